//! Webhooks (docs/webhooks.md): a study's `notify` read off its document, the destinations
//! it may name, the Standard Webhooks signature, and the delivery of the outbox the store
//! keeps (`crate::store::webhooks`), by any node.

pub mod deliver;
pub mod destination;
pub mod sign;
pub mod target;

pub use deliver::{DeliverySettings, install_crypto};
pub use destination::{Allowed, Destinations, Refusal, Resolver, SystemResolver};
pub use target::Notify;
