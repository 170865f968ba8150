//! What the HTTP floors share, below both: the RFC 9457 problem type and the errors that
//! become one ([`problem`]), the listener that answers a broken request with a problem before
//! the application sees it ([`connection`]), and the resources the API serves
//! ([`resource`]). It imports the simulator and the store, never the API or access control,
//! so that access control (in front of the API) and the figures derived for
//! reads can use them without importing the API.

pub mod connection;
pub mod problem;
pub mod resource;
