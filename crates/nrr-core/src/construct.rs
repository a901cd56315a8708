//! A construction heuristic run alone, reported like an engine run.

use crate::engine::{EngineError, RunResult, RunStats};
use crate::observer::{Event, Observer, Trajectory};
use crate::state::Problem;
use crate::strategy::{InitialSolution, SolverRng};
use rand::SeedableRng;
use std::time::Instant;

/// Runs a construction heuristic alone, reported like an engine run with zero iterations: the
/// solution is validated and its cost recomputed.
pub fn construct<'a>(
    mut init: impl InitialSolution + 'a,
    problem: &'a Problem,
    seed: u64,
    mut observers: Vec<Box<dyn Observer + 'a>>,
) -> Result<RunResult, EngineError> {
    let start = Instant::now();
    let mut rng = SolverRng::seed_from_u64(seed);
    let solution = init
        .initial(problem, &crate::Halt::never(), &mut rng)
        .map_err(|source| EngineError::Strategy {
            stage: "init",
            name: init.name().to_string(),
            source,
        })?;
    solution
        .validate(problem.instance())
        .map_err(|source| EngineError::Infeasible {
            stage: "init",
            name: init.name().to_string(),
            source,
        })?;
    let cost = solution.cost(problem.instance());
    let elapsed = start.elapsed();
    let event = Event::Started { elapsed, cost };
    let mut trajectory = Trajectory::default();
    trajectory.observe(&event);
    for o in &mut observers {
        o.observe(&event);
    }
    Ok(RunResult {
        solution,
        cost,
        initial_cost: cost,
        trajectory,
        stats: RunStats {
            time_init: elapsed,
            ..RunStats::default()
        },
        elapsed,
    })
}
