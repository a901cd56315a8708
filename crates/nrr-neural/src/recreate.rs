//! [`PomoRecreate`]: the engine's recreate step by POMO rollouts.

use crate::error::{NeuralError, Result};
use crate::model::PomoModel;
use crate::rollout::{Decoding, FrameInstance, Job, RolloutStats, RolloutTour, run_jobs};
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{DEPOT, Instance, NodeId, Recreate, Solution, SolverRng, StrategyError, SubProblem};
use nrr_heuristics::recreate::LocalSearchPolish;
use rand::seq::index;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// Maps an instance into the model's frame: the bounding box of depot and customers is moved
/// to the origin and scaled by its larger side (aspect ratio kept), so every coordinate lies in
/// `[0, 1]`; demands stay integers (the model sees demand / capacity).
///
/// Fails for instances without coordinates (explicit distance matrices).
pub fn to_frame(instance: &Instance) -> Result<FrameInstance> {
    if !instance.has_coordinates() {
        return Err(NeuralError::Unsupported {
            name: instance.name().to_string(),
            message: "it has no coordinates (explicit distance matrix)".into(),
        });
    }
    let pts = instance.coords();
    let (mut lo_x, mut lo_y) = (f64::INFINITY, f64::INFINITY);
    let (mut hi_x, mut hi_y) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in pts {
        lo_x = lo_x.min(p.x);
        lo_y = lo_y.min(p.y);
        hi_x = hi_x.max(p.x);
        hi_y = hi_y.max(p.y);
    }
    let side = (hi_x - lo_x).max(hi_y - lo_y);
    let scale = if side > 0.0 { side } else { 1.0 };
    let map = |i: usize| {
        let p = pts[i];
        [
            (((p.x - lo_x) / scale) as f32).clamp(0.0, 1.0),
            (((p.y - lo_y) / scale) as f32).clamp(0.0, 1.0),
        ]
    };
    Ok(FrameInstance {
        depot: map(0),
        customers: (1..pts.len()).map(map).collect(),
        demands: instance.demands()[1..].to_vec(),
        capacity: instance.capacity(),
    })
}

/// The 8 symmetries of the unit square applied to depot and customers, in the order of the
/// training code: `(x,y), (1−x,y), (x,1−y), (1−x,1−y), (y,x), (1−y,x), (y,1−x), (1−y,1−x)`.
pub fn augment8(frame: &FrameInstance) -> Vec<FrameInstance> {
    let maps: [fn([f32; 2]) -> [f32; 2]; 8] = [
        |[x, y]| [x, y],
        |[x, y]| [1.0 - x, y],
        |[x, y]| [x, 1.0 - y],
        |[x, y]| [1.0 - x, 1.0 - y],
        |[x, y]| [y, x],
        |[x, y]| [1.0 - y, x],
        |[x, y]| [y, 1.0 - x],
        |[x, y]| [1.0 - y, 1.0 - x],
    ];
    maps.iter()
        .map(|f| FrameInstance {
            depot: f(frame.depot),
            customers: frame.customers.iter().map(|&c| f(c)).collect(),
            ..frame.clone()
        })
        .collect()
}

/// Splits a rollout's node sequence at the depot visits into routes.
pub fn tour_to_solution(tour: &[u32]) -> Solution {
    let routes = tour
        .split(|&v| v == DEPOT)
        .filter(|r| !r.is_empty())
        .map(|r| r.to_vec())
        .collect();
    Solution::new(routes)
}

/// Keeps the `k` cheapest rollouts of `ranked`, cheapest first, dropping rollouts that repeat
/// an already kept cost (in practice the same tours from another start or symmetry).
fn cheapest_distinct(ranked: &mut Vec<(f64, &RolloutTour)>, k: usize) {
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
    ranked.dedup_by(|b, a| b.0 == a.0);
    ranked.truncate(k);
}

/// Length of a node sequence (depot-to-depot pieces included) under the instance's metric.
fn tour_cost(instance: &Instance, tour: &[NodeId]) -> f64 {
    tour.windows(2).map(|w| instance.dist(w[0], w[1])).sum()
}

/// Recreates each ruined sub-graph with POMO rollouts of an exported model.
///
/// For every sub-problem: map it into the model's frame ([`to_frame`]), optionally make the 8
/// symmetric copies ([`augment8`]), run the rollouts (greedy from each start customer, or
/// sampled), evaluate every rollout with the sub-instance's own metric (e.g. CVRPLIB's rounded
/// distances, not the normalised frame) and keep the cheapest. With
/// [`PomoParams::polish`]` = k` the `k` cheapest rollouts are first improved by a
/// local search ([`LocalSearchPolish`]) and the cheapest result is kept (off by default: the
/// paper's recreate is the model alone).
///
/// **Improvement step:** when the best rollout is not strictly cheaper than the sub-graph's
/// current tours, the current tours are returned unchanged ([`SubProblem::current`]). A weak
/// model therefore never makes a sub-graph worse, and the engine's acceptance sees gain 0
/// instead of a loss; the price is that a worse-but-different tour set is never proposed
/// (which simulated annealing could have accepted). The same fallback is used for
/// sub-problems whose rollouts did not finish before the deadline, and (defensively) for any
/// rollout that failed the feasibility check, so every returned solution is feasible.
///
/// All sub-problems of one call are decoded together: jobs are sorted by size and packed into
/// decoder batches of at most [`PomoParams::batch_rollouts`] rollouts, padding the
/// node and rollout axes (padding is masked, so it does not change the result).
///
/// Deterministic for a given rng state (greedy decoding draws nothing from the rng unless
/// [`PomoParams::starts`] asks for fewer starts than customers).
#[derive(Debug)]
pub struct PomoRecreate {
    model: PomoModel,
    params: PomoParams,
    stats: RolloutStats,
    polish_time: Duration,
}

/// Parameters of [`PomoRecreate`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PomoParams {
    /// The model, not empty: a shipped model's name (e.g. `pomo-n100`, the default) or the path
    /// prefix of `<prefix>.json` and its two ONNX graphs, as the caller's model finder resolves
    /// it (`nrr_config::Resources`; [`PomoRecreate::new`] takes the loaded model).
    pub model: String,
    /// Start customers per sub-problem, at least 1, drawn from the rng without replacement;
    /// all when absent (default), and a count at least the number of customers means all.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub starts: Option<usize>,
    /// Sampled decoding with this many rollouts per sub-problem (and per augmented copy), at
    /// least 1, their start customers cycling through the starts; greedy decoding, one rollout
    /// per start customer, when absent (default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Also decode the 8 symmetric copies of every sub-problem (×8 the work; default off).
    pub augment: bool,
    /// Improve the `k` cheapest distinct rollouts of every sub-problem with a local search
    /// (relocate, swap, 2-opt, 2-opt*; [`LocalSearchPolish`]) before choosing; 0 (the default)
    /// keeps the model's tours as they are.
    pub polish: usize,
    /// Most rollouts per decoder call, at least 1 (memory, not results; default
    /// [`PomoRecreate::DEFAULT_BATCH_ROLLOUTS`]); a single sub-problem copy always fits.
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
            batch_rollouts: PomoRecreate::DEFAULT_BATCH_ROLLOUTS,
        }
    }
}

impl Params for PomoParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        if self.model.is_empty() {
            return Err(c.fail("model", "must name a model"));
        }
        if let Some(k) = self.starts {
            c.at_least("starts", k as u64, 1)?;
        }
        if let Some(n) = self.samples {
            c.at_least("samples", n as u64, 1)?;
        }
        c.at_least("batch_rollouts", self.batch_rollouts as u64, 1)
    }
}

impl PomoRecreate {
    /// Default size of one decoder batch, in rollouts.
    pub const DEFAULT_BATCH_ROLLOUTS: usize = 1600;

    /// The recreate of `model` with `params` (their `model` names it; it is not read here), or
    /// the first value out of range.
    pub fn new(model: PomoModel, params: PomoParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            model,
            params,
            stats: RolloutStats::default(),
            polish_time: Duration::ZERO,
        })
    }

    /// Its parameters.
    pub fn params(&self) -> &PomoParams {
        &self.params
    }

    /// The decoding its parameters ask for.
    fn decoding(&self) -> Decoding {
        match self.params.samples {
            Some(_) => Decoding::Sampling,
            None => Decoding::Greedy,
        }
    }

    /// The model.
    pub fn model(&self) -> &PomoModel {
        &self.model
    }

    /// Counters and times of all rollouts run so far.
    pub fn stats(&self) -> &RolloutStats {
        &self.stats
    }

    /// Time spent in the local search of [`PomoParams::polish`] so far.
    pub fn polish_time(&self) -> Duration {
        self.polish_time
    }

    /// The start customers (sub-instance ids) of one sub-problem's rollouts.
    fn rollout_starts(&self, n: usize, rng: &mut SolverRng) -> Vec<u32> {
        let k = self.params.starts.map_or(n, |k| k.min(n));
        let starts: Vec<u32> = if k == n {
            (1..=n as u32).collect()
        } else {
            let mut s: Vec<u32> = index::sample(rng, n, k)
                .into_iter()
                .map(|i| i as u32 + 1)
                .collect();
            s.sort_unstable();
            s
        };
        match self.decoding() {
            Decoding::Greedy => starts,
            Decoding::Sampling => (0..self.params.samples.unwrap_or(1))
                .map(|r| starts[r % k])
                .collect(),
        }
    }

    /// The cheapest rollout of each sub-problem (after the local search, with
    /// [`PomoParams::polish`]) with its cost under the sub-instance's metric, without
    /// the fallback to the current tours: `None` for sub-problems of fewer than two
    /// customers (nothing to decide) and for those not finished before `deadline`. Every
    /// returned solution has passed [`Solution::validate`].
    pub fn best_rollouts(
        &mut self,
        batch: &[SubProblem],
        deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Result<Vec<Option<(Solution, f64)>>> {
        let mut frames: Vec<(usize, Vec<FrameInstance>, Vec<u32>)> = Vec::new();
        for (i, sub) in batch.iter().enumerate() {
            let n = sub.instance().num_customers();
            if n < 2 {
                continue;
            }
            let frame = to_frame(sub.instance())?;
            let copies = if self.params.augment {
                augment8(&frame)
            } else {
                vec![frame]
            };
            let starts = self.rollout_starts(n, rng);
            frames.push((i, copies, starts));
        }
        let mut jobs = Vec::new();
        let mut owner = Vec::new();
        for (i, copies, starts) in &frames {
            for copy in copies {
                jobs.push(Job {
                    instance: copy,
                    starts: starts.clone(),
                });
                owner.push(*i);
            }
        }
        let decoding = self.decoding();
        let tours = run_jobs(
            &mut self.model,
            &jobs,
            decoding,
            self.params.batch_rollouts,
            deadline,
            rng,
            &mut self.stats,
        )?;

        let keep = self.params.polish.max(1);
        let mut ranked: Vec<Vec<(f64, &RolloutTour)>> = vec![Vec::new(); batch.len()];
        for (&i, job_tours) in owner.iter().zip(&tours) {
            let Some(job_tours) = job_tours else { continue };
            let inst = batch[i].instance();
            for tour in job_tours {
                ranked[i].push((tour_cost(inst, tour), tour));
            }
        }
        let t0 = Instant::now();
        let out = batch
            .iter()
            .zip(&mut ranked)
            .map(|(sub, ranked)| {
                cheapest_distinct(ranked, keep);
                let inst = sub.instance();
                let polisher = (self.params.polish > 0 && !ranked.is_empty())
                    .then(|| LocalSearchPolish::new(inst));
                let mut best: Option<(Solution, f64)> = None;
                for &(cost, tour) in ranked.iter() {
                    let sol = tour_to_solution(tour);
                    if let Err(e) = sol.validate(inst) {
                        debug_assert!(false, "infeasible POMO rollout: {e}");
                        continue;
                    }
                    let (sol, cost) = match &polisher {
                        Some(p) => p.polish(&sol),
                        None => (sol, cost),
                    };
                    if best.as_ref().is_none_or(|(_, c)| cost < *c) {
                        best = Some((sol, cost));
                    }
                }
                best
            })
            .collect();
        if self.params.polish > 0 {
            self.polish_time += t0.elapsed();
        }
        Ok(out)
    }

    /// The recreation of each sub-problem, in order: its best rollout when strictly cheaper
    /// than its current tours, else the current tours (see the type's documentation).
    pub fn recreate_all(
        &mut self,
        batch: &[SubProblem],
        deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Result<Vec<Solution>> {
        let best = self.best_rollouts(batch, deadline, rng)?;
        Ok(batch
            .iter()
            .zip(best)
            .map(|(sub, best)| {
                let current = sub.current_cost();
                match best {
                    Some((sol, cost)) if cost < current - 1e-9 * current.abs().max(1.0) => sol,
                    _ => sub.current().clone(),
                }
            })
            .collect())
    }
}

impl Recreate for PomoRecreate {
    fn name(&self) -> &str {
        "pomo"
    }

    fn recreate(
        &mut self,
        batch: &[SubProblem],
        deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Result<Vec<Solution>, StrategyError> {
        Ok(self.recreate_all(batch, deadline, rng)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::Metric;

    #[test]
    fn frame_keeps_the_aspect_ratio() {
        let inst = Instance::new(
            "t",
            vec![
                Point2::new(10.0, 5.0),
                Point2::new(30.0, 5.0),
                Point2::new(20.0, 10.0),
            ],
            vec![0, 1, 2],
            5,
            Metric::Euclidean,
        )
        .unwrap();
        let f = to_frame(&inst).unwrap();
        assert_eq!(f.depot, [0.0, 0.0]);
        assert_eq!(f.customers, vec![[1.0, 0.0], [0.5, 0.25]]);
        assert_eq!(f.demands, vec![1, 2]);
        let aug = augment8(&f);
        assert_eq!(aug.len(), 8);
        assert_eq!(aug[7].customers[1], [0.75, 0.5]);
    }

    #[test]
    fn tours_split_at_the_depot() {
        let s = tour_to_solution(&[0, 3, 1, 0, 2, 0]);
        assert_eq!(s.routes(), &[vec![3, 1], vec![2]]);
    }
}
