//! Named configurations of the engine: the construction heuristics alone, the paper's RR
//! baseline and the NRR configuration with the heuristic sub-solver in place of POMO.

use crate::accept::SimulatedAnnealing;
use crate::{
    BestInsertion, Improved, InsertionOrder, IterationBudget, RandomScorer, Savings, SisrRecreate,
    Sweep, SweepSubGraphs, TourKnn,
};
use nrr_core::select::{Disjoint, Multi};
use nrr_core::{
    Engine, EngineError, Event, InitialSolution, Observer, Problem, Restart, RestartFrom,
    RunResult, RunStats, SolverRng, Stop, Trajectory,
};
use rand::SeedableRng;
use std::fmt;
use std::str::FromStr;
use std::time::Instant;

/// A named solver configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Clarke-Wright savings alone.
    Savings,
    /// The sweep construction alone.
    Sweep,
    /// The paper's RR baseline: savings init, random scores, tour_knn SGs, multi selection (8),
    /// best-insertion recreate (farthest customer first: in random order it never improved a
    /// savings solution on X-n101/502/1001 in 10 s), simulated annealing.
    Rr,
    /// The paper's NRR configuration with the SISR sub-solver instead of POMO: savings init
    /// improved by a granular local search over the whole instance, disjoint sweep SGs
    /// (200 customers; at least 16 tours up to 1/8 of the customers), random scores,
    /// disjoint selection (16), simulated annealing.
    ///
    /// Random scores measured best: the scorer only matters where an iteration has more SGs
    /// than the 16 it takes (here: large instances with short tours). At 60 s, 1 thread,
    /// seeds 1–3 (mean gap), Brussels1: random 1.55 %, learned NSF 1.71 %, potential 1.82 %;
    /// Flanders1: 1.48 / 1.63 / 1.69 %; Antwerp1 and Ghent1 equal within the seed spread
    /// (`docs/benchmarks.md`, "Learned SG scorer"). Scorers that rank by expected gain keep
    /// returning to the same regions; a uniform choice spreads the work.
    NrrHeuristic,
}

impl Method {
    /// Every method, in the order of the list above.
    pub const ALL: [Method; 4] = [
        Method::Savings,
        Method::Sweep,
        Method::Rr,
        Method::NrrHeuristic,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Savings => "savings",
            Method::Sweep => "sweep",
            Method::Rr => "rr",
            Method::NrrHeuristic => "nrr-heuristic",
        }
    }

    /// Whether the method only constructs a solution (no ruin-recreate loop).
    pub fn is_construction(self) -> bool {
        matches!(self, Method::Savings | Method::Sweep)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
                format!("unknown method {s:?}; expected one of {}", names.join(", "))
            })
    }
}

/// Restart rule of the loop methods: back to the best solution after 25 iterations without a
/// new best (the paper's 25; restarting from the best beat fresh sweep solutions here).
pub const RESTART: Restart = Restart {
    after: 25,
    from: RestartFrom::Best,
};

/// SG size of `nrr-heuristic`: 200 customers, not the paper's 100 (which suits POMO trained on
/// N = 100). On X-n251/502/1001 at 10 s, sizes 50/100/150/200/250/300/400 were measured; 200–250
/// were best (e.g. X-n502-k39: 1.64 % gap at 100, 0.19 % at 200 with 50 SISR iterations per
/// customer).
pub const NRR_HEURISTIC_SG_TARGET: usize = 200;

/// Fewest tours per SG of `nrr-heuristic` (SGs are sized in tours where tours are long). With
/// the 200-customer target alone, Flanders2 (30,000 customers, ~117 per tour) got SGs of two
/// tours, between which the sub-solver can exchange little: 6.80 % gap in 60 s (2 threads).
/// At least 4 / 6 / 10 / 16 / 24 tours: 5.62 / 5.01 / 4.07 / 3.49 / 3.75 %; Brussels2 (~88
/// per tour) 8.16 % with 2, 3.71 / 2.99 / 3.27 % with 10 / 16 / 24; Leuven2 (~87 per tour)
/// 2.73 / 2.50 % with 10 / 16 (`docs/benchmarks.md`). Limited by
/// [`NRR_HEURISTIC_SG_MAX_SHARE`] and [`NRR_HEURISTIC_SG_MAX_CUSTOMERS`].
pub const NRR_HEURISTIC_SG_MIN_TOURS: usize = 16;

/// Largest SG of `nrr-heuristic` that the tour minimum may build, in customers: the sub-solver's
/// distance matrix of a 4,000-customer SG takes 128 MB (one per thread at a time), so tours of
/// thousands of customers cannot make it grow without bound. No instance measured here reaches
/// it (Flanders2's 16-tour SGs hold ~1,900 customers).
pub const NRR_HEURISTIC_SG_MAX_CUSTOMERS: usize = 4000;

/// Share of the customers up to which the tour minimum may grow an SG of `nrr-heuristic`
/// (1/8). With 16 tours everywhere, X-n513-k21 (21 tours of 24) became one or two SGs and went
/// from 0.35 % to 1.60 % at 30 s; with this cap no X instance (n ≤ 1,000) gets SGs beyond the
/// size target, while Flanders2 (cap 3,750) and Brussels2 (2,000) keep their 16 tours.
pub const NRR_HEURISTIC_SG_MAX_SHARE: f64 = 0.125;

/// SISR iterations per SG customer in `nrr-heuristic` (10,000 for a 200-customer SG): fewer
/// engine iterations with deeper sub-solves won over 5, 10 and 20 per customer at 10 s.
pub const NRR_HEURISTIC_SISR_PER_CUSTOMER: f64 = 50.0;

/// The engine of a loop method, without stop rule, seed or observers; `None` for the
/// construction methods.
///
/// ```
/// use nrr_core::{Problem, Stop};
/// use nrr_heuristics::methods::{Method, engine};
/// let inst = nrr_data::read_vrp("../../data/A-n32-k5.vrp".as_ref()).unwrap();
/// let problem = Problem::new(inst);
/// let result = engine(Method::NrrHeuristic, &problem)
///     .unwrap()
///     .with_stop(Stop::Iterations(5))
///     .with_seed(1)
///     .run()?;
/// assert!(result.cost <= result.initial_cost);
/// # Ok::<(), nrr_core::EngineError>(())
/// ```
pub fn engine(method: Method, problem: &Problem) -> Option<Engine<'_>> {
    let base = Engine::new(problem)
        .with_init(Box::new(Savings::default()))
        .with_acceptance(Box::new(SimulatedAnnealing::default()))
        .with_restart(Some(RESTART));
    match method {
        Method::Savings | Method::Sweep => None,
        Method::Rr => Some(
            base.with_subgraphs(Box::new(TourKnn::default()))
                .with_scorer(Box::new(RandomScorer))
                .with_selector(Box::new(Multi::default()))
                .with_recreate(Box::new(
                    BestInsertion::default().with_order(InsertionOrder::FarthestFirst),
                )),
        ),
        Method::NrrHeuristic => Some(
            base.with_init(Box::new(Improved::new(Savings::default())))
                .with_subgraphs(Box::new(
                    SweepSubGraphs::default()
                        .with_target(NRR_HEURISTIC_SG_TARGET)
                        .with_min_tours(NRR_HEURISTIC_SG_MIN_TOURS)
                        .with_max_customers(NRR_HEURISTIC_SG_MAX_CUSTOMERS)
                        .with_max_share(NRR_HEURISTIC_SG_MAX_SHARE),
                ))
                .with_scorer(Box::new(RandomScorer))
                .with_selector(Box::new(Disjoint::default()))
                .with_recreate(Box::new(SisrRecreate::default().with_iterations(
                    IterationBudget::PerCustomer(NRR_HEURISTIC_SISR_PER_CUSTOMER),
                ))),
        ),
    }
}

/// Runs `method` on `problem` until `stop` and returns the validated best solution.
pub fn solve<'a>(
    method: Method,
    problem: &'a Problem,
    stop: Stop,
    seed: u64,
    observers: Vec<Box<dyn Observer + 'a>>,
) -> Result<RunResult, EngineError> {
    let Some(mut engine) = engine(method, problem) else {
        let init: Box<dyn InitialSolution> = match method {
            Method::Sweep => Box::new(Sweep::default()),
            _ => Box::new(Savings::default()),
        };
        return construct(init, problem, seed, observers);
    };
    for o in observers {
        engine = engine.add_observer(o);
    }
    engine.with_stop(stop).with_seed(seed).run()
}

/// Runs a construction heuristic alone, reported like an engine run with zero iterations.
pub fn construct<'a>(
    mut init: Box<dyn InitialSolution>,
    problem: &'a Problem,
    seed: u64,
    mut observers: Vec<Box<dyn Observer + 'a>>,
) -> Result<RunResult, EngineError> {
    let start = Instant::now();
    let mut rng = SolverRng::seed_from_u64(seed);
    let solution = init
        .initial(problem, &mut rng)
        .map_err(|source| EngineError::Strategy {
            stage: "init",
            name: init.name().to_string(),
            source,
        })?;
    solution
        .validate(problem.instance())
        .map_err(|source| EngineError::Infeasible {
            stage: "init",
            name: init.name().to_string(),
            source,
        })?;
    let cost = solution.cost(problem.instance());
    let elapsed = start.elapsed();
    let event = Event::Started { elapsed, cost };
    let mut trajectory = Trajectory::default();
    trajectory.observe(&event);
    for o in &mut observers {
        o.observe(&event);
    }
    Ok(RunResult {
        solution,
        cost,
        initial_cost: cost,
        trajectory,
        stats: RunStats {
            time_init: elapsed,
            ..RunStats::default()
        },
        elapsed,
    })
}
