//! End-to-end runs of the named methods on CVRPLIB instances.

use nrr_core::{Problem, Stop};
use nrr_heuristics::methods::{Method, solve};
use std::path::Path;

fn problem(name: &str) -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/cvrplib/X")
        .join(format!("{name}.vrp"));
    Problem::new(nrr_data::read_vrp(&path).expect("benchmark instance parses"))
}

#[test]
fn every_method_returns_a_validated_solution_with_recomputed_cost() {
    let problem = problem("X-n101-k25");
    for method in Method::ALL {
        let result = solve(method, &problem, Stop::Iterations(30), 1, vec![]).unwrap();
        result.solution.validate(problem.instance()).unwrap();
        assert_eq!(
            result.cost,
            result.solution.cost(problem.instance()),
            "{method}"
        );
        assert!(result.cost <= result.initial_cost, "{method}");
        if method.is_construction() {
            assert_eq!(result.stats.iterations, 0);
        } else {
            assert_eq!(result.stats.iterations, 30, "{method}");
        }
    }
}

#[test]
fn same_seed_and_iterations_give_the_same_solution() {
    let problem = problem("X-n219-k73");
    for method in [Method::Rr, Method::NrrHeuristic] {
        let run = |seed| solve(method, &problem, Stop::Iterations(40), seed, vec![]).unwrap();
        let (a, b) = (run(5), run(5));
        assert_eq!(a.solution, b.solution, "{method}");
        assert_eq!(a.cost, b.cost);
    }
}

#[test]
fn nrr_heuristic_improves_on_savings() {
    let problem = problem("X-n101-k25");
    let savings = solve(Method::Savings, &problem, Stop::Iterations(0), 1, vec![]).unwrap();
    let nrr = solve(
        Method::NrrHeuristic,
        &problem,
        Stop::Iterations(40),
        1,
        vec![],
    )
    .unwrap();
    assert!(
        nrr.cost < 0.98 * savings.cost,
        "{} vs savings {}",
        nrr.cost,
        savings.cost
    );
}
