//! The `.sol` reader on arbitrary bytes: a solution or an error, never a panic; a solution it
//! returns is checked against a small instance without panicking, and survives writing and
//! reading back.
#![no_main]

use libfuzzer_sys::fuzz_target;
use nalgebra::Point2;
use nrr_core::{Instance, Metric};
use std::path::Path;
use std::sync::LazyLock;

/// Ten customers on a line, demand 1 each, capacity 4.
static INSTANCE: LazyLock<Instance> = LazyLock::new(|| {
    let coords = (0..=10).map(|i| Point2::new(f64::from(i), 0.0)).collect();
    let demands = (0..=10).map(|i| u32::from(i > 0)).collect();
    Instance::new("line", coords, demands, 4, Metric::RoundedEuclidean).expect("valid")
});

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.sol");
    let Ok(file) = nrr_data::parse_sol(text, path) else {
        return;
    };
    if file.solution.validate(&INSTANCE).is_ok() {
        let cost = file.solution.cost(&INSTANCE);
        assert!(cost.is_finite() && cost >= 0.0);
    }
    let written = nrr_data::format_sol(&file.solution, file.cost.unwrap_or(0.0));
    let again = nrr_data::parse_sol(&written, path).expect("a written solution reads back");
    assert_eq!(again.solution.routes(), file.solution.routes());
});
