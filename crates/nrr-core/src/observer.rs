//! Observers see every event of a run: new best solutions, iterations, restarts.

use serde::{Deserialize, Serialize};
use std::time::Duration;

/// Something that happened during a run.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Event {
    /// The initial solution is ready.
    Started {
        /// Time since the run started.
        elapsed: Duration,
        /// Its cost.
        cost: f64,
    },
    /// A new best solution was found.
    NewBest {
        /// Iteration that found it.
        iteration: u64,
        /// Time since the run started.
        elapsed: Duration,
        /// Its cost.
        cost: f64,
    },
    /// An iteration finished.
    Iteration {
        /// Its number (1-based).
        iteration: u64,
        /// Time since the run started.
        elapsed: Duration,
        /// Cost of the current solution after the acceptance decision.
        current: f64,
        /// Best cost so far.
        best: f64,
        /// Whether the candidate was accepted.
        accepted: bool,
        /// Fraction of the budget used.
        progress: f64,
    },
    /// The search restarted from the best or from a fresh solution.
    Restart {
        /// Iteration at which it happened.
        iteration: u64,
        /// Cost of the solution the search continues from.
        cost: f64,
    },
}

/// Receives the events of a run (progress bars, logging, trajectory recording).
pub trait Observer: Send {
    /// Called for each event, in order.
    fn observe(&mut self, event: &Event);
}

impl<T: Observer + ?Sized> Observer for &mut T {
    fn observe(&mut self, event: &Event) {
        (**self).observe(event);
    }
}

impl<T: Observer + ?Sized> Observer for Box<T> {
    fn observe(&mut self, event: &Event) {
        (**self).observe(event);
    }
}

/// One point of the anytime trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryPoint {
    /// Seconds since the run started.
    pub seconds: f64,
    /// Best cost at that time.
    pub best_cost: f64,
}

/// The anytime trajectory: the best cost each time it changed.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// The points, in time order.
    pub points: Vec<TrajectoryPoint>,
}

impl Observer for Trajectory {
    fn observe(&mut self, event: &Event) {
        match *event {
            Event::Started { elapsed, cost } | Event::NewBest { elapsed, cost, .. } => {
                self.points.push(TrajectoryPoint {
                    seconds: elapsed.as_secs_f64(),
                    best_cost: cost,
                })
            }
            _ => {}
        }
    }
}
