//! The learned delegate on the embedded (tract) backend: parity with scikit-learn (its file and
//! its built-in copy), a run it drives, and the errors for missing or mismatched models.

use nrr_core::select::Disjoint;
use nrr_core::{Engine, Problem, Stop};
use nrr_heuristics::{
    AdjacencyParams, AdjacencySubGraphs, Savings, SisrParams, SisrRecreate, TRIAL_FEATURES,
};
use nrr_neural::{Backend, DelegateModel, DelegateParams, DelegateScorer, NeuralError};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn prefix() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/delegate-sisr")
}

/// The file and the copy compiled in give scikit-learn's scores.
#[test]
fn tract_delegate_scores_match_scikit_learn() {
    let text = std::fs::read_to_string(prefix().with_file_name("delegate-sisr-parity.json"))
        .expect("parity file");
    let json: Value = serde_json::from_str(&text).unwrap();
    let rows: Vec<f32> = json["sg_feat"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap() as f32)
        })
        .collect();
    let want: Vec<f64> = json["score"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(rows.len(), want.len() * TRIAL_FEATURES.len());
    let file = DelegateModel::load(prefix(), &Backend::Tract).unwrap();
    let built_in = DelegateModel::built_in(&Backend::Tract).unwrap();
    assert_eq!(file.info(), built_in.info());
    for mut model in [file, built_in] {
        let got = model.predict(want.len(), &rows).unwrap();
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            assert!((f64::from(*g) - w).abs() < 1e-3, "{g} vs {w}");
        }
    }
}

fn run(problem: &Problem, seed: u64, params: DelegateParams) -> nrr_core::RunResult {
    let model = DelegateModel::load(prefix(), &Backend::Tract).unwrap();
    let scorer = DelegateScorer::new(model, params).unwrap();
    let sgs = AdjacencySubGraphs::new(AdjacencyParams {
        min_tours: 3,
        ..AdjacencyParams::default()
    })
    .unwrap();
    Engine::new(problem)
        .with_init(Savings::default())
        .with_subgraphs(sgs)
        .with_scorer(scorer)
        .with_selector(Disjoint::default())
        .with_recreate(SisrRecreate::new(SisrParams::default()).unwrap())
        .with_acceptance(nrr_heuristics::accept::HillClimbing)
        .with_stop(Stop::Iterations(8))
        .with_seed(seed)
        .run()
        .unwrap()
}

#[test]
fn a_run_driven_by_the_delegate_is_feasible_and_reproducible() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/X-n101-k25.vrp");
    let problem = Problem::new(nrr_data::read_vrp(&path).unwrap());
    for params in [
        DelegateParams::default(),
        DelegateParams {
            online_memory: 4.0,
            ..DelegateParams::default()
        },
    ] {
        let a = run(&problem, 4, params.clone());
        a.solution.validate(problem.instance()).unwrap();
        assert_eq!(a.cost, a.solution.cost(problem.instance()));
        assert!(a.cost < a.initial_cost);
        assert_eq!(run(&problem, 4, params).solution, a.solution);
    }
}

#[test]
fn the_online_memory_is_off_or_at_least_two_calls() {
    for (memory, ok) in [
        (0.0, true),
        (2.0, true),
        (50.0, true),
        (1.5, false),
        (-1.0, false),
    ] {
        let model = DelegateModel::load(prefix(), &Backend::Tract).unwrap();
        let params = DelegateParams {
            online_memory: memory,
            ..DelegateParams::default()
        };
        let made = DelegateScorer::new(model, params);
        assert_eq!(made.is_ok(), ok, "online_memory {memory}");
        if let Err(e) = made {
            assert!(e.to_string().contains("online_memory"), "{e}");
        }
    }
}

#[test]
fn missing_and_mismatched_models_are_clear_errors() {
    let err = DelegateModel::load("/nonexistent/delegate-x", &Backend::Tract).unwrap_err();
    assert!(matches!(err, NeuralError::MissingFile { .. }), "{err}");

    let dir = tempfile::tempdir().unwrap();
    let src = prefix();
    let models = src.parent().unwrap();
    for f in ["delegate-sisr.json", "delegate-sisr.onnx"] {
        std::fs::copy(models.join(f), dir.path().join(f)).unwrap();
    }
    let json = dir.path().join("delegate-sisr.json");
    let text = std::fs::read_to_string(&json).unwrap();
    std::fs::write(&json, text.replacen("\"since_tried\"", "\"since_seen\"", 1)).unwrap();
    let err = DelegateModel::load(dir.path().join("delegate-sisr"), &Backend::Tract).unwrap_err();
    assert!(
        matches!(err, NeuralError::Metadata { .. }) && err.to_string().contains("since_tried"),
        "{err}"
    );
    std::fs::write(&json, text.replace("\"sg_feat\"", "\"features\"")).unwrap();
    let err = DelegateModel::load(dir.path().join("delegate-sisr"), &Backend::Tract).unwrap_err();
    assert!(matches!(err, NeuralError::Metadata { .. }), "{err}");
}
