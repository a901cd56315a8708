//! Plugging a user-written selection policy into the `nrr-heuristic` preset.
//!
//! `FarthestFromDepot` ruins the sub-graph whose tours lie farthest from the depot on average
//! (it ignores the scores); everything else is the preset, unchanged.
//!
//! Run with `cargo run --release -p nrr --example custom_selector`.

use nrr::prelude::*;
use std::path::Path;

/// Picks the SG whose tour centres are farthest from the depot on average.
struct FarthestFromDepot;

impl Selector for FarthestFromDepot {
    fn name(&self) -> &str {
        "farthest-from-depot"
    }

    fn select(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        _scores: &[f64],
        _rng: &mut SolverRng,
    ) -> Result<Selection, StrategyError> {
        let depot = problem.instance().depot();
        let distance = |g: &SubGraph| {
            let total: f64 = g
                .tours()
                .iter()
                .map(|&t| (state.tour(t).centre() - depot).norm())
                .sum();
            total / g.tours().len() as f64
        };
        let farthest = (0..subgraphs.len())
            .max_by(|&a, &b| distance(&subgraphs[a]).total_cmp(&distance(&subgraphs[b])))
            .ok_or("no SG to choose from")?; // an error ends the run, naming this selector
        Ok(Selection {
            chosen: vec![farthest],
            keep: Keep::Best,
        })
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/X-n101-k25.vrp");
    let problem = Problem::new(read_vrp(&path)?);

    let result = Preset::NrrHeuristic
        .config()
        .engine(&problem, &Resources::default())?
        .with_selector(FarthestFromDepot) // ← yours; the rest is the preset
        .with_stop(Stop::Iterations(50))
        .with_seed(7)
        .run()?;

    result.solution.validate(problem.instance())?;
    println!(
        "{}: initial {} -> {} after {} iterations ({} improvements)",
        problem.instance().name(),
        result.initial_cost,
        result.cost,
        result.stats.iterations,
        result.stats.improvements
    );
    assert!(result.cost <= result.initial_cost);
    Ok(())
}
