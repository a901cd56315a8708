//! Property tests: every combination of the built-in strategies keeps the engine's solution
//! feasible and its reported cost equal to the recomputed one.

use nalgebra::Point2;
use nrr_core::select::{Disjoint, DisjointParams, Greedy, Multi, MultiParams, Sampling};
use nrr_core::*;
use nrr_heuristics::accept::{
    HillClimbing, SimulatedAnnealing, SimulatedAnnealingParams, ThresholdAccepting, ThresholdParams,
};
use nrr_heuristics::*;
use proptest::prelude::*;

fn instance(points: &[(u16, u16, u8)], capacity: u32) -> Instance {
    let mut coords = vec![Point2::new(500.0, 500.0)];
    let mut demands = vec![0];
    for &(x, y, d) in points {
        coords.push(Point2::new(f64::from(x % 1000), f64::from(y % 1000)));
        demands.push(u32::from(d % 9) + 1);
    }
    Instance::new("prop", coords, demands, capacity, Metric::RoundedEuclidean).unwrap()
}

fn init(i: u8) -> Box<dyn InitialSolution> {
    match i % 2 {
        0 => Box::new(Savings::default()),
        _ => Box::new(Sweep::default()),
    }
}

fn builder(i: u8) -> Box<dyn SubGraphBuilder> {
    match i % 4 {
        0 | 1 => Box::new(
            SweepSubGraphs::new(SweepSgParams {
                target: 20,
                disjoint: i.is_multiple_of(4),
                ..SweepSgParams::default()
            })
            .unwrap(),
        ),
        2 => Box::new(TourKnn::new(TourKnnParams { k: 3 })),
        _ => Box::new(
            AddNn::new(AddNnParams {
                target: 20,
                ..AddNnParams::default()
            })
            .unwrap(),
        ),
    }
}

fn scorer(i: u8) -> Box<dyn Scorer> {
    match i % 2 {
        0 => Box::new(RandomScorer),
        _ => Box::new(PotentialScorer::default()),
    }
}

/// Disjoint selection needs disjoint SGs only among the chosen ones, which it ensures itself.
fn selector(i: u8) -> Box<dyn Selector> {
    match i % 4 {
        0 => Box::new(Greedy),
        1 => Box::new(Sampling::default()),
        2 => Box::new(
            Multi::new(MultiParams {
                count: 3,
                ..MultiParams::default()
            })
            .unwrap(),
        ),
        _ => Box::new(Disjoint::new(DisjointParams { max: 4 }).unwrap()),
    }
}

fn recreate(i: u8) -> Box<dyn Recreate> {
    match i % 2 {
        0 => Box::new(BestInsertion::default()),
        _ => Box::new(
            SisrRecreate::new(SisrParams {
                iterations: IterationBudget::Fixed(50),
                ..SisrParams::default()
            })
            .unwrap(),
        ),
    }
}

fn acceptance(i: u8) -> Box<dyn Acceptance> {
    match i % 3 {
        0 => Box::new(
            SimulatedAnnealing::new(SimulatedAnnealingParams {
                initial: 1.0,
                ..SimulatedAnnealingParams::default()
            })
            .unwrap(),
        ),
        1 => Box::new(HillClimbing),
        _ => Box::new(ThresholdAccepting::new(ThresholdParams { initial: 1.0 }).unwrap()),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn any_strategy_mix_returns_a_feasible_consistent_solution(
        points in prop::collection::vec((any::<u16>(), any::<u16>(), any::<u8>()), 2..60),
        capacity in 9u32..40,
        choice in prop::array::uniform6(any::<u8>()),
        restart_fresh in any::<bool>(),
        seed in any::<u64>(),
    ) {
        let problem = Problem::new(instance(&points, capacity));
        let result = Engine::new(&problem)
            .with_init(init(choice[0]))
            .with_subgraphs(builder(choice[1]))
            .with_scorer(scorer(choice[2]))
            .with_selector(selector(choice[3]))
            .with_recreate(recreate(choice[4]))
            .with_acceptance(acceptance(choice[5]))
            .with_restart(Some(Restart {
                after: 3,
                from: if restart_fresh { RestartFrom::Fresh } else { RestartFrom::Best },
            }))
            .with_stop(Stop::Iterations(12))
            .with_seed(seed)
            .run()
            .unwrap();
        prop_assert_eq!(result.solution.validate(problem.instance()), Ok(()));
        prop_assert_eq!(result.cost, result.solution.cost(problem.instance()));
        prop_assert!(result.cost <= result.initial_cost);
        let last = result.trajectory.points.last().unwrap().best_cost;
        prop_assert_eq!(last, result.cost);
    }
}
