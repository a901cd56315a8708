//! From a configuration to strategies, an engine and a run.

use crate::sections::*;
use crate::{ConfigError, SolverConfig};
use nrr_core::select;
use nrr_core::{
    Acceptance, Engine, InitialSolution, Observer, Problem, Recreate, RunResult, Scorer, Selector,
    Stop, SubGraphBuilder, construct,
};
use nrr_heuristics::{self as h, accept};
use std::path::PathBuf;

/// A function from a configured model name to the path prefix of its files.
type FindModel<'r> = dyn Fn(&str) -> Result<PathBuf, String> + 'r;

/// What building the learned parts needs beyond the configuration: where models are found and
/// (feature `neural`) the inference backend.
///
/// The default takes a configured model as a path prefix as it is (`models/pomo-n100` reads
/// `models/pomo-n100.json`) and runs models on the built-in backend. The `nrr` binary also
/// finds its shipped models by name, beside the executable. The shipped delegate model
/// (`delegate-sisr`, the default preset's) is compiled in: where no file of that name is found,
/// the built-in copy is used.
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
        self.load_found(what, name, (self.find_model)(name), load)
    }

    /// Loads the model `name` with `load` on the backend from what the finder answered.
    #[cfg(feature = "neural")]
    fn load_found<T>(
        &self,
        what: &'static str,
        name: &str,
        found: Result<PathBuf, String>,
        load: impl Fn(&std::path::Path, &nrr_neural::Backend) -> nrr_neural::Result<T>,
    ) -> Result<T, ConfigError> {
        let fail = |message| ConfigError::Model {
            what,
            name: name.to_string(),
            message,
        };
        let path = found.map_err(fail)?;
        load(&path, &self.backend).map_err(|e| fail(format!("loading {}: {e}", path.display())))
    }

    /// The delegate model `name`: as [`Self::load`] finds and loads it, except that the shipped
    /// model's name, where the finder finds no file of it, is the copy compiled into
    /// `nrr-neural`.
    #[cfg(feature = "neural")]
    fn load_delegate(&self, name: &str) -> Result<nrr_neural::DelegateModel, ConfigError> {
        const WHAT: &str = "delegate model";
        let found = (self.find_model)(name);
        let has_file = found
            .as_ref()
            .is_ok_and(|p| nrr_neural::metadata_path(p).is_file());
        if name == nrr_neural::delegate::BUILT_IN_DELEGATE && !has_file {
            return nrr_neural::DelegateModel::built_in(&self.backend).map_err(|e| {
                ConfigError::Model {
                    what: WHAT,
                    name: name.to_string(),
                    message: format!("loading the built-in copy: {e}"),
                }
            });
        }
        self.load_found(WHAT, name, found, |path, backend| {
            nrr_neural::DelegateModel::load(path, backend)
        })
    }
}

impl SolverConfig {
    /// The initial-solution strategy.
    pub fn initial(&self) -> Result<Box<dyn InitialSolution + 'static>, ConfigError> {
        self.validate()?;
        build_init(&self.init)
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
        Ok(Engine::new(problem)
            .with_init(build_init(&self.init)?)
            .with_subgraphs(build_subgraphs(&search.subgraphs)?)
            .with_scorer(build_scorer(&search.scorer, resources)?)
            .with_selector(build_selector(&search.selector)?)
            .with_recreate(build_recreate(&search.recreate, resources)?)
            .with_acceptance(build_acceptance(&search.acceptance)?)
            .with_restart(search.restart)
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

fn build_init(init: &InitConfig) -> Result<Box<dyn InitialSolution + 'static>, ConfigError> {
    let search = |ls: &GranularParams| h::GranularSearch::new(*ls);
    let one = |c: &Construction| -> Result<Box<dyn InitialSolution + 'static>, ConfigError> {
        Ok(match &init.local_search {
            Some(ls) => Box::new(h::Improved::new(construction(c)?).with_search(search(ls)?)),
            None => construction(c)?,
        })
    };
    // Savings with several radial weights is one start per weight, each improved; their
    // candidate pairs are gathered once.
    let starts =
        |c: &Construction| -> Result<Vec<Box<dyn InitialSolution + 'static>>, ConfigError> {
            match (c, &init.local_search) {
                (Construction::Savings(p), Some(ls)) if p.mu.values().len() > 1 => {
                    Ok(vec![Box::new(h::SavingsStarts::new(
                        h::Savings::new(p.clone())?,
                        search(ls)?,
                    ))])
                }
                _ => Ok(vec![one(c)?]),
            }
        };
    // Several starts: the cheapest of them, each improved (those after the first up to
    // `up_to` customers).
    let improved = |cs: &[&Construction],
                    up_to: Option<usize>|
     -> Result<Box<dyn InitialSolution + 'static>, ConfigError> {
        let mut all = Vec::new();
        for c in cs {
            all.extend(starts(c)?);
        }
        Ok(match all.len() {
            1 => all.pop().expect("one start"),
            _ => Box::new(h::Cheapest::new(all).with_others_up_to(up_to)),
        })
    };
    let mut main = vec![&init.construction];
    main.extend(&init.extra_starts);
    let main = improved(&main, init.extra_starts_max_customers)?;
    let built: Box<dyn InitialSolution + 'static> = match &init.alternative {
        Some(a) => Box::new(h::Alternative::new(
            main,
            improved(&[&a.construction], None)?,
            a.params,
        )?),
        None => main,
    };
    Ok(match &init.fewer_routes {
        Some(f) => Box::new(
            h::FewerRoutes::new(built, *f)?
                .with_search(search(&init.local_search.unwrap_or_default())?),
        ),
        None => built,
    })
}

fn construction(c: &Construction) -> Result<Box<dyn InitialSolution + 'static>, ConfigError> {
    Ok(match c {
        Construction::Savings(p) => Box::new(h::Savings::new(p.clone())?),
        Construction::Sweep(p) => Box::new(h::Sweep::new(*p)),
    })
}

fn build_subgraphs(c: &SubGraphsConfig) -> Result<Box<dyn SubGraphBuilder + 'static>, ConfigError> {
    Ok(match c {
        SubGraphsConfig::Sweep(p) => Box::new(h::SweepSubGraphs::new(p.clone())?),
        SubGraphsConfig::Adjacency(p) => Box::new(h::AdjacencySubGraphs::new(p.clone())?),
        SubGraphsConfig::TourKnn(p) => Box::new(h::TourKnn::new(*p)),
        SubGraphsConfig::AddNn(p) => Box::new(h::AddNn::new(*p)?),
    })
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
        ScorerConfig::Potential(p) => Box::new(h::PotentialScorer::new(p.clone())?),
        ScorerConfig::Recency => Box::new(h::RecencyScorer::default()),
        ScorerConfig::Fallback { primary, fallback } => Box::new(nrr_core::FallbackScorer::new(
            build_scorer(primary, resources)?,
            build_scorer(fallback, resources)?,
        )),
        ScorerConfig::ByCount {
            min_candidates,
            max_candidates,
            max_recreations,
            few,
            many,
        } => Box::new(
            nrr_core::ByCountScorer::new(
                *min_candidates..=*max_candidates,
                build_scorer(few, resources)?,
                build_scorer(many, resources)?,
            )
            .with_max_recreations(*max_recreations),
        ),
        #[cfg(feature = "neural")]
        ScorerConfig::Nsf(p) => {
            let model = resources.load("NSF model", &p.model, |path, backend| {
                nrr_neural::NsfModel::load(path, backend)
            })?;
            Box::new(nrr_neural::NsfScorer::new(model, p.clone())?)
        }
        #[cfg(not(feature = "neural"))]
        ScorerConfig::Nsf(_) => {
            let _ = resources;
            return Err(ConfigError::NeuralDisabled { part: "NSF scorer" });
        }
        #[cfg(feature = "neural")]
        ScorerConfig::Delegate(p) => {
            let model = resources.load_delegate(&p.model)?;
            Box::new(nrr_neural::DelegateScorer::new(model, p.clone())?)
        }
        #[cfg(not(feature = "neural"))]
        ScorerConfig::Delegate(_) => {
            let _ = resources;
            return Err(ConfigError::NeuralDisabled {
                part: "delegate scorer",
            });
        }
    })
}

fn build_selector(c: &SelectorConfig) -> Result<Box<dyn Selector + 'static>, ConfigError> {
    Ok(match c {
        SelectorConfig::Greedy => Box::new(select::Greedy),
        SelectorConfig::Sampling(p) => Box::new(select::Sampling::new(p.clone())?),
        SelectorConfig::Multi(p) => Box::new(select::Multi::new(p.clone())?),
        SelectorConfig::Disjoint(p) => Box::new(select::Disjoint::new(p.clone())?),
    })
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
        RecreateConfig::BestInsertion(p) => Box::new(h::BestInsertion::new(*p)),
        RecreateConfig::Sisr(p) => Box::new(h::SisrRecreate::new(p.clone())?),
        #[cfg(feature = "neural")]
        RecreateConfig::Pomo(p) => {
            let model = resources.load("POMO model", &p.model, |path, backend| {
                nrr_neural::PomoModel::load(path, backend)
            })?;
            Box::new(nrr_neural::PomoRecreate::new(model, p.clone())?)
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

fn build_acceptance(c: &AcceptanceConfig) -> Result<Box<dyn Acceptance + 'static>, ConfigError> {
    Ok(match c {
        AcceptanceConfig::SimulatedAnnealing(p) => Box::new(accept::SimulatedAnnealing::new(*p)?),
        AcceptanceConfig::HillClimbing => Box::new(accept::HillClimbing),
        AcceptanceConfig::Threshold(p) => Box::new(accept::ThresholdAccepting::new(*p)?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every section built from its defaults is the strategy's own default (the parameter
    /// types are the strategies', so this holds by construction; the test guards the
    /// sections that add a layer, like the alternative's table).
    #[test]
    fn a_section_of_defaults_builds_the_strategy_of_defaults() {
        let config = crate::SolverConfig::default();
        assert_eq!(config.initial().unwrap().name(), "savings");
        let alternative: AlternativeConfig = toml::from_str("within = 0.5").unwrap();
        assert_eq!(
            alternative,
            AlternativeConfig::new(
                Construction::Sweep(SweepParams::default()),
                AlternativeParams {
                    within: 0.5,
                    ..AlternativeParams::default()
                }
            )
        );
        let sa = build_acceptance(&AcceptanceConfig::default()).unwrap();
        assert_eq!(sa.name(), accept::SimulatedAnnealing::default().name());
    }
}
