//! When to stop: one object, a deadline and a cancel flag, passed to every long loop.
//!
//! Loops poll [`Termination::reason`] every few hundred iterations (reading the clock costs
//! tens of nanoseconds); a stopped loop returns what it has and says why, as a status.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Why a run stopped before it was done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stop {
    /// The time limit was reached.
    TimeLimit,
    /// The caller cancelled the run (Ctrl-C).
    Cancelled,
}

impl Stop {
    /// The name used in plan files.
    pub fn name(self) -> &'static str {
        match self {
            Self::TimeLimit => "time_limit",
            Self::Cancelled => "cancelled",
        }
    }
}

/// A deadline and a cancel flag; the default never stops.
#[derive(Debug, Clone, Default)]
pub struct Termination {
    deadline: Option<Instant>,
    cancel: Option<Arc<AtomicBool>>,
}

/// How many iterations a loop runs between two polls of its [`Termination`]: rare enough that
/// the clock is free, often enough that a stop is seen within microseconds.
pub const POLL_EVERY: usize = 256;

impl Termination {
    /// Never stops.
    pub fn never() -> Self {
        Self::default()
    }

    /// Stops `seconds` from now (`None`: no time limit). Seconds beyond what a `Duration` holds
    /// mean no limit.
    pub fn within_seconds(seconds: Option<f64>) -> Self {
        let deadline =
            seconds.and_then(|s| Duration::try_from_secs_f64(s).ok()).and_then(|d| Instant::now().checked_add(d));
        Self { deadline, cancel: None }
    }

    /// The same, also stopping when `flag` is set (by another thread).
    #[must_use]
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// The same, with the deadline brought forward to `limit` from now if that is earlier
    /// (budgets of one stage inside the run's limit).
    #[must_use]
    pub fn at_most(&self, limit: Duration) -> Self {
        let own = Instant::now().checked_add(limit);
        let deadline = match (self.deadline, own) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        Self { deadline, cancel: self.cancel.clone() }
    }

    /// The same, with the deadline brought forward to `ms` milliseconds from now if earlier.
    #[must_use]
    pub fn at_most_ms(&self, ms: f64) -> Self {
        match Duration::try_from_secs_f64(ms / 1e3) {
            Ok(d) => self.at_most(d),
            Err(_) => self.clone(),
        }
    }

    /// The same, with the deadline brought forward so that at most `fraction` of the time left
    /// is used (a stage that must leave time for the stages after it). Without a deadline, the
    /// same.
    #[must_use]
    pub fn share(&self, fraction: f64) -> Self {
        match self.remaining() {
            Some(left) => self.at_most(left.mul_f64(fraction.clamp(0.0, 1.0))),
            None => self.clone(),
        }
    }

    /// Why to stop now, if at all. Cancellation wins over the deadline.
    pub fn reason(&self) -> Option<Stop> {
        if self.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Some(Stop::Cancelled);
        }
        match self.deadline {
            Some(d) if Instant::now() >= d => Some(Stop::TimeLimit),
            _ => None,
        }
    }

    /// Whether to stop now.
    pub fn stopped(&self) -> bool {
        self.reason().is_some()
    }

    /// Whether the run was cancelled (as opposed to timed out).
    pub fn cancelled(&self) -> bool {
        self.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// Time left before the deadline (`None`: no deadline).
    pub fn remaining(&self) -> Option<Duration> {
        self.deadline.map(|d| d.saturating_duration_since(Instant::now()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn never_stops_without_a_limit() {
        assert_eq!(Termination::never().reason(), None);
        assert_eq!(Termination::within_seconds(None).reason(), None);
        assert_eq!(Termination::within_seconds(Some(1e300)).reason(), None);
    }

    #[test]
    fn a_past_deadline_stops_and_cancel_wins() {
        let t = Termination::within_seconds(Some(0.0));
        assert_eq!(t.reason(), Some(Stop::TimeLimit));
        let flag = Arc::new(AtomicBool::new(false));
        let t = Termination::within_seconds(Some(0.0)).with_cancel(flag.clone());
        flag.store(true, Ordering::Relaxed);
        assert_eq!(t.reason(), Some(Stop::Cancelled));
        assert!(t.at_most_ms(1e9).cancelled());
    }

    #[test]
    fn a_share_leaves_time_for_what_follows() {
        let run = Termination::within_seconds(Some(100.0));
        let half = run.share(0.5).remaining().unwrap();
        assert!(half <= Duration::from_secs(50) && half > Duration::from_secs(49));
        assert_eq!(Termination::never().share(0.5).remaining(), None);
    }

    #[test]
    fn a_stage_budget_only_brings_the_deadline_forward() {
        let run = Termination::within_seconds(Some(3600.0));
        assert!(run.at_most_ms(0.0).stopped());
        assert!(!run.at_most_ms(1e12).stopped());
        assert!(run.at_most_ms(1e12).remaining().unwrap() <= Duration::from_secs(3600));
        assert!(Termination::never().at_most_ms(0.0).stopped());
    }
}
