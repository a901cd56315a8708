//! The sections of a [`SolverConfig`](crate::SolverConfig): one serde type per loop stage, each
//! an enum over the built-in strategies (`kind = "…"` in TOML) holding that strategy's own
//! parameter type.
//!
//! The parameter types belong to the strategies (`nrr_heuristics::SisrParams`,
//! `nrr_core::select::DisjointParams`, `nrr_neural::PomoParams`, …): each defines its fields,
//! their defaults and their ranges once, and this module only names them. They are re-exported
//! here. Every parameter has its default, so a section may name just its `kind`; unknown keys
//! are errors (a typo is never silently ignored); the value ranges are checked by
//! [`SolverConfig::validate`](crate::SolverConfig::validate), which asks each parameter type.

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};

pub use nrr_core::Restart as RestartConfig;
pub use nrr_core::RestartFrom;
pub use nrr_core::select::{DisjointParams, MultiParams, SamplingParams};
pub use nrr_heuristics::accept::{SimulatedAnnealingParams, ThresholdParams};
pub use nrr_heuristics::{
    AddNnParams, AddNnRule, AdjacencyParams, AlternativeParams, BestInsertionParams,
    FewerRoutesParams, GranularParams, InsertionOrder, IterationBudget, PotentialParams,
    RadialWeights, SavingsParams, SisrParams, SweepDirection, SweepParams, SweepSgParams,
    TourKnnParams,
};
pub use nrr_neural::{DelegateParams, NsfParams, PomoParams};

/// How the first solution is built (and a fresh restart's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct InitConfig {
    /// The construction heuristic.
    pub construction: Construction,
    /// More constructions built beside `construction` (in parallel, each improved by the same
    /// local search), the cheapest start of all kept (ties to the earlier; `Cheapest`); none
    /// by default. In TOML an array of tables, `[[init.extra_starts]]`, each with its `kind`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extra_starts: Vec<Construction>,
    /// Instances of more customers than this get `construction` only, without the extra
    /// starts (default: no limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra_starts_max_customers: Option<usize>,
    /// A granular local search over the whole instance run on the constructed solution
    /// (`Improved`); none when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub local_search: Option<GranularParams>,
    /// A second construction, improved by the same local search, whose solution is kept
    /// instead where it costs at most `within` more (`Alternative`); none when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alternative: Option<AlternativeConfig>,
    /// Routes removed by ejection chains after that, down to the bound the total demand sets,
    /// while the cost falls (`FewerRoutes`); none when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fewer_routes: Option<FewerRoutesParams>,
}

impl Default for InitConfig {
    fn default() -> Self {
        Self {
            construction: Construction::Savings(SavingsParams::default()),
            extra_starts: Vec::new(),
            extra_starts_max_customers: None,
            local_search: None,
            alternative: None,
            fewer_routes: None,
        }
    }
}

/// The alternative initial solution: its construction (default: the sweep) beside the keys of
/// [`AlternativeParams`] (`within`), in one table.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[non_exhaustive]
pub struct AlternativeConfig {
    /// The alternative construction heuristic.
    pub construction: Construction,
    /// When its solution is kept.
    #[serde(flatten)]
    pub params: AlternativeParams,
}

impl AlternativeConfig {
    /// `construction`, kept as `params` say.
    pub fn new(construction: Construction, params: AlternativeParams) -> Self {
        Self {
            construction,
            params,
        }
    }
}

impl Default for AlternativeConfig {
    fn default() -> Self {
        Self::new(
            Construction::Sweep(SweepParams::default()),
            AlternativeParams::default(),
        )
    }
}

impl<'de> Deserialize<'de> for AlternativeConfig {
    /// The `construction` table is taken out and the rest read as [`AlternativeParams`], whose
    /// unknown keys are errors (serde's `flatten` would let them pass).
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut table = toml::Table::deserialize(d)?;
        let construction = match table.remove("construction") {
            Some(c) => Construction::deserialize(c).map_err(D::Error::custom)?,
            None => AlternativeConfig::default().construction,
        };
        let params =
            AlternativeParams::deserialize(toml::Value::Table(table)).map_err(D::Error::custom)?;
        Ok(Self::new(construction, params))
    }
}

/// A construction heuristic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Construction {
    /// Clarke-Wright savings (`Savings`).
    Savings(SavingsParams),
    /// The sweep construction (`Sweep`).
    Sweep(SweepParams),
}

/// The ruin-recreate loop; a configuration without it only constructs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct SearchConfig {
    /// Iterations a rejected SG stays tabu (0: no tabu list).
    #[serde(default = "default_tabu_tenure")]
    pub tabu_tenure: u64,
    /// How the candidate SGs are cut.
    pub subgraphs: SubGraphsConfig,
    /// How each SG's improvement potential is scored.
    pub scorer: ScorerConfig,
    /// Which SGs are ruined and how the results are inserted.
    pub selector: SelectorConfig,
    /// How the ruined SGs are rebuilt.
    pub recreate: RecreateConfig,
    /// When the loop moves to a candidate solution.
    pub acceptance: AcceptanceConfig,
    /// When and from where the loop restarts; never when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restart: Option<RestartConfig>,
}

fn default_tabu_tenure() -> u64 {
    nrr_core::Engine::DEFAULT_TABU_TENURE
}

/// SG construction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum SubGraphsConfig {
    /// Tours ordered by polar angle, cut into SGs of about `target` customers
    /// (`SweepSubGraphs`).
    Sweep(SweepSgParams),
    /// Each tour with its `k` nearest tours by centre (`TourKnn`).
    TourKnn(TourKnnParams),
    /// Each tour grown by its nearest tours to about `target` customers (`AddNn`).
    AddNn(AddNnParams),
    /// Disjoint SGs grown along the near-neighbour links between tours, cut by the sweep's
    /// rule (`AdjacencySubGraphs`).
    Adjacency(AdjacencyParams),
}

/// SG scoring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
#[non_exhaustive]
pub enum ScorerConfig {
    /// Uniform random scores (`RandomScorer`).
    Random,
    /// The hand-made potential score (`PotentialScorer`).
    Potential(PotentialParams),
    /// Where the sub-solver has not been for longest (`RecencyScorer`).
    Recency,
    /// The learned delegate: predicted gain from the SGs' trial history (`DelegateScorer`,
    /// feature `neural`).
    Delegate(DelegateParams),
    /// The learned neural scoring function (`NsfScorer`, feature `neural`).
    Nsf(NsfParams),
    /// `primary`'s scores; a call it fails is answered by `fallback` (`FallbackScorer`, which
    /// counts them), e.g. the learned scorer with the potential score where the model cannot
    /// score an instance. Its sections are `[search.scorer.primary]` and
    /// `[search.scorer.fallback]`; by default NSF and potential.
    Fallback {
        /// The scorer asked first.
        #[serde(default = "nsf_scorer")]
        primary: Box<ScorerConfig>,
        /// The scorer that answers the calls `primary` fails.
        #[serde(default = "potential_scorer")]
        fallback: Box<ScorerConfig>,
    },
    /// `many`'s scores on calls with `min_candidates` to `max_candidates` SGs, `few`'s on the
    /// others (`ByCountScorer`): a learned choice where there are many candidates and scoring
    /// them stays cheap, a uniform one where the selection takes a large share of them anyway,
    /// where there are too many to score, or once every candidate was recreated many times.
    /// Its sections are `[search.scorer.few]` and `[search.scorer.many]`; by default random
    /// and the delegate on [`DELEGATE_MIN_CANDIDATES`](crate::DELEGATE_MIN_CANDIDATES) to
    /// [`DELEGATE_MAX_CANDIDATES`](crate::DELEGATE_MAX_CANDIDATES) candidates, until it has
    /// recreated [`DELEGATE_MAX_RECREATIONS`](crate::DELEGATE_MAX_RECREATIONS) times their count.
    ByCount {
        /// Fewest SGs of a call that `many` scores, at least 1.
        #[serde(default = "delegate_min_candidates")]
        min_candidates: usize,
        /// Most SGs of a call that `many` scores, at least `min_candidates`.
        #[serde(default = "delegate_max_candidates")]
        max_candidates: usize,
        /// `few` scores every call from the first one whose candidates `many`'s choices have
        /// recreated this many times over (`many`'s recreations so far at least this times
        /// the call's count of SGs); a number > 0, e.g. 1e9 to never stop.
        #[serde(default = "delegate_max_recreations")]
        max_recreations: f64,
        /// The scorer of the other calls.
        #[serde(default = "random_scorer")]
        few: Box<ScorerConfig>,
        /// The scorer of the calls with `min_candidates` to `max_candidates` SGs.
        #[serde(default = "delegate_scorer")]
        many: Box<ScorerConfig>,
    },
}

fn delegate_min_candidates() -> usize {
    crate::presets::DELEGATE_MIN_CANDIDATES
}

fn delegate_max_candidates() -> usize {
    crate::presets::DELEGATE_MAX_CANDIDATES
}

fn delegate_max_recreations() -> f64 {
    crate::presets::DELEGATE_MAX_RECREATIONS
}

fn random_scorer() -> Box<ScorerConfig> {
    Box::new(ScorerConfig::Random)
}

fn delegate_scorer() -> Box<ScorerConfig> {
    Box::new(ScorerConfig::Delegate(DelegateParams::default()))
}

fn nsf_scorer() -> Box<ScorerConfig> {
    Box::new(ScorerConfig::Nsf(NsfParams::default()))
}

fn potential_scorer() -> Box<ScorerConfig> {
    Box::new(ScorerConfig::Potential(PotentialParams::default()))
}

/// SG selection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
#[non_exhaustive]
pub enum SelectorConfig {
    /// The best-scored SG (ties at random).
    Greedy,
    /// One SG sampled by softmax of the scores (`Sampling`).
    Sampling(SamplingParams),
    /// `count` SGs drawn by softmax without replacement, the best result kept (`Multi`).
    Multi(MultiParams),
    /// Up to `max` pairwise disjoint SGs, highest scores first, every improving result kept
    /// (`Disjoint`).
    Disjoint(DisjointParams),
}

/// Rebuilding the ruined SGs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum RecreateConfig {
    /// Cheapest insertion of every customer (`BestInsertion`).
    BestInsertion(BestInsertionParams),
    /// The SISR sub-solver (`SisrRecreate`).
    Sisr(SisrParams),
    /// The learned POMO construction (`PomoRecreate`, feature `neural`).
    Pomo(PomoParams),
}

/// Acceptance of a candidate solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
#[non_exhaustive]
pub enum AcceptanceConfig {
    /// Simulated annealing (Metropolis rule); the temperature, a fraction of the cost per
    /// customer, cools geometrically over the budget (`SimulatedAnnealing`).
    SimulatedAnnealing(SimulatedAnnealingParams),
    /// Only candidates no worse than the current solution (`kind = "greedy"` is read as this
    /// too).
    #[serde(alias = "greedy")]
    HillClimbing,
    /// Threshold accepting: candidates worse by less than a threshold that shrinks linearly
    /// to 0 over the budget (`ThresholdAccepting`).
    Threshold(ThresholdParams),
}

impl Default for AcceptanceConfig {
    fn default() -> Self {
        AcceptanceConfig::SimulatedAnnealing(SimulatedAnnealingParams::default())
    }
}

impl SubGraphsConfig {
    /// The `kind` name.
    pub fn kind(&self) -> &'static str {
        match self {
            SubGraphsConfig::Sweep(_) => "sweep",
            SubGraphsConfig::TourKnn(_) => "tour-knn",
            SubGraphsConfig::AddNn(_) => "add-nn",
            SubGraphsConfig::Adjacency(_) => "adjacency",
        }
    }
}

impl ScorerConfig {
    /// The `kind` name.
    pub fn kind(&self) -> &'static str {
        match self {
            ScorerConfig::Random => "random",
            ScorerConfig::Potential(_) => "potential",
            ScorerConfig::Recency => "recency",
            ScorerConfig::Delegate(_) => "delegate",
            ScorerConfig::Nsf(_) => "nsf",
            ScorerConfig::Fallback { .. } => "fallback",
            ScorerConfig::ByCount { .. } => "by-count",
        }
    }
}

impl RecreateConfig {
    /// The `kind` name.
    pub fn kind(&self) -> &'static str {
        match self {
            RecreateConfig::BestInsertion(_) => "best-insertion",
            RecreateConfig::Sisr(_) => "sisr",
            RecreateConfig::Pomo(_) => "pomo",
        }
    }
}
