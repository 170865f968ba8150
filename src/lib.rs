//! metrodyn: the dynamic-quality study of a metro car (see `docs/model.md`).
//!
//! The modules, bottom up (the layers of docs/architecture.md): each imports only those
//! before it in this list.
//!
//! - [`sim`]: the physics, pure: a study document in, results out; it imports nothing outside
//!   itself. Beside it [`logging`] (where the service logs) and [`readable_json`] (JSON laid
//!   out for people).
//! - [`store`]: the database, SQLite and PostgreSQL behind one trait.
//! - [`http`]: what the API and access control share: the problem type, the listener, the
//!   resources served. Beside it [`report`] (the charts and the HTML report) and
//!   [`validate`] (the validation report).
//! - [`derived`]: a final study's figures (modal tables, result, power curve, report page),
//!   derived once.
//! - [`notify`]: webhooks (a study's `notify`, safe destinations, the signature, the delivery
//!   of the outbox); beside it [`worker`], the pool that claims pieces and runs them under a
//!   lease.
//! - [`auth`]: keys, scopes, tenants, quotas, the audit log.
//! - [`api`]: the routes, HTTP into studies and results into responses.
//! - [`server`]: the roles of a node (`serve`, `worker`), their start-up and shutdown.
//! - [`cli`]: the `metrodyn` command line.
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
