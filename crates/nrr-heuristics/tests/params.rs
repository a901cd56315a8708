//! The strategies are built from their parameter types, which reject a value out of range with
//! its key named (nothing is clamped), and whose defaults are the strategies' defaults.

use nrr_core::params::{ParamError, Params};
use nrr_core::select::{Disjoint, DisjointParams, Multi, MultiParams};
use nrr_heuristics::accept::{SimulatedAnnealing, SimulatedAnnealingParams};
use nrr_heuristics::*;

/// The key `result` names, which must be an error.
fn key<T: std::fmt::Debug>(result: Result<T, ParamError>) -> String {
    result.expect_err("out of range").key
}

#[test]
fn counts_of_zero_are_rejected_not_raised() {
    let sg = SweepSgParams::default;
    assert_eq!(
        key(SweepSubGraphs::new(SweepSgParams { target: 0, ..sg() })),
        "target"
    );
    assert_eq!(
        key(SweepSubGraphs::new(SweepSgParams {
            min_tours: 0,
            ..sg()
        })),
        "min_tours"
    );
    assert_eq!(
        key(SweepSubGraphs::new(SweepSgParams {
            max_customers: Some(0),
            ..sg()
        })),
        "max_customers"
    );
    assert_eq!(
        key(SweepSubGraphs::new(SweepSgParams { starts: 0, ..sg() })),
        "starts"
    );
    let adjacency = AdjacencyParams {
        links: 0,
        ..AdjacencyParams::default()
    };
    assert_eq!(key(AdjacencySubGraphs::new(adjacency)), "links");
    assert_eq!(
        key(AddNn::new(AddNnParams {
            target: 0,
            ..AddNnParams::default()
        })),
        "target"
    );
    assert_eq!(
        key(Multi::new(MultiParams {
            count: 0,
            ..MultiParams::default()
        })),
        "count"
    );
    assert_eq!(key(Disjoint::new(DisjointParams { max: 0 })), "max");
    assert_eq!(
        key(GranularSearch::new(GranularParams { neighbours: 0 })),
        "neighbours"
    );
    let sisr = SisrParams {
        neighbours: 0,
        ..SisrParams::default()
    };
    assert_eq!(key(SisrRecreate::new(sisr)), "neighbours");
}

#[test]
fn fractions_out_of_range_and_nan_are_rejected() {
    let sg = SweepSgParams::default;
    assert_eq!(
        key(SweepSubGraphs::new(SweepSgParams {
            tolerance: 2.0,
            ..sg()
        })),
        "tolerance"
    );
    assert_eq!(
        key(SweepSubGraphs::new(SweepSgParams {
            tolerance: f64::NAN,
            ..sg()
        })),
        "tolerance"
    );
    assert_eq!(
        key(SweepSubGraphs::new(SweepSgParams {
            max_share: -1.0,
            ..sg()
        })),
        "max_share"
    );
    let sisr = SisrParams::default;
    for (params, name) in [
        (
            SisrParams {
                split_rate: 1.5,
                ..sisr()
            },
            "split_rate",
        ),
        (
            SisrParams {
                split_depth: -0.5,
                ..sisr()
            },
            "split_depth",
        ),
        (
            SisrParams {
                blink_rate: 1.0,
                ..sisr()
            },
            "blink_rate",
        ),
        (
            SisrParams {
                run_cooling: f64::NAN,
                ..sisr()
            },
            "run_cooling",
        ),
        (
            SisrParams {
                warm_up: 2.0,
                ..sisr()
            },
            "warm_up",
        ),
        (
            SisrParams {
                avg_removed: 0.5,
                ..sisr()
            },
            "avg_removed",
        ),
        (
            SisrParams {
                string_share: -1.0,
                ..sisr()
            },
            "string_share",
        ),
        (
            SisrParams {
                start_temperature: -1.0,
                ..sisr()
            },
            "start_temperature",
        ),
        (
            SisrParams {
                deepen_power: 5.0,
                ..sisr()
            },
            "deepen_power",
        ),
        (
            SisrParams {
                iterations: IterationBudget::PerCustomer(0.0),
                ..sisr()
            },
            "iterations.per_customer",
        ),
    ] {
        assert_eq!(key(SisrRecreate::new(params)), name);
    }
    let potential = PotentialParams {
        half_life: 0.0,
        ..PotentialParams::default()
    };
    assert_eq!(key(PotentialScorer::new(potential)), "half_life");
    let sa = SimulatedAnnealingParams {
        final_: -1.0,
        ..SimulatedAnnealingParams::default()
    };
    assert_eq!(key(SimulatedAnnealing::new(sa)), "final");
    let fleet = FewerRoutesParams {
        max_increase: f64::NAN,
        ..FewerRoutesParams::default()
    };
    assert_eq!(
        key(FewerRoutes::new(Savings::default(), fleet)),
        "max_increase"
    );
    let savings = SavingsParams {
        mu: RadialWeights::Cheapest(vec![]),
        ..SavingsParams::default()
    };
    assert_eq!(key(Savings::new(savings)), "mu");
}

#[test]
fn the_message_says_the_range_and_the_value_and_a_prefix_places_the_key() {
    let e = SisrParams {
        blink_rate: 1.5,
        ..SisrParams::default()
    }
    .validate_under("search.recreate")
    .unwrap_err();
    assert_eq!(e.key, "search.recreate.blink_rate");
    assert_eq!(
        e.to_string(),
        "search.recreate.blink_rate must be a number in [0, 0.999], got 1.5"
    );
}

#[test]
fn defaults_are_valid_and_build_the_default_strategies() {
    let same = |a: &dyn std::fmt::Debug, b: &dyn std::fmt::Debug| {
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    };
    same(
        &SisrRecreate::new(SisrParams::default()).unwrap(),
        &SisrRecreate::default(),
    );
    same(
        &Savings::new(SavingsParams::default()).unwrap(),
        &Savings::default(),
    );
    same(
        &SweepSubGraphs::new(SweepSgParams::default()).unwrap(),
        &SweepSubGraphs::default(),
    );
    same(
        &AdjacencySubGraphs::new(AdjacencyParams::default()).unwrap(),
        &AdjacencySubGraphs::default(),
    );
    same(
        &PotentialScorer::new(PotentialParams::default()).unwrap(),
        &PotentialScorer::default(),
    );
    same(
        &GranularSearch::new(GranularParams::default()).unwrap(),
        &GranularSearch::default(),
    );
    same(&Sweep::new(SweepParams::default()), &Sweep::default());
    same(&TourKnn::new(TourKnnParams::default()), &TourKnn::default());
    same(
        &BestInsertion::new(BestInsertionParams::default()),
        &BestInsertion::default(),
    );
}
