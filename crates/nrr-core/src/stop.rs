//! When the engine stops: wall time, iterations, a target cost, an interrupt flag, or any of them.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A stopping rule, checked before every iteration.
///
/// ```
/// use std::time::Duration;
/// use nrr_core::Stop;
///
/// let stop = Stop::any([Stop::Time(Duration::from_secs(10)), Stop::Iterations(500)]);
/// assert!(!stop.is_met(Duration::from_secs(1), 10, 100.0));
/// assert!(stop.is_met(Duration::from_secs(1), 500, 100.0));
/// // With an iteration limit, progress counts iterations (reproducible), not the clock.
/// assert!((stop.progress(Duration::from_secs(5), 100) - 0.2).abs() < 1e-12);
/// let clock = Stop::Time(Duration::from_secs(10));
/// assert!((clock.progress(Duration::from_secs(5), 100) - 0.5).abs() < 1e-12);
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

    /// Fraction of the budget used, in `[0, 1]`, 0 when there is no limit. With an iteration
    /// limit it is the share of the iterations done (the largest over several), whatever the
    /// clock says, so that a run with an iteration budget is reproducible even where a time
    /// limit stands beside it as a safety net; otherwise the share of the (shortest) time limit.
    pub fn progress(&self, elapsed: Duration, iterations: u64) -> f64 {
        let p = match self.iteration_progress(iterations) {
            Some(p) => p,
            None => self.time_progress(elapsed).unwrap_or(0.0),
        };
        p.clamp(0.0, 1.0)
    }

    fn iteration_progress(&self, iterations: u64) -> Option<f64> {
        match self {
            Stop::Iterations(limit) if *limit > 0 => Some(iterations as f64 / *limit as f64),
            Stop::Iterations(_) => Some(1.0),
            Stop::AnyOf(rules) => rules
                .iter()
                .filter_map(|r| r.iteration_progress(iterations))
                .reduce(f64::max),
            _ => None,
        }
    }

    fn time_progress(&self, elapsed: Duration) -> Option<f64> {
        match self {
            Stop::Time(limit) if !limit.is_zero() => {
                Some(elapsed.as_secs_f64() / limit.as_secs_f64())
            }
            Stop::Time(_) => Some(1.0),
            Stop::AnyOf(rules) => rules
                .iter()
                .filter_map(|r| r.time_progress(elapsed))
                .reduce(f64::max),
            _ => None,
        }
    }

    /// The shortest wall-time limit among the rules, if any.
    pub fn time_limit(&self) -> Option<Duration> {
        match self {
            Stop::Time(limit) => Some(*limit),
            Stop::AnyOf(rules) => rules.iter().filter_map(Stop::time_limit).min(),
            _ => None,
        }
    }

    /// The wall time that is the run's budget: the shortest time limit where there is no
    /// iteration limit, `None` otherwise (with an iteration limit the iterations are the budget,
    /// as in [`Stop::progress`], and a time limit beside it is a safety net).
    ///
    /// ```
    /// use std::time::Duration;
    /// use nrr_core::Stop;
    ///
    /// let minute = Duration::from_secs(60);
    /// assert_eq!(Stop::Time(minute).time_budget(), Some(minute));
    /// assert_eq!(Stop::any([Stop::Time(minute), Stop::Iterations(10)]).time_budget(), None);
    /// ```
    pub fn time_budget(&self) -> Option<Duration> {
        match self.iteration_progress(0) {
            Some(_) => None,
            None => self.time_limit(),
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

/// What a long step before or inside an iteration checks to end early: the wall-time limit and
/// the interrupt flags of a run's [`Stop`], from the run's start (an iteration or a target cost
/// limit does not apply before there is a solution). The engine hands one to
/// [`InitialSolution::initial`](crate::InitialSolution::initial).
///
/// ```
/// use std::sync::Arc;
/// use std::sync::atomic::{AtomicBool, Ordering};
/// use std::time::{Duration, Instant};
/// use nrr_core::{Halt, Stop};
///
/// let flag = Arc::new(AtomicBool::new(false));
/// let stop = Stop::any([Stop::Iterations(10), Stop::Interrupt(flag.clone())]);
/// let halt = Halt::new(&stop, Instant::now());
/// assert!(!halt.is_due(), "iterations do not halt a construction");
/// flag.store(true, Ordering::Relaxed);
/// assert!(halt.is_due());
/// assert!(Halt::new(&Stop::Time(Duration::ZERO), Instant::now()).is_due());
/// assert!(!Halt::never().is_due());
/// ```
#[derive(Debug, Clone, Default)]
pub struct Halt {
    deadline: Option<Instant>,
    flags: Vec<Arc<AtomicBool>>,
}

impl Halt {
    /// Never due (a step outside a run, or a run bounded by iterations only).
    pub fn never() -> Self {
        Self::default()
    }

    /// Due once the shortest time limit of `stop`, counted from `started`, has passed or one
    /// of its interrupt flags is set.
    pub fn new(stop: &Stop, started: Instant) -> Self {
        fn flags(stop: &Stop, out: &mut Vec<Arc<AtomicBool>>) {
            match stop {
                Stop::Interrupt(flag) => out.push(flag.clone()),
                Stop::AnyOf(rules) => rules.iter().for_each(|r| flags(r, out)),
                Stop::Time(_) | Stop::Iterations(_) | Stop::TargetCost(_) => {}
            }
        }
        let mut halt = Self {
            deadline: stop.time_limit().and_then(|t| started.checked_add(t)),
            flags: Vec::new(),
        };
        flags(stop, &mut halt.flags);
        halt
    }

    /// Whether the step should end now, returning what it has.
    pub fn is_due(&self) -> bool {
        self.flags.iter().any(|f| f.load(Ordering::Relaxed))
            || self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}
