//! metrodyn: the dynamic-quality study of a metro car (see `docs/model.md`).
//!
//! - [`sim`]: the physics, pure and deterministic (vehicle, model, track, integration,
//!   spectral method, indicators, modal analysis, studies, the checks of docs/model.md §8).
//! - [`cli`]: the `metrodyn` command line; [`validate`] its validation report; [`logging`]
//!   where and how the service logs; [`readable_json`] JSON laid out for people.
//! - [`derived`]: the figures a study's reads serve, derived from its pieces once.
//! - [`server`]: the REST service, built from [`api`] (HTTP), [`store`] (SQLite) and
//!   [`worker`] (the simulation thread pool), behind [`auth`] (API keys, scopes, tenants);
//!   [`http`] holds what the API and access control share (problem details, resources).
pub mod api;
pub mod auth;
pub mod cli;
pub mod derived;
pub mod http;
pub mod logging;
pub mod notify;
pub mod readable_json;
pub mod report;
pub mod server;
pub mod sim;
pub mod store;
pub mod validate;
pub mod worker;
