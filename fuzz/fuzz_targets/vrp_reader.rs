//! The `.vrp` reader on arbitrary bytes: it returns an instance or an error, never panics,
//! and an instance it returns survives writing and reading back unchanged.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.vrp");
    let Ok(inst) = nrr_data::parse_vrp(text, path) else {
        return;
    };
    // What the solver reads from every instance must be well defined.
    let n = inst.num_customers();
    assert!(n >= 1);
    assert!(inst.total_demand() <= u64::from(u32::MAX));
    for c in 1..=n as u32 {
        assert!(inst.demand(c) <= inst.capacity());
        let d = inst.dist(0, c);
        assert!(d.is_finite() && d >= 0.0, "d(0, {c}) = {d}");
    }
    // EUC_2D with integer coordinates can be written; reading it back gives the same instance.
    if let Ok(written) = nrr_data::format_vrp(&inst, "") {
        let again = nrr_data::parse_vrp(&written, path).expect("a written instance reads back");
        assert_eq!(again.coords(), inst.coords());
        assert_eq!(again.demands(), inst.demands());
        assert_eq!(again.capacity(), inst.capacity());
    }
});
