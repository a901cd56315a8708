//! The sections of a [`SolverConfig`](crate::SolverConfig): one serde type per loop stage, each
//! an enum over the built-in strategies (`kind = "…"` in TOML) with that strategy's parameters.
//!
//! Every parameter has the default of the strategy's own `Default`, so a section may name just
//! its `kind`. Unknown keys are errors (a typo is never silently ignored); the value ranges are
//! checked by [`SolverConfig::validate`](crate::SolverConfig::validate).

use serde::{Deserialize, Serialize};

/// How the first solution is built (and a fresh restart's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct InitConfig {
    /// The construction heuristic.
    pub construction: Construction,
    /// A granular local search over the whole instance run on the constructed solution
    /// (`Improved`); none when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub local_search: Option<LocalSearchParams>,
    /// A second construction, improved by the same local search, whose solution is kept
    /// instead where it costs at most `within` more (`Alternative`); none when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alternative: Option<AlternativeParams>,
    /// Routes removed by ejection chains after that, down to the bound the total demand sets,
    /// while the cost falls (`FewerRoutes`); none when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fewer_routes: Option<FewerRoutesParams>,
}

impl Default for InitConfig {
    fn default() -> Self {
        Self {
            construction: Construction::Savings(SavingsParams::default()),
            local_search: None,
            alternative: None,
            fewer_routes: None,
        }
    }
}

/// Parameters of the alternative initial solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct AlternativeParams {
    /// The alternative construction heuristic (default: the sweep).
    pub construction: Construction,
    /// Its solution is kept while it costs at most this fraction more than the first
    /// construction's (0: only if no costlier).
    pub within: f64,
}

impl Default for AlternativeParams {
    fn default() -> Self {
        Self {
            construction: Construction::Sweep(SweepParams::default()),
            within: 0.0,
        }
    }
}

/// Parameters of the route reduction of the initial solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct FewerRoutesParams {
    /// Placements (insertions and ejections) per customer allowed for each route removed.
    pub steps_per_customer: f64,
    /// A route fewer is kept if the locally optimised solution costs at most this fraction
    /// more than before (0: only if cheaper).
    pub max_increase: f64,
}

impl Default for FewerRoutesParams {
    fn default() -> Self {
        Self {
            steps_per_customer: 20.0,
            max_increase: 0.0,
        }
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

/// Parameters of the savings construction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct SavingsParams {
    /// Candidate pairs per customer, with its nearest neighbours (capped at the problem's
    /// neighbour lists); the whole lists when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub neighbours: Option<usize>,
    /// Route-shape weight λ of `s(i, j) = d(0, i) + d(0, j) − λ d(i, j) + μ |d(0, i) − d(0, j)|`.
    pub lambda: f64,
    /// Radial weight μ of that saving (0: classic savings; larger: petal-shaped routes), or a
    /// list of them: each is built (and improved by the local search, if any) and the cheapest
    /// start is kept.
    pub mu: RadialWeights,
}

/// One radial weight of savings (`mu = 1.0`), or several to keep the cheapest start of
/// (`mu = [0.0, 1.0, 2.0]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum RadialWeights {
    /// One weight.
    One(f64),
    /// Several weights; the cheapest start is kept.
    Cheapest(Vec<f64>),
}

impl RadialWeights {
    /// The weights, in order.
    pub fn values(&self) -> Vec<f64> {
        match self {
            RadialWeights::One(mu) => vec![*mu],
            RadialWeights::Cheapest(mus) => mus.clone(),
        }
    }
}

impl Default for SavingsParams {
    fn default() -> Self {
        Self {
            neighbours: None,
            lambda: 1.0,
            mu: RadialWeights::One(0.0),
        }
    }
}

/// Parameters of the sweep construction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct SweepParams {
    /// Angular direction of the sweep.
    pub direction: Direction,
    /// 2-opt on every route (up to `Sweep::TWO_OPT_MAX_LEN` customers).
    pub two_opt: bool,
}

impl Default for SweepParams {
    fn default() -> Self {
        Self {
            direction: Direction::Both,
            two_opt: true,
        }
    }
}

/// Direction of the sweep construction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// Counter-clockwise (increasing polar angle).
    Forward,
    /// Clockwise (decreasing polar angle).
    Backward,
    /// Both; the cheaper solution is kept.
    Both,
}

/// Parameters of the whole-instance granular local search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct LocalSearchParams {
    /// Neighbours per customer that moves are tried with.
    pub neighbours: usize,
}

impl Default for LocalSearchParams {
    fn default() -> Self {
        Self { neighbours: 20 }
    }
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
    Sweep(SweepSubGraphsParams),
    /// Each tour with its `k` nearest tours by centre (`TourKnn`).
    TourKnn(TourKnnParams),
    /// Each tour grown by its nearest tours to about `target` customers (`AddNn`).
    AddNn(AddNnParams),
    /// Disjoint SGs grown along the near-neighbour links between tours, cut by the sweep's
    /// rule (`AdjacencySubGraphs`).
    Adjacency(AdjacencySubGraphsParams),
}

/// Parameters of the sweep SGs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct SweepSubGraphsParams {
    /// Customers per SG (the paper's `n_target`).
    pub target: usize,
    /// Relative size tolerance around the target, in [0, 1].
    pub tolerance: f64,
    /// Disjoint SGs from one sweep (else overlapping ones from several start angles).
    pub disjoint: bool,
    /// Start angles of the overlapping mode.
    pub starts: usize,
    /// Fewest tours per SG, where tours are long.
    pub min_tours: usize,
    /// Largest SG the tour minimum may build, in customers; no limit when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_customers: Option<usize>,
    /// Share of all customers up to which the tour minimum may grow an SG, in (0, 1].
    pub max_share: f64,
}

impl Default for SweepSubGraphsParams {
    fn default() -> Self {
        Self {
            target: nrr_heuristics::subgraphs::DEFAULT_TARGET,
            tolerance: 0.15,
            disjoint: true,
            starts: 8,
            min_tours: 2,
            max_customers: None,
            max_share: 1.0,
        }
    }
}

/// Parameters of the adjacency SGs (the closing rule's as in the sweep).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct AdjacencySubGraphsParams {
    /// Customers per SG.
    pub target: usize,
    /// Relative size tolerance around the target, in [0, 1].
    pub tolerance: f64,
    /// Fewest tours per SG, where tours are long.
    pub min_tours: usize,
    /// Largest SG the tour minimum may build, in customers; no limit when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_customers: Option<usize>,
    /// Share of all customers up to which the tour minimum may grow an SG, in (0, 1].
    pub max_share: f64,
    /// Nearest neighbours per customer that link its tour to theirs.
    pub links: usize,
}

impl Default for AdjacencySubGraphsParams {
    fn default() -> Self {
        Self {
            target: nrr_heuristics::subgraphs::DEFAULT_TARGET,
            tolerance: 0.15,
            min_tours: 2,
            max_customers: None,
            max_share: 1.0,
            links: 5,
        }
    }
}

/// Parameters of the tour-kNN SGs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct TourKnnParams {
    /// Nearest tours added to each tour.
    pub k: usize,
}

impl Default for TourKnnParams {
    fn default() -> Self {
        Self { k: 8 }
    }
}

/// Parameters of the add-nearest-neighbour SGs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct AddNnParams {
    /// Customers per SG.
    pub target: usize,
    /// Which tour is added next.
    pub rule: AddNnRule,
}

impl Default for AddNnParams {
    fn default() -> Self {
        Self {
            target: nrr_heuristics::subgraphs::DEFAULT_TARGET,
            rule: AddNnRule::Closest,
        }
    }
}

/// Growth rule of the add-nearest-neighbour SGs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AddNnRule {
    /// Nearest tours one at a time while that brings the size closer to the target.
    Closest,
    /// Always the `⌈target / median tour size⌉ + 1` nearest tours (the reference code).
    ReferenceK,
}

/// SG scoring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum ScorerConfig {
    /// Uniform random scores (`RandomScorer`).
    Random,
    /// The hand-made potential score (`PotentialScorer`).
    Potential(PotentialParams),
    /// The learned neural scoring function (`NsfScorer`, feature `neural`).
    Nsf(NsfParams),
}

/// Weights of the potential score.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct PotentialParams {
    /// Weight of the geometric-inefficiency term.
    pub geometry_weight: f64,
    /// Weight of the fresh/settled mix term.
    pub mix_weight: f64,
    /// Weight of the staleness penalty.
    pub staleness_weight: f64,
    /// Weight of the spare-vehicle indicator.
    pub slack_weight: f64,
    /// Amplitude of the uniform random noise.
    pub noise: f64,
    /// Iterations during which a new tour counts as fresh.
    pub fresh_window: u64,
    /// Half-life of the staleness count, in iterations.
    pub half_life: f64,
}

impl Default for PotentialParams {
    fn default() -> Self {
        Self {
            geometry_weight: 1.0,
            mix_weight: 1.0,
            staleness_weight: 1.0,
            slack_weight: 0.5,
            noise: 0.5,
            fresh_window: 5,
            half_life: 20.0,
        }
    }
}

/// Parameters of the neural scoring function.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct NsfParams {
    /// The model: a shipped model's name (e.g. `nsf-sisr`) or the path prefix of
    /// `<prefix>.json` and its two ONNX graphs, as [`Resources`](crate::Resources) finds it.
    pub model: String,
    /// Random exploration: W · (std of the scores) · U[0, 1) added to each score.
    pub exploration: f64,
}

impl Default for NsfParams {
    fn default() -> Self {
        Self {
            model: "nsf-sisr".into(),
            exploration: 0.0,
        }
    }
}

/// SG selection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
#[non_exhaustive]
pub enum SelectorConfig {
    /// The best-scored SG (ties at random).
    Greedy,
    /// One SG sampled by softmax of the scores.
    Sampling {
        /// Softmax temperature, in standard deviations of the scores.
        #[serde(default = "one")]
        temperature: f64,
    },
    /// `count` SGs drawn by softmax without replacement, the best result kept.
    Multi {
        /// SGs recreated per iteration.
        #[serde(default = "eight")]
        count: usize,
        /// Softmax temperature, in standard deviations of the scores.
        #[serde(default = "one")]
        temperature: f64,
    },
    /// Up to `max` pairwise disjoint SGs, highest scores first, every improving result kept.
    Disjoint {
        /// Most SGs recreated per iteration.
        #[serde(default = "sixteen")]
        max: usize,
    },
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
            ScorerConfig::Nsf(_) => "nsf",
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

fn one() -> f64 {
    1.0
}
fn eight() -> usize {
    8
}
fn sixteen() -> usize {
    16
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

/// Parameters of best insertion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct BestInsertionParams {
    /// The order customers are inserted in.
    pub order: InsertionOrder,
}

/// Insertion order of best insertion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InsertionOrder {
    /// Uniformly random.
    #[default]
    Random,
    /// Farthest from the depot first.
    FarthestFirst,
}

/// Parameters of the SISR sub-solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct SisrParams {
    /// SISR iterations per sub-problem.
    pub iterations: Iterations,
    /// Mean customers removed per SISR iteration (c̄).
    pub avg_removed: f64,
    /// Longest string removed from one tour (L_max).
    pub max_string_len: f64,
    /// Share of the mean tour length up to which L_max and c̄ grow together on long tours
    /// (0: off).
    pub string_share: f64,
    /// Probability of the split-string removal, in [0, 1].
    pub split_rate: f64,
    /// Split depth β, in [0, 1].
    pub split_depth: f64,
    /// Probability of skipping a position during reinsertion, in [0, 0.999].
    pub blink_rate: f64,
    /// Start temperature of the sub-solver's annealing.
    pub start_temperature: f64,
    /// End temperature of the sub-solver's annealing.
    pub end_temperature: f64,
    /// Cooling over the run, in [0, 1]: a sub-problem cut at progress `p` anneals at both
    /// temperatures times `run_cooling^p` (1: the same temperatures all run long).
    pub run_cooling: f64,
    /// Short sub-solves at the start, in [0, 1]: a sub-problem cut at progress `p` below it
    /// gets `p / warm_up` of the iteration budget, at least 1/16 (0: off).
    pub warm_up: f64,
    /// Deeper sub-solves in long runs, in seconds per thousand customers (0: off): a run with a
    /// time budget of `t` seconds per thousand customers of the instance above it gives every
    /// sub-problem `(t / deepen_after)^deepen_power` times the iteration budget. Runs whose
    /// budget is not time (no time limit, or an iteration limit beside it) are unchanged.
    pub deepen_after: f64,
    /// The exponent of that growth (1: the iteration budget grows with the time budget).
    pub deepen_power: f64,
    /// Also start from a savings solution of the sub-problem, keeping the better start.
    pub savings_start: bool,
    /// The local search on the starts and on the final solution.
    pub local_search: bool,
    /// Nearest neighbours per customer scanned by that local search.
    pub neighbours: usize,
}

impl Default for SisrParams {
    fn default() -> Self {
        Self {
            iterations: Iterations::PerCustomer(20.0),
            avg_removed: 10.0,
            max_string_len: 10.0,
            string_share: 0.0,
            split_rate: 0.5,
            split_depth: 0.01,
            blink_rate: 0.01,
            start_temperature: 1.0,
            end_temperature: 0.03,
            run_cooling: 1.0,
            warm_up: 0.0,
            deepen_after: 0.0,
            deepen_power: 1.0,
            savings_start: false,
            local_search: true,
            neighbours: 20,
        }
    }
}

/// An iteration budget of the SISR sub-solver: `{ fixed = 1000 }` or `{ per_customer = 50.0 }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Iterations {
    /// The same number for every sub-problem.
    Fixed(u64),
    /// This many per customer of the sub-problem.
    PerCustomer(f64),
}

/// Parameters of the POMO recreate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[non_exhaustive]
pub struct PomoParams {
    /// The model: a shipped model's name (e.g. `pomo-n100`) or the path prefix of
    /// `<prefix>.json` and its two ONNX graphs, as [`Resources`](crate::Resources) finds it.
    pub model: String,
    /// Start customers per sub-graph; all when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub starts: Option<usize>,
    /// Sampled decoding with this many rollouts per sub-graph (and per augmented copy);
    /// greedy decoding when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Also decode the 8 symmetric copies of every sub-graph (×8 work).
    pub augment: bool,
    /// Improve the K cheapest rollouts of every sub-graph with a local search before choosing.
    pub polish: usize,
    /// Rollouts per decoder batch (memory, not results).
    pub batch_rollouts: usize,
}

impl Default for PomoParams {
    fn default() -> Self {
        Self {
            model: "pomo-n100".into(),
            starts: None,
            samples: None,
            augment: false,
            polish: 0,
            batch_rollouts: 1600,
        }
    }
}

/// Acceptance of a candidate solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
#[non_exhaustive]
pub enum AcceptanceConfig {
    /// Simulated annealing (Metropolis rule); the temperature, a fraction of the cost per
    /// customer, cools geometrically over the budget.
    SimulatedAnnealing {
        /// Start temperature (fraction of the cost per customer).
        #[serde(default = "sa_initial")]
        initial: f64,
        /// End temperature (fraction of the cost per customer).
        #[serde(default = "sa_final", rename = "final")]
        final_: f64,
    },
    /// Only candidates no worse than the current solution (`kind = "greedy"` is read as this
    /// too).
    #[serde(alias = "greedy")]
    HillClimbing,
    /// Threshold accepting: candidates worse by less than a threshold that shrinks linearly
    /// to 0 over the budget.
    Threshold {
        /// Start threshold (fraction of the cost per customer).
        #[serde(default = "threshold_initial")]
        initial: f64,
    },
}

fn sa_initial() -> f64 {
    0.05
}
fn sa_final() -> f64 {
    0.0005
}
fn threshold_initial() -> f64 {
    0.02
}

impl Default for AcceptanceConfig {
    fn default() -> Self {
        AcceptanceConfig::SimulatedAnnealing {
            initial: sa_initial(),
            final_: sa_final(),
        }
    }
}

/// The restart rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct RestartConfig {
    /// Iterations without a new best that trigger a restart.
    pub after: u64,
    /// Where the loop continues.
    pub from: RestartFrom,
}

/// Where a restart continues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RestartFrom {
    /// From the best solution so far.
    Best,
    /// From a fresh initial solution.
    Fresh,
}
