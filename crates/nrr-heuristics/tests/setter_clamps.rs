//! The setters that accept any value document how they bring it into range; these are those
//! rules (`nrr-config` rejects out-of-range values instead of relying on them).

use nrr_core::select::{Disjoint, Multi};
use nrr_heuristics::accept::{SimulatedAnnealing, ThresholdAccepting};
use nrr_heuristics::{AddNn, GranularSearch, PotentialScorer, SisrRecreate, SweepSubGraphs};
use std::fmt::Debug;

/// `given` and `expected` build the same strategy.
fn same(given: impl Debug, expected: impl Debug) {
    assert_eq!(format!("{given:?}"), format!("{expected:?}"));
}

#[test]
fn counts_of_zero_are_raised_to_one() {
    let sg = SweepSubGraphs::default;
    same(sg().with_target(0), sg().with_target(1));
    same(sg().with_min_tours(0), sg().with_min_tours(1));
    same(sg().with_max_customers(0), sg().with_max_customers(1));
    same(sg().with_starts(0), sg().with_starts(1));
    same(
        AddNn::default().with_target(0),
        AddNn::default().with_target(1),
    );
    same(
        Multi::default().with_count(0),
        Multi::default().with_count(1),
    );
    same(
        Disjoint::default().with_max(0),
        Disjoint::default().with_max(1),
    );
    same(
        GranularSearch::default().with_neighbours(0),
        GranularSearch::default().with_neighbours(1),
    );
    let sisr = SisrRecreate::default;
    same(sisr().with_neighbours(0), sisr().with_neighbours(1));
}

#[test]
fn fractions_are_clamped_and_nan_counts_as_the_lower_bound() {
    let sg = SweepSubGraphs::default;
    same(sg().with_tolerance(2.0), sg().with_tolerance(1.0));
    same(sg().with_tolerance(f64::NAN), sg().with_tolerance(0.0));
    same(sg().with_max_share(-1.0), sg().with_max_share(0.0));
    same(sg().with_max_share(f64::NAN), sg().with_max_share(0.0));
    let sisr = SisrRecreate::default;
    same(sisr().with_split_rate(1.5), sisr().with_split_rate(1.0));
    same(
        sisr().with_split_rate(f64::NAN),
        sisr().with_split_rate(0.0),
    );
    same(sisr().with_split_depth(-0.5), sisr().with_split_depth(0.0));
    same(sisr().with_blink_rate(1.0), sisr().with_blink_rate(0.999));
    same(
        sisr().with_blink_rate(f64::NAN),
        sisr().with_blink_rate(0.0),
    );
    same(sisr().with_run_cooling(2.0), sisr().with_run_cooling(1.0));
    same(sisr().with_warm_up(1.5), sisr().with_warm_up(1.0));
    same(sisr().with_warm_up(f64::NAN), sisr().with_warm_up(0.0));
    same(
        sisr().with_run_cooling(f64::NAN),
        sisr().with_run_cooling(0.0),
    );
    let after = std::time::Duration::from_secs(60);
    same(
        sisr().with_deepening(after, -1.0),
        sisr().with_deepening(after, 0.0),
    );
    same(
        sisr().with_deepening(after, f64::NAN),
        sisr().with_deepening(after, 0.0),
    );
}

#[test]
fn lower_bounds_of_real_parameters() {
    let sisr = SisrRecreate::default;
    same(sisr().with_avg_removed(0.2), sisr().with_avg_removed(1.0));
    same(
        sisr().with_avg_removed(f64::NAN),
        sisr().with_avg_removed(1.0),
    );
    same(
        sisr().with_max_string_len(-3.0),
        sisr().with_max_string_len(1.0),
    );
    same(
        sisr().with_string_share(-0.5),
        sisr().with_string_share(f64::NAN),
    );
    same(
        sisr().with_string_share(-0.5),
        sisr().with_string_share(0.0),
    );
    same(
        sisr().with_temperatures(-1.0, f64::NAN),
        sisr().with_temperatures(0.0, 0.0),
    );
    let sa = SimulatedAnnealing::default;
    same(sa().with_initial(-1.0), sa().with_initial(0.0));
    same(sa().with_final(f64::NAN), sa().with_final(0.0));
    let ta = ThresholdAccepting::default;
    same(ta().with_initial(-0.1), ta().with_initial(0.0));
    let p = PotentialScorer::default;
    same(p().with_half_life(0.0), p().with_half_life(1e-9));
}
