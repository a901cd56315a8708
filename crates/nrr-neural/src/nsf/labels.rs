//! Training data for the neural scoring function: every candidate SG of sampled iterations,
//! labelled with the improvement its recreation achieves.

use super::features::{NodeGraph, SG_FEATURES, sg_features};
use nrr_core::{
    Problem, Recreate, ScoreContext, Scorer, SolverRng, StrategyError, SubGraph, SubProblem,
    WorkingSolution,
};
use nrr_heuristics::PotentialScorer;
use rand::SeedableRng;

/// The labelled SGs of one run (one instance), in the order they were scored.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LabelledSgs {
    /// Index of the labelled iteration each SG belongs to (0, 1, … per run).
    pub group: Vec<i64>,
    /// Engine iteration of each SG's scoring call.
    pub iteration: Vec<i64>,
    /// `[sgs, SG_FEATURES.len()]` meta features.
    pub features: Vec<f32>,
    /// Members of all SGs concatenated (node ids); SG `i` is `members[offsets[i]..offsets[i+1]]`.
    pub members: Vec<i64>,
    /// `sgs + 1` offsets into `members`.
    pub offsets: Vec<i64>,
    /// Cost before − cost after recreating the SG (its own tours only), in instance units.
    pub gain: Vec<f64>,
    /// Cost of the current solution divided by the number of customers at that call: the
    /// unit `gain` is normalised by for training.
    pub cost_per_customer: Vec<f64>,
    /// The SG's cost before recreation.
    pub sg_cost: Vec<f64>,
    /// The score the wrapped scorer gave (what the engine used to select).
    pub inner_score: Vec<f64>,
    /// Number of labelled iterations so far.
    pub groups: usize,
}

impl LabelledSgs {
    /// Number of labelled SGs.
    pub fn len(&self) -> usize {
        self.gain.len()
    }

    /// Whether nothing was labelled.
    pub fn is_empty(&self) -> bool {
        self.gain.is_empty()
    }
}

/// Which scoring calls are labelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LabelSchedule {
    /// Label the call of every `every`-th iteration (from 0).
    pub every: u64,
    /// Stop labelling after this many labelled iterations.
    pub max_groups: usize,
}

/// Why a labelled iteration failed (the scoring call, and with it the run, then fails).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LabelError {
    /// The labelling recreate returned an error.
    #[error("the labelling recreate `{name}` failed: {source}")]
    Recreate {
        /// The recreate's name.
        name: String,
        /// Its error.
        #[source]
        source: StrategyError,
    },
    /// The labelling recreate returned another number of solutions than it was given SGs.
    #[error("the labelling recreate `{name}` returned {solutions} solutions for {sgs} SGs")]
    Count {
        /// The recreate's name.
        name: String,
        /// Solutions returned.
        solutions: usize,
        /// SGs given.
        sgs: usize,
    },
}

/// A [`Scorer`] that scores with another scorer and, on scheduled calls, also recreates every
/// candidate SG with `labeller` and records the SG's features and achieved improvement.
///
/// The labelling uses its own random stream (seeded from `seed` and the iteration), so the
/// engine's search follows the wrapped scorer's decisions alone. A failure of either the
/// wrapped scorer or the labelling recreate is the scoring call's error ([`LabelError`] for the
/// labeller), which ends the run. Lend the scorer to the engine (`with_scorer(&mut scorer)`)
/// and take the labelled SGs afterwards with [`Self::into_data`].
pub struct LabellingScorer<'a> {
    inner: Box<dyn Scorer + 'a>,
    labeller: Box<dyn Recreate + 'a>,
    graph: NodeGraph,
    signals: PotentialScorer,
    schedule: LabelSchedule,
    seed: u64,
    data: LabelledSgs,
}

impl<'a> LabellingScorer<'a> {
    /// Labels the SGs of `problem` (whose node graph is `graph`) with `labeller`, scoring with
    /// `inner`.
    pub fn new(
        inner: Box<dyn Scorer + 'a>,
        labeller: Box<dyn Recreate + 'a>,
        graph: NodeGraph,
        schedule: LabelSchedule,
        seed: u64,
    ) -> Self {
        Self {
            inner,
            labeller,
            graph,
            signals: PotentialScorer::default(),
            schedule,
            seed,
            data: LabelledSgs::default(),
        }
    }

    /// The SGs labelled so far.
    pub fn data(&self) -> &LabelledSgs {
        &self.data
    }

    /// The SGs labelled, once the run is over.
    pub fn into_data(self) -> LabelledSgs {
        self.data
    }

    fn label(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        features: Vec<f32>,
        inner_scores: &[f64],
    ) -> Result<(), LabelError> {
        // Cut at the run's progress, as the engine cuts the SGs it recreates, so a recreate
        // that adapts to it (SISR's warm-up and run cooling) labels with the budget and the
        // temperatures the run's own recreate has at this point.
        let batch: Vec<SubProblem> = subgraphs
            .iter()
            .map(|g| SubProblem::new(problem, state, g).with_progress(context.progress))
            .collect();
        let mut rng = SolverRng::seed_from_u64(self.seed ^ context.iteration.wrapping_mul(0x9e37));
        let solutions = self
            .labeller
            .recreate(&batch, None, &mut rng)
            .map_err(|source| LabelError::Recreate {
                name: self.labeller.name().to_string(),
                source,
            })?;
        if solutions.len() != batch.len() {
            return Err(LabelError::Count {
                name: self.labeller.name().to_string(),
                solutions: solutions.len(),
                sgs: batch.len(),
            });
        }
        let sink = &mut self.data;
        let group = sink.groups as i64;
        sink.groups += 1;
        let per_customer = state.cost() / problem.instance().num_customers().max(1) as f64;
        sink.features.extend_from_slice(&features);
        if sink.offsets.is_empty() {
            sink.offsets.push(0);
        }
        for (i, (sub, sol)) in batch.iter().zip(&solutions).enumerate() {
            let after = match sol.validate(sub.instance()) {
                Ok(()) => sol.cost(sub.instance()).min(sub.current_cost()),
                Err(_) => sub.current_cost(),
            };
            sink.members
                .extend(sub.global_ids().iter().map(|&c| i64::from(c)));
            let end = sink.members.len() as i64;
            sink.offsets.push(end);
            sink.group.push(group);
            sink.iteration.push(context.iteration as i64);
            sink.gain.push(sub.current_cost() - after);
            sink.cost_per_customer.push(per_customer);
            sink.sg_cost.push(sub.current_cost());
            sink.inner_score.push(inner_scores[i]);
        }
        debug_assert_eq!(sink.features.len(), sink.gain.len() * SG_FEATURES.len());
        Ok(())
    }
}

impl Scorer for LabellingScorer<'_> {
    fn name(&self) -> &str {
        "labelling"
    }

    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        let scores = self.inner.score(problem, state, subgraphs, context, rng)?;
        let features = sg_features(
            problem,
            state,
            subgraphs,
            context,
            &self.graph,
            &mut self.signals,
        );
        // Scores of another count are the engine's to report (a broken contract); unlabelled.
        if scores.len() == subgraphs.len()
            && self.data.groups < self.schedule.max_groups
            && context.iteration.is_multiple_of(self.schedule.every.max(1))
        {
            self.label(problem, state, subgraphs, context, features, &scores)?;
        }
        Ok(scores)
    }

    fn observe(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        outcomes: &[nrr_core::SgOutcome],
    ) {
        self.inner.observe(problem, state, subgraphs, outcomes);
    }
}
