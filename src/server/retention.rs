//! `--retain-days N`: the studies that ended (succeeded, failed, cancelled) more than N days
//! ago are deleted with everything stored of them, each with an entry `study.purge` in the
//! audit log. A queued or running study is never purged, however old. Without the flag every
//! study is kept.
//!
//! Any node may run it (`serve` and `worker` take the flag): the store deletes each study
//! once however many nodes purge at once, and whichever deleted it writes its entry.

use std::sync::Arc;
use std::time::Duration;

use tokio::sync::watch;
use tokio::task::JoinHandle;

use crate::store::{AuditEntry, Store, StudyRecord};

/// The longest retention the flag takes (a hundred years): far beyond any use, and well
/// inside what a [`Duration`] holds.
const MAX_DAYS: f64 = 36_500.0;
const SECONDS_PER_DAY: f64 = 86_400.0;
/// Studies deleted by one call of the store; a full batch is followed by another at once.
const BATCH: u32 = 100;
/// The pause between purges: an hour, or a 24th of a retention shorter than a day (so that a
/// study goes within about 4 % of its retention), but never under a second.
const LONGEST_PAUSE: Duration = Duration::from_secs(3600);
const SHORTEST_PAUSE: Duration = Duration::from_secs(1);
/// The `client` of a purge's audit entries.
const CLIENT: &str = "retention";

/// The retention flag, the same on `serve` and `worker`.
#[derive(Debug, clap::Args)]
pub struct RetentionArgs {
    /// Delete the studies that ended (succeeded, failed or cancelled) more than this many
    /// days ago, with everything stored of them, each audited as `study.purge`; a fraction
    /// is accepted (`0.5`: twelve hours). Checked on start, then every hour (a 24th of a
    /// retention under a day). Default: keep every study.
    #[arg(
        long = "retain-days",
        env = "METRODYN_RETAIN_DAYS",
        value_name = "DAYS",
        value_parser = parse_days
    )]
    pub retain_days: Option<Duration>,
}

/// `DAYS` of `--retain-days`: a number of days over 0, at most [`MAX_DAYS`].
fn parse_days(text: &str) -> Result<Duration, String> {
    let days: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number of days (such as 30 or 0.5)"))?;
    if !(days > 0.0 && days <= MAX_DAYS) {
        return Err(format!(
            "{text} days: must be over 0 and at most {MAX_DAYS}"
        ));
    }
    Ok(Duration::from_secs_f64(days * SECONDS_PER_DAY))
}

/// How long a node waits between purges of a retention of `age`.
fn pause(age: Duration) -> Duration {
    (age / 24).clamp(SHORTEST_PAUSE, LONGEST_PAUSE)
}

/// Purge the studies that ended more than `age` ago, now and after every [`pause`], until
/// `stop` turns `true`.
pub fn spawn(
    store: Arc<dyn Store>,
    age: Duration,
    mut stop: watch::Receiver<bool>,
) -> JoinHandle<()> {
    tokio::spawn(async move {
        while !*stop.borrow() {
            // A full batch may have left more: the next one at once.
            if purge(&*store, age).await == BATCH as usize {
                continue;
            }
            tokio::select! {
                _ = tokio::time::sleep(pause(age)) => {}
                _ = stop.changed() => {}
            }
        }
    })
}

/// One batch: delete, then audit what was deleted; how many. A failure is logged, and the
/// next purge tries again.
async fn purge(store: &dyn Store, age: Duration) -> usize {
    let purged = match store.purge_ended(age, BATCH).await {
        Ok(purged) => purged,
        Err(e) => {
            tracing::warn!(error = %e, "purging the studies past their retention failed");
            return 0;
        }
    };
    let days = age.as_secs_f64() / SECONDS_PER_DAY;
    for record in &purged {
        if let Err(e) = store.record_audit(entry(record, days)).await {
            tracing::error!(error = %e, study = %record.id, "writing the audit log failed");
        }
    }
    if !purged.is_empty() {
        tracing::info!(
            purged = purged.len(),
            retain_days = days,
            "deleted ended studies"
        );
    }
    purged.len()
}

/// The audit entry of a purged study: no key acted, the study's tenant, what it was.
fn entry(record: &StudyRecord, days: f64) -> AuditEntry {
    let ended = record
        .finished_at
        .as_ref()
        .map_or_else(|| "at an unknown time".to_string(), |at| at.to_string());
    AuditEntry {
        key_id: None,
        key_name: None,
        tenant: Some(record.tenant.clone()),
        action: "study.purge".into(),
        target: Some(record.id.to_string()),
        client: CLIENT.into(),
        detail: Some(format!(
            "{}, ended {ended}; --retain-days {days}",
            record.status.as_str()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn days_are_a_positive_number_and_set_the_pause() {
        assert_eq!(parse_days("30"), Ok(Duration::from_secs(30 * 86_400)));
        assert_eq!(parse_days("0.5"), Ok(Duration::from_secs(43_200)));
        for bad in ["0", "-1", "nan", "inf", "1e9", "a week", ""] {
            assert!(parse_days(bad).is_err(), "{bad:?} was accepted");
        }
        assert_eq!(pause(Duration::from_secs(30 * 86_400)), LONGEST_PAUSE);
        assert_eq!(
            pause(Duration::from_secs(43_200)),
            Duration::from_secs(1800)
        );
        assert_eq!(pause(Duration::from_secs(5)), SHORTEST_PAUSE);
    }
}
