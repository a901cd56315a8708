//! The embedded (tract) backend: parity with PyTorch, feasibility of recreated sub-graphs,
//! determinism, and the errors for missing or mismatched models.

mod common;

use nalgebra::Point2;
use nrr_core::{
    Instance, Metric, Problem, Recreate, Solution, SolverRng, SubGraph, SubProblem, TourId,
    WorkingSolution,
};
use nrr_neural::{Backend, NeuralError, PomoModel, PomoParams, PomoRecreate};

/// The POMO recreate of `model` with the default parameters changed by `change`.
fn pomo(model: PomoModel, change: impl FnOnce(&mut PomoParams)) -> PomoRecreate {
    let mut params = PomoParams::default();
    change(&mut params);
    PomoRecreate::new(model, params).unwrap()
}
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use std::path::Path;

#[test]
fn tract_greedy_rollouts_match_pytorch() {
    common::check_parity(&Backend::Tract);
}

/// A random instance and a feasible but poor solution of it (routes filled in random order).
fn random_case(seed: u64, n: usize, capacity: u32) -> (Instance, Solution) {
    let mut rng = SolverRng::seed_from_u64(seed);
    let coords = (0..=n)
        .map(|_| Point2::new(rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)))
        .collect();
    let mut demands: Vec<u32> = (0..=n)
        .map(|_| rng.random_range(1..=capacity.min(9)))
        .collect();
    demands[0] = 0;
    let inst = Instance::new("rand", coords, demands, capacity, Metric::RoundedEuclidean).unwrap();
    let mut order: Vec<u32> = (1..=n as u32).collect();
    for i in (1..order.len()).rev() {
        order.swap(i, rng.random_range(0..=i));
    }
    let mut routes: Vec<Vec<u32>> = vec![Vec::new()];
    let mut load = 0;
    for c in order {
        let d = inst.demand(c);
        if load + d > capacity {
            routes.push(Vec::new());
            load = 0;
        }
        routes.last_mut().unwrap().push(c);
        load += d;
    }
    (inst, Solution::new(routes))
}

/// The whole solution as one ruined sub-graph.
fn whole_subproblem(inst: Instance, sol: &Solution) -> SubProblem {
    let problem = Problem::new(inst);
    let state = WorkingSolution::from_solution(problem.instance(), sol);
    let tours: Vec<TourId> = (0..state.tours().len()).collect();
    let sg = SubGraph::new(&state, tours);
    SubProblem::new(&problem, &state, &sg)
}

fn recreate_batch(recreate: &mut PomoRecreate, batch: &[SubProblem], seed: u64) -> Vec<Solution> {
    let mut rng = SolverRng::seed_from_u64(seed);
    recreate.recreate(batch, None, &mut rng).expect("recreate")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// Every recreated sub-graph is feasible and never worse than its current tours, for
    /// mixed sizes in one batch and every decoding option.
    #[test]
    fn recreated_subgraphs_are_feasible_and_not_worse(
        seed in any::<u64>(),
        sizes in proptest::collection::vec(2usize..70, 1..4),
        capacity in 9u32..60,
        option in 0usize..5,
    ) {
        let model = PomoModel::load(common::model_prefix(), &Backend::Tract).unwrap();
        let mut recreate = match option {
            0 => pomo(model, |_| {}),
            1 => pomo(model, |p| { p.starts = Some(5); p.augment = true }),
            2 => pomo(model, |p| { p.samples = Some(16); p.starts = Some(4) }),
            3 => pomo(model, |p| { p.starts = Some(6); p.polish = 3 }),
            _ => pomo(model, |p| p.batch_rollouts = 1),
        };
        let batch: Vec<SubProblem> = sizes
            .iter()
            .enumerate()
            .map(|(i, &n)| {
                let (inst, sol) = random_case(seed.wrapping_add(i as u64), n, capacity);
                whole_subproblem(inst, &sol)
            })
            .collect();
        let out = recreate_batch(&mut recreate, &batch, seed);
        prop_assert_eq!(out.len(), batch.len());
        for (sub, sol) in batch.iter().zip(&out) {
            prop_assert!(sol.validate(sub.instance()).is_ok(), "{:?}", sol.validate(sub.instance()));
            prop_assert!(sol.cost(sub.instance()) <= sub.current_cost() + 1e-9);
        }
    }
}

#[test]
fn poor_tours_are_improved_and_results_are_deterministic() {
    let model = PomoModel::load(common::model_prefix(), &Backend::Tract).unwrap();
    let mut recreate = pomo(model, |p| {
        p.samples = Some(32);
        p.augment = true;
    });
    let batch: Vec<SubProblem> = [(1, 40), (2, 55)]
        .iter()
        .map(|&(s, n)| {
            let (inst, sol) = random_case(s, n, 30);
            whole_subproblem(inst, &sol)
        })
        .collect();
    let a = recreate_batch(&mut recreate, &batch, 7);
    let b = recreate_batch(&mut recreate, &batch, 7);
    assert_eq!(a, b, "same seed, same solutions");
    for (sub, sol) in batch.iter().zip(&a) {
        assert!(
            sol.cost(sub.instance()) < 0.8 * sub.current_cost(),
            "random-order routes should be improved a lot: {} vs {}",
            sol.cost(sub.instance()),
            sub.current_cost()
        );
    }
}

#[test]
fn polishing_never_loses_to_the_plain_rollouts() {
    let batch: Vec<SubProblem> = (10..16)
        .map(|s| {
            let (inst, sol) = random_case(s, 45, 25);
            whole_subproblem(inst, &sol)
        })
        .collect();
    let best = |polish: usize| {
        let model = PomoModel::load(common::model_prefix(), &Backend::Tract).unwrap();
        let mut recreate = pomo(model, |p| {
            p.starts = Some(8);
            p.polish = polish;
        });
        let mut rng = SolverRng::seed_from_u64(3);
        recreate
            .best_rollouts(&batch, None, &mut rng)
            .unwrap()
            .into_iter()
            .map(|b| b.expect("45 customers, no deadline"))
            .collect::<Vec<_>>()
    };
    let (plain, polished) = (best(0), best(4));
    let mut strictly_better = 0;
    for ((sub, (_, plain)), (sol, cost)) in batch.iter().zip(&plain).zip(&polished) {
        sol.validate(sub.instance()).unwrap();
        assert!(
            (sol.cost(sub.instance()) - cost).abs() < 1e-6,
            "cost is recomputed"
        );
        assert!(*cost <= plain + 1e-9, "{cost} > {plain}");
        strictly_better += usize::from(*cost < plain - 1e-9);
    }
    assert!(
        strictly_better > 0,
        "the local search improved none of 6 rollouts"
    );
}

#[test]
fn a_current_optimum_is_kept() {
    // Two customers far apart with capacity for one: the current solution is the only one.
    let inst = Instance::new(
        "two",
        vec![
            Point2::new(0.0, 0.0),
            Point2::new(100.0, 0.0),
            Point2::new(0.0, 100.0),
        ],
        vec![0, 5, 5],
        5,
        Metric::RoundedEuclidean,
    )
    .unwrap();
    let current = Solution::new(vec![vec![2], vec![1]]);
    let sub = whole_subproblem(inst, &current);
    let model = PomoModel::load(common::model_prefix(), &Backend::Tract).unwrap();
    let out = recreate_batch(&mut pomo(model, |_| {}), std::slice::from_ref(&sub), 1);
    assert_eq!(&out[0], sub.current());
}

fn copy_model(dir: &Path) {
    let src = common::model_prefix();
    let src_dir = src.parent().unwrap();
    for f in [
        "pomo-n50.json",
        "pomo-n50-encoder.onnx",
        "pomo-n50-decoder.onnx",
    ] {
        std::fs::copy(src_dir.join(f), dir.join(f)).unwrap();
    }
}

#[test]
fn a_missing_model_file_names_the_file() {
    let err = PomoModel::load("/nonexistent/pomo-x", &Backend::Tract).unwrap_err();
    assert!(matches!(err, NeuralError::MissingFile { .. }), "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("/nonexistent/pomo-x.json") && msg.contains("metadata"),
        "{msg}"
    );

    let dir = tempfile::tempdir().unwrap();
    copy_model(dir.path());
    std::fs::remove_file(dir.path().join("pomo-n50-decoder.onnx")).unwrap();
    let err = PomoModel::load(dir.path().join("pomo-n50"), &Backend::Tract).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("pomo-n50-decoder.onnx") && msg.contains("decoder"),
        "{msg}"
    );
}

#[test]
fn a_wrong_model_names_what_was_expected() {
    // The metadata points the decoder at the encoder graph.
    let dir = tempfile::tempdir().unwrap();
    copy_model(dir.path());
    let json_path = dir.path().join("pomo-n50.json");
    let text = std::fs::read_to_string(&json_path).unwrap();
    let swapped = text.replace(
        "\"decoder\": \"pomo-n50-decoder.onnx\"",
        "\"decoder\": \"pomo-n50-encoder.onnx\"",
    );
    assert_ne!(text, swapped);
    std::fs::write(&json_path, swapped).unwrap();
    let err = PomoModel::load(dir.path().join("pomo-n50"), &Backend::Tract).unwrap_err();
    assert!(
        matches!(
            err,
            NeuralError::Interface {
                graph: "decoder",
                ..
            }
        ),
        "{err}"
    );
    let msg = err.to_string();
    assert!(msg.contains("current_node int64"), "{msg}");

    // Metadata whose tensor names are not the ones this crate feeds.
    copy_model(dir.path());
    let text = std::fs::read_to_string(&json_path).unwrap();
    std::fs::write(&json_path, text.replace("\"ninf_mask\"", "\"mask\"")).unwrap();
    let err = PomoModel::load(dir.path().join("pomo-n50"), &Backend::Tract).unwrap_err();
    let msg = err.to_string();
    assert!(
        matches!(err, NeuralError::Metadata { .. }) && msg.contains("ninf_mask"),
        "{msg}"
    );

    // A file that is not ONNX at all.
    copy_model(dir.path());
    std::fs::write(dir.path().join("pomo-n50-encoder.onnx"), b"not a model").unwrap();
    assert!(PomoModel::load(dir.path().join("pomo-n50"), &Backend::Tract).is_err());
}

#[test]
fn a_second_backend_is_refused() {
    PomoModel::load(common::model_prefix(), &Backend::Tract).unwrap();
    // Any existing file will do: the conflict is detected before the library is opened.
    let library = common::model_prefix().with_extension("json");
    let err =
        PomoModel::load(common::model_prefix(), &Backend::OnnxRuntime { library }).unwrap_err();
    assert!(matches!(err, NeuralError::BackendConflict { .. }), "{err}");
}
