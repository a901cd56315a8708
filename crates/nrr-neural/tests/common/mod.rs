//! Helpers shared by the integration tests (each test file is its own process, so each can
//! install its own `ort` backend).
#![allow(dead_code)]

use nrr_neural::{Backend, FrameInstance, PomoModel};
use serde_json::Value;
use std::path::PathBuf;

/// `models/pomo-n50` of the repository.
pub fn model_prefix() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/pomo-n50")
}

/// One instance of `models/pomo-n50-parity.json` with the PyTorch greedy results.
pub struct ParityCase {
    pub instance: FrameInstance,
    pub tours: Vec<Vec<u32>>,
    pub costs: Vec<f64>,
}

pub fn parity_cases() -> Vec<ParityCase> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/pomo-n50-parity.json");
    let text = std::fs::read_to_string(&path).expect("parity file");
    let json: Value = serde_json::from_str(&text).unwrap();
    let xy = |v: &Value| [v[0].as_f64().unwrap() as f32, v[1].as_f64().unwrap() as f32];
    json["instances"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| ParityCase {
            instance: FrameInstance {
                depot: xy(&c["depot"]),
                customers: c["customers"].as_array().unwrap().iter().map(xy).collect(),
                demands: c["demand"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|d| d.as_u64().unwrap() as u32)
                    .collect(),
                capacity: c["capacity"].as_u64().unwrap() as u32,
            },
            tours: c["tours"]
                .as_array()
                .unwrap()
                .iter()
                .map(|t| {
                    t.as_array()
                        .unwrap()
                        .iter()
                        .map(|v| v.as_u64().unwrap() as u32)
                        .collect()
                })
                .collect(),
            costs: c["costs"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect(),
        })
        .collect()
}

/// Euclidean length of a node sequence in the frame's (f32) coordinates.
pub fn frame_cost(inst: &FrameInstance, tour: &[u32]) -> f64 {
    let at = |v: u32| {
        if v == 0 {
            inst.depot
        } else {
            inst.customers[v as usize - 1]
        }
    };
    tour.windows(2)
        .map(|w| {
            let (a, b) = (at(w[0]), at(w[1]));
            let (dx, dy) = (a[0] as f64 - b[0] as f64, a[1] as f64 - b[1] as f64);
            (dx * dx + dy * dy).sqrt()
        })
        .sum()
}

/// The Rust greedy rollouts reproduce every PyTorch tour and cost of the parity file.
pub fn check_parity(backend: &Backend) {
    let mut model = PomoModel::load(model_prefix(), backend).expect("load model");
    let cases = parity_cases();
    assert_eq!(cases.len(), 3);
    let mut checked = 0;
    for (ci, case) in cases.iter().enumerate() {
        let tours = model.greedy_tours(&case.instance).expect("rollouts");
        assert_eq!(
            tours.len(),
            case.tours.len(),
            "instance {ci}: one tour per start"
        );
        for (p, (got, want)) in tours.iter().zip(&case.tours).enumerate() {
            assert_eq!(
                got,
                want,
                "instance {ci}, start customer {}: tour differs",
                p + 1
            );
            let cost = frame_cost(&case.instance, got);
            assert!(
                (cost - case.costs[p]).abs() < 1e-4,
                "instance {ci}, start {}: cost {cost} vs PyTorch {}",
                p + 1,
                case.costs[p]
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 60);
}

/// `models/nsf-sisr` of the repository.
pub fn nsf_prefix() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/nsf-sisr")
}

/// The scores of `models/nsf-sisr-parity.json`'s fixed inputs on `backend` match PyTorch's.
pub fn check_nsf_parity(backend: &Backend) {
    let mut model = nrr_neural::NsfModel::load(nsf_prefix(), backend).expect("NSF model");
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models/nsf-sisr-parity.json");
    let json: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let floats = |k: &str| -> Vec<f32> {
        json[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap() as f32)
            .collect()
    };
    let ints = |k: &str| -> Vec<i64> {
        json[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_i64().unwrap())
            .collect()
    };
    let size = |k: &str| json[k].as_u64().unwrap() as usize;
    let emb = model
        .encode(size("nodes"), &floats("node_feat"), &ints("knn"))
        .unwrap();
    let got = model
        .head(
            &emb,
            size("sgs"),
            size("width"),
            &ints("members"),
            &floats("mask"),
            &floats("sg_feat"),
        )
        .unwrap();
    let want = floats("score");
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(&want) {
        assert!(
            (g - w).abs() <= 1e-4 * (1.0 + w.abs()),
            "Rust {got:?} vs PyTorch {want:?}"
        );
    }
}
