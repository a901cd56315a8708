//! The POMO decoding loop in Rust: state, masking and node choice around the decoder graph.
//!
//! The rules are those of `training/nrr_train/onnx_rollout.py` (and the PyTorch rollout it
//! mirrors):
//! - every rollout starts at the depot and is forced to its start customer;
//! - forbidden: visited customers, customers whose demand exceeds the remaining capacity, and
//!   the depot while at the depot;
//! - a rollout that has visited every customer may only choose the depot (finished);
//! - visiting the depot resets the remaining capacity; the model sees
//!   `load = remaining / capacity` (the mask uses the integer remaining capacity);
//! - greedy = argmax of the log-probabilities (first maximum), sampling = a draw from them.
//!
//! Instances of different sizes share one decoder call: their encoder outputs are padded with
//! zero nodes that stay masked (−∞ in the attention and the compatibility, so they get
//! probability 0 exactly), and rows with fewer rollouts are padded with finished dummy
//! rollouts.

use crate::error::Result;
use crate::model::{Encoding, PomoModel};
use nrr_core::SolverRng;
use rand::Rng;
use std::time::{Duration, Instant};

/// Counters and times of the rollouts run so far (see [`crate::PomoRecreate::stats`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RolloutStats {
    /// Decoder batches run (each: one encoder pass per distinct size, then the step loop).
    pub batches: u64,
    /// Instance copies encoded (sub-problems × augmentations).
    pub instances: u64,
    /// Rollouts decoded (padding dummies not counted).
    pub rollouts: u64,
    /// Decoder calls.
    pub decoder_steps: u64,
    /// Time in the encoder graph.
    pub encoder_time: Duration,
    /// Time in the decoder graph.
    pub decoder_time: Duration,
    /// Time in Rust-side masking, choice and bookkeeping.
    pub host_time: Duration,
}

/// A CVRP instance in the model's frame: coordinates in the unit square, integer demands.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameInstance {
    /// Depot coordinates.
    pub depot: [f32; 2],
    /// Customer coordinates; customer `k` (0-based) is node `k + 1`.
    pub customers: Vec<[f32; 2]>,
    /// Customer demands, `demands[k]` for node `k + 1` (each in `1..=capacity`).
    pub demands: Vec<u32>,
    /// Vehicle capacity.
    pub capacity: u32,
}

impl FrameInstance {
    /// Number of customers.
    pub fn num_customers(&self) -> usize {
        self.customers.len()
    }
}

/// How each step chooses the next node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decoding {
    /// The most probable node (the first one on ties).
    Greedy,
    /// A draw from the model's distribution.
    Sampling,
}

/// A rollout's node sequence: `0, start, …, 0` with `0` for every depot visit.
pub type RolloutTour = Vec<u32>;

/// One row of a decoder batch: an instance and the start customer of each of its rollouts.
pub(crate) struct Job<'a> {
    pub instance: &'a FrameInstance,
    pub starts: Vec<u32>,
}

/// Runs the rollouts of every job; `result[j][r]` is rollout `r` of job `j`, or `None` for the
/// jobs that could not be finished before `deadline`.
///
/// Jobs are sorted by size and cut into decoder batches of at most `batch_rollouts` rollouts
/// (at least one job each); within a batch the encoder runs once per distinct size.
pub(crate) fn run_jobs(
    model: &mut PomoModel,
    jobs: &[Job],
    decoding: Decoding,
    batch_rollouts: usize,
    deadline: Option<Instant>,
    rng: &mut SolverRng,
    stats: &mut RolloutStats,
) -> Result<Vec<Option<Vec<RolloutTour>>>> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&j| (jobs[j].instance.num_customers(), jobs[j].starts.len(), j));
    let mut results: Vec<Option<Vec<RolloutTour>>> = (0..jobs.len()).map(|_| None).collect();
    let mut at = 0;
    while at < order.len() {
        let mut end = at + 1;
        let mut max_p = jobs[order[at]].starts.len();
        while end < order.len() {
            let p = max_p.max(jobs[order[end]].starts.len());
            if (end + 1 - at) * p > batch_rollouts {
                break;
            }
            max_p = p;
            end += 1;
        }
        let chunk: Vec<&Job> = order[at..end].iter().map(|&j| &jobs[j]).collect();
        if deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        if let Some(tours) = run_batch(model, &chunk, decoding, deadline, rng, stats)? {
            for (&j, t) in order[at..end].iter().zip(tours) {
                results[j] = Some(t);
            }
        }
        at = end;
    }
    Ok(results)
}

/// The state of all rollouts of one decoder batch.
struct Batch {
    /// Rollouts per row (the largest row's count).
    p: usize,
    /// Nodes per row after padding.
    nodes: usize,
    /// Customers of each row.
    n: Vec<usize>,
    /// Demands of each row, `[rows · nodes]` (0 for the depot and padding).
    demand: Vec<u32>,
    /// Capacity of each row.
    capacity: Vec<u32>,
    current: Vec<i64>,
    remaining: Vec<u32>,
    /// Unvisited customers per rollout (0 = finished; dummy rollouts start finished).
    left: Vec<usize>,
    visited: Vec<bool>,
    tours: Vec<RolloutTour>,
}

impl Batch {
    fn new(jobs: &[&Job], nodes: usize, p: usize) -> Self {
        let rows = jobs.len();
        let mut b = Batch {
            p,
            nodes,
            n: jobs.iter().map(|j| j.instance.num_customers()).collect(),
            demand: vec![0; rows * nodes],
            capacity: jobs.iter().map(|j| j.instance.capacity).collect(),
            current: vec![0; rows * p],
            remaining: vec![0; rows * p],
            left: vec![0; rows * p],
            visited: vec![false; rows * p * nodes],
            tours: vec![Vec::new(); rows * p],
        };
        for (row, job) in jobs.iter().enumerate() {
            let dem = &job.instance.demands;
            b.demand[row * nodes + 1..row * nodes + 1 + dem.len()].copy_from_slice(dem);
            for k in 0..p {
                let r = row * p + k;
                b.remaining[r] = b.capacity[row];
                match job.starts.get(k) {
                    Some(&s) => {
                        b.current[r] = s as i64;
                        b.visited[r * nodes + s as usize] = true;
                        b.remaining[r] -= dem[s as usize - 1];
                        b.left[r] = b.n[row] - 1;
                        b.tours[r] = vec![0, s];
                    }
                    None => b.tours[r] = vec![0],
                }
            }
        }
        b
    }

    fn done(&self) -> bool {
        self.left
            .iter()
            .zip(&self.current)
            .all(|(&l, &c)| l == 0 && c == 0)
    }

    /// Writes the additive mask and the normalised load of every rollout.
    fn inputs(&self, mask: &mut [f32], load: &mut [f32]) {
        let nodes = self.nodes;
        for (r, m) in mask.chunks_exact_mut(nodes).enumerate() {
            let row = r / self.p;
            let cap = self.capacity[row];
            load[r] = self.remaining[r] as f32 / cap as f32;
            m.fill(f32::NEG_INFINITY);
            if self.left[r] == 0 {
                m[0] = 0.0;
                continue;
            }
            if self.current[r] != 0 {
                m[0] = 0.0;
            }
            let rem = self.remaining[r];
            let dem = &self.demand[row * nodes..(row + 1) * nodes];
            let vis = &self.visited[r * nodes..(r + 1) * nodes];
            for j in 1..=self.n[row] {
                if !vis[j] && dem[j] <= rem {
                    m[j] = 0.0;
                }
            }
        }
    }

    /// Applies the chosen next node of every rollout.
    fn advance(&mut self, next: &[u32]) {
        let nodes = self.nodes;
        for (r, &nx) in next.iter().enumerate() {
            let row = r / self.p;
            let parked = self.left[r] == 0 && self.current[r] == 0;
            if parked {
                continue;
            }
            if nx == 0 {
                self.remaining[r] = self.capacity[row];
            } else {
                self.remaining[r] -= self.demand[row * nodes + nx as usize];
                self.visited[r * nodes + nx as usize] = true;
                self.left[r] -= 1;
            }
            self.current[r] = nx as i64;
            self.tours[r].push(nx);
        }
    }
}

/// The index of the first maximum among finite entries.
fn argmax(lp: &[f32]) -> Option<usize> {
    let mut best = None;
    let mut best_v = f32::NEG_INFINITY;
    for (j, &v) in lp.iter().enumerate() {
        if v > best_v {
            best_v = v;
            best = Some(j);
        }
    }
    best
}

/// A draw from `exp(lp)` (entries at −∞ have probability 0).
fn sample(lp: &[f32], rng: &mut SolverRng) -> Option<usize> {
    let total: f64 = lp.iter().map(|&v| (v as f64).exp()).sum();
    if total.is_nan() || total <= 0.0 {
        return None;
    }
    let target = rng.random::<f64>() * total;
    let mut acc = 0.0;
    let mut last = None;
    for (j, &v) in lp.iter().enumerate() {
        if v == f32::NEG_INFINITY {
            continue;
        }
        acc += (v as f64).exp();
        last = Some(j);
        if acc > target {
            return last;
        }
    }
    last
}

/// Encodes the jobs of one decoder batch (already sorted by size) and decodes them to the end;
/// `None` when the deadline passed first.
fn run_batch(
    model: &mut PomoModel,
    jobs: &[&Job],
    decoding: Decoding,
    deadline: Option<Instant>,
    rng: &mut SolverRng,
    stats: &mut RolloutStats,
) -> Result<Option<Vec<Vec<RolloutTour>>>> {
    let started = Instant::now();
    let inference_before = stats.encoder_time + stats.decoder_time;
    let nodes = jobs
        .iter()
        .map(|j| j.instance.num_customers() + 1)
        .max()
        .unwrap_or(1);
    let p = jobs.iter().map(|j| j.starts.len()).max().unwrap_or(0);
    let mut encodings: Vec<Encoding> = Vec::new();
    let mut i = 0;
    while i < jobs.len() {
        let n = jobs[i].instance.num_customers();
        let end = i + jobs[i..]
            .iter()
            .take_while(|j| j.instance.num_customers() == n)
            .count();
        let group = &jobs[i..end];
        let mut depot = Vec::with_capacity(group.len() * 2);
        let mut cust = Vec::with_capacity(group.len() * n * 2);
        let mut demand = Vec::with_capacity(group.len() * n);
        for job in group {
            let inst = job.instance;
            depot.extend_from_slice(&inst.depot);
            cust.extend(inst.customers.iter().flatten());
            let cap = inst.capacity as f32;
            demand.extend(inst.demands.iter().map(|&d| d as f32 / cap));
        }
        let t = Instant::now();
        encodings.push(model.encode(group.len(), n, &depot, &cust, &demand)?);
        stats.encoder_time += t.elapsed();
        i = end;
    }
    let parts: Vec<&Encoding> = encodings.iter().collect();
    let ctx = model.context(&parts, nodes)?;
    drop(encodings);

    let mut batch = Batch::new(jobs, nodes, p);
    let rollouts = jobs.len() * p;
    let mut mask = vec![0.0f32; rollouts * nodes];
    let mut load = vec![0.0f32; rollouts];
    let mut log_probs = Vec::with_capacity(rollouts * nodes);
    let mut next = vec![0u32; rollouts];
    let max_steps = 3 * nodes + 10;
    for _ in 0..max_steps {
        if batch.done() {
            break;
        }
        if deadline.is_some_and(|d| Instant::now() >= d) {
            return Ok(None);
        }
        batch.inputs(&mut mask, &mut load);
        let t = Instant::now();
        model.decode(&ctx, p, &batch.current, &load, &mask, &mut log_probs)?;
        stats.decoder_time += t.elapsed();
        stats.decoder_steps += 1;
        for (r, lp) in log_probs.chunks_exact(nodes).enumerate() {
            if batch.left[r] == 0 {
                next[r] = 0;
                continue;
            }
            let choice = match decoding {
                Decoding::Greedy => argmax(lp),
                Decoding::Sampling => sample(lp, rng),
            };
            let Some(choice) = choice else {
                return Err(ort::Error::new(
                    "the decoder gave no finite log-probability for an unfinished rollout",
                )
                .into());
            };
            next[r] = choice as u32;
        }
        batch.advance(&next);
    }
    if !batch.done() {
        return Err(
            ort::Error::new(format!("rollouts did not finish within {max_steps} steps")).into(),
        );
    }
    stats.batches += 1;
    stats.instances += jobs.len() as u64;
    stats.rollouts += jobs.iter().map(|j| j.starts.len() as u64).sum::<u64>();
    let inference = stats.encoder_time + stats.decoder_time;
    stats.host_time += started
        .elapsed()
        .saturating_sub(inference - inference_before);
    let mut tours = batch.tours.into_iter();
    Ok(Some(
        jobs.iter()
            .map(|job| {
                let row: Vec<RolloutTour> = tours.by_ref().take(p).collect();
                row.into_iter().take(job.starts.len()).collect()
            })
            .collect(),
    ))
}

impl PomoModel {
    /// Greedy rollouts from every start customer (`tours[k]` starts at customer `k + 1`) on an
    /// instance already in the model's frame, exactly as `training/nrr_train/onnx_rollout.py`
    /// does them (used by the parity test against PyTorch).
    pub fn greedy_tours(&mut self, instance: &FrameInstance) -> Result<Vec<RolloutTour>> {
        let n = instance.num_customers() as u32;
        let job = Job {
            instance,
            starts: (1..=n).collect(),
        };
        let mut rng = <SolverRng as rand::SeedableRng>::seed_from_u64(0);
        let mut stats = RolloutStats::default();
        let out = run_jobs(
            self,
            &[job],
            Decoding::Greedy,
            usize::MAX,
            None,
            &mut rng,
            &mut stats,
        )?;
        Ok(out.into_iter().next().flatten().unwrap_or_default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn argmax_takes_the_first_maximum_and_skips_minus_infinity() {
        let ninf = f32::NEG_INFINITY;
        assert_eq!(argmax(&[ninf, -1.0, -0.5, -0.5]), Some(2));
        assert_eq!(argmax(&[ninf, ninf]), None);
    }

    #[test]
    fn sampling_never_draws_a_masked_node() {
        let ninf = f32::NEG_INFINITY;
        let lp = [ninf, (0.25f32).ln(), ninf, (0.75f32).ln()];
        let mut rng = SolverRng::seed_from_u64(3);
        let mut counts = [0usize; 4];
        for _ in 0..4000 {
            counts[sample(&lp, &mut rng).unwrap()] += 1;
        }
        assert_eq!(counts[0] + counts[2], 0);
        assert!(
            (counts[3] as f64 / 4000.0 - 0.75).abs() < 0.03,
            "{counts:?}"
        );
    }

    #[test]
    fn masks_follow_the_rollout_rules() {
        let inst = FrameInstance {
            depot: [0.0, 0.0],
            customers: vec![[0.1, 0.0], [0.2, 0.0], [0.3, 0.0]],
            demands: vec![3, 2, 2],
            capacity: 4,
        };
        let small = FrameInstance {
            customers: vec![[0.1, 0.0]],
            demands: vec![1],
            ..inst.clone()
        };
        let jobs = [
            &Job {
                instance: &small,
                starts: vec![1],
            },
            &Job {
                instance: &inst,
                starts: vec![1, 2],
            },
        ];
        let mut b = Batch::new(&jobs, 4, 2);
        let mut mask = vec![0.0; 4 * 4];
        let mut load = vec![0.0; 4];
        b.inputs(&mut mask, &mut load);
        let ok = |v: f32| v == 0.0;
        let allowed: Vec<Vec<bool>> = mask
            .chunks(4)
            .map(|m| m.iter().map(|&v| ok(v)).collect())
            .collect();
        // small row: rollout 0 finished at customer 1 -> only the depot; rollout 1 is a dummy.
        assert_eq!(allowed[0], [true, false, false, false]);
        assert_eq!(allowed[1], [true, false, false, false]);
        // start 1 (demand 3): remaining 1, customers 2 and 3 need 2 -> only the depot.
        assert_eq!(allowed[2], [true, false, false, false]);
        // start 2 (demand 2): remaining 2 -> customer 3 (demand 2) or the depot, not 1 (3).
        assert_eq!(allowed[3], [true, false, false, true]);
        assert_eq!(load[2], 0.25);
        b.advance(&[0, 0, 0, 0]);
        b.inputs(&mut mask, &mut load);
        let at_depot = &mask[2 * 4..3 * 4];
        assert_eq!(
            at_depot[0],
            f32::NEG_INFINITY,
            "no depot while at the depot"
        );
        assert_eq!(load[2], 1.0);
        assert_eq!(b.tours[0], vec![0, 1, 0]);
        assert_eq!(b.tours[1], vec![0]);
    }
}
