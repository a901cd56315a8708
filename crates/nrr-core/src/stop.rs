//! When the engine stops: wall time, iterations, a target cost, an interrupt flag, or any of them.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// A stopping rule, checked before every iteration.
///
/// ```
/// use std::time::Duration;
/// use nrr_core::Stop;
///
/// let stop = Stop::any([Stop::Time(Duration::from_secs(10)), Stop::Iterations(500)]);
/// assert!(!stop.is_met(Duration::from_secs(1), 10, 100.0));
/// assert!(stop.is_met(Duration::from_secs(1), 500, 100.0));
/// assert!((stop.progress(Duration::from_secs(5), 100) - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub enum Stop {
    /// Stop once this much wall time has passed since the run started (initial solution included).
    Time(Duration),
    /// Stop after this many iterations.
    Iterations(u64),
    /// Stop once the best cost is at or below this value.
    TargetCost(f64),
    /// Stop when the flag is set (e.g. by a Ctrl-C handler).
    Interrupt(Arc<AtomicBool>),
    /// Stop when any of the rules is met.
    AnyOf(Vec<Stop>),
}

impl Stop {
    /// Combines rules: stop when any is met.
    pub fn any(rules: impl IntoIterator<Item = Stop>) -> Self {
        Stop::AnyOf(rules.into_iter().collect())
    }

    /// Whether the rule is met after `elapsed` time, `iterations` iterations and `best` cost.
    pub fn is_met(&self, elapsed: Duration, iterations: u64, best: f64) -> bool {
        match self {
            Stop::Time(limit) => elapsed >= *limit,
            Stop::Iterations(limit) => iterations >= *limit,
            Stop::TargetCost(target) => best <= *target,
            Stop::Interrupt(flag) => flag.load(Ordering::Relaxed),
            Stop::AnyOf(rules) => rules.iter().any(|r| r.is_met(elapsed, iterations, best)),
        }
    }

    /// Fraction of the budget used, in `[0, 1]`: the largest over the time and iteration
    /// limits, 0 when there is none.
    pub fn progress(&self, elapsed: Duration, iterations: u64) -> f64 {
        let p = match self {
            Stop::Time(limit) if !limit.is_zero() => elapsed.as_secs_f64() / limit.as_secs_f64(),
            Stop::Time(_) => 1.0,
            Stop::Iterations(limit) if *limit > 0 => iterations as f64 / *limit as f64,
            Stop::Iterations(_) => 1.0,
            Stop::TargetCost(_) | Stop::Interrupt(_) => 0.0,
            Stop::AnyOf(rules) => rules
                .iter()
                .map(|r| r.progress(elapsed, iterations))
                .fold(0.0, f64::max),
        };
        p.clamp(0.0, 1.0)
    }

    /// The shortest wall-time limit among the rules, if any.
    pub fn time_limit(&self) -> Option<Duration> {
        match self {
            Stop::Time(limit) => Some(*limit),
            Stop::AnyOf(rules) => rules.iter().filter_map(Stop::time_limit).min(),
            _ => None,
        }
    }

    /// Whether the rule bounds the run by time or iterations (a run needs one of them or an
    /// interrupt to end).
    pub fn is_bounded(&self) -> bool {
        match self {
            Stop::Time(_) | Stop::Iterations(_) | Stop::Interrupt(_) => true,
            Stop::TargetCost(_) => false,
            Stop::AnyOf(rules) => rules.iter().any(Stop::is_bounded),
        }
    }
}
