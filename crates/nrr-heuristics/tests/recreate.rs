//! Tests of the recreate strategies: feasibility, no worse than the warm start, determinism
//! (also across rayon thread counts), quality against construction heuristics, and a run
//! inside the engine.

use nalgebra::Point2;
use nrr_core::select::Disjoint;
use nrr_core::{
    AcceptContext, Acceptance, Engine, InitialSolution, Instance, Metric, Problem, Recreate,
    ScoreContext, Scorer, Solution, SolverRng, Stop, StrategyError, SubGraph, SubGraphBuilder,
    SubProblem, WorkingSolution,
};
use nrr_heuristics::recreate::{
    BestInsertion, BestInsertionParams, InsertionOrder, IterationBudget, SisrParams, SisrRecreate,
};
use proptest::prelude::*;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use std::time::{Duration, Instant};

/// A random instance: coordinates on a grid, demands `1..=max_demand`.
fn random_instance(
    n: usize,
    capacity: u32,
    max_demand: u32,
    metric: Metric,
    seed: u64,
) -> Instance {
    let mut rng = SolverRng::seed_from_u64(seed);
    let coords = (0..=n)
        .map(|_| {
            Point2::new(
                rng.random_range(0..=1000) as f64,
                rng.random_range(0..=1000) as f64,
            )
        })
        .collect();
    let demands = (0..=n)
        .map(|i| {
            if i == 0 {
                0
            } else {
                rng.random_range(1..=max_demand.min(capacity))
            }
        })
        .collect();
    Instance::new("rand", coords, demands, capacity, metric).expect("valid instance")
}

/// One route per customer, or a random permutation cut into feasible routes at random points.
fn start_solution(inst: &Instance, singletons: bool, seed: u64) -> Solution {
    if singletons {
        return Solution::new(inst.customers().map(|c| vec![c]).collect());
    }
    let mut rng = SolverRng::seed_from_u64(seed);
    let mut order: Vec<u32> = inst.customers().collect();
    order.shuffle(&mut rng);
    let (mut routes, mut route, mut load) = (Vec::new(), Vec::new(), 0);
    for c in order {
        if load + inst.demand(c) > inst.capacity() || (!route.is_empty() && rng.random_bool(0.1)) {
            routes.push(std::mem::take(&mut route));
            load = 0;
        }
        route.push(c);
        load += inst.demand(c);
    }
    routes.push(route);
    Solution::new(routes)
}

/// Sub-problems made of random groups of tours of `start`.
fn sub_problems(inst: &Instance, start: &Solution, groups: usize, seed: u64) -> Vec<SubProblem> {
    let problem = Problem::new(inst.clone());
    let state = WorkingSolution::from_solution(inst, start);
    let mut rng = SolverRng::seed_from_u64(seed);
    let mut tours: Vec<usize> = (0..state.tours().len()).collect();
    tours.shuffle(&mut rng);
    let per = tours.len().div_ceil(groups.max(1));
    tours
        .chunks(per.max(1))
        .map(|chunk| SubProblem::new(&problem, &state, &SubGraph::new(&state, chunk.to_vec())))
        .collect()
}

fn tolerance(cost: f64) -> f64 {
    1e-9 * cost.abs().max(1.0)
}

fn quick_sisr() -> SisrRecreate {
    fixed(150)
}

/// The sub-solver with parameters `params` (valid in every test).
fn sisr_with(params: SisrParams) -> SisrRecreate {
    SisrRecreate::new(params).unwrap()
}

/// The sub-solver with a fixed budget of `k` iterations.
fn fixed(k: u64) -> SisrRecreate {
    sisr_with(fixed_params(k))
}

/// The default parameters with a fixed budget of `k` iterations.
fn fixed_params(k: u64) -> SisrParams {
    SisrParams {
        iterations: IterationBudget::Fixed(k),
        ..SisrParams::default()
    }
}

/// Best insertion, farthest customer first.
fn farthest_first() -> BestInsertion {
    BestInsertion::new(BestInsertionParams {
        order: InsertionOrder::FarthestFirst,
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, .. ProptestConfig::default() })]

    #[test]
    fn recreators_return_feasible_solutions(
        n in 1usize..45,
        capacity in 5u32..60,
        max_demand in 1u32..20,
        euclid in any::<bool>(),
        singletons in any::<bool>(),
        groups in 1usize..4,
        seed in any::<u64>(),
    ) {
        let metric = if euclid { Metric::Euclidean } else { Metric::RoundedEuclidean };
        let inst = random_instance(n, capacity, max_demand, metric, seed);
        let start = start_solution(&inst, singletons, seed ^ 1);
        start.validate(&inst).expect("the start is feasible");
        let batch = sub_problems(&inst, &start, groups, seed ^ 2);
        let mut rng = SolverRng::seed_from_u64(seed ^ 3);

        let inserted = BestInsertion::default().recreate(&batch, None, &mut rng).unwrap();
        let farthest = farthest_first().recreate(&batch, None, &mut rng).unwrap();
        let solved = quick_sisr().recreate(&batch, None, &mut rng).unwrap();
        prop_assert_eq!(inserted.len(), batch.len());
        prop_assert_eq!(farthest.len(), batch.len());
        prop_assert_eq!(solved.len(), batch.len());
        for (k, sub) in batch.iter().enumerate() {
            for sol in [&inserted[k], &farthest[k], &solved[k]] {
                prop_assert!(sol.validate(sub.instance()).is_ok(), "{:?}", sol.validate(sub.instance()));
                prop_assert!(sub.lift(sol).is_ok());
            }
            let cost = solved[k].cost(sub.instance());
            prop_assert!(
                cost <= sub.current_cost() + tolerance(sub.current_cost()),
                "sisr {} > current {}", cost, sub.current_cost()
            );
        }
    }

    #[test]
    fn recreators_are_deterministic(
        n in 2usize..40,
        capacity in 10u32..40,
        singletons in any::<bool>(),
        seed in any::<u64>(),
    ) {
        let inst = random_instance(n, capacity, 9, Metric::RoundedEuclidean, seed);
        let start = start_solution(&inst, singletons, seed);
        let batch = sub_problems(&inst, &start, 3, seed);
        for recreate in [
            &mut BestInsertion::default() as &mut dyn Recreate,
            &mut quick_sisr(),
        ] {
            let a = recreate.recreate(&batch, None, &mut SolverRng::seed_from_u64(seed)).unwrap();
            let b = recreate.recreate(&batch, None, &mut SolverRng::seed_from_u64(seed)).unwrap();
            prop_assert_eq!(a, b);
        }
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let inst = random_instance(120, 40, 9, Metric::RoundedEuclidean, 11);
    let start = start_solution(&inst, false, 12);
    let batch = sub_problems(&inst, &start, 6, 13);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a rayon pool");
        pool.install(|| {
            let mut rng = SolverRng::seed_from_u64(5);
            let sisr = quick_sisr().recreate(&batch, None, &mut rng).unwrap();
            let bi = BestInsertion::default()
                .recreate(&batch, None, &mut rng)
                .unwrap();
            (sisr, bi)
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

#[test]
fn sub_solver_beats_construction_heuristics() {
    // Our SGs: 100 customers on a [0, 100000]² grid, capacity 50, demands 1..=9.
    let mut rng = SolverRng::seed_from_u64(2024);
    let coords = (0..=100)
        .map(|_| {
            Point2::new(
                rng.random_range(0..=100_000) as f64,
                rng.random_range(0..=100_000) as f64,
            )
        })
        .collect();
    let demands = (0..=100)
        .map(|i| if i == 0 { 0 } else { rng.random_range(1..=9) })
        .collect();
    let inst = Instance::new("q", coords, demands, 50, Metric::RoundedEuclidean).unwrap();
    let singletons = start_solution(&inst, true, 0);

    let insertion = BestInsertion::default()
        .solve(&inst, &mut SolverRng::seed_from_u64(1))
        .cost(&inst);
    let farthest = farthest_first()
        .solve(&inst, &mut SolverRng::seed_from_u64(1))
        .cost(&inst);
    let savings = sisr_with(SisrParams {
        local_search: false,
        ..fixed_params(0)
    })
    .solve(&inst, None, None, &mut SolverRng::seed_from_u64(1));
    savings.validate(&inst).unwrap();
    let savings = savings.cost(&inst);
    let sisr = SisrRecreate::default().solve(
        &inst,
        Some(&singletons),
        None,
        &mut SolverRng::seed_from_u64(1),
    );
    sisr.validate(&inst).unwrap();
    let sisr = sisr.cost(&inst);

    // Savings is within a few percent of the best known on such instances, best insertion
    // far behind; the sub-solver must beat both clearly.
    eprintln!("sisr {sisr}, best insertion {insertion} / farthest {farthest}, savings {savings}");
    assert!(sisr < 0.99 * savings, "sisr {sisr} vs savings {savings}");
    assert!(
        sisr < 0.9 * insertion.min(farthest),
        "sisr {sisr} vs best insertion {insertion} / farthest {farthest}"
    );
    // More iterations do not hurt on average; here a single instance, so only a weak check.
    let longer = fixed(6000)
        .solve(
            &inst,
            Some(&singletons),
            None,
            &mut SolverRng::seed_from_u64(1),
        )
        .cost(&inst);
    assert!(
        longer < 1.01 * sisr,
        "6000 iterations {longer} vs default {sisr}"
    );
}

#[test]
fn sub_solver_warm_start_and_deadline() {
    let inst = random_instance(60, 30, 9, Metric::RoundedEuclidean, 8);
    let start = start_solution(&inst, false, 9);
    let sisr = SisrRecreate::default();
    // A deadline already passed: the warm start comes back untouched.
    let past = Instant::now() - Duration::from_millis(1);
    let mut rng = SolverRng::seed_from_u64(1);
    assert_eq!(sisr.solve(&inst, Some(&start), Some(past), &mut rng), start);
    // An infeasible or missing warm start is ignored.
    let broken = Solution::new(vec![vec![1, 2]]);
    for warm in [Some(&broken), None] {
        let sol = sisr.solve(&inst, warm, None, &mut rng);
        sol.validate(&inst).unwrap();
    }
    // Zero iterations with the local search: a polish of the warm start, never worse.
    let polished = fixed(0).solve(&inst, Some(&start), None, &mut rng);
    polished.validate(&inst).unwrap();
    assert!(polished.cost(&inst) < start.cost(&inst));
    // A single customer.
    let one = random_instance(1, 10, 9, Metric::RoundedEuclidean, 3);
    let sol = sisr.solve(&one, None, None, &mut rng);
    assert_eq!(sol.routes(), &[vec![1]]);
}

#[test]
fn run_cooling_follows_the_sub_problems_progress() {
    let inst = random_instance(80, 40, 11, Metric::RoundedEuclidean, 6);
    let start = start_solution(&inst, false, 11);
    let subs = sub_problems(&inst, &start, 2, 5);
    let solve = |sisr: &mut SisrRecreate, progress: f64| {
        let batch: Vec<SubProblem> = subs
            .iter()
            .cloned()
            .map(|s| s.with_progress(progress))
            .collect();
        sisr.recreate(&batch, None, &mut SolverRng::seed_from_u64(3))
            .unwrap()
    };
    let sisr = || fixed(400);
    // Without run cooling, progress changes nothing.
    assert_eq!(solve(&mut sisr(), 0.0), solve(&mut sisr(), 0.9));
    // With it, progress 0 is the plain schedule, and a late sub-problem anneals colder: other
    // moves are accepted, the result is still feasible and no worse than the warm start.
    let mut cooled = sisr_with(SisrParams {
        run_cooling: 0.0,
        ..fixed_params(400)
    });
    assert_eq!(solve(&mut cooled, 0.0), solve(&mut sisr(), 0.0));
    let late = solve(&mut cooled, 1.0);
    assert_ne!(late, solve(&mut sisr(), 1.0));
    for (sub, sol) in subs.iter().zip(&late) {
        sol.validate(sub.instance()).unwrap();
        let cost = sol.cost(sub.instance());
        assert!(cost <= sub.current_cost() + tolerance(cost));
    }
}

#[test]
fn warm_up_shortens_the_early_sub_solves() {
    let inst = random_instance(80, 40, 11, Metric::RoundedEuclidean, 6);
    let start = start_solution(&inst, false, 11);
    let subs = sub_problems(&inst, &start, 2, 5);
    let solve = |sisr: SisrRecreate, progress: f64| {
        let batch: Vec<SubProblem> = subs
            .iter()
            .cloned()
            .map(|s| s.with_progress(progress))
            .collect();
        let mut sisr = sisr;
        sisr.recreate(&batch, None, &mut SolverRng::seed_from_u64(3))
            .unwrap()
    };
    let warm = || {
        sisr_with(SisrParams {
            warm_up: 0.5,
            ..fixed_params(1600)
        })
    };
    // Progress 0: 1/16 of the budget; 0.25: half; from 0.5 on: all of it.
    assert_eq!(solve(warm(), 0.0), solve(fixed(100), 0.0));
    assert_eq!(solve(warm(), 0.01), solve(fixed(100), 0.01));
    assert_eq!(solve(warm(), 0.25), solve(fixed(800), 0.25));
    assert_eq!(solve(warm(), 0.5), solve(fixed(1600), 0.5));
    assert_eq!(solve(warm(), 0.9), solve(fixed(1600), 0.9));
    assert_ne!(solve(fixed(100), 0.0), solve(fixed(1600), 0.0));
}

#[test]
fn deepening_grows_the_sub_solves_of_long_runs() {
    let inst = random_instance(80, 40, 11, Metric::RoundedEuclidean, 6);
    let start = start_solution(&inst, false, 11);
    let subs = sub_problems(&inst, &start, 2, 5);
    let solve = |sisr: SisrRecreate, budget: Option<Duration>, progress: f64| {
        let batch: Vec<SubProblem> = subs
            .iter()
            .cloned()
            .map(|s| s.with_progress(progress).with_time_budget(budget))
            .collect();
        let mut sisr = sisr;
        sisr.recreate(&batch, None, &mut SolverRng::seed_from_u64(3))
            .unwrap()
    };
    let secs = |s| Some(Duration::from_secs(s));
    // 50 s per thousand customers: 4 s for the 80 customers of the instance.
    let deepened = |after: f64, power: f64, warm_up: f64| {
        sisr_with(SisrParams {
            deepen_after: after,
            deepen_power: power,
            warm_up,
            ..fixed_params(200)
        })
    };
    let linear = || deepened(50.0, 1.0, 0.0);
    // No time limit, or a budget up to 4 s: the plain budget.
    assert_eq!(solve(linear(), None, 0.5), solve(fixed(200), None, 0.5));
    assert_eq!(solve(linear(), secs(2), 0.5), solve(fixed(200), None, 0.5));
    assert_eq!(solve(linear(), secs(4), 0.5), solve(fixed(200), None, 0.5));
    // 16 s: four times the budget; with power 0.5, twice.
    assert_eq!(solve(linear(), secs(16), 0.5), solve(fixed(800), None, 0.5));
    let root = deepened(50.0, 0.5, 0.0);
    assert_eq!(solve(root, secs(16), 0.5), solve(fixed(400), None, 0.5));
    // It multiplies the warm-up's share: progress 0.25 of 0.5 is half of four times.
    let both = deepened(50.0, 1.0, 0.5);
    assert_eq!(solve(both, secs(16), 0.25), solve(fixed(400), None, 0.25));
    // Off with a zero `after`.
    let off = deepened(0.0, 1.0, 0.0);
    assert_eq!(solve(off, secs(600), 0.5), solve(fixed(200), None, 0.5));
    assert_ne!(solve(fixed(200), None, 0.5), solve(fixed(800), None, 0.5));
}

#[test]
fn budgets_and_names() {
    assert_eq!(IterationBudget::Fixed(7).for_customers(100), 7);
    assert_eq!(IterationBudget::PerCustomer(2.5).for_customers(3), 8);
    assert_eq!(
        SisrRecreate::default().params().iterations,
        IterationBudget::PerCustomer(20.0)
    );
    assert_eq!(
        BestInsertion::default().params().order,
        InsertionOrder::Random
    );
    assert_eq!(SisrRecreate::default().name(), "sisr");
}

// ---- a small engine run with both recreators -------------------------------------------

struct Singletons;
impl InitialSolution for Singletons {
    fn name(&self) -> &str {
        "singletons"
    }
    fn initial(
        &mut self,
        problem: &Problem,
        _: &nrr_core::Halt,
        _: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        Ok(Solution::new(
            problem.instance().customers().map(|c| vec![c]).collect(),
        ))
    }
}

/// Random disjoint groups of about `size` customers.
struct RandomGroups(usize);
impl SubGraphBuilder for RandomGroups {
    fn name(&self) -> &str {
        "random_groups"
    }
    fn build(
        &mut self,
        _: &Problem,
        state: &WorkingSolution,
        rng: &mut SolverRng,
    ) -> Result<Vec<SubGraph>, StrategyError> {
        let mut tours: Vec<usize> = (0..state.tours().len()).collect();
        tours.shuffle(rng);
        let mut out = Vec::new();
        let (mut group, mut size) = (Vec::new(), 0);
        for t in tours {
            size += state.tour(t).len();
            group.push(t);
            if size >= self.0 {
                out.push(SubGraph::new(state, std::mem::take(&mut group)));
                size = 0;
            }
        }
        if !group.is_empty() {
            out.push(SubGraph::new(state, group));
        }
        Ok(out)
    }
}

struct Zero;
impl Scorer for Zero {
    fn name(&self) -> &str {
        "zero"
    }
    fn score(
        &mut self,
        _: &Problem,
        _: &WorkingSolution,
        sgs: &[SubGraph],
        _: ScoreContext,
        _: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        Ok(vec![0.0; sgs.len()])
    }
}

struct Improving;
impl Acceptance for Improving {
    fn name(&self) -> &str {
        "improving"
    }
    fn accept(&mut self, c: AcceptContext, _: &mut SolverRng) -> bool {
        c.candidate <= c.current
    }
}

#[test]
fn both_recreators_work_inside_the_engine() {
    let inst = random_instance(300, 50, 9, Metric::RoundedEuclidean, 77);
    let problem = Problem::new(inst);
    let run = |recreate: Box<dyn Recreate>| {
        Engine::new(&problem)
            .with_init(Box::new(Singletons))
            .with_subgraphs(Box::new(RandomGroups(60)))
            .with_scorer(Box::new(Zero))
            .with_selector(Box::new(Disjoint::default()))
            .with_recreate(recreate)
            .with_acceptance(Box::new(Improving))
            .with_stop(Stop::Iterations(15))
            .with_seed(3)
            .run()
            .expect("the engine runs")
    };
    let bi = run(Box::<BestInsertion>::default());
    let sisr = run(Box::new(fixed(300)));
    for r in [&bi, &sisr] {
        r.solution.validate(problem.instance()).unwrap();
        assert!(r.cost < r.initial_cost);
    }
    assert!(
        sisr.cost < bi.cost,
        "sisr {} vs best insertion {}",
        sisr.cost,
        bi.cost
    );
}

/// The whole instance `inst` from `solution` as one sub-problem cut at `progress`.
fn whole_problem(inst: &Instance, solution: &Solution, progress: f64) -> SubProblem {
    let mut sub = sub_problems(inst, solution, 1, 1).remove(0);
    assert_eq!(sub.instance().num_customers(), sub.instance_customers());
    sub = sub.with_progress(progress);
    sub
}

#[test]
fn a_whole_instance_anneal_carries_on_from_the_solution_it_returned() {
    let inst = random_instance(80, 30, 9, Metric::RoundedEuclidean, 21);
    let start = start_solution(&inst, false, 22);
    let params = SisrParams {
        whole_run_anneal: true,
        ..fixed_params(400)
    };
    let lifted = |sub: &SubProblem, s: &Solution| Solution::new(sub.lift(s).unwrap());
    // One call, then a second one from the solution it returned: the anneal goes on from
    // where the first left it, so the result differs from a fresh sub-solver's.
    let mut carrying = sisr_with(params.clone());
    let first = whole_problem(&inst, &start, 0.0);
    let returned = carrying
        .recreate(
            std::slice::from_ref(&first),
            None,
            &mut SolverRng::seed_from_u64(1),
        )
        .unwrap()
        .remove(0);
    assert!(
        returned.cost(first.instance()) <= first.current_cost() + tolerance(first.current_cost())
    );
    let next = whole_problem(&inst, &lifted(&first, &returned), 0.5);
    let go_on = |r: &mut SisrRecreate| {
        r.recreate(
            std::slice::from_ref(&next),
            None,
            &mut SolverRng::seed_from_u64(2),
        )
        .unwrap()
        .remove(0)
    };
    let carried = go_on(&mut carrying.clone());
    let fresh = go_on(&mut sisr_with(params.clone()));
    assert!(carried.validate(next.instance()).is_ok());
    assert!(carried.cost(next.instance()) <= next.current_cost() + tolerance(next.current_cost()));
    assert_ne!(
        carried, fresh,
        "the carried anneal searched from its own current solution"
    );
    assert_eq!(carried, go_on(&mut carrying.clone()), "deterministic");
    // From any other solution the anneal starts afresh.
    let other = whole_problem(&inst, &start_solution(&inst, false, 23), 0.5);
    let from_other = |r: &mut SisrRecreate| {
        r.recreate(
            std::slice::from_ref(&other),
            None,
            &mut SolverRng::seed_from_u64(3),
        )
        .unwrap()
    };
    assert_eq!(
        from_other(&mut carrying),
        from_other(&mut sisr_with(params))
    );
}
