//! Construction strategies on CVRPLIB X instances and on random instances: savings and sweep
//! initial solutions, SG builders and scorers.

use nalgebra::Point2;
use nrr_core::{
    ExplicitMatrix, InitialSolution, Instance, Metric, Problem, ScoreContext, Scorer, Solution,
    SolverRng, SubGraph, SubGraphBuilder, WorkingSolution,
};
use nrr_heuristics::{
    AddNn, AddNnParams, AddNnRule, PotentialScorer, RadialWeights, RandomScorer, Savings,
    SavingsParams, Sweep, SweepDirection, SweepParams, SweepSgParams, SweepSubGraphs, TourKnn,
};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use std::path::PathBuf;

const X_DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/cvrplib/X"
);
const X_INSTANCES: [&str; 3] = ["X-n101-k25", "X-n502-k39", "X-n1001-k43"];

fn x_path(name: &str) -> PathBuf {
    PathBuf::from(X_DIR).join(format!("{name}.vrp"))
}

fn bks(name: &str) -> f64 {
    nrr_data::find_bks(&x_path(name))
        .unwrap()
        .unwrap_or_else(|| panic!("no BKS for {name}"))
        .cost
}

fn x_problem(name: &str) -> Problem {
    Problem::new(nrr_data::read_vrp(&x_path(name)).unwrap())
}

/// Every SG names existing tours (sorted, unique) and counts their customers.
fn assert_valid_sgs(state: &WorkingSolution, sgs: &[SubGraph]) {
    for g in sgs {
        assert!(!g.tours().is_empty());
        assert!(g.tours().windows(2).all(|w| w[0] < w[1]), "{:?}", g.tours());
        assert!(g.tours().iter().all(|&t| t < state.tours().len()));
        let size: usize = g.tours().iter().map(|&t| state.tour(t).len()).sum();
        assert_eq!(size, g.num_customers());
    }
    let mut keys: Vec<u64> = sgs.iter().map(SubGraph::key).collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), sgs.len(), "duplicate SGs");
}

/// The SGs partition the tours.
fn assert_partition(state: &WorkingSolution, sgs: &[SubGraph]) {
    let mut count = vec![0; state.tours().len()];
    for g in sgs {
        for &t in g.tours() {
            count[t] += 1;
        }
    }
    assert!(count.iter().all(|&c| c == 1), "not a partition: {count:?}");
}

/// Disjoint sweep SG sizes follow the closing rule: all SGs but at most one (the leftover
/// or the one it was merged into) have `(1.15 n_t − max tour len, 1.15 n_t]` customers or
/// exactly two tours.
fn assert_sweep_sizes(state: &WorkingSolution, sgs: &[SubGraph], target: f64) {
    let longest = state.tours().iter().map(|t| t.len()).max().unwrap_or(0) as f64;
    let low = (0.85 * target).min(1.15 * target - longest);
    let bad = sgs
        .iter()
        .filter(|g| {
            let s = g.num_customers() as f64;
            let upper_ok = s <= 1.15 * target || g.tours().len() <= 2;
            !(upper_ok && s > low)
        })
        .count();
    assert!(bad <= 1, "{bad} SGs out of bounds");
}

fn check_builders(problem: &Problem, state: &WorkingSolution, rng: &mut SolverRng) {
    let tours = state.tours().len();
    let sgs = SweepSubGraphs::default()
        .build(problem, state, rng)
        .unwrap();
    assert_valid_sgs(state, &sgs);
    assert_partition(state, &sgs);
    for i in 0..sgs.len() {
        for j in i + 1..sgs.len() {
            assert!(!sgs[i].overlaps(&sgs[j]));
        }
    }
    if problem.instance().has_coordinates() {
        assert_sweep_sizes(state, &sgs, 100.0);
    }
    let sgs = SweepSubGraphs::new(SweepSgParams {
        target: 40,
        disjoint: false,
        ..SweepSgParams::default()
    })
    .unwrap()
    .build(problem, state, rng)
    .unwrap();
    assert_valid_sgs(state, &sgs);
    let sgs = TourKnn::default().build(problem, state, rng).unwrap();
    assert_valid_sgs(state, &sgs);
    assert!(sgs.len() <= tours);
    assert!(sgs.iter().all(|g| g.tours().len() == tours.min(9)));
    for rule in [AddNnRule::Closest, AddNnRule::ReferenceK] {
        let params = AddNnParams {
            rule,
            ..AddNnParams::default()
        };
        let sgs = AddNn::new(params)
            .unwrap()
            .build(problem, state, rng)
            .unwrap();
        assert_valid_sgs(state, &sgs);
        assert!(!sgs.is_empty() || tours == 0);
    }
}

#[test]
fn savings_and_sweep_on_x_instances() {
    let mut rng = SolverRng::seed_from_u64(7);
    for name in X_INSTANCES {
        let problem = x_problem(name);
        let inst = problem.instance();
        let savings = Savings::default()
            .initial(&problem, &nrr_core::Halt::never(), &mut rng)
            .unwrap();
        savings.validate(inst).unwrap();
        let gap = savings.cost(inst) / bks(name) - 1.0;
        eprintln!(
            "{name}: savings {} ({:+.2}% vs BKS)",
            savings.cost(inst),
            100.0 * gap
        );
        assert!(gap < 0.10, "{name}: savings gap {gap}");
        let mut sweep = Sweep::default();
        for _ in 0..3 {
            let s = sweep
                .initial(&problem, &nrr_core::Halt::never(), &mut rng)
                .unwrap();
            s.validate(inst).unwrap();
            eprintln!("{name}: sweep {}", s.cost(inst));
        }
        let state = WorkingSolution::from_solution(inst, &savings);
        check_builders(&problem, &state, &mut rng);
    }
}

#[test]
fn scorers_give_one_score_per_sg() {
    let problem = x_problem("X-n502-k39");
    let mut rng = SolverRng::seed_from_u64(1);
    let sol = Savings::default()
        .initial(&problem, &nrr_core::Halt::never(), &mut rng)
        .unwrap();
    let state = WorkingSolution::from_solution(problem.instance(), &sol);
    let sgs = TourKnn::default()
        .build(&problem, &state, &mut rng)
        .unwrap();
    let scorers: Vec<Box<dyn Scorer>> =
        vec![Box::new(RandomScorer), Box::new(PotentialScorer::default())];
    for mut s in scorers {
        for iteration in 0..3 {
            let context = ScoreContext::new(iteration, 0.0);
            let scores = s.score(&problem, &state, &sgs, context, &mut rng).unwrap();
            assert_eq!(scores.len(), sgs.len(), "{}", s.name());
            assert!(scores.iter().all(|x| x.is_finite()));
        }
    }
}

#[test]
fn matrix_only_instance() {
    let mut rng = SolverRng::seed_from_u64(3);
    let n = 30;
    let points: Vec<(f64, f64)> = (0..=n)
        .map(|_| (rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)))
        .collect();
    let mut lower = Vec::new();
    for i in 0..=n {
        for j in 0..i {
            let (a, b) = (points[i], points[j]);
            lower.push(((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt().round());
        }
    }
    let matrix = ExplicitMatrix::from_lower_row(n + 1, lower).unwrap();
    let demands: Vec<u32> = (0..=n)
        .map(|i| if i == 0 { 0 } else { 1 + i as u32 % 5 })
        .collect();
    let problem = Problem::new(Instance::from_matrix("m", matrix, demands, 12).unwrap());
    let sol = Savings::default()
        .initial(&problem, &nrr_core::Halt::never(), &mut rng)
        .unwrap();
    sol.validate(problem.instance()).unwrap();
    assert!(
        Sweep::default()
            .initial(&problem, &nrr_core::Halt::never(), &mut rng)
            .is_err()
    );
    let state = WorkingSolution::from_solution(problem.instance(), &sol);
    check_builders(&problem, &state, &mut rng);
}

/// A random instance: uniform coordinates, demands `1..=max_demand`, capacity `capacity`.
fn random_instance(seed: u64, n: usize, max_demand: u32, capacity: u32) -> Instance {
    let mut rng = SolverRng::seed_from_u64(seed);
    let coords = (0..=n)
        .map(|_| Point2::new(rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)))
        .collect();
    let demands = (0..=n)
        .map(|i| {
            if i == 0 {
                0
            } else {
                rng.random_range(1..=max_demand)
            }
        })
        .collect();
    Instance::new("rand", coords, demands, capacity, Metric::RoundedEuclidean).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_instances_construct_feasibly(
        seed in any::<u64>(),
        n in 1usize..80,
        capacity in 1u32..60,
        demand_frac in 0.05f64..1.0,
        lambda in 0.5f64..2.0,
        mu in 0.0f64..1.0,
    ) {
        let max_demand = ((capacity as f64 * demand_frac).ceil() as u32).clamp(1, capacity);
        let problem = Problem::new(random_instance(seed, n, max_demand, capacity));
        let inst = problem.instance();
        let mut rng = SolverRng::seed_from_u64(seed);
        let params = SavingsParams { lambda, mu: RadialWeights::One(mu), ..SavingsParams::default() };
        let savings = Savings::new(params).unwrap().initial(&problem, &nrr_core::Halt::never(), &mut rng).unwrap();
        prop_assert!(savings.validate(inst).is_ok());
        let mut sweep = Sweep::default();
        for direction in [SweepDirection::Both, SweepDirection::Forward, SweepDirection::Backward] {
            sweep = Sweep::new(SweepParams { direction, ..SweepParams::default() });
            let s = sweep.initial(&problem, &nrr_core::Halt::never(), &mut rng).unwrap();
            prop_assert!(s.validate(inst).is_ok());
        }
        for sol in [savings, Solution::new(sweep.routes_from(inst, seed as usize).unwrap())] {
            let state = WorkingSolution::from_solution(inst, &sol);
            check_builders(&problem, &state, &mut rng);
        }
    }
}

/// 30,000 uniform customers: savings must take seconds (run with `--release --ignored`; the
/// `savings_30k` example prints the timings).
#[test]
#[ignore]
fn savings_30k_customers() {
    let inst = random_instance_scaled(30_000);
    let t = std::time::Instant::now();
    let problem = Problem::new(inst);
    let lists = t.elapsed();
    let mut rng = SolverRng::seed_from_u64(0);
    let sol = Savings::default()
        .initial(&problem, &nrr_core::Halt::never(), &mut rng)
        .unwrap();
    eprintln!(
        "30k: lists {:?}, savings {:?}, {} routes",
        lists,
        t.elapsed() - lists,
        sol.num_routes()
    );
    sol.validate(problem.instance()).unwrap();
}

fn random_instance_scaled(n: usize) -> Instance {
    let mut rng = SolverRng::seed_from_u64(30_000);
    let coords = (0..=n)
        .map(|_| {
            Point2::new(
                rng.random_range(0.0..100_000.0),
                rng.random_range(0.0..100_000.0),
            )
        })
        .collect();
    let demands = (0..=n)
        .map(|i| if i == 0 { 0 } else { rng.random_range(1..=9) })
        .collect();
    Instance::new("u30k", coords, demands, 50, Metric::RoundedEuclidean).unwrap()
}
