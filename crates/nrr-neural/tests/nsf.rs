//! The neural scoring function on the embedded (tract) backend: parity with PyTorch, the
//! embedding cache, the errors for missing or mismatched models and for calls the model
//! cannot answer (and the explicit fallback that answers them instead).

mod common;

use nrr_core::{
    FallbackScorer, Problem, ScoreContext, Scorer, SolverRng, SubGraph, WorkingSolution,
};
use nrr_heuristics::{PotentialParams, PotentialScorer, Savings, SweepSgParams, SweepSubGraphs};
use nrr_neural::{Backend, NeuralError, NsfModel, NsfParams, NsfScorer};
use rand::SeedableRng;
use std::path::Path;

#[test]
fn tract_nsf_scores_match_pytorch() {
    common::check_nsf_parity(&Backend::Tract);
}

fn x_problem() -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/X-n101-k25.vrp");
    Problem::new(nrr_data::read_vrp(&path).unwrap())
}

/// Sweep SGs of 20 customers.
fn sg_params() -> SweepSgParams {
    SweepSgParams {
        target: 20,
        ..SweepSgParams::default()
    }
}

fn sgs_of(problem: &Problem, seed: u64) -> (WorkingSolution, Vec<SubGraph>) {
    use nrr_core::{InitialSolution, SubGraphBuilder};
    let mut rng = SolverRng::seed_from_u64(seed);
    let sol = Savings::default()
        .initial(problem, &nrr_core::Halt::never(), &mut rng)
        .unwrap();
    let state = WorkingSolution::from_solution(problem.instance(), &sol);
    let sgs = SweepSubGraphs::new(sg_params())
        .unwrap()
        .build(problem, &state, &mut rng)
        .unwrap();
    (state, sgs)
}

#[test]
fn cached_embeddings_give_the_same_scores_and_run_the_encoder_once() {
    let problem = x_problem();
    let (state, sgs) = sgs_of(&problem, 1);
    assert!(sgs.len() > 1);
    let load = || NsfModel::load(common::nsf_prefix(), &Backend::Tract).unwrap();
    let mut cached = NsfScorer::new(load(), NsfParams::default()).unwrap();
    let mut uncached = NsfScorer::new(load(), NsfParams::default())
        .unwrap()
        .with_cache(false);
    let mut rng = SolverRng::seed_from_u64(0);
    for iteration in 0..4 {
        let ctx = ScoreContext::new(iteration, iteration as f64 / 4.0);
        let a = cached.score(&problem, &state, &sgs, ctx, &mut rng).unwrap();
        let b = uncached
            .score(&problem, &state, &sgs, ctx, &mut rng)
            .unwrap();
        assert_eq!(a, b);
        assert_eq!(a.len(), sgs.len());
        assert!(a.iter().all(|s| s.is_finite()));
    }
    assert_eq!(cached.stats().encodes, 1);
    assert_eq!(uncached.stats().encodes, 4);
    // Scores depend on the SGs: not all equal.
    let s = cached
        .score(&problem, &state, &sgs, ScoreContext::new(5, 0.5), &mut rng)
        .unwrap();
    assert!(s.iter().any(|&x| (x - s[0]).abs() > 1e-6), "{s:?}");
    // Another instance is encoded anew.
    let other = Problem::new(
        nrr_data::read_vrp(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/A-n32-k5.vrp"))
            .unwrap(),
    );
    let (state2, sgs2) = sgs_of(&other, 2);
    let ctx = ScoreContext::new(0, 0.0);
    let a = cached.score(&other, &state2, &sgs2, ctx, &mut rng).unwrap();
    assert_eq!(a.len(), sgs2.len());
    assert_eq!(cached.stats().encodes, 2);
}

#[test]
fn an_instance_without_coordinates_is_an_error_that_a_fallback_scorer_answers() {
    let m =
        nrr_core::ExplicitMatrix::from_lower_row(4, vec![3.0, 4.0, 5.0, 3.0, 4.0, 5.0]).unwrap();
    let inst = nrr_core::Instance::from_matrix("m", m, vec![0, 1, 1, 1], 2).unwrap();
    let problem = Problem::new(inst);
    let sol = nrr_core::Solution::new(vec![vec![1, 2], vec![3]]);
    let state = WorkingSolution::from_solution(problem.instance(), &sol);
    let sgs = vec![
        SubGraph::new(&state, vec![0]),
        SubGraph::new(&state, vec![1]),
    ];
    let load = || NsfModel::load(common::nsf_prefix(), &Backend::Tract).unwrap();
    let mut rng = SolverRng::seed_from_u64(0);
    let ctx = ScoreContext::new(0, 0.0);
    let err = NsfScorer::new(load(), NsfParams::default())
        .unwrap()
        .score(&problem, &state, &sgs, ctx, &mut rng)
        .unwrap_err();
    let err = err.downcast_ref::<NeuralError>().unwrap();
    assert!(matches!(err, NeuralError::Unsupported { .. }), "{err}");
    assert!(err.to_string().contains("coordinates"), "{err}");

    let potential = || {
        PotentialScorer::new(PotentialParams {
            noise: 0.0,
            ..PotentialParams::default()
        })
        .unwrap()
    };
    let mut scorer = FallbackScorer::new(
        NsfScorer::new(load(), NsfParams::default()).unwrap(),
        potential(),
    );
    let s = scorer.score(&problem, &state, &sgs, ctx, &mut rng).unwrap();
    let alone = potential()
        .score(&problem, &state, &sgs, ctx, &mut rng)
        .unwrap();
    assert_eq!(s, alone);
    assert_eq!(scorer.stats().fallbacks, 1);
    let first = scorer.stats().first_error.as_deref().unwrap();
    assert!(first.contains("coordinates"), "{first}");
}

#[test]
fn an_inference_error_is_the_scorers_error_and_ends_the_run() {
    // Metadata whose kNN width disagrees with the graphs': the encoder's `knn` input gets 20
    // columns where the graph takes 25. Loading checks the graphs against the tensor list,
    // which is unchanged, so the mismatch shows at inference.
    let dir = tempfile::tempdir().unwrap();
    copy_nsf(dir.path());
    let json = dir.path().join("nsf-sisr.json");
    let text = std::fs::read_to_string(&json).unwrap();
    let narrowed = text.replacen("\"k\": 25", "\"k\": 20", 1);
    assert_ne!(narrowed, text);
    std::fs::write(&json, narrowed).unwrap();
    let model = NsfModel::load(dir.path().join("nsf-sisr"), &Backend::Tract).unwrap();
    assert_eq!(model.info().k, 20);
    let mut scorer = NsfScorer::new(model, NsfParams::default()).unwrap();

    let problem = x_problem();
    let (state, sgs) = sgs_of(&problem, 1);
    let mut rng = SolverRng::seed_from_u64(0);
    let err = scorer
        .score(&problem, &state, &sgs, ScoreContext::new(0, 0.0), &mut rng)
        .unwrap_err();
    let err = err.downcast_ref::<NeuralError>().unwrap();
    assert!(matches!(err, NeuralError::Ort(_)), "{err}");
    assert_eq!(scorer.stats().heads, 0);

    // In a run, the error ends it, naming the stage and the scorer.
    let err = nrr_core::Engine::new(&problem)
        .with_init(Savings::default())
        .with_subgraphs(SweepSubGraphs::new(sg_params()).unwrap())
        .with_scorer(&mut scorer)
        .with_selector(nrr_core::select::Greedy)
        .with_recreate(nrr_heuristics::BestInsertion::default())
        .with_acceptance(nrr_heuristics::accept::HillClimbing)
        .with_stop(nrr_core::Stop::Iterations(3))
        .run()
        .unwrap_err();
    assert!(
        matches!(
            &err,
            nrr_core::EngineError::Strategy { stage: "scorer", name, .. } if name == "nsf"
        ),
        "{err}"
    );
    assert!(err.to_string().contains("inference failed"), "{err}");
}

fn copy_nsf(dir: &Path) {
    let src = common::nsf_prefix();
    let src_dir = src.parent().unwrap();
    for f in [
        "nsf-sisr.json",
        "nsf-sisr-encoder.onnx",
        "nsf-sisr-head.onnx",
    ] {
        std::fs::copy(src_dir.join(f), dir.join(f)).unwrap();
    }
}

#[test]
fn missing_and_mismatched_models_are_clear_errors() {
    let err = NsfModel::load("/nonexistent/nsf-x", &Backend::Tract).unwrap_err();
    assert!(matches!(err, NeuralError::MissingFile { .. }), "{err}");
    assert!(err.to_string().contains("/nonexistent/nsf-x.json"), "{err}");

    let dir = tempfile::tempdir().unwrap();
    let prefix = dir.path().join("nsf-sisr");
    copy_nsf(dir.path());
    std::fs::remove_file(dir.path().join("nsf-sisr-head.onnx")).unwrap();
    let err = NsfModel::load(&prefix, &Backend::Tract).unwrap_err();
    assert!(err.to_string().contains("nsf-sisr-head.onnx"), "{err}");

    // Features this build does not compute.
    copy_nsf(dir.path());
    let json = dir.path().join("nsf-sisr.json");
    let text = std::fs::read_to_string(&json).unwrap();
    std::fs::write(&json, text.replacen("\"knn_dist\"", "\"density\"", 1)).unwrap();
    let err = NsfModel::load(&prefix, &Backend::Tract).unwrap_err();
    assert!(
        matches!(err, NeuralError::Metadata { .. }) && err.to_string().contains("knn_dist"),
        "{err}"
    );

    // The head graph where the encoder should be.
    std::fs::write(&json, &text).unwrap();
    let swapped = text.replace(
        "\"encoder\": \"nsf-sisr-encoder.onnx\"",
        "\"encoder\": \"nsf-sisr-head.onnx\"",
    );
    assert_ne!(swapped, text);
    std::fs::write(&json, swapped).unwrap();
    let err = NsfModel::load(&prefix, &Backend::Tract).unwrap_err();
    assert!(matches!(err, NeuralError::Interface { .. }), "{err}");

    // Not JSON.
    std::fs::write(&json, "{").unwrap();
    let err = NsfModel::load(&prefix, &Backend::Tract).unwrap_err();
    assert!(matches!(err, NeuralError::Metadata { .. }), "{err}");
}
