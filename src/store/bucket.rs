//! The token bucket of a tenant's submission rate, as pure arithmetic so that every backend
//! keeps the same two numbers (tokens, time of the last refill) and agrees on the answer.

use super::{NewStudy, SubmitOutcome, TenantQuota};

/// The state of one bucket as stored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bucket {
    pub tokens: f64,
    pub refilled_ms: i64,
}

/// What taking one token gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Take {
    /// Store this state if the submission goes ahead.
    Taken(Bucket),
    /// Empty: one token is back after this many milliseconds.
    Empty { retry_after_ms: u64 },
}

/// Refill `bucket` (a new tenant starts full) up to `now_ms` and take one token.
pub fn take(bucket: Option<Bucket>, quota: &TenantQuota, now_ms: i64) -> Take {
    let burst = f64::from(quota.burst.max(1));
    let per_ms = f64::from(quota.per_minute) / 60_000.0;
    let tokens = match bucket {
        None => burst,
        Some(b) => {
            // A clock that stepped back refills nothing rather than draining the bucket.
            let elapsed = (now_ms - b.refilled_ms).max(0) as f64;
            (b.tokens + elapsed * per_ms).min(burst)
        }
    };
    if tokens >= 1.0 {
        return Take::Taken(Bucket {
            tokens: tokens - 1.0,
            refilled_ms: now_ms,
        });
    }
    let retry_after_ms = if per_ms > 0.0 {
        ((1.0 - tokens) / per_ms).ceil() as u64
    } else {
        // A rate of zero never refills: a day is as good as never for a client's retry.
        86_400_000
    };
    Take::Empty { retry_after_ms }
}

/// The answer of the quotas to one submission.
#[derive(Clone, Debug)]
pub enum Admission {
    /// Store this bucket with the study.
    Admitted(Bucket),
    /// The refusal naming the quota.
    Refused(SubmitOutcome),
}

/// Whether the tenant of `new` may submit it now: the bucket to store if the study is
/// stored, or the refusal naming the quota. Both backends load the same two facts (the
/// stored bucket, the tenant's live pieces) in their dialect and decide here.
pub fn admit(
    stored: Option<Bucket>,
    tenant_active_pieces: u64,
    new: &NewStudy,
    quota: &TenantQuota,
    now_ms: i64,
) -> Admission {
    let bucket = match take(stored, quota, now_ms) {
        Take::Taken(bucket) => bucket,
        Take::Empty { retry_after_ms } => {
            return Admission::Refused(SubmitOutcome::RateLimited {
                retry_after_ms,
                per_minute: quota.per_minute,
            });
        }
    };
    if tenant_active_pieces + u64::from(new.pieces_total) > quota.max_queued_pieces {
        return Admission::Refused(SubmitOutcome::TenantQueueFull {
            active_pieces: tenant_active_pieces,
            limit: quota.max_queued_pieces,
        });
    }
    Admission::Admitted(bucket)
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUOTA: TenantQuota = TenantQuota {
        max_queued_pieces: 100,
        per_minute: 60,
        burst: 2,
    };

    #[test]
    fn a_new_tenant_gets_the_burst_then_waits_for_the_refill() {
        let Take::Taken(one) = take(None, &QUOTA, 1000) else {
            panic!("first")
        };
        assert_eq!(one.tokens, 1.0);
        let Take::Taken(two) = take(Some(one), &QUOTA, 1000) else {
            panic!("second")
        };
        assert_eq!(two.tokens, 0.0);
        // 60 per minute: one token a second; 250 ms later three quarters are missing.
        assert_eq!(
            take(Some(two), &QUOTA, 1250),
            Take::Empty {
                retry_after_ms: 750
            }
        );
        assert!(matches!(take(Some(two), &QUOTA, 2000), Take::Taken(_)));
    }

    #[test]
    fn the_bucket_never_holds_more_than_the_burst() {
        let idle = Bucket {
            tokens: 0.0,
            refilled_ms: 0,
        };
        let Take::Taken(after) = take(Some(idle), &QUOTA, 3_600_000) else {
            panic!("refilled")
        };
        assert_eq!(after.tokens, 1.0);
    }
}
