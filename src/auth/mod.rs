//! Access control: API keys, scopes and tenants, as one layer in front of `/v1`.
//!
//! - [`token`]: the shape of a token (`mdk_<id>_<secret>`), its hash, the constant-time
//!   comparison.
//! - [`keys`]: issuing and revoking keys, shared by `metrodyn keys` and `/v1/keys`.
//! - [`caller`]: who is asking ([`Caller`]: the key, its tenant and scopes, the peer).
//! - [`command`]: `metrodyn keys create|list|revoke`.
//! - [`ticket`]: short-lived signed tickets for what a browser opens by navigation.
//! - [`layer`]: the middleware that turns an `Authorization: Bearer` header into a
//!   [`Caller`] (401 when it cannot, 403 when the scope is missing).
//!
//! Modes: while no key exists the service is open (every caller is the tenant `default`),
//! which the server allows only on a loopback address unless told `--insecure-open`. Once
//! a key exists every `/v1` request needs one. Key management and the audit log need an
//! admin key in either mode: the first key comes from the command line.

pub mod caller;
pub mod command;
pub mod keys;
pub mod layer;
pub mod ticket;
pub mod token;

pub use caller::Caller;
pub use layer::{Authenticator, authenticate};
pub use token::Token;
