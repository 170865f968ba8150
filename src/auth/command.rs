//! `metrodyn keys create|list|revoke`: key management on the database, for the operator
//! (the first key of a service can only come from here).

use std::process::ExitCode;

use clap::{Args, Subcommand};

use super::keys::{self, KeyRequest};
use crate::notify::Notify;
use crate::notify::destination::check_form;
use crate::notify::target;
use crate::store::{
    self, AuditEntry, KeyQuotas, KeyRecord, Location, RevokeOutcome, Scope, Store, Timestamp,
};

#[derive(Debug, Args)]
pub struct KeysArgs {
    #[command(subcommand)]
    pub command: KeysCommand,
}

#[derive(Debug, Args)]
pub struct Database {
    /// The service's database (the same as `serve --database`: a SQLite path or `sqlite:`
    /// URL, or a `postgres://` URL).
    #[arg(long, env = "METRODYN_DATABASE", default_value = "metrodyn.db")]
    pub database: Location,
}

#[derive(Debug, Subcommand)]
pub enum KeysCommand {
    /// Create a key and print its token, alone on the last line (it is shown only once).
    Create {
        #[command(flatten)]
        db: Database,
        /// Unique name of the key (letters, digits, `.`, `_`, `-`).
        #[arg(long)]
        name: String,
        /// Comma-separated: submit, read, admin (admin implies the others, and sees every
        /// tenant).
        #[arg(long, value_parser = parse_scopes)]
        scopes: ScopeList,
        /// The team whose studies the key submits and sees (default: the name).
        #[arg(long)]
        tenant: Option<String>,
        /// The tenant's bound on queued or running pieces with this key.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        max_queued_pieces: Option<u64>,
        /// The tenant's submissions per minute with this key.
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
        submissions_per_minute: Option<u32>,
        /// The tenant's burst of submissions with this key.
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
        submission_burst: Option<u32>,
        /// The default webhook of the studies submitted with this key that name no `notify`
        /// (docs/webhooks.md). Checked here as a URL only (https, or http); the service
        /// checks the destination against its allow-list when a study uses it. Its secret
        /// is printed once.
        #[arg(long, value_name = "URL")]
        notify_url: Option<String>,
        /// An event of that webhook (repeat for more; default: the study's end).
        #[arg(long = "notify-event", value_name = "EVENT", requires = "notify_url")]
        notify_events: Vec<String>,
    },
    /// List the keys (never their tokens).
    List {
        #[command(flatten)]
        db: Database,
    },
    /// Revoke a key: it stops working at once.
    Revoke {
        #[command(flatten)]
        db: Database,
        #[arg(long)]
        name: String,
    },
}

/// Scopes arrive as one comma-separated value.
#[derive(Clone, Debug)]
pub struct ScopeList(Vec<Scope>);

fn parse_scopes(text: &str) -> Result<ScopeList, String> {
    Scope::parse_list(text).map(ScopeList)
}

pub fn main(args: KeysArgs) -> ExitCode {
    let runtime = match tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
    {
        Ok(runtime) => runtime,
        Err(e) => return fail(&format!("cannot start the async runtime: {e}")),
    };
    match runtime.block_on(run(args.command)) {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(message) => fail(&message),
    }
}

fn fail(message: &str) -> ExitCode {
    eprintln!("metrodyn keys: {message}");
    ExitCode::from(2)
}

async fn run(command: KeysCommand) -> Result<String, String> {
    let location = match &command {
        KeysCommand::Create { db, .. }
        | KeysCommand::List { db }
        | KeysCommand::Revoke { db, .. } => db.database.clone(),
    };
    let store = store::open(&location)
        .await
        .map_err(|e| format!("opening {location}: {e}"))?;
    let out = execute(&*store, command).await;
    store.close().await;
    out
}

async fn execute(store: &dyn Store, command: KeysCommand) -> Result<String, String> {
    match command {
        KeysCommand::Create {
            name,
            scopes,
            tenant,
            max_queued_pieces,
            submissions_per_minute,
            submission_burst,
            notify_url,
            notify_events,
            ..
        } => {
            let notify = match notify_url {
                Some(url) => Some(notify(url, notify_events)?),
                None => None,
            };
            let request = KeyRequest {
                name,
                tenant,
                scopes: scopes.0,
                quotas: KeyQuotas {
                    max_queued_pieces,
                    submissions_per_minute,
                    submission_burst,
                },
                notify,
            };
            let (key, token) = keys::issue(store, request)
                .await
                .map_err(|e| e.to_string())?;
            audit(store, "key.create", &key).await?;
            Ok(created(&key, token.expose()))
        }
        KeysCommand::List { .. } => {
            let keys = store.keys().await.map_err(|e| e.to_string())?;
            Ok(table(&keys))
        }
        KeysCommand::Revoke { name, .. } => match store.revoke_key(&name).await {
            Ok(RevokeOutcome::Revoked(key)) => {
                audit(store, "key.revoke", &key).await?;
                Ok(format!("revoked key {}\n", key.name))
            }
            Ok(RevokeOutcome::AlreadyRevoked(key)) => Ok(format!(
                "key {} was already revoked at {}\n",
                key.name,
                key.revoked_at.as_ref().map_or("", Timestamp::as_str)
            )),
            Ok(RevokeOutcome::NotFound) => Err(format!("no key named {name:?}")),
            Err(e) => Err(e.to_string()),
        },
    }
}

/// The key's webhook as the API would read it (the same field names in errors), its URL
/// checked for its form only: the command line knows no allow-list.
fn notify(url: String, events: Vec<String>) -> Result<Notify, String> {
    let mut value = serde_json::json!({ "url": url });
    if !events.is_empty() {
        value["events"] = serde_json::json!(events);
    }
    let notify = target::parse(&value).map_err(|e| e.to_string())?;
    check_form(&notify.url).map_err(|reason| format!("notify.url: {reason}"))?;
    Ok(notify)
}

fn created(key: &KeyRecord, token: &str) -> String {
    let mut out = format!(
        "created key {} (tenant {}, scopes {})",
        key.name,
        key.tenant,
        Scope::join(&key.scopes)
    );
    if let Some(n) = &key.notify {
        out += &format!(
            "; webhook of its studies that name none: {} ({}), signed with the secret {} \
             (shown only this once)",
            n.url,
            n.events.join(","),
            n.secret
        );
    }
    out + &format!("; the token below is shown only this once:\n{token}\n")
}

async fn audit(store: &dyn Store, action: &str, key: &KeyRecord) -> Result<(), String> {
    let entry = AuditEntry {
        key_id: None,
        key_name: None,
        tenant: Some(key.tenant.clone()),
        action: action.to_string(),
        target: Some(key.name.clone()),
        client: "cli".to_string(),
        detail: Some(format!("scopes {}", Scope::join(&key.scopes))),
    };
    store.record_audit(entry).await.map_err(|e| e.to_string())
}

fn table(keys: &[KeyRecord]) -> String {
    let mut out = format!(
        "{:<24} {:<16} {:<18} {:<24} {:<24} {:<24} {}\n",
        "name", "tenant", "scopes", "created", "last used", "revoked", "notify"
    );
    for k in keys {
        out += &format!(
            "{:<24} {:<16} {:<18} {:<24} {:<24} {:<24} {}\n",
            k.name,
            k.tenant,
            Scope::join(&k.scopes),
            k.created_at,
            k.last_used_at.as_ref().map_or("-", Timestamp::as_str),
            k.revoked_at.as_ref().map_or("-", Timestamp::as_str),
            // Never the secret: it was shown once, at creation.
            k.notify.as_ref().map_or("-".into(), |n| format!(
                "{} ({})",
                n.url,
                n.events.join(",")
            )),
        );
    }
    out
}
