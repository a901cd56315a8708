//! The ONNX Runtime backend: parity of the Rust rollout and of the NSF scores with PyTorch and the errors for a bad
//! library. Needs `ORT_DYLIB_PATH` (which `.ci/run` sets); skipped with a message otherwise.
//! One test only: the backend of a process is chosen once, so the order matters.

mod common;

use nrr_neural::{Backend, NeuralError, ORT_DYLIB_ENV, PomoModel};

#[test]
fn onnxruntime_greedy_rollouts_match_pytorch() {
    let Ok(backend) = Backend::onnxruntime_from_env() else {
        eprintln!("SKIPPED: {ORT_DYLIB_ENV} is not set, the ONNX Runtime parity test did not run");
        return;
    };
    // A missing library and a library that is not ONNX Runtime are clear errors (and leave
    // the backend free for the real one).
    for library in [
        "/nonexistent/libonnxruntime.so.1.31.1",
        "/lib/x86_64-linux-gnu/libm.so.6",
    ] {
        if !library.starts_with("/nonexistent") && !std::path::Path::new(library).exists() {
            continue;
        }
        let bad = Backend::OnnxRuntime {
            library: library.into(),
        };
        let err = PomoModel::load(common::model_prefix(), &bad).unwrap_err();
        assert!(matches!(err, NeuralError::Library { .. }), "{err}");
        assert!(
            err.to_string().contains("libonnxruntime.so.1.31.1"),
            "{err}"
        );
    }
    common::check_parity(&backend);
    common::check_nsf_parity(&backend);
}
