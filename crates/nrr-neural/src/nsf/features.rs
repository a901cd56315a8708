//! The inputs of the neural scoring function: per-node features of an instance (computed once)
//! and per-SG meta features of the current solution (computed every iteration).
//!
//! The same functions feed the training data (`nrr sg-data`) and the scorer, so a model sees
//! at run time exactly the features it was trained on.

use crate::error::{NeuralError, Result};
use nrr_core::{Instance, NeighbourLists, Problem, ScoreContext, SubGraph, WorkingSolution};
use nrr_heuristics::PotentialScorer;
use nrr_heuristics::scoring::standardised_rho;

/// Names of the node features, in column order.
pub const NODE_FEATURES: [&str; 9] = [
    "x", "y", "dx", "dy", "rho", "phi", "demand", "is_depot", "knn_dist",
];

/// Names of the SG meta features, in column order.
pub const SG_FEATURES: [&str; 16] = [
    "progress",
    "size_share",
    "size",
    "tours",
    "cost_ratio",
    "centre_dx",
    "centre_dy",
    "fill",
    "slack",
    "rho",
    "rho_z",
    "fresh_share",
    "mix",
    "staleness",
    "age",
    "potential",
];

/// An instance as the node encoder sees it: node features and the kNN graph.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeGraph {
    /// Nodes, depot (node 0) included.
    pub nodes: usize,
    /// Neighbours per node.
    pub k: usize,
    /// `[nodes, NODE_FEATURES.len()]`, row-major.
    pub features: Vec<f32>,
    /// `[nodes, k]`: each node's `k` nearest customers (cyclically repeated when the instance
    /// has fewer than `k + 1` customers, the node itself when it has one).
    pub knn: Vec<i64>,
    /// Unit-square frame: `(x − min_x) / scale`, `(y − min_y) / scale`.
    min: [f64; 2],
    scale: f64,
}

impl NodeGraph {
    /// The node features and kNN graph of `instance` with `k` neighbours per node.
    ///
    /// Coordinates are mapped into the unit square (same scale on both axes); `dx, dy` are
    /// relative to the depot, `rho` is the distance to the depot over the largest one, `phi`
    /// the polar angle around the depot over π, `demand` is over the capacity, `knn_dist` the
    /// mean distance to the `k` neighbours over its instance mean.
    pub fn new(instance: &Instance, k: usize) -> Result<Self> {
        if !instance.has_coordinates() {
            return Err(NeuralError::Unsupported {
                name: instance.name().to_string(),
                message: "the neural scoring function needs node coordinates".into(),
            });
        }
        if k == 0 {
            return Err(NeuralError::Unsupported {
                name: instance.name().to_string(),
                message: "the kNN graph needs k >= 1".into(),
            });
        }
        let coords = instance.coords();
        let nodes = coords.len();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in coords {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        let scale = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-12);
        let unit = |i: usize| ((coords[i].x - lo[0]) / scale, (coords[i].y - lo[1]) / scale);
        let lists = NeighbourLists::build(instance, k);
        let mut knn = Vec::with_capacity(nodes * k);
        for node in 0..nodes {
            let of = lists.of(node as u32);
            for j in 0..k {
                knn.push(if of.is_empty() {
                    node as i64
                } else {
                    i64::from(of[j % of.len()])
                });
            }
        }
        let (x0, y0) = unit(0);
        let radius: Vec<f64> = (0..nodes)
            .map(|i| {
                let (x, y) = unit(i);
                (x - x0).hypot(y - y0)
            })
            .collect();
        let max_radius = radius.iter().cloned().fold(1e-12, f64::max);
        let knn_dist: Vec<f64> = (0..nodes)
            .map(|i| {
                let (x, y) = unit(i);
                let row = &knn[i * k..(i + 1) * k];
                row.iter()
                    .map(|&j| {
                        let (a, b) = unit(j as usize);
                        (a - x).hypot(b - y)
                    })
                    .sum::<f64>()
                    / k as f64
            })
            .collect();
        let mean_knn = (knn_dist.iter().sum::<f64>() / nodes as f64).max(1e-12);
        let capacity = f64::from(instance.capacity().max(1));
        let mut features = Vec::with_capacity(nodes * NODE_FEATURES.len());
        for i in 0..nodes {
            let (x, y) = unit(i);
            let (dx, dy) = (x - x0, y - y0);
            let row = [
                x,
                y,
                dx,
                dy,
                radius[i] / max_radius,
                dy.atan2(dx) / std::f64::consts::PI,
                f64::from(instance.demand(i as u32)) / capacity,
                f64::from(u8::from(i == 0)),
                knn_dist[i] / mean_knn,
            ];
            features.extend(row.iter().map(|&v| v as f32));
        }
        Ok(Self {
            nodes,
            k,
            features,
            knn,
            min: lo,
            scale,
        })
    }

    /// A point of the instance in the unit-square frame of the features.
    fn to_unit(&self, x: f64, y: f64) -> (f64, f64) {
        (
            (x - self.min[0]) / self.scale,
            (y - self.min[1]) / self.scale,
        )
    }
}

/// The SG meta features of one scoring call: `[subgraphs.len(), SG_FEATURES.len()]`.
///
/// `signals` keeps the tour and SG memories the features need across calls (fresh tours,
/// staleness, ages); it must see every call of a run, in order.
pub fn sg_features(
    problem: &Problem,
    state: &WorkingSolution,
    subgraphs: &[SubGraph],
    context: ScoreContext,
    graph: &NodeGraph,
    signals: &mut PotentialScorer,
) -> Vec<f32> {
    let inst = problem.instance();
    let raw = signals.signals(problem, state, subgraphs, context.iteration);
    let rho_z = standardised_rho(&raw);
    let n = inst.num_customers().max(1) as f64;
    let per_customer = state.cost() / n;
    let capacity = f64::from(inst.capacity().max(1));
    let depot = graph.to_unit(inst.depot().x, inst.depot().y);
    let mut out = Vec::with_capacity(subgraphs.len() * SG_FEATURES.len());
    for ((g, s), z) in subgraphs.iter().zip(&raw).zip(rho_z) {
        let (mut cost, mut load, mut cx, mut cy) = (0.0, 0u64, 0.0, 0.0);
        for &t in g.tours() {
            let tour = state.tour(t);
            cost += tour.cost();
            load += tour.load();
            let w = tour.len() as f64;
            let (x, y) = graph.to_unit(tour.centre().x, tour.centre().y);
            cx += w * x;
            cy += w * y;
        }
        let size = g.num_customers().max(1) as f64;
        let tours = g.tours().len().max(1) as f64;
        let p = s.fresh_share;
        let mix = 4.0 * p * (1.0 - p);
        let row = [
            context.progress,
            size / n,
            size / 1000.0,
            tours / 16.0,
            cost / size / per_customer.max(1e-12),
            cx / size - depot.0,
            cy / size - depot.1,
            load as f64 / (capacity * tours),
            s.slack,
            s.rho,
            z,
            p,
            mix,
            s.staleness,
            s.mean_age.ln_1p() / 5.0,
            // The potential scorer's default score without its noise.
            z + mix - s.staleness + 0.5 * s.slack,
        ];
        out.extend(row.iter().map(|&v| v as f32));
    }
    out
}

/// The members of each SG as node ids, padded into `[subgraphs.len(), width]` with node 0
/// and a mask (1 = member, 0 = padding); `width` is the largest SG.
pub fn sg_members(state: &WorkingSolution, subgraphs: &[SubGraph]) -> (Vec<i64>, Vec<f32>, usize) {
    let width = subgraphs
        .iter()
        .map(SubGraph::num_customers)
        .max()
        .unwrap_or(0)
        .max(1);
    let mut members = Vec::with_capacity(subgraphs.len() * width);
    let mut mask = Vec::with_capacity(subgraphs.len() * width);
    for g in subgraphs {
        let start = members.len();
        for &t in g.tours() {
            members.extend(state.tour(t).customers().iter().map(|&c| i64::from(c)));
        }
        mask.resize(members.len(), 1.0);
        members.resize(start + width, 0);
        mask.resize(start + width, 0.0);
    }
    (members, mask, width)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::{Metric, Solution};

    fn instance() -> Instance {
        let coords = vec![
            Point2::new(50.0, 50.0),
            Point2::new(0.0, 0.0),
            Point2::new(100.0, 0.0),
            Point2::new(100.0, 100.0),
            Point2::new(0.0, 100.0),
        ];
        Instance::new("f", coords, vec![0, 1, 2, 3, 4], 10, Metric::Euclidean).unwrap()
    }

    #[test]
    fn node_features_are_in_the_unit_frame() {
        let g = NodeGraph::new(&instance(), 2).unwrap();
        assert_eq!(g.nodes, 5);
        assert_eq!(g.features.len(), 5 * NODE_FEATURES.len());
        let row = |i: usize| &g.features[i * 9..(i + 1) * 9];
        assert_eq!(row(0)[..4], [0.5, 0.5, 0.0, 0.0]);
        assert_eq!(row(0)[7], 1.0);
        assert_eq!(row(3)[..2], [1.0, 1.0]);
        assert!((row(3)[4] - 1.0).abs() < 1e-6);
        assert!((row(3)[5] - 0.25).abs() < 1e-6);
        assert!((row(4)[6] - 0.4).abs() < 1e-6);
        // Customer 1's two nearest customers are 2 and 4 (both at 100).
        let mut nb = g.knn[2..4].to_vec();
        nb.sort_unstable();
        assert_eq!(nb, vec![2, 4]);
    }

    #[test]
    fn small_instances_repeat_neighbours_and_matrices_are_refused() {
        let g = NodeGraph::new(&instance(), 6).unwrap();
        assert_eq!(g.knn.len(), 5 * 6);
        assert!(g.knn[6..12].iter().all(|&j| (2..=4).contains(&j)));
        let m = nrr_core::ExplicitMatrix::from_lower_row(3, vec![1.0, 1.0, 1.0]).unwrap();
        let inst = Instance::from_matrix("m", m, vec![0, 1, 1], 5).unwrap();
        assert!(NodeGraph::new(&inst, 2).is_err());
    }

    #[test]
    fn members_are_padded_and_masked() {
        let inst = instance();
        let sol = Solution::new(vec![vec![1, 2], vec![3], vec![4]]);
        let state = WorkingSolution::from_solution(&inst, &sol);
        let sgs = vec![
            SubGraph::new(&state, vec![0]),
            SubGraph::new(&state, vec![1, 2]),
        ];
        let (members, mask, width) = sg_members(&state, &sgs);
        assert_eq!(width, 2);
        assert_eq!(members, vec![1, 2, 3, 4]);
        assert_eq!(mask, vec![1.0; 4]);
        let sgs = vec![SubGraph::new(&state, vec![1]), sgs[0].clone()];
        let (members, mask, _) = sg_members(&state, &sgs);
        assert_eq!(members, vec![3, 0, 1, 2]);
        assert_eq!(mask, vec![1.0, 0.0, 1.0, 1.0]);
        let problem = Problem::new(inst);
        let graph = NodeGraph::new(problem.instance(), 2).unwrap();
        let ctx = ScoreContext::new(0, 0.5);
        let f = sg_features(
            &problem,
            &state,
            &sgs,
            ctx,
            &graph,
            &mut PotentialScorer::default(),
        );
        assert_eq!(f.len(), 2 * SG_FEATURES.len());
        assert_eq!(f[0], 0.5);
        assert!((f[1] - 0.25).abs() < 1e-6);
    }
}
