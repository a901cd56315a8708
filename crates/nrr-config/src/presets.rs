//! The named methods as configurations: the construction heuristics alone, the paper's RR
//! baseline, the NRR configuration with the heuristic sub-solver, and the paper's NRR with
//! POMO.

use crate::sections::*;
use crate::{ConfigError, SolverConfig};
use std::fmt;
use std::str::FromStr;

/// A named configuration (`nrr solve --method NAME`, `nrr config show NAME`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Preset {
    /// Clarke-Wright savings alone.
    Savings,
    /// The sweep construction alone.
    Sweep,
    /// The paper's RR baseline: savings init, random scores, tour-kNN SGs, multi selection (8),
    /// best-insertion recreate (farthest customer first: in random order it never improved a
    /// savings solution on X-n101/502/1001 in 10 s), simulated annealing.
    Rr,
    /// The paper's NRR configuration with the SISR sub-solver instead of POMO: the cheaper of
    /// two savings starts, radial weight 1 over 1,000 candidate neighbours
    /// (`NRR_HEURISTIC_SAVINGS_MU`, `NRR_HEURISTIC_SAVINGS_NEIGHBOURS`) and 2 over the problem's
    /// 40 (`NRR_HEURISTIC_SAVINGS_SHORT_MU`; only up to 30,000 customers,
    /// `NRR_HEURISTIC_EXTRA_STARTS_MAX_CUSTOMERS`), each improved by a granular local search
    /// over the whole instance, or the sweep's improved the
    /// same way where it costs at most 15 % more (`NRR_HEURISTIC_SWEEP_WITHIN`; built only up
    /// to 30,000 customers, `NRR_HEURISTIC_SWEEP_MAX_CUSTOMERS`), then routes removed by
    /// ejection chains towards the bound the total demand sets while each removal makes it
    /// cheaper, where routes are long (`NRR_HEURISTIC_FEWER_ROUTES_MIN_ROUTE_CUSTOMERS`; up to
    /// 30,000 customers, `NRR_HEURISTIC_FEWER_ROUTES_MAX_CUSTOMERS`), disjoint
    /// adjacency SGs (tours grouped by the near-neighbour links between them, cut by the sweep's
    /// rule: 200 customers, at least 16 tours up to 1/8 of the customers; one partition kept
    /// for `⌈n / 50,000⌉` iterations, `NRR_HEURISTIC_SG_KEEP_PARTITION_PER`), random scores
    /// outside 300–10,000 candidate SGs and the learned delegate's within
    /// ([`DELEGATE_MIN_CANDIDATES`], [`DELEGATE_MAX_CANDIDATES`]; with the feature `neural`),
    /// disjoint selection (16), simulated annealing; the sub-solver's temperatures cool over
    /// the run (`NRR_HEURISTIC_RUN_COOLING`), its ruins grow on long tours
    /// (`NRR_HEURISTIC_STRING_SHARE`), its first sub-solves are short
    /// (`NRR_HEURISTIC_WARM_UP`) and long runs get deeper ones
    /// (`NRR_HEURISTIC_DEEPEN_AFTER_S`). On one thread, instances of up to 1,000 customers are
    /// one SG annealed once over the run (`NRR_HEURISTIC_ONE_THREAD_WHOLE_UP_TO`), as is any
    /// instance small enough to be one SG.
    ///
    /// Adjacency SGs instead of the paper's sweep: where tours are long, a sweep SG is a run of
    /// a few tours in the angular order of their centres, and many tours whose customers are
    /// neighbours never share one. Belgium at FILO2's short-run times (seed 1, 2 threads): mean
    /// gap 1.41 → 1.18 % (Leuven2 3.17 → 1.59 %); the 32 X instances with n ≥ 501 at
    /// 30 s: 0.497 → 0.470 % (`docs/experiments/2026-12-16-adjacency-sgs.md`).
    ///
    /// Random scores measured best below a few hundred candidates: the scorer only matters
    /// where an iteration has more SGs than the 16 it takes (here: large instances with short
    /// tours). At 60 s, 1 thread, seeds 1–3 (mean gap), Brussels1: random 1.55 %, learned
    /// NSF 1.71 %, potential 1.82 %; Flanders1: 1.48 / 1.63 / 1.69 %; Antwerp1 and Ghent1 equal
    /// within the seed spread (`docs/experiments/2026-12-16-nsf-scorer.md`). Scorers that rank by expected gain keep
    /// returning to the same regions; a uniform choice spreads the work.
    NrrHeuristic,
    /// The paper's NRR: savings init, disjoint sweep SGs of the paper's 100 customers,
    /// potential scores (the shipped NSF was trained on the SISR sub-solver's improvements,
    /// not POMO's), disjoint selection of 16 SGs recreated in one batch by POMO (the shipped
    /// `pomo-n100`), simulated annealing. Building it needs the feature `neural`.
    Nrr,
}

/// Iterations without a new best after which the loop methods restart from the best solution
/// (the paper's 25; restarting from the best beat fresh sweep solutions here).
pub const RESTART_AFTER: u64 = 25;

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
/// 2.73 / 2.50 % with 10 / 16 (`docs/experiments/2026-12-15-belgium-filo2-times.md`). Limited by
/// [`NRR_HEURISTIC_SG_MAX_SHARE`] and [`NRR_HEURISTIC_SG_MAX_CUSTOMERS`].
pub const NRR_HEURISTIC_SG_MIN_TOURS: usize = 16;

/// Largest SG of `nrr-heuristic` that the tour minimum may build, in customers: the sub-solver's
/// distance matrix of a 4,000-customer SG takes 64 MB (128 MB where distances are not integers;
/// one per thread at a time), so tours of thousands of customers cannot make it grow without
/// bound. No instance measured here reaches
/// it (Flanders2's 16-tour SGs hold ~1,900 customers).
pub const NRR_HEURISTIC_SG_MAX_CUSTOMERS: usize = 4000;

/// Share of the customers up to which the tour minimum may grow an SG of `nrr-heuristic`
/// (1/8). With 16 tours everywhere, X-n513-k21 (21 tours of 24) became one or two SGs and went
/// from 0.35 % to 1.60 % at 30 s; with this cap no X instance (n ≤ 1,000) gets SGs beyond the
/// size target, while Flanders2 (cap 3,750) and Brussels2 (2,000) keep their 16 tours.
pub const NRR_HEURISTIC_SG_MAX_SHARE: f64 = 0.125;

/// Customers per call that one SG partition of `nrr-heuristic` serves: a partition is rebuilt
/// every `⌈n / 50,000⌉` calls (every call up to Molise's 50,000, every 20th at 1,000,000). The
/// full build grows with `n` while an iteration recreates 16 SGs whatever `n`: at 1,000,000
/// customers it was half of an iteration's time (perf, two threads); kept, 1.7 → 4.1
/// iterations a second there (`docs/experiments/2026-12-23-million-iterations.md`).
pub const NRR_HEURISTIC_SG_KEEP_PARTITION_PER: usize = 50_000;

/// Fewest candidate SGs of a call that `nrr-heuristic` scores with the learned delegate
/// (`delegate-sisr`) instead of random scores (up to [`DELEGATE_MAX_CANDIDATES`]), also the
/// default of a `by-count` scorer. One thread, seeds 1–3, each beside random of the same seed:
/// where a call has many hundreds to thousands of candidates of which it takes 16, the
/// delegate won every run: a generated 100,000-customer instance (550–599 candidates) at 60 s,
/// 443.87 M against 443.98 M (−0.025 %; two threads −0.021 %);
/// a generated 200,000 (~1,000–1,250) at 60 s, 593 s and on two threads, in 13 of 13
/// settings (−0.011 to −0.024 %), but not on two threads at 593 s, where every candidate is
/// recreated ~100 times: above random in each of three seeds (+0.003 to +0.004 %), hence
/// [`DELEGATE_MAX_RECREATIONS`]. On
/// the 22–125 candidates of Belgium and Italy (Antwerp1 to
/// Molise) it tied random in most settings and lost beyond the spread in a few (Valle-D-Aosta
/// +0.034 % on two threads), so below this count the run is exactly the random-score run
/// (`docs/experiments/2026-12-23-learned-delegate.md`).
pub const DELEGATE_MIN_CANDIDATES: usize = 300;

/// Most candidate SGs of a call that `nrr-heuristic` scores with the learned delegate, also
/// the default of a `by-count` scorer. Its features read every tour once a call (customers
/// are read again only for tours new, moved or recreated since the last call), so its share
/// of the run still grows with the instance while an iteration's work does not. Two threads,
/// 240 s, seeds 1–3, beside random: 500,000 customers 2,325,963,040 against 2,326,270,931
/// (−0.013 %) and 1,000,000 (~5,000 candidates) 4,617,481,939 against 4,617,858,975
/// (−0.008 %); every delegate run below every random run; its scoring share at 1,000,000 is
/// now 5.8 % (was 10 %). Twice the largest count measured; above it the run is random's
/// (`docs/experiments/2026-12-23-learned-delegate.md`, sessions 35–36).
pub const DELEGATE_MAX_CANDIDATES: usize = 10_000;

/// How many times over `nrr-heuristic`'s delegate recreates the candidate SGs before random
/// scores take over for the rest of the run, also the default of a `by-count` scorer
/// (`max_recreations`). On a generated 200,000-customer instance (~1,000–1,250 candidates)
/// the delegate won at 60 s and on one thread at 593 s (at most ~28 recreations per
/// candidate by the end), but lost to random on two threads at 593 s in each of three seeds
/// (~80–100 per candidate): its lead shrinks as every part of the solution gets rebuilt
/// often. 40 lies between, so every run it was measured to win is unchanged. With it, two
/// threads at 593 s on a machine that ran ~3,500 iterations: 900,693,671 against random's
/// 900,840,905 (−0.016 %, seeds 1–3, below random in each, and in a repeat of seed 1);
/// whether the switch itself pays at ~6,000 iterations is not measured
/// (`docs/experiments/2026-12-23-learned-delegate.md`, session 37).
pub const DELEGATE_MAX_RECREATIONS: f64 = 40.0;

/// SISR iterations per SG customer in `nrr-heuristic` (10,000 for a 200-customer SG): fewer
/// engine iterations with deeper sub-solves won over 5, 10 and 20 per customer at 10 s.
pub const NRR_HEURISTIC_SISR_PER_CUSTOMER: f64 = 50.0;

/// Cooling over the run of `nrr-heuristic`'s sub-solver: a sub-problem cut at progress `p`
/// anneals at the SISR temperatures times `0.1^p`, so that late sub-solves search near their
/// warm start instead of re-heating it. X-n502/627/801/936/1001 at 30 s (seed 1, 2 threads),
/// mean gap with factor 1 / 0.3 / 0.1 / 0.03: 0.64 / 0.48 / 0.41 / 0.52 %; Flanders2 and
/// Leuven2 at 60 s unchanged within a run's noise (3.73 → 3.80 %, 2.63 → 2.81 %)
/// (`docs/experiments/2026-12-16-run-cooling.md`).
const NRR_HEURISTIC_RUN_COOLING: f64 = 0.1;

/// How much costlier than savings (both improved by the granular local search) the sweep's
/// start of `nrr-heuristic` may be and still be kept. The SG search keeps the shape of its start;
/// where the sweep's petals are nearly as cheap as savings' compact tours, they end far better.
/// At 60 s, seed 1, 2 threads, the sweep start against savings (cost ratio of the starts in
/// brackets): Leuven2 1.31 % (3 seeds) vs 2.41 % (1.016), Ghent2 2.45 vs 2.75 (1.023), Brussels2
/// 2.08 vs 3.26 (1.114), Leuven1 0.25 vs 0.42 (1.130), Antwerp2 1.26 vs 1.34 (1.139); Antwerp1
/// 0.36 vs 0.32 (1.156), Ghent1 0.43 vs 0.39 (1.172), Flanders2 5.64 vs 3.65 (1.176). Brussels1
/// (1.20) and Flanders1 (1.23) keep savings. All 32 X instances with n ≥ 501 (ratios 0.99–1.13)
/// take the sweep: 30 s mean gap 0.470 → 0.467 % with `init.construction.kind=sweep`, 0.560 %
/// with this preset (one seed each; `docs/experiments/2026-12-16-petal-starts.md`).
const NRR_HEURISTIC_SWEEP_WITHIN: f64 = 0.15;

/// Largest instance, in customers, on which `nrr-heuristic` builds the sweep's start beside the
/// savings starts: the largest measured where it pays (Belgium, up to 30,000 customers: kept and
/// better on Leuven2, Antwerp2, Ghent2, Brussels2). Above it the sweep's start was never worth
/// its time: not kept on Molise (50,000; 1.1 s of a 7 s start), kept and beaten by savings on a
/// generated 100,000-customer instance (`docs/results/gen100k-radial`), and on a generated
/// 1,000,000-customer one, built beside the savings starts, it took a thread from their local
/// search: 4,639,937,899 at 60 s instead of 4,621,863,422
/// (`docs/experiments/2026-12-21-italy-filo2.md`).
const NRR_HEURISTIC_SWEEP_MAX_CUSTOMERS: usize = 30_000;

/// Fewest customers per route (on average) for which `nrr-heuristic` removes routes from its
/// start by ejection chains (`FewerRoutes`: a route fewer, improved by the local search, kept
/// while it costs less than the start). On long routes a run keeps about its start's count:
/// an SG of 16 routes of ~90 customers seldom has the room to close one. Ghent2 (99.9 % of its
/// capacity used) ended with 111 routes from the savings and sweep starts, one above the bound
/// that FILO2 and the BKS reach; its start with 110 routes is 0.3 % cheaper. On short routes the
/// search closes surplus routes itself (X-n524-k153 starts with 175 and ends with 155 either
/// way), and the chains' start is only another start. Seed 1 at FILO2's short-run times, with
/// and without the removal (one thread: side by side, with `max_increase = 0.02`, which gives
/// these instances the same starts; two threads: one after the other):
/// Ghent2 (91 per route) 2.18 → 1.58 % on one thread (seed 2: 2.23 → 1.63), 1.79 → 1.50 % on
/// two; Brussels2 (82) 2.09 → 1.85 / 1.71 → 1.34 %; Flanders2 (116) 1.84 → 1.58 / 1.33 → 1.27 %;
/// but Antwerp2 (58) 0.94 → 1.07 / 0.82 → 1.03 % (back at 121 routes from 120) and Leuven1 (15)
/// 0.24 → 0.42 / 0.21 → 0.30 %; the 18 X instances of n ≥ 501 whose start it changes (≤ 40 per
/// route) 0.423 → 0.429 % on one thread, within seed noise
/// (`docs/experiments/2026-12-21-one-core.md`).
const NRR_HEURISTIC_FEWER_ROUTES_MIN_ROUTE_CUSTOMERS: f64 = 70.0;

/// Largest instance, in customers, whose start `nrr-heuristic` reduces by ejection chains: the
/// largest measured (Belgium); each route removed costs a local search of the whole instance.
const NRR_HEURISTIC_FEWER_ROUTES_MAX_CUSTOMERS: usize = 30_000;

/// Ruins of `nrr-heuristic`'s sub-solver that grow with long tours: the SISR string length and
/// mean ruin size (10 and 10) are scaled up to a quarter of the SG's mean tour length (no change
/// on tours of up to 40 customers, e.g. every X instance). At 60 s, seed 1, with the sweep start:
/// Leuven2 1.41 → 1.01 %, Ghent2 2.45 → 2.28, Antwerp2 1.26 → 1.07, Brussels2 2.08 → 2.15;
/// Flanders2 (savings start) 3.65 → 3.36 %. Fixed strings of 20 / 30 on Leuven2: 1.94 / 2.32 %
/// (10: 2.33).
const NRR_HEURISTIC_STRING_SHARE: f64 = 0.25;

/// Radial weight of `nrr-heuristic`'s savings start over long candidate lists
/// ([`NRR_HEURISTIC_SAVINGS_NEIGHBOURS`]); with [`NRR_HEURISTIC_SAVINGS_SHORT_MU`] over the
/// problem's 40 neighbours, each start is built and improved by the granular local search, and
/// the cheaper kept (before the sweep's start is weighed against it). Paessens' term
/// `μ · |d(0, i) − d(0, j)|` favours links that run away from the depot, so the tours become
/// petals like those of the best known solutions. After the local search, μ = 1 over 1,000
/// neighbours gave the cheapest start on all 10 Belgium instances but Brussels2 and Flanders2
/// (μ = 2 there), on Molise, Valle-D-Aosta and a generated 100k; classic savings (μ = 0, the
/// preset's third start until 2026-12-23) was cheapest on none of them and on a uniform 20k
/// only, by 0.012 % (`docs/experiments/2026-12-23-savings-heaps.md`).
const NRR_HEURISTIC_SAVINGS_MU: f64 = 1.0;

/// The third radial weight of `nrr-heuristic`'s savings starts, over the problem's 40 nearest
/// neighbours only: with long lists its bonus links customers near the depot to far ones
/// (plain savings on Flanders2 7,419,127 with 40 neighbours, 26,190,511 with 1,000; Molise
/// 151,371,346 with 1,000). Its start was the cheapest on Flanders2 (7.34 % above the BKS after
/// the local search, classic savings 8.24 %); Flanders2 at 154 s: 1.42 % from the μ = 2
/// start, 2.19 % from μ = 1, 2.66 % from classic savings (seed 1, 2026-12-17).
const NRR_HEURISTIC_SAVINGS_SHORT_MU: f64 = 2.0;

/// Largest instance that gets `nrr-heuristic`'s second savings start
/// ([`NRR_HEURISTIC_SAVINGS_SHORT_MU`]): it was the cheapest only where routes are long
/// (Brussels2, Flanders2: 15,000 and 30,000 customers), 3.5 % dearer on Valle-D-Aosta, 5.8 % on
/// Molise, 1.1 % on a generated mixed 100k after the local search; at 1,000,000 customers
/// it held a thread for ~30 s after the cheaper start was done: first solution 85.6 → 56.4 s
/// on two threads, 148 → 67 s on one (same start).
const NRR_HEURISTIC_EXTRA_STARTS_MAX_CUSTOMERS: usize = 30_000;

/// Candidate neighbours per customer of `nrr-heuristic`'s savings start of weight
/// [`NRR_HEURISTIC_SAVINGS_MU`] (the problem's lists hold 40). Where towns hold hundreds of
/// customers and a route ~25 (FILO2's Italy instances), 40 neighbours leave routes half full
/// that no listed pair can join. Plain savings (μ = 0) on Molise with 40 / 100 / 250 / 500 /
/// 1,000 neighbours: 116,455,057 / 114,805,710 / 114,178,022 / 113,584,304 / 112,705,877 /
/// 112,306,550 (2,091 → 2,017 routes); Valle-D-Aosta 22,611,716 → 21,911,391 (822 → 801
/// routes); on the 32 X instances with n ≥ 501 (all pairs) −0.0 to −1.9 %; on Belgium
/// within ±0.2 % except Ghent2 (−0.7 %). One thread at FILO2's short-run time, FILO2 started
/// beside it, mean of seeds 1–3: Molise 113,000,726 with 40 neighbours (2026-12-21; FILO2
/// 111,704,784 at the same second), 111,291,596 with 1,000 (FILO2 111,659,615); Valle-D-Aosta
/// 21,799,824 (21,753,690), 21,692,527 (21,744,893). The first solution comes later (one
/// thread, Molise: 23.5 s instead of 7–18 s; 11.6 s since the pairs are merged from
/// per-customer heaps and μ = 0 is gone) and the construction peaks at 0.74 GiB there (was
/// 1.1; `docs/experiments/2026-12-22-wide-savings.md`, `2026-12-23-savings-heaps.md`).
const NRR_HEURISTIC_SAVINGS_NEIGHBOURS: usize = 1000;

/// Most candidate pairs of `nrr-heuristic`'s long-list savings start: `n · k` up to 50
/// million (about half of them kept, each a 4-byte id and, while its weight merges, 16
/// bytes), so instances of up to 50,000 customers get the full
/// [`NRR_HEURISTIC_SAVINGS_NEIGHBOURS`] and a 1,000,000-customer one 50.
const NRR_HEURISTIC_SAVINGS_MAX_PAIRS: usize = 50_000_000;

/// Warm-up of `nrr-heuristic`'s sub-solver: sub-problems cut in the first 10 % of the run get
/// a share of the SISR budget that grows with the progress (1/16 at the start). Where an engine
/// iteration of full sub-solves takes 12–20 s (Brussels2, Flanders2), the first improvement
/// otherwise came after 10 % of FILO2's time.
const NRR_HEURISTIC_WARM_UP: f64 = 0.1;

/// Deeper sub-solves in long runs of `nrr-heuristic`: above 60 s per thousand customers, the
/// SISR budget per customer grows with the time budget (power 1: 500 per customer for a
/// 1,000-customer instance at 600 s). The same 50 per customer repeated over a long run stalls:
/// X-n1001-k43 at 300 s, one thread, seed 1, with 50 / 125 / 250 / 500 per customer: 0.72 /
/// 0.38 / 0.28 / 0.32 %; X-n627-k43 with 50 / 250: 0.45 / 0.27 %. Scaled per customer of the
/// instance, so runs of at most a minute per thousand customers (X at 30 s, Belgium at
/// FILO2's times) keep the tuned budget. Seed 1, 2 threads: X-n502/627/801/936/1001 at 600 s
/// 0.417 → 0.194 % mean gap; the 32 X instances with n ≥ 501 at FILO2's short-run times 0.493 →
/// 0.453 % (`docs/experiments/2026-12-17-deepening.md`).
const NRR_HEURISTIC_DEEPEN_AFTER_S: f64 = 60.0;

/// Largest instance, in customers, that `nrr-heuristic` anneals whole on one thread: one SG of
/// every tour, searched by one SISR anneal whose temperature falls once over the run
/// (`whole_run_anneal`; each engine iteration carries the anneal on), instead of SGs of 200
/// re-annealed from a high temperature in every engine iteration. SGs run in parallel; on one
/// thread they buy nothing but shorter insertion scans. One thread at FILO2's short-run times,
/// 12 X instances of 513–1,000 customers: mean gap 0.533 % with SGs (seed 1), 0.466 / 0.474 %
/// annealed whole (seeds 1 / 2), FILO2 started beside it 0.517 % at the same second. Leuven1
/// and Leuven2 (3,000 customers, one thread, seed 1) were worse annealed whole: 0.350 → 0.501 %,
/// 1.203 → 1.409 % (`docs/experiments/2026-12-21-one-core.md`).
const NRR_HEURISTIC_ONE_THREAD_WHOLE_UP_TO: usize = 1000;

/// SG size of `nrr`: the paper's `n_target = 100`.
pub const NRR_SG_TARGET: usize = 100;

impl Preset {
    /// Every preset, in the order of the list above.
    pub const ALL: [Preset; 5] = [
        Preset::Savings,
        Preset::Sweep,
        Preset::Rr,
        Preset::NrrHeuristic,
        Preset::Nrr,
    ];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Savings => "savings",
            Preset::Sweep => "sweep",
            Preset::Rr => "rr",
            Preset::NrrHeuristic => "nrr-heuristic",
            Preset::Nrr => "nrr",
        }
    }

    /// The configuration.
    pub fn config(self) -> SolverConfig {
        let savings = InitConfig::default();
        match self {
            Preset::Savings => SolverConfig::construction(savings),
            Preset::Sweep => SolverConfig::construction(InitConfig {
                construction: Construction::Sweep(SweepParams::default()),
                ..InitConfig::default()
            }),
            Preset::Rr => SolverConfig::with_search(
                savings,
                loop_of(
                    SubGraphsConfig::TourKnn(TourKnnParams::default()),
                    ScorerConfig::Random,
                    SelectorConfig::Multi(MultiParams {
                        count: 8,
                        temperature: 1.0,
                    }),
                    RecreateConfig::BestInsertion(BestInsertionParams {
                        order: InsertionOrder::FarthestFirst,
                    }),
                ),
            ),
            Preset::NrrHeuristic => SolverConfig::with_search(
                InitConfig {
                    construction: Construction::Savings(SavingsParams {
                        mu: RadialWeights::One(NRR_HEURISTIC_SAVINGS_MU),
                        neighbours: Some(NRR_HEURISTIC_SAVINGS_NEIGHBOURS),
                        max_pairs: Some(NRR_HEURISTIC_SAVINGS_MAX_PAIRS),
                        ..SavingsParams::default()
                    }),
                    extra_starts: vec![Construction::Savings(SavingsParams {
                        mu: RadialWeights::One(NRR_HEURISTIC_SAVINGS_SHORT_MU),
                        ..SavingsParams::default()
                    })],
                    extra_starts_max_customers: Some(NRR_HEURISTIC_EXTRA_STARTS_MAX_CUSTOMERS),
                    local_search: Some(GranularParams::default()),
                    alternative: Some(AlternativeConfig::new(
                        Construction::Sweep(SweepParams::default()),
                        AlternativeParams {
                            within: NRR_HEURISTIC_SWEEP_WITHIN,
                            max_customers: Some(NRR_HEURISTIC_SWEEP_MAX_CUSTOMERS),
                        },
                    )),
                    fewer_routes: Some(FewerRoutesParams {
                        max_customers: Some(NRR_HEURISTIC_FEWER_ROUTES_MAX_CUSTOMERS),
                        min_route_customers: NRR_HEURISTIC_FEWER_ROUTES_MIN_ROUTE_CUSTOMERS,
                        ..FewerRoutesParams::default()
                    }),
                    ..savings
                },
                loop_of(
                    SubGraphsConfig::Adjacency(AdjacencyParams {
                        target: NRR_HEURISTIC_SG_TARGET,
                        min_tours: NRR_HEURISTIC_SG_MIN_TOURS,
                        max_customers: Some(NRR_HEURISTIC_SG_MAX_CUSTOMERS),
                        max_share: NRR_HEURISTIC_SG_MAX_SHARE,
                        one_thread_whole_up_to: Some(NRR_HEURISTIC_ONE_THREAD_WHOLE_UP_TO),
                        keep_partition_per: Some(NRR_HEURISTIC_SG_KEEP_PARTITION_PER),
                        ..AdjacencyParams::default()
                    }),
                    nrr_heuristic_scorer(),
                    SelectorConfig::Disjoint(DisjointParams { max: 16 }),
                    RecreateConfig::Sisr(SisrParams {
                        iterations: IterationBudget::PerCustomer(NRR_HEURISTIC_SISR_PER_CUSTOMER),
                        run_cooling: NRR_HEURISTIC_RUN_COOLING,
                        string_share: NRR_HEURISTIC_STRING_SHARE,
                        warm_up: NRR_HEURISTIC_WARM_UP,
                        deepen_after: NRR_HEURISTIC_DEEPEN_AFTER_S,
                        whole_run_anneal: true,
                        ..SisrParams::default()
                    }),
                ),
            ),
            Preset::Nrr => SolverConfig::with_search(
                savings,
                loop_of(
                    SubGraphsConfig::Sweep(SweepSgParams {
                        target: NRR_SG_TARGET,
                        ..SweepSgParams::default()
                    }),
                    ScorerConfig::Potential(PotentialParams::default()),
                    SelectorConfig::Disjoint(DisjointParams { max: 16 }),
                    RecreateConfig::Pomo(PomoParams::default()),
                ),
            ),
        }
    }
}

/// The scorer of `nrr-heuristic`: with the feature `neural` (the `nrr` binary, the Python
/// package), the shipped delegate model on calls with [`DELEGATE_MIN_CANDIDATES`] to
/// [`DELEGATE_MAX_CANDIDATES`] SGs and random scores on the others; without it, random scores
/// on every call.
fn nrr_heuristic_scorer() -> ScorerConfig {
    if cfg!(feature = "neural") {
        ScorerConfig::ByCount {
            min_candidates: DELEGATE_MIN_CANDIDATES,
            max_candidates: DELEGATE_MAX_CANDIDATES,
            max_recreations: DELEGATE_MAX_RECREATIONS,
            few: Box::new(ScorerConfig::Random),
            many: Box::new(ScorerConfig::Delegate(DelegateParams::default())),
        }
    } else {
        ScorerConfig::Random
    }
}

/// The loop shared by the presets: simulated annealing, restart from the best after
/// [`RESTART_AFTER`] iterations, the engine's tabu tenure.
fn loop_of(
    subgraphs: SubGraphsConfig,
    scorer: ScorerConfig,
    selector: SelectorConfig,
    recreate: RecreateConfig,
) -> SearchConfig {
    SearchConfig {
        tabu_tenure: nrr_core::Engine::DEFAULT_TABU_TENURE,
        subgraphs,
        scorer,
        selector,
        recreate,
        acceptance: AcceptanceConfig::default(),
        restart: Some(RestartConfig {
            after: RESTART_AFTER,
            from: RestartFrom::Best,
        }),
    }
}

impl fmt::Display for Preset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Preset {
    type Err = ConfigError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Preset::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| ConfigError::UnknownPreset {
                name: s.to_string(),
            })
    }
}
