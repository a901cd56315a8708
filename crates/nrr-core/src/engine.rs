//! The generic ruin-recreate engine (Algorithm 2 of the NRR paper) over the strategy traits.

use crate::observer::{Event, Observer, Trajectory};
use crate::params::{Check, ParamError, Params};
use crate::solution::{Solution, SolutionError, route_cost};
use crate::state::{Problem, WorkingSolution};
use crate::stop::{Halt, Stop};
use crate::strategy::{
    AcceptContext, Acceptance, InitialSolution, Keep, Recreate, ScoreContext, Scorer, Selector,
    SgOutcome, SolverRng, StrategyError, SubGraphBuilder,
};
use crate::subgraph::{SubGraph, SubProblem};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::time::{Duration, Instant};

/// Where the search continues after too many iterations without a new best.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RestartFrom {
    /// From the best solution found so far.
    Best,
    /// From a fresh solution of the initial-solution strategy.
    Fresh,
}

/// Restart rule: after `after` iterations without a new best, continue from `from`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Restart {
    /// Iterations without a new best that trigger a restart, at least 1.
    pub after: u64,
    /// Where to continue.
    pub from: RestartFrom,
}

impl Default for Restart {
    /// The paper's rule: from the best solution after 25 iterations without a new best.
    fn default() -> Self {
        Self {
            after: 25,
            from: RestartFrom::Best,
        }
    }
}

impl Params for Restart {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.at_least("after", self.after, 1)
    }
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EngineError {
    /// A required strategy was not set.
    #[error("the engine has no {0} strategy (set it with Engine::with_{0})")]
    Missing(&'static str),
    /// The stop rule can never end the run.
    #[error("the stop rule has no time, iteration or interrupt limit, so the run would never end")]
    Unbounded,
    /// A strategy returned an error.
    #[error("{stage} strategy `{name}` failed: {source}")]
    Strategy {
        /// The loop stage.
        stage: &'static str,
        /// The strategy's name.
        name: String,
        /// Its error.
        #[source]
        source: StrategyError,
    },
    /// A strategy returned an infeasible solution.
    #[error("{stage} strategy `{name}` returned an infeasible solution: {source}")]
    Infeasible {
        /// The loop stage.
        stage: &'static str,
        /// The strategy's name.
        name: String,
        /// What is wrong with it.
        #[source]
        source: SolutionError,
    },
    /// A strategy broke the trait's contract (wrong number of results, bad indices...).
    #[error("{stage} strategy `{name}` broke its contract: {message}")]
    Contract {
        /// The loop stage.
        stage: &'static str,
        /// The strategy's name.
        name: String,
        /// What went wrong.
        message: String,
    },
}

/// Counters and per-stage times of a run.
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct RunStats {
    /// Iterations done.
    pub iterations: u64,
    /// Candidates accepted.
    pub accepted: u64,
    /// New best solutions found after the initial one.
    pub improvements: u64,
    /// Restarts done.
    pub restarts: u64,
    /// SGs ruined and recreated in total.
    pub subgraphs_recreated: u64,
    /// Time building the initial solution (and fresh restarts).
    pub time_init: Duration,
    /// Time constructing SGs.
    pub time_construct: Duration,
    /// Time scoring SGs.
    pub time_score: Duration,
    /// Time selecting SGs.
    pub time_select: Duration,
    /// Time ruining and recreating SGs.
    pub time_recreate: Duration,
    /// Time inserting and deciding acceptance.
    pub time_accept: Duration,
}

/// The outcome of a run.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct RunResult {
    /// The best solution found, validated.
    pub solution: Solution,
    /// Its cost, recomputed from the instance.
    pub cost: f64,
    /// Cost of the initial solution.
    pub initial_cost: f64,
    /// Best cost over time.
    pub trajectory: Trajectory,
    /// Counters and stage times.
    pub stats: RunStats,
    /// Wall time of the whole run.
    pub elapsed: Duration,
}

/// The ruin-recreate loop, assembled from one strategy per decision.
///
/// ```no_run
/// # use nrr_core::*;
/// # fn strategies() -> (Box<dyn InitialSolution>, Box<dyn SubGraphBuilder>, Box<dyn Scorer>,
/// #     Box<dyn Selector>, Box<dyn Recreate>, Box<dyn Acceptance>) { unimplemented!() }
/// # let problem: Problem = unimplemented!();
/// let (init, sgs, scorer, selector, recreate, accept) = strategies();
/// let result = Engine::new(&problem)
///     .with_init(init)
///     .with_subgraphs(sgs)
///     .with_scorer(scorer)
///     .with_selector(selector)
///     .with_recreate(recreate)
///     .with_acceptance(accept)
///     .with_stop(Stop::Iterations(100))
///     .with_seed(1)
///     .run()?;
/// println!("{} after {} iterations", result.cost, result.stats.iterations);
/// # Ok::<(), EngineError>(())
/// ```
/// (`crates/nrr/examples/custom_selector.rs` and `custom_recreate.rs` in the repository are
/// complete, runnable programs.)
#[must_use = "an engine does nothing until `run` is called"]
pub struct Engine<'a> {
    problem: &'a Problem,
    init: Option<Box<dyn InitialSolution + 'a>>,
    subgraphs: Option<Box<dyn SubGraphBuilder + 'a>>,
    scorer: Option<Box<dyn Scorer + 'a>>,
    selector: Option<Box<dyn Selector + 'a>>,
    recreate: Option<Box<dyn Recreate + 'a>>,
    acceptance: Option<Box<dyn Acceptance + 'a>>,
    observers: Vec<Box<dyn Observer + 'a>>,
    initial_solution: Option<Solution>,
    stop: Stop,
    seed: u64,
    restart: Option<Restart>,
    tabu_tenure: u64,
}

impl<'a> Engine<'a> {
    /// Tabu tenure of a rejected SG, in iterations (reference code: 10).
    pub const DEFAULT_TABU_TENURE: u64 = 10;

    /// A new engine for `problem`; set the strategies with the `with_*` methods.
    ///
    /// Defaults: stop after 1,000 iterations, seed 0, no restarts, tabu tenure 10.
    pub fn new(problem: &'a Problem) -> Self {
        Self {
            problem,
            init: None,
            subgraphs: None,
            scorer: None,
            selector: None,
            recreate: None,
            acceptance: None,
            observers: Vec::new(),
            initial_solution: None,
            stop: Stop::Iterations(1000),
            seed: 0,
            restart: None,
            tabu_tenure: Self::DEFAULT_TABU_TENURE,
        }
    }

    /// Sets the initial-solution strategy.
    pub fn with_init(mut self, init: impl InitialSolution + 'a) -> Self {
        self.init = Some(Box::new(init));
        self
    }

    /// Starts from this solution instead of calling the initial-solution strategy (which is
    /// then only needed for [`RestartFrom::Fresh`]).
    pub fn with_initial_solution(mut self, solution: Solution) -> Self {
        self.initial_solution = Some(solution);
        self
    }

    /// Sets the SG construction strategy.
    pub fn with_subgraphs(mut self, builder: impl SubGraphBuilder + 'a) -> Self {
        self.subgraphs = Some(Box::new(builder));
        self
    }

    /// Sets the SG scoring strategy.
    pub fn with_scorer(mut self, scorer: impl Scorer + 'a) -> Self {
        self.scorer = Some(Box::new(scorer));
        self
    }

    /// Sets the SG selection strategy.
    pub fn with_selector(mut self, selector: impl Selector + 'a) -> Self {
        self.selector = Some(Box::new(selector));
        self
    }

    /// Sets the recreate strategy.
    pub fn with_recreate(mut self, recreate: impl Recreate + 'a) -> Self {
        self.recreate = Some(Box::new(recreate));
        self
    }

    /// Sets the acceptance rule.
    pub fn with_acceptance(mut self, acceptance: impl Acceptance + 'a) -> Self {
        self.acceptance = Some(Box::new(acceptance));
        self
    }

    /// Sets the stop rule.
    pub fn with_stop(mut self, stop: Stop) -> Self {
        self.stop = stop;
        self
    }

    /// Sets the seed of the run's random number generator.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets (or removes) the restart rule.
    pub fn with_restart(mut self, restart: Option<Restart>) -> Self {
        self.restart = restart;
        self
    }

    /// Sets how many iterations a rejected SG stays tabu (0 disables the tabu list).
    pub fn with_tabu_tenure(mut self, iterations: u64) -> Self {
        self.tabu_tenure = iterations;
        self
    }

    /// Adds an observer of the run's events.
    pub fn add_observer(mut self, observer: impl Observer + 'a) -> Self {
        self.observers.push(Box::new(observer));
        self
    }

    /// Checks that the engine can run: every required strategy is set and the stop rule is
    /// bounded. [`Engine::run`] does the same before any work; call this to fail early where
    /// the engine is assembled far from where it runs (e.g. before loading data).
    pub fn check(&self) -> Result<(), EngineError> {
        if !self.stop.is_bounded() {
            return Err(EngineError::Unbounded);
        }
        let needs_init = self.initial_solution.is_none()
            || matches!(
                self.restart,
                Some(Restart {
                    from: RestartFrom::Fresh,
                    ..
                })
            );
        let missing = [
            ("init", needs_init && self.init.is_none()),
            ("subgraphs", self.subgraphs.is_none()),
            ("scorer", self.scorer.is_none()),
            ("selector", self.selector.is_none()),
            ("recreate", self.recreate.is_none()),
            ("acceptance", self.acceptance.is_none()),
        ];
        match missing.into_iter().find(|(_, absent)| *absent) {
            Some((stage, _)) => Err(EngineError::Missing(stage)),
            None => Ok(()),
        }
    }

    /// Runs the loop until the stop rule is met and returns the best solution found.
    pub fn run(self) -> Result<RunResult, EngineError> {
        Run::new(self)?.execute()
    }
}

/// The mutable state of one run.
struct Run<'a> {
    problem: &'a Problem,
    init: Option<Box<dyn InitialSolution + 'a>>,
    subgraphs: Box<dyn SubGraphBuilder + 'a>,
    scorer: Box<dyn Scorer + 'a>,
    selector: Box<dyn Selector + 'a>,
    recreate: Box<dyn Recreate + 'a>,
    acceptance: Box<dyn Acceptance + 'a>,
    observers: Vec<Box<dyn Observer + 'a>>,
    initial_solution: Option<Solution>,
    stop: Stop,
    restart: Option<Restart>,
    tabu_tenure: u64,
    rng: SolverRng,
    start: Instant,
    trajectory: Trajectory,
    stats: RunStats,
    tabu: HashMap<u64, u64>,
    /// Best solution, materialised lazily: while `best_is_current`, it is the current state.
    best: Solution,
    best_cost: f64,
    best_is_current: bool,
}

/// One recreated SG, ready to insert.
struct Recreated {
    subgraph: usize,
    routes: Vec<Vec<crate::NodeId>>,
    gain: f64,
}

/// The error of the `stage` strategy `name`, as the run reports it.
fn failed(stage: &'static str, name: &str, source: StrategyError) -> EngineError {
    EngineError::Strategy {
        stage,
        name: name.to_string(),
        source,
    }
}

fn improves(new: f64, old: f64) -> bool {
    new < old - 1e-9 * old.abs().max(1.0)
}

impl<'a> Run<'a> {
    fn new(engine: Engine<'a>) -> Result<Self, EngineError> {
        engine.check()?;
        let checked = "checked by Engine::check";
        Ok(Self {
            problem: engine.problem,
            init: engine.init,
            subgraphs: engine.subgraphs.expect(checked),
            scorer: engine.scorer.expect(checked),
            selector: engine.selector.expect(checked),
            recreate: engine.recreate.expect(checked),
            acceptance: engine.acceptance.expect(checked),
            observers: engine.observers,
            initial_solution: engine.initial_solution,
            stop: engine.stop,
            restart: engine.restart,
            tabu_tenure: engine.tabu_tenure,
            rng: SolverRng::seed_from_u64(engine.seed),
            start: Instant::now(),
            trajectory: Trajectory::default(),
            stats: RunStats::default(),
            tabu: HashMap::new(),
            best: Solution::default(),
            best_cost: f64::INFINITY,
            best_is_current: false,
        })
    }

    fn emit(&mut self, event: Event) {
        self.trajectory.observe(&event);
        for o in &mut self.observers {
            o.observe(&event);
        }
    }

    fn fresh_solution(&mut self) -> Result<WorkingSolution, EngineError> {
        let t = Instant::now();
        let solution = match self.initial_solution.take() {
            Some(s) => s,
            None => {
                let init = self.init.as_mut().ok_or(EngineError::Missing("init"))?;
                let halt = Halt::new(&self.stop, self.start);
                init.initial(self.problem, &halt, &mut self.rng)
                    .map_err(|source| failed("init", init.name(), source))?
            }
        };
        solution
            .validate(self.problem.instance())
            .map_err(|source| EngineError::Infeasible {
                stage: "init",
                name: self.init.as_ref().map_or("given", |i| i.name()).to_string(),
                source,
            })?;
        self.stats.time_init += t.elapsed();
        Ok(WorkingSolution::from_solution(
            self.problem.instance(),
            &solution,
        ))
    }

    fn execute(mut self) -> Result<RunResult, EngineError> {
        let deadline = self.stop.time_limit().map(|d| self.start + d);
        let mut state = self.fresh_solution()?;
        let initial_cost = state.cost();
        self.best_cost = state.cost();
        self.best_is_current = true;
        self.emit(Event::Started {
            elapsed: self.start.elapsed(),
            cost: initial_cost,
        });
        let mut since_best = 0u64;
        loop {
            let elapsed = self.start.elapsed();
            let iteration = self.stats.iterations;
            if self.stop.is_met(elapsed, iteration, self.best_cost) {
                break;
            }
            let progress = self.stop.progress(elapsed, iteration);
            let Some(accepted) = self.iterate(&mut state, progress, deadline)? else {
                break; // nothing left to ruin (e.g. a single tour)
            };
            self.stats.iterations += 1;
            self.stats.accepted += u64::from(accepted);
            let iteration = self.stats.iterations;
            if improves(state.cost(), self.best_cost) {
                self.best_cost = state.cost();
                self.best_is_current = true;
                self.stats.improvements += 1;
                since_best = 0;
                self.emit(Event::NewBest {
                    iteration,
                    elapsed: self.start.elapsed(),
                    cost: self.best_cost,
                });
            } else {
                since_best += 1;
            }
            self.emit(Event::Iteration {
                iteration,
                elapsed: self.start.elapsed(),
                current: state.cost(),
                best: self.best_cost,
                accepted,
                progress,
            });
            if let Some(rule) = self.restart
                && since_best >= rule.after
            {
                since_best = 0;
                self.restart_search(&mut state, rule.from)?;
            }
        }
        if self.best_is_current {
            self.best = state.to_solution();
        }
        let instance = self.problem.instance();
        self.best
            .validate(instance)
            .map_err(|source| EngineError::Infeasible {
                stage: "engine",
                name: "best solution".into(),
                source,
            })?;
        Ok(RunResult {
            cost: self.best.cost(instance),
            solution: self.best,
            initial_cost,
            trajectory: self.trajectory,
            stats: self.stats,
            elapsed: self.start.elapsed(),
        })
    }

    fn restart_search(
        &mut self,
        state: &mut WorkingSolution,
        from: RestartFrom,
    ) -> Result<(), EngineError> {
        match from {
            RestartFrom::Best if self.best_is_current => {}
            RestartFrom::Best => {
                *state = WorkingSolution::from_solution(self.problem.instance(), &self.best);
                self.best_is_current = true;
            }
            RestartFrom::Fresh => {
                self.snapshot_best(state);
                *state = self.fresh_solution()?;
                if improves(state.cost(), self.best_cost) {
                    self.best_cost = state.cost();
                    self.best_is_current = true;
                    self.stats.improvements += 1;
                    self.emit(Event::NewBest {
                        iteration: self.stats.iterations,
                        elapsed: self.start.elapsed(),
                        cost: self.best_cost,
                    });
                }
            }
        }
        self.stats.restarts += 1;
        self.acceptance.restarted();
        self.tabu.clear();
        let (iteration, cost) = (self.stats.iterations, state.cost());
        self.emit(Event::Restart { iteration, cost });
        Ok(())
    }

    /// Copies the current state out as the best solution before it is changed.
    fn snapshot_best(&mut self, state: &WorkingSolution) {
        if self.best_is_current {
            self.best = state.to_solution();
            self.best_is_current = false;
        }
    }

    fn contract(&self, stage: &'static str, name: &str, message: String) -> EngineError {
        EngineError::Contract {
            stage,
            name: name.to_string(),
            message,
        }
    }

    /// One iteration; `None` when there is no SG to work on.
    fn iterate(
        &mut self,
        state: &mut WorkingSolution,
        progress: f64,
        deadline: Option<Instant>,
    ) -> Result<Option<bool>, EngineError> {
        let problem = self.problem;
        let iteration = self.stats.iterations;

        let t = Instant::now();
        let mut subgraphs = self
            .subgraphs
            .build(problem, state, &mut self.rng)
            .map_err(|source| failed("subgraphs", self.subgraphs.name(), source))?;
        if self.tabu_tenure > 0 {
            self.tabu.retain(|_, until| *until > iteration);
            let open: Vec<SubGraph> = subgraphs
                .iter()
                .filter(|g| !self.tabu.contains_key(&g.key()))
                .cloned()
                .collect();
            if !open.is_empty() {
                subgraphs = open;
            }
        }
        self.stats.time_construct += t.elapsed();
        if subgraphs.is_empty() {
            return Ok(None);
        }

        let t = Instant::now();
        let context = ScoreContext {
            iteration,
            progress,
        };
        let scores = self
            .scorer
            .score(problem, state, &subgraphs, context, &mut self.rng)
            .map_err(|source| failed("scorer", self.scorer.name(), source))?;
        if scores.len() != subgraphs.len() {
            let msg = format!("{} scores for {} SGs", scores.len(), subgraphs.len());
            return Err(self.contract("scorer", self.scorer.name(), msg));
        }
        self.stats.time_score += t.elapsed();

        let t = Instant::now();
        let selection = self
            .selector
            .select(problem, state, &subgraphs, &scores, &mut self.rng)
            .map_err(|source| failed("selector", self.selector.name(), source))?;
        self.check_selection(&subgraphs, &selection)?;
        self.stats.time_select += t.elapsed();

        let t = Instant::now();
        let time_budget = self.stop.time_budget();
        let batch: Vec<SubProblem> = selection
            .chosen
            .iter()
            .map(|&i| {
                SubProblem::new(problem, state, &subgraphs[i])
                    .with_progress(progress)
                    .with_time_budget(time_budget)
            })
            .collect();
        let solutions = self
            .recreate
            .recreate(&batch, deadline, &mut self.rng)
            .map_err(|source| failed("recreate", self.recreate.name(), source))?;
        if solutions.len() != batch.len() {
            let msg = format!(
                "{} solutions for {} sub-problems",
                solutions.len(),
                batch.len()
            );
            return Err(self.contract("recreate", self.recreate.name(), msg));
        }
        let mut recreated = Vec::with_capacity(batch.len());
        for ((sub, sol), &sg) in batch.iter().zip(&solutions).zip(&selection.chosen) {
            let routes = sub.lift(sol).map_err(|source| EngineError::Infeasible {
                stage: "recreate",
                name: self.recreate.name().to_string(),
                source,
            })?;
            let cost: f64 = routes
                .iter()
                .map(|r| route_cost(problem.instance(), r))
                .sum();
            recreated.push(Recreated {
                subgraph: sg,
                routes,
                gain: sub.current_cost() - cost,
            });
        }
        let outcomes: Vec<SgOutcome> = recreated
            .iter()
            .map(|r| SgOutcome {
                subgraph: r.subgraph,
                gain: r.gain,
            })
            .collect();
        self.scorer.observe(problem, state, &subgraphs, &outcomes);
        self.stats.subgraphs_recreated += recreated.len() as u64;
        self.stats.time_recreate += t.elapsed();

        let t = Instant::now();
        for r in &recreated {
            if !improves(state.cost() - r.gain, state.cost()) && self.tabu_tenure > 0 {
                self.tabu
                    .insert(subgraphs[r.subgraph].key(), iteration + self.tabu_tenure);
            }
        }
        let applied = choose_insertions(recreated, selection.keep, state.cost());
        let candidate = state.cost() - applied.iter().map(|r| r.gain).sum::<f64>();
        let context = AcceptContext {
            candidate,
            current: state.cost(),
            best: self.best_cost,
            progress,
            num_customers: problem.instance().num_customers(),
        };
        let accepted = self.acceptance.accept(context, &mut self.rng);
        if accepted && !applied.is_empty() {
            if !improves(candidate, self.best_cost) {
                self.snapshot_best(state);
            }
            let mut remove = Vec::new();
            let mut add = Vec::new();
            for r in applied {
                remove.extend_from_slice(subgraphs[r.subgraph].tours());
                add.extend(r.routes);
            }
            state.replace(problem.instance(), &remove, add);
        }
        self.stats.time_accept += t.elapsed();
        Ok(Some(accepted))
    }

    fn check_selection(
        &self,
        subgraphs: &[SubGraph],
        selection: &crate::Selection,
    ) -> Result<(), EngineError> {
        let name = self.selector.name();
        if selection.chosen.is_empty() {
            return Err(self.contract("selector", name, "chose no SG".into()));
        }
        if let Some(&i) = selection.chosen.iter().find(|&&i| i >= subgraphs.len()) {
            let msg = format!("chose SG {i} of {}", subgraphs.len());
            return Err(self.contract("selector", name, msg));
        }
        if selection.keep == Keep::AllImproving {
            for (a, &i) in selection.chosen.iter().enumerate() {
                for &j in &selection.chosen[a + 1..] {
                    if i == j || subgraphs[i].overlaps(&subgraphs[j]) {
                        let msg = format!(
                            "SGs {i} and {j} overlap but Keep::AllImproving needs disjoint SGs"
                        );
                        return Err(self.contract("selector", name, msg));
                    }
                }
            }
        }
        Ok(())
    }
}

/// The recreated SGs that form the candidate solution.
fn choose_insertions(mut recreated: Vec<Recreated>, keep: Keep, current: f64) -> Vec<Recreated> {
    let best_first = |a: &Recreated, b: &Recreated| b.gain.total_cmp(&a.gain);
    match keep {
        Keep::Best => {
            recreated.sort_by(best_first);
            recreated.truncate(1);
            recreated
        }
        Keep::AllImproving => {
            let (improving, mut rest): (Vec<_>, Vec<_>) = recreated
                .into_iter()
                .partition(|r| improves(current - r.gain, current));
            if improving.is_empty() {
                rest.sort_by(best_first);
                rest.truncate(1);
                rest
            } else {
                improving
            }
        }
    }
}
