//! From a configuration to strategies, an engine and a run.

use crate::sections::*;
use crate::{ConfigError, SolverConfig};
use nrr_core::select;
use nrr_core::{
    Acceptance, Engine, InitialSolution, Observer, Problem, Recreate, Restart, RunResult, Scorer,
    Selector, Stop, SubGraphBuilder, construct,
};
use nrr_heuristics::{self as h, accept};
use std::path::PathBuf;
use std::time::Duration;

/// A function from a configured model name to the path prefix of its files.
type FindModel<'r> = dyn Fn(&str) -> Result<PathBuf, String> + 'r;

/// What building the learned parts needs beyond the configuration: where models are found and
/// (feature `neural`) the inference backend.
///
/// The default takes a configured model as a path prefix as it is (`models/pomo-n100` reads
/// `models/pomo-n100.json`) and runs models on the built-in backend. The `nrr` binary also
/// finds its shipped models by name, beside the executable.
pub struct Resources<'r> {
    find_model: Box<FindModel<'r>>,
    #[cfg(feature = "neural")]
    backend: nrr_neural::Backend,
}

impl Default for Resources<'_> {
    fn default() -> Self {
        Self {
            find_model: Box::new(|name| Ok(PathBuf::from(name))),
            #[cfg(feature = "neural")]
            backend: nrr_neural::Backend::default(),
        }
    }
}

impl<'r> Resources<'r> {
    /// Resolves configured model names with `find` (name → path prefix, or why not).
    #[must_use]
    pub fn with_model_finder(
        mut self,
        find: impl Fn(&str) -> Result<PathBuf, String> + 'r,
    ) -> Self {
        self.find_model = Box::new(find);
        self
    }

    /// Runs the models on `backend`.
    #[cfg(feature = "neural")]
    #[must_use]
    pub fn with_backend(mut self, backend: nrr_neural::Backend) -> Self {
        self.backend = backend;
        self
    }

    /// Finds the model `name` and loads it with `load` on the backend.
    #[cfg(feature = "neural")]
    fn load<T>(
        &self,
        what: &'static str,
        name: &str,
        load: impl Fn(&std::path::Path, &nrr_neural::Backend) -> nrr_neural::Result<T>,
    ) -> Result<T, ConfigError> {
        let fail = |message| ConfigError::Model {
            what,
            name: name.to_string(),
            message,
        };
        let path = (self.find_model)(name).map_err(fail)?;
        load(&path, &self.backend).map_err(|e| fail(format!("loading {}: {e}", path.display())))
    }
}

impl SolverConfig {
    /// The initial-solution strategy.
    pub fn initial(&self) -> Result<Box<dyn InitialSolution + 'static>, ConfigError> {
        self.validate()?;
        Ok(build_init(&self.init))
    }

    /// The engine of the loop, without stop rule, seed or observers; a
    /// [`ConfigError::NoSearch`] for a construction-only configuration (run it with
    /// [`Self::solve`] or [`nrr_core::construct`]). Every strategy is set, so the engine can be
    /// given to [`Engine::run`] as it is or with some strategies replaced.
    pub fn engine<'a>(
        &self,
        problem: &'a Problem,
        resources: &Resources,
    ) -> Result<Engine<'a>, ConfigError> {
        self.validate()?;
        let search = self.search.as_ref().ok_or(ConfigError::NoSearch)?;
        let restart = search.restart.as_ref().map(|r| Restart {
            after: r.after,
            from: match r.from {
                RestartFrom::Best => nrr_core::RestartFrom::Best,
                RestartFrom::Fresh => nrr_core::RestartFrom::Fresh,
            },
        });
        Ok(Engine::new(problem)
            .with_init(build_init(&self.init))
            .with_subgraphs(build_subgraphs(&search.subgraphs))
            .with_scorer(build_scorer(&search.scorer, resources)?)
            .with_selector(build_selector(&search.selector))
            .with_recreate(build_recreate(&search.recreate, resources)?)
            .with_acceptance(build_acceptance(&search.acceptance))
            .with_restart(restart)
            .with_tabu_tenure(search.tabu_tenure))
    }

    /// Runs the configuration on `problem` until `stop` (a construction-only one stops when it
    /// has its solution) and returns the validated best solution.
    pub fn solve<'a>(
        &self,
        problem: &'a Problem,
        resources: &Resources,
        stop: Stop,
        seed: u64,
        observers: Vec<Box<dyn Observer + 'a>>,
    ) -> Result<RunResult, ConfigError> {
        if self.is_construction() {
            return Ok(construct(self.initial()?, problem, seed, observers)?);
        }
        let mut engine = self.engine(problem, resources)?;
        for o in observers {
            engine = engine.add_observer(o);
        }
        Ok(engine.with_stop(stop).with_seed(seed).run()?)
    }
}

fn build_init(init: &InitConfig) -> Box<dyn InitialSolution + 'static> {
    let search =
        |ls: &LocalSearchParams| h::GranularSearch::default().with_neighbours(ls.neighbours);
    let one = |c: &Construction| -> Box<dyn InitialSolution + 'static> {
        match &init.local_search {
            Some(ls) => Box::new(h::Improved::new(construction(c)).with_search(search(ls))),
            None => construction(c),
        }
    };
    // Savings with several radial weights: the cheapest of them, each improved.
    let improved = |c: &Construction| -> Box<dyn InitialSolution + 'static> {
        match c {
            Construction::Savings(p) if p.mu.values().len() > 1 => {
                let each = p.mu.values().into_iter().map(|mu| {
                    one(&Construction::Savings(SavingsParams {
                        mu: RadialWeights::One(mu),
                        ..p.clone()
                    }))
                });
                Box::new(h::Cheapest::new(each.collect()))
            }
            _ => one(c),
        }
    };
    let built = match &init.alternative {
        Some(a) => Box::new(
            h::Alternative::new(improved(&init.construction), improved(&a.construction))
                .with_within(a.within),
        ),
        None => improved(&init.construction),
    };
    match &init.fewer_routes {
        Some(f) => Box::new(
            h::FewerRoutes::new(built)
                .with_search(search(
                    init.local_search
                        .as_ref()
                        .unwrap_or(&LocalSearchParams::default()),
                ))
                .with_steps_per_customer(f.steps_per_customer)
                .with_max_increase(f.max_increase),
        ),
        None => built,
    }
}

fn construction(c: &Construction) -> Box<dyn InitialSolution + 'static> {
    match c {
        Construction::Savings(p) => Box::new(savings(p)),
        Construction::Sweep(p) => Box::new(sweep(p)),
    }
}

fn savings(p: &SavingsParams) -> h::Savings {
    // Several weights are split into one savings each by `build_init`.
    let s = h::Savings::default()
        .with_lambda(p.lambda)
        .with_mu(p.mu.values().first().copied().unwrap_or(0.0));
    match p.neighbours {
        Some(k) => s.with_neighbours(k),
        None => s,
    }
}

fn sweep(p: &SweepParams) -> h::Sweep {
    h::Sweep::default()
        .with_direction(match p.direction {
            Direction::Forward => h::SweepDirection::Forward,
            Direction::Backward => h::SweepDirection::Backward,
            Direction::Both => h::SweepDirection::Both,
        })
        .with_two_opt(p.two_opt)
}

fn build_subgraphs(c: &SubGraphsConfig) -> Box<dyn SubGraphBuilder + 'static> {
    match c {
        SubGraphsConfig::Sweep(p) => Box::new(
            h::SweepSubGraphs::default()
                .with_target(p.target)
                .with_tolerance(p.tolerance)
                .with_disjoint(p.disjoint)
                .with_starts(p.starts)
                .with_min_tours(p.min_tours)
                .with_max_share(p.max_share)
                .with_max_customers(p.max_customers.unwrap_or(usize::MAX)),
        ),
        SubGraphsConfig::Adjacency(p) => Box::new(
            h::AdjacencySubGraphs::default()
                .with_target(p.target)
                .with_tolerance(p.tolerance)
                .with_min_tours(p.min_tours)
                .with_max_share(p.max_share)
                .with_max_customers(p.max_customers.unwrap_or(usize::MAX))
                .with_links(p.links),
        ),
        SubGraphsConfig::TourKnn(p) => Box::new(h::TourKnn::default().with_k(p.k)),
        SubGraphsConfig::AddNn(p) => Box::new(h::AddNn::default().with_target(p.target).with_rule(
            match p.rule {
                AddNnRule::Closest => h::AddNnRule::Closest,
                AddNnRule::ReferenceK => h::AddNnRule::ReferenceK,
            },
        )),
    }
}

fn potential(p: &PotentialParams) -> h::PotentialScorer {
    h::PotentialScorer::default()
        .with_geometry_weight(p.geometry_weight)
        .with_mix_weight(p.mix_weight)
        .with_staleness_weight(p.staleness_weight)
        .with_slack_weight(p.slack_weight)
        .with_noise(p.noise)
        .with_fresh_window(p.fresh_window)
        .with_half_life(p.half_life)
}

impl ScorerConfig {
    /// The scorer this section describes, its values checked as [`SolverConfig::validate`]
    /// checks them and its NSF model found and loaded through `resources`: what
    /// [`SolverConfig::engine`] installs, for callers that wrap it in a scorer of their own
    /// (e.g. `nrr sg-data`, which labels the SGs while this scorer drives the search).
    ///
    /// ```
    /// use nrr_config::{Resources, sections::ScorerConfig};
    /// let scorer = ScorerConfig::Random.build(&Resources::default())?;
    /// assert_eq!(scorer.name(), "random");
    /// # Ok::<(), nrr_config::ConfigError>(())
    /// ```
    pub fn build(&self, resources: &Resources) -> Result<Box<dyn Scorer + 'static>, ConfigError> {
        crate::validate::validate_scorer(self)?;
        build_scorer(self, resources)
    }
}

fn build_scorer(
    c: &ScorerConfig,
    resources: &Resources,
) -> Result<Box<dyn Scorer + 'static>, ConfigError> {
    Ok(match c {
        ScorerConfig::Random => Box::new(h::RandomScorer),
        ScorerConfig::Potential(p) => Box::new(potential(p)),
        #[cfg(feature = "neural")]
        ScorerConfig::Nsf(p) => {
            let model = resources.load("NSF model", &p.model, |path, backend| {
                nrr_neural::NsfModel::load(path, backend)
            })?;
            Box::new(nrr_neural::NsfScorer::new(model).with_exploration(p.exploration))
        }
        #[cfg(not(feature = "neural"))]
        ScorerConfig::Nsf(_) => {
            let _ = resources;
            return Err(ConfigError::NeuralDisabled { part: "NSF scorer" });
        }
    })
}

fn build_selector(c: &SelectorConfig) -> Box<dyn Selector + 'static> {
    match *c {
        SelectorConfig::Greedy => Box::new(select::Greedy),
        SelectorConfig::Sampling { temperature } => {
            Box::new(select::Sampling::default().with_temperature(temperature))
        }
        SelectorConfig::Multi { count, temperature } => Box::new(
            select::Multi::default()
                .with_count(count)
                .with_temperature(temperature),
        ),
        SelectorConfig::Disjoint { max } => Box::new(select::Disjoint::default().with_max(max)),
    }
}

impl RecreateConfig {
    /// The recreate step this section describes, its values checked as
    /// [`SolverConfig::validate`] checks them and its POMO model found and loaded through
    /// `resources`: what [`SolverConfig::engine`] installs, for callers that run it outside the
    /// loop (e.g. `nrr sg-data`, which recreates every candidate SG to label it).
    ///
    /// ```
    /// use nrr_config::{Resources, sections::RecreateConfig, sections::SisrParams};
    /// let recreate = RecreateConfig::Sisr(SisrParams::default()).build(&Resources::default())?;
    /// assert_eq!(recreate.name(), "sisr");
    /// # Ok::<(), nrr_config::ConfigError>(())
    /// ```
    pub fn build(&self, resources: &Resources) -> Result<Box<dyn Recreate + 'static>, ConfigError> {
        crate::validate::validate_recreate(self)?;
        build_recreate(self, resources)
    }
}

fn build_recreate(
    c: &RecreateConfig,
    resources: &Resources,
) -> Result<Box<dyn Recreate + 'static>, ConfigError> {
    Ok(match c {
        RecreateConfig::BestInsertion(p) => {
            Box::new(h::BestInsertion::default().with_order(match p.order {
                InsertionOrder::Random => h::InsertionOrder::Random,
                InsertionOrder::FarthestFirst => h::InsertionOrder::FarthestFirst,
            }))
        }
        RecreateConfig::Sisr(p) => Box::new(
            h::SisrRecreate::default()
                .with_iterations(match p.iterations {
                    Iterations::Fixed(n) => h::IterationBudget::Fixed(n),
                    Iterations::PerCustomer(x) => h::IterationBudget::PerCustomer(x),
                })
                .with_avg_removed(p.avg_removed)
                .with_max_string_len(p.max_string_len)
                .with_string_share(p.string_share)
                .with_split_rate(p.split_rate)
                .with_split_depth(p.split_depth)
                .with_blink_rate(p.blink_rate)
                .with_temperatures(p.start_temperature, p.end_temperature)
                .with_run_cooling(p.run_cooling)
                .with_warm_up(p.warm_up)
                .with_deepening(Duration::from_secs_f64(p.deepen_after), p.deepen_power)
                .with_savings_start(p.savings_start)
                .with_local_search(p.local_search)
                .with_neighbours(p.neighbours),
        ),
        #[cfg(feature = "neural")]
        RecreateConfig::Pomo(p) => {
            let model = resources.load("POMO model", &p.model, |path, backend| {
                nrr_neural::PomoModel::load(path, backend)
            })?;
            let mut r = nrr_neural::PomoRecreate::new(model)
                .with_augmentation(p.augment)
                .with_polish(p.polish)
                .with_batch_rollouts(p.batch_rollouts);
            if let Some(k) = p.starts {
                r = r.with_starts(k);
            }
            if let Some(n) = p.samples {
                r = r.sampling(n);
            }
            Box::new(r)
        }
        #[cfg(not(feature = "neural"))]
        RecreateConfig::Pomo(_) => {
            let _ = resources;
            return Err(ConfigError::NeuralDisabled {
                part: "POMO recreate",
            });
        }
    })
}

fn build_acceptance(c: &AcceptanceConfig) -> Box<dyn Acceptance + 'static> {
    match *c {
        AcceptanceConfig::SimulatedAnnealing { initial, final_ } => Box::new(
            accept::SimulatedAnnealing::default()
                .with_initial(initial)
                .with_final(final_),
        ),
        AcceptanceConfig::HillClimbing => Box::new(accept::HillClimbing),
        AcceptanceConfig::Threshold { initial } => {
            Box::new(accept::ThresholdAccepting::default().with_initial(initial))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The configured defaults are the strategies' own defaults (so a section that names only
    /// its kind means what the strategy's documentation says).
    #[test]
    fn section_defaults_are_the_strategy_defaults() {
        let same = |a: &dyn std::fmt::Debug, b: &dyn std::fmt::Debug| {
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        };
        same(&savings(&SavingsParams::default()), &h::Savings::default());
        same(&sweep(&SweepParams::default()), &h::Sweep::default());
        same(
            &h::GranularSearch::default().with_neighbours(LocalSearchParams::default().neighbours),
            &h::GranularSearch::default(),
        );
        same(
            &potential(&PotentialParams::default()),
            &h::PotentialScorer::default(),
        );
        let sg = SweepSubGraphsParams::default();
        let built = h::SweepSubGraphs::default()
            .with_target(sg.target)
            .with_tolerance(sg.tolerance)
            .with_disjoint(sg.disjoint)
            .with_starts(sg.starts)
            .with_min_tours(sg.min_tours)
            .with_max_share(sg.max_share);
        same(&built, &h::SweepSubGraphs::default());
        same(
            &h::TourKnn::default().with_k(TourKnnParams::default().k),
            &h::TourKnn::default(),
        );
        let sisr = SisrParams::default();
        let Iterations::PerCustomer(per) = sisr.iterations else {
            panic!()
        };
        let built = h::SisrRecreate::default()
            .with_iterations(h::IterationBudget::PerCustomer(per))
            .with_avg_removed(sisr.avg_removed)
            .with_max_string_len(sisr.max_string_len)
            .with_string_share(sisr.string_share)
            .with_split_rate(sisr.split_rate)
            .with_split_depth(sisr.split_depth)
            .with_blink_rate(sisr.blink_rate)
            .with_temperatures(sisr.start_temperature, sisr.end_temperature)
            .with_run_cooling(sisr.run_cooling)
            .with_warm_up(sisr.warm_up)
            .with_deepening(
                Duration::from_secs_f64(sisr.deepen_after),
                sisr.deepen_power,
            )
            .with_savings_start(sisr.savings_start)
            .with_local_search(sisr.local_search)
            .with_neighbours(sisr.neighbours);
        same(&built, &h::SisrRecreate::default());
        same(
            &build_acceptance(&AcceptanceConfig::default()).name(),
            &accept::SimulatedAnnealing::default().name(),
        );
        let AcceptanceConfig::SimulatedAnnealing { initial, final_ } = AcceptanceConfig::default()
        else {
            panic!()
        };
        same(
            &accept::SimulatedAnnealing::default()
                .with_initial(initial)
                .with_final(final_),
            &accept::SimulatedAnnealing::default(),
        );
    }
}
