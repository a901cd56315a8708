//! The POMO, NSF and delegate model metadata parsers on arbitrary bytes: an info or an error naming the
//! file, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.json");
    if let Ok(info) = nrr_neural::ModelInfo::from_json(text, path) {
        assert!(info.heads > 0 && info.dim % info.heads == 0);
    }
    if let Ok(info) = nrr_neural::nsf::NsfInfo::from_json(text, path) {
        assert!(info.k > 0 && info.dim > 0);
    }
    if let Err(e) = nrr_neural::ModelInfo::from_json(text, path) {
        assert!(e.to_string().contains("fuzz.json"), "{e}");
    }
    match nrr_neural::delegate::DelegateInfo::from_json(text, path) {
        Ok(info) => assert!(info.val_spearman.is_none_or(|s| s.is_finite())),
        Err(e) => assert!(e.to_string().contains("fuzz.json"), "{e}"),
    }
});
