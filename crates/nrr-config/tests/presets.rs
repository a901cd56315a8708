//! End-to-end runs of the heuristic presets on CVRPLIB instances.

use nrr_config::{Preset, Resources};
use nrr_core::{Problem, RunResult, Stop};
use std::path::Path;

fn solve(preset: Preset, problem: &Problem, stop: Stop, seed: u64) -> RunResult {
    preset
        .config()
        .solve(problem, &Resources::default(), stop, seed, vec![])
        .unwrap()
}

fn problem(name: &str) -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/cvrplib/X")
        .join(format!("{name}.vrp"));
    Problem::new(nrr_data::read_vrp(&path).expect("benchmark instance parses"))
}

#[test]
fn every_method_returns_a_validated_solution_with_recomputed_cost() {
    let problem = problem("X-n101-k25");
    // The paper's nrr needs the POMO model files (its own test below); nrr-heuristic's delegate
    // is compiled in.
    for method in Preset::ALL.into_iter().filter(|&p| p != Preset::Nrr) {
        let result = solve(method, &problem, Stop::Iterations(30), 1);
        result.solution.validate(problem.instance()).unwrap();
        assert_eq!(
            result.cost,
            result.solution.cost(problem.instance()),
            "{method}"
        );
        assert!(result.cost <= result.initial_cost, "{method}");
        if method.config().is_construction() {
            assert_eq!(result.stats.iterations, 0);
        } else {
            assert_eq!(result.stats.iterations, 30, "{method}");
        }
    }
}

#[test]
fn same_seed_and_iterations_give_the_same_solution() {
    let problem = problem("X-n219-k73");
    for method in [Preset::Rr, Preset::NrrHeuristic] {
        let run = |seed| solve(method, &problem, Stop::Iterations(40), seed);
        let (a, b) = (run(5), run(5));
        assert_eq!(a.solution, b.solution, "{method}");
        assert_eq!(a.cost, b.cost);
    }
}

#[test]
fn nrr_heuristic_improves_on_savings() {
    let problem = problem("X-n101-k25");
    let savings = solve(Preset::Savings, &problem, Stop::Iterations(0), 1);
    let nrr = solve(Preset::NrrHeuristic, &problem, Stop::Iterations(40), 1);
    assert!(
        nrr.cost < 0.98 * savings.cost,
        "{} vs savings {}",
        nrr.cost,
        savings.cost
    );
}

#[test]
fn the_learned_parts_need_the_neural_feature_and_their_model() {
    let problem = problem("X-n101-k25");
    let e = Preset::Nrr
        .config()
        .engine(&problem, &Resources::default())
        .err()
        .expect("no model here")
        .to_string();
    if cfg!(feature = "neural") {
        // The default finder takes the name as a path: there is no ./pomo-n100.json here.
        assert!(
            e.contains("POMO model pomo-n100") && e.contains("pomo-n100.json"),
            "{e}"
        );
    } else {
        assert!(e.contains("POMO recreate") && e.contains("neural"), "{e}");
    }
}
