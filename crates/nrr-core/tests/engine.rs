//! Engine behaviour with minimal strategies written here (the real ones live in other crates).

use nalgebra::Point2;
use nrr_core::select::{Disjoint, Multi, MultiParams};
use nrr_core::*;
use rand::{Rng, SeedableRng};

/// Multi selection of `count` SGs.
fn multi(count: usize) -> Multi {
    Multi::new(MultiParams {
        count,
        ..MultiParams::default()
    })
    .unwrap()
}

fn random_instance(n: usize, seed: u64) -> Instance {
    let mut rng = SolverRng::seed_from_u64(seed);
    let coords = (0..=n)
        .map(|_| {
            Point2::new(
                rng.random_range(0..1000) as f64,
                rng.random_range(0..1000) as f64,
            )
        })
        .collect();
    let mut demands: Vec<u32> = (0..=n).map(|_| rng.random_range(1..=9)).collect();
    demands[0] = 0;
    Instance::new("rand", coords, demands, 30, Metric::RoundedEuclidean).unwrap()
}

/// One route per customer.
struct Singletons;
impl InitialSolution for Singletons {
    fn name(&self) -> &str {
        "singletons"
    }
    fn initial(
        &mut self,
        p: &Problem,
        _: &nrr_core::Halt,
        _: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        Ok(Solution::new(
            p.instance().customers().map(|c| vec![c]).collect(),
        ))
    }
}

/// Consecutive groups of `size` tours (disjoint).
struct Chunks(usize);
impl SubGraphBuilder for Chunks {
    fn name(&self) -> &str {
        "chunks"
    }
    fn build(
        &mut self,
        _: &Problem,
        s: &WorkingSolution,
        rng: &mut SolverRng,
    ) -> Result<Vec<SubGraph>, StrategyError> {
        let mut ids: Vec<TourId> = (0..s.tours().len()).collect();
        // shuffle so that different tours meet
        for i in (1..ids.len()).rev() {
            ids.swap(i, rng.random_range(0..=i));
        }
        Ok(ids
            .chunks(self.0)
            .map(|c| SubGraph::new(s, c.to_vec()))
            .collect())
    }
}

struct RandomScores;
impl Scorer for RandomScores {
    fn name(&self) -> &str {
        "random"
    }
    fn score(
        &mut self,
        _: &Problem,
        _: &WorkingSolution,
        sgs: &[SubGraph],
        _: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        Ok(sgs.iter().map(|_| rng.random()).collect())
    }
}

/// Nearest-neighbour tours from the depot, a new route when the capacity is reached.
struct NearestNeighbour;
impl Recreate for NearestNeighbour {
    fn name(&self) -> &str {
        "nearest-neighbour"
    }
    fn recreate(
        &mut self,
        batch: &[SubProblem],
        _: Option<std::time::Instant>,
        _: &mut SolverRng,
    ) -> Result<Vec<Solution>, StrategyError> {
        Ok(batch
            .iter()
            .map(|sub| {
                let inst = sub.instance();
                let mut open: Vec<NodeId> = inst.customers().collect();
                let mut routes = vec![];
                let (mut route, mut load, mut at) = (vec![], 0, DEPOT);
                while !open.is_empty() {
                    let fit = open
                        .iter()
                        .enumerate()
                        .filter(|(_, c)| load + inst.demand(**c) <= inst.capacity())
                        .min_by(|a, b| inst.dist(at, *a.1).total_cmp(&inst.dist(at, *b.1)));
                    match fit {
                        Some((i, &c)) => {
                            open.swap_remove(i);
                            route.push(c);
                            load += inst.demand(c);
                            at = c;
                        }
                        None => {
                            routes.push(std::mem::take(&mut route));
                            (load, at) = (0, DEPOT);
                        }
                    }
                }
                routes.push(route);
                Solution::new(routes)
            })
            .collect())
    }
}

struct AlwaysAccept;
impl Acceptance for AlwaysAccept {
    fn name(&self) -> &str {
        "always"
    }
    fn accept(&mut self, _: AcceptContext, _: &mut SolverRng) -> bool {
        true
    }
}

fn engine<'a>(problem: &'a Problem, selector: Box<dyn Selector>) -> Engine<'a> {
    Engine::new(problem)
        .with_init(Box::new(Singletons))
        .with_subgraphs(Box::new(Chunks(6)))
        .with_scorer(Box::new(RandomScores))
        .with_selector(selector)
        .with_recreate(Box::new(NearestNeighbour))
        .with_acceptance(Box::new(AlwaysAccept))
}

#[test]
fn improves_and_returns_a_feasible_validated_best() {
    let problem = Problem::new(random_instance(60, 1));
    let result = engine(&problem, Box::new(Disjoint::default()))
        .with_stop(Stop::Iterations(50))
        .with_seed(3)
        .run()
        .unwrap();
    result.solution.validate(problem.instance()).unwrap();
    assert_eq!(result.cost, result.solution.cost(problem.instance()));
    assert!(result.cost < result.initial_cost);
    assert_eq!(result.stats.iterations, 50);
    let points = &result.trajectory.points;
    assert_eq!(points[0].best_cost, result.initial_cost);
    assert!(points.windows(2).all(|w| w[1].best_cost < w[0].best_cost));
    assert_eq!(points.last().unwrap().best_cost, result.cost);
}

#[test]
fn same_seed_same_solution() {
    let problem = Problem::new(random_instance(80, 2));
    let run = |seed| {
        engine(&problem, Box::new(multi(3)))
            .with_stop(Stop::Iterations(40))
            .with_seed(seed)
            .with_restart(Some(Restart {
                after: 5,
                from: RestartFrom::Best,
            }))
            .run()
            .unwrap()
            .solution
    };
    assert_eq!(run(9), run(9));
}

/// Records `what` of every sub-problem it gets, then recreates like [`NearestNeighbour`]; raises
/// `done` (when given) after the first batch, to end a run that has no other limit.
struct Records<T> {
    seen: Vec<T>,
    what: fn(&SubProblem) -> T,
    done: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

impl<T> Records<T> {
    fn new(what: fn(&SubProblem) -> T) -> Self {
        Self {
            seen: Vec::new(),
            what,
            done: None,
        }
    }
}

impl<T: Send> Recreate for Records<T> {
    fn name(&self) -> &str {
        "records"
    }
    fn recreate(
        &mut self,
        batch: &[SubProblem],
        deadline: Option<std::time::Instant>,
        rng: &mut SolverRng,
    ) -> Result<Vec<Solution>, StrategyError> {
        self.seen.extend(batch.iter().map(self.what));
        if let Some(done) = &self.done {
            done.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        NearestNeighbour.recreate(batch, deadline, rng)
    }
}

#[test]
fn sub_problems_carry_the_share_of_the_iterations_done() {
    let problem = Problem::new(random_instance(60, 4));
    let mut seen = Records::new(SubProblem::progress);
    // The time limit beside the iteration limit does not make progress depend on the clock.
    engine(&problem, Box::new(multi(1)))
        .with_recreate(&mut seen)
        .with_stop(Stop::any([
            Stop::Iterations(4),
            Stop::Time(std::time::Duration::from_secs(600)),
        ]))
        .run()
        .unwrap();
    assert_eq!(seen.seen, [0.0, 0.25, 0.5, 0.75]);
}

#[test]
fn best_is_kept_apart_from_a_worsening_current() {
    // Always accepting Keep::Best moves lets the current solution get worse; the result must
    // still be the best ever seen, which the trajectory records.
    let problem = Problem::new(random_instance(50, 4));
    let result = engine(&problem, Box::new(multi(1)))
        .with_stop(Stop::Iterations(60))
        .run()
        .unwrap();
    let best_seen = result
        .trajectory
        .points
        .iter()
        .map(|p| p.best_cost)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(result.cost, best_seen);
    result.solution.validate(problem.instance()).unwrap();
}

#[test]
fn observers_see_every_iteration_and_a_borrowed_one_is_read_afterwards() {
    #[derive(Default)]
    struct Count {
        iterations: u64,
        new_bests: u64,
    }
    impl Observer for Count {
        fn observe(&mut self, e: &Event) {
            match e {
                Event::Iteration { .. } => self.iterations += 1,
                Event::NewBest { .. } => self.new_bests += 1,
                _ => {}
            }
        }
    }
    let mut count = Count::default();
    let problem = Problem::new(random_instance(40, 5));
    let result = engine(&problem, Box::new(Disjoint::default()))
        .with_stop(Stop::Iterations(20))
        .add_observer(&mut count) // lent, not given: read below
        .run()
        .unwrap();
    assert_eq!(count.iterations, 20);
    assert_eq!(count.new_bests, result.stats.improvements);
}

#[test]
fn a_borrowed_strategy_keeps_its_state_for_the_caller() {
    /// Greedy acceptance that counts its decisions.
    #[derive(Default)]
    struct Counting {
        decisions: u64,
        restarts: u64,
    }
    impl Acceptance for Counting {
        fn name(&self) -> &str {
            "counting"
        }
        fn accept(&mut self, c: AcceptContext, _: &mut SolverRng) -> bool {
            self.decisions += 1;
            c.candidate <= c.current
        }
        fn restarted(&mut self) {
            self.restarts += 1;
        }
    }
    let mut counting = Counting::default();
    let problem = Problem::new(random_instance(40, 5));
    let result = engine(&problem, Box::new(Disjoint::default()))
        .with_acceptance(&mut counting)
        .with_restart(Some(Restart {
            after: 3,
            from: RestartFrom::Best,
        }))
        .with_stop(Stop::Iterations(30))
        .run()
        .unwrap();
    assert_eq!(counting.decisions, result.stats.iterations);
    assert_eq!(counting.restarts, result.stats.restarts);
}

#[test]
fn the_scorer_observes_what_each_chosen_sg_gained() {
    /// Random scores; records the top-scored SGs it expects chosen and what it is told.
    #[derive(Default)]
    struct Watching {
        expected: Vec<usize>,
        calls: u64,
        outcomes: u64,
        before: f64,
        gains: f64,
    }
    impl Scorer for Watching {
        fn name(&self) -> &str {
            "watching"
        }
        fn score(
            &mut self,
            _: &Problem,
            s: &WorkingSolution,
            sgs: &[SubGraph],
            _: ScoreContext,
            _: &mut SolverRng,
        ) -> Result<Vec<f64>, StrategyError> {
            // Distinct scores, highest first: Disjoint takes the first SGs in order.
            self.expected = (0..sgs.len().min(2)).collect();
            self.before = s.cost();
            Ok((0..sgs.len()).map(|i| -(i as f64)).collect())
        }
        fn observe(
            &mut self,
            _: &Problem,
            s: &WorkingSolution,
            sgs: &[SubGraph],
            outcomes: &[SgOutcome],
        ) {
            assert_eq!(
                s.cost(),
                self.before,
                "observed before the candidate is applied"
            );
            let chosen: Vec<usize> = outcomes.iter().map(|o| o.subgraph).collect();
            assert_eq!(chosen, self.expected);
            assert!(outcomes.iter().all(|o| o.subgraph < sgs.len()));
            self.calls += 1;
            self.outcomes += outcomes.len() as u64;
            self.gains += outcomes.iter().map(|o| o.gain.max(0.0)).sum::<f64>();
        }
    }
    let problem = Problem::new(random_instance(60, 2));
    let mut watching = Watching::default();
    let result = engine(
        &problem,
        Box::new(Disjoint::new(nrr_core::select::DisjointParams { max: 2 }).unwrap()),
    )
    .with_scorer(&mut watching)
    .with_stop(Stop::Iterations(20))
    .run()
    .unwrap();
    assert_eq!(watching.calls, result.stats.iterations);
    assert_eq!(watching.outcomes, result.stats.subgraphs_recreated);
    // The improving recreations are applied (AlwaysAccept): the run gained at most their sum.
    assert!(result.cost < result.initial_cost);
    assert!(result.initial_cost - result.cost <= watching.gains + 1e-6);
}

#[test]
fn broken_strategies_are_reported_not_trusted() {
    struct Overlapping;
    impl Selector for Overlapping {
        fn name(&self) -> &str {
            "overlapping"
        }
        fn select(
            &mut self,
            _: &Problem,
            _: &WorkingSolution,
            _: &[SubGraph],
            _: &[f64],
            _: &mut SolverRng,
        ) -> Result<Selection, StrategyError> {
            Ok(Selection {
                chosen: vec![0, 0],
                keep: Keep::AllImproving,
            })
        }
    }
    struct DropsACustomer;
    impl Recreate for DropsACustomer {
        fn name(&self) -> &str {
            "drops"
        }
        fn recreate(
            &mut self,
            batch: &[SubProblem],
            _: Option<std::time::Instant>,
            _: &mut SolverRng,
        ) -> Result<Vec<Solution>, StrategyError> {
            Ok(batch
                .iter()
                .map(|s| {
                    let mut routes = s.current().routes().to_vec();
                    routes[0].pop();
                    Solution::new(routes.into_iter().filter(|r| !r.is_empty()).collect())
                })
                .collect())
        }
    }
    let problem = Problem::new(random_instance(30, 6));
    let err = engine(&problem, Box::new(Overlapping)).run().unwrap_err();
    assert!(
        matches!(
            err,
            EngineError::Contract {
                stage: "selector",
                ..
            }
        ),
        "{err}"
    );
    let err = engine(&problem, Box::new(Disjoint::default()))
        .with_recreate(Box::new(DropsACustomer))
        .run()
        .unwrap_err();
    assert!(
        matches!(
            err,
            EngineError::Infeasible {
                stage: "recreate",
                source: SolutionError::MissingCustomer { .. },
                ..
            }
        ),
        "{err}"
    );
    let err = Engine::new(&problem).run().unwrap_err();
    assert!(matches!(err, EngineError::Missing("init")), "{err}");
    // `check` reports the same before anything runs, naming the first missing strategy.
    assert!(
        engine(&problem, Box::new(Disjoint::default()))
            .check()
            .is_ok()
    );
    let err = Engine::new(&problem).check().unwrap_err();
    assert!(matches!(err, EngineError::Missing("init")), "{err}");
    let err = Engine::new(&problem)
        .with_init(Singletons)
        .with_subgraphs(Chunks(6))
        .check()
        .unwrap_err();
    assert!(matches!(err, EngineError::Missing("scorer")), "{err}");
    let err = engine(&problem, Box::new(Disjoint::default()))
        .with_stop(Stop::TargetCost(0.0))
        .run()
        .unwrap_err();
    assert!(matches!(err, EngineError::Unbounded));
}

#[test]
fn engines_run_on_other_threads() {
    // The strategy traits require `Send`: one engine per seed, each on a thread of its own.
    let problem = Problem::new(random_instance(40, 5));
    let costs: Vec<f64> = std::thread::scope(|scope| {
        let runs: Vec<_> = [1, 2]
            .map(|seed| {
                let engine = engine(&problem, Box::new(Disjoint::default()))
                    .with_stop(Stop::Iterations(10))
                    .with_seed(seed);
                scope.spawn(move || engine.run().unwrap().cost)
            })
            .into();
        runs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let alone = engine(&problem, Box::new(Disjoint::default()))
        .with_stop(Stop::Iterations(10))
        .with_seed(2)
        .run()
        .unwrap();
    assert_eq!(costs[1], alone.cost);
}

#[test]
fn sub_problems_carry_the_runs_time_budget() {
    use std::sync::Arc;
    use std::sync::atomic::AtomicBool;
    use std::time::Duration;
    let problem = Problem::new(random_instance(40, 3));
    let budgets = |stop: Stop| {
        let done = Arc::new(AtomicBool::new(false));
        let mut records = Records::new(SubProblem::time_budget);
        records.done = Some(Arc::clone(&done));
        engine(&problem, Box::new(Disjoint::default()))
            .with_recreate(&mut records)
            .with_stop(Stop::any([stop, Stop::Interrupt(done)]))
            .run()
            .unwrap();
        assert!(!records.seen.is_empty());
        records.seen
    };
    let hour = Duration::from_secs(3600);
    // A time limit alone: every sub-problem carries it (the limit, not the clock).
    assert!(budgets(Stop::Time(hour)).iter().all(|b| *b == Some(hour)));
    // An iteration limit, alone or with a time limit beside it: no time budget.
    assert!(budgets(Stop::Iterations(3)).iter().all(Option::is_none));
    let both = Stop::any([Stop::Iterations(3), Stop::Time(hour)]);
    assert!(budgets(both).iter().all(Option::is_none));
}

/// Builds, scores or selects like the strategies above, but fails on call `at` (from 0).
struct FailsAt {
    at: u64,
    calls: u64,
}

impl FailsAt {
    fn new(at: u64) -> Self {
        Self { at, calls: 0 }
    }

    fn call(&mut self) -> Result<(), StrategyError> {
        let call = self.calls;
        self.calls += 1;
        if call == self.at {
            return Err(format!("call {call} failed").into());
        }
        Ok(())
    }
}

impl SubGraphBuilder for FailsAt {
    fn name(&self) -> &str {
        "failing-builder"
    }
    fn build(
        &mut self,
        p: &Problem,
        s: &WorkingSolution,
        rng: &mut SolverRng,
    ) -> Result<Vec<SubGraph>, StrategyError> {
        self.call()?;
        Chunks(6).build(p, s, rng)
    }
}

impl Scorer for FailsAt {
    fn name(&self) -> &str {
        "failing-scorer"
    }
    fn score(
        &mut self,
        p: &Problem,
        s: &WorkingSolution,
        sgs: &[SubGraph],
        c: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        self.call()?;
        RandomScores.score(p, s, sgs, c, rng)
    }
}

impl Selector for FailsAt {
    fn name(&self) -> &str {
        "failing-selector"
    }
    fn select(
        &mut self,
        p: &Problem,
        s: &WorkingSolution,
        sgs: &[SubGraph],
        scores: &[f64],
        rng: &mut SolverRng,
    ) -> Result<Selection, StrategyError> {
        self.call()?;
        Disjoint::default().select(p, s, sgs, scores, rng)
    }
}

/// The stage and strategy of a failed run, and its error's message.
fn strategy_error(err: EngineError) -> (&'static str, String, String) {
    match err {
        EngineError::Strategy {
            stage,
            name,
            source,
        } => (stage, name, source.to_string()),
        other => panic!("expected EngineError::Strategy, got {other}"),
    }
}

#[test]
fn a_failing_builder_scorer_or_selector_ends_the_run_naming_its_stage() {
    let problem = Problem::new(random_instance(60, 7));
    let run = |engine: Engine| engine.with_stop(Stop::Iterations(10)).run().unwrap_err();

    let mut builder = FailsAt::new(3);
    let err = run(engine(&problem, Box::new(Disjoint::default())).with_subgraphs(&mut builder));
    assert_eq!(
        err.to_string(),
        "subgraphs strategy `failing-builder` failed: call 3 failed"
    );
    let expected = (
        "subgraphs",
        "failing-builder".to_string(),
        "call 3 failed".into(),
    );
    assert_eq!(strategy_error(err), expected);
    assert_eq!(builder.calls, 4, "the run stops at the first error");

    let mut scorer = FailsAt::new(2);
    let err = run(engine(&problem, Box::new(Disjoint::default())).with_scorer(&mut scorer));
    let expected = (
        "scorer",
        "failing-scorer".to_string(),
        "call 2 failed".into(),
    );
    assert_eq!(strategy_error(err), expected);
    assert_eq!(scorer.calls, 3);

    let err = run(engine(&problem, Box::new(FailsAt::new(0))));
    let expected = (
        "selector",
        "failing-selector".to_string(),
        "call 0 failed".into(),
    );
    assert_eq!(strategy_error(err), expected);

    // A fallback scorer keeps the run going and counts the call it answered.
    let mut fallback = FallbackScorer::new(FailsAt::new(2), RandomScores);
    let result = engine(&problem, Box::new(Disjoint::default()))
        .with_scorer(&mut fallback)
        .with_stop(Stop::Iterations(10))
        .run()
        .unwrap();
    assert_eq!(result.stats.iterations, 10);
    let stats = fallback.stats();
    assert_eq!((stats.calls, stats.fallbacks), (10, 1));
    assert_eq!(stats.first_error.as_deref(), Some("call 2 failed"));
}
