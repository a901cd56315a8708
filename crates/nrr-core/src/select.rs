//! Built-in selection policies over SG scores: greedy, sampling, multi and disjoint.

use crate::params::{Check, ParamError, Params};
use crate::state::{Problem, WorkingSolution};
use crate::strategy::{Keep, Selection, Selector, SolverRng, StrategyError};
use crate::subgraph::SubGraph;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Softmax weights of `scores` at `temperature`, scores first standardised (so that the
/// temperature does not depend on the cost scale of the instance).
fn softmax_weights(scores: &[f64], temperature: f64) -> Vec<f64> {
    let n = scores.len() as f64;
    let mean = scores.iter().sum::<f64>() / n;
    let std = (scores.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n).sqrt();
    let scale = if std > 0.0 { std } else { 1.0 } * temperature.max(1e-12);
    let max = scores.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    scores.iter().map(|s| ((s - max) / scale).exp()).collect()
}

/// Draws `k` distinct indices with probabilities proportional to `weights` (`O(k · len)`).
fn draw_without_replacement(mut weights: Vec<f64>, k: usize, rng: &mut SolverRng) -> Vec<usize> {
    let mut chosen = Vec::with_capacity(k);
    for _ in 0..k.min(weights.len()) {
        let total: f64 = weights.iter().sum();
        let pick = if total > 0.0 && total.is_finite() {
            let mut r = rng.random::<f64>() * total;
            let mut pick = None;
            for (i, &w) in weights.iter().enumerate() {
                if w > 0.0 {
                    pick = Some(i);
                    if r < w {
                        break;
                    }
                    r -= w;
                }
            }
            pick
        } else {
            None
        };
        // All remaining weights vanished: fall back to a uniform draw among the unchosen.
        let pick = pick.unwrap_or_else(|| {
            let open: Vec<usize> = (0..weights.len()).filter(|i| !chosen.contains(i)).collect();
            open[rng.random_range(0..open.len())]
        });
        weights[pick] = 0.0;
        chosen.push(pick);
    }
    chosen
}

/// Indices ordered by decreasing score, ties broken at random.
fn ranked(scores: &[f64], rng: &mut SolverRng) -> Vec<usize> {
    let jitter: Vec<u64> = scores.iter().map(|_| rng.random()).collect();
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| {
        scores[b]
            .total_cmp(&scores[a])
            .then(jitter[a].cmp(&jitter[b]))
    });
    order
}

/// Always the SG with the highest score (ties at random).
#[derive(Debug, Clone, Copy, Default)]
pub struct Greedy;

impl Selector for Greedy {
    fn name(&self) -> &str {
        "greedy"
    }

    fn select(
        &mut self,
        _: &Problem,
        _: &WorkingSolution,
        _: &[SubGraph],
        scores: &[f64],
        rng: &mut SolverRng,
    ) -> Result<Selection, StrategyError> {
        let best = ranked(scores, rng)
            .first()
            .copied()
            .ok_or("no SG to choose from")?;
        Ok(Selection {
            chosen: vec![best],
            keep: Keep::Best,
        })
    }
}

/// Parameters of [`Sampling`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SamplingParams {
    /// Softmax temperature, in standard deviations of the scores, > 0 (default 1).
    pub temperature: f64,
}

impl Default for SamplingParams {
    fn default() -> Self {
        Self { temperature: 1.0 }
    }
}

impl Params for SamplingParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.positive("temperature", self.temperature)
    }
}

/// One SG drawn from the softmax of the scores.
#[derive(Debug, Clone, Default)]
pub struct Sampling {
    params: SamplingParams,
}

impl Sampling {
    /// The policy with `params`, or the first value out of range.
    pub fn new(params: SamplingParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &SamplingParams {
        &self.params
    }
}

impl Selector for Sampling {
    fn name(&self) -> &str {
        "sampling"
    }

    fn select(
        &mut self,
        _: &Problem,
        _: &WorkingSolution,
        _: &[SubGraph],
        scores: &[f64],
        rng: &mut SolverRng,
    ) -> Result<Selection, StrategyError> {
        let weights = softmax_weights(scores, self.params.temperature);
        Ok(Selection {
            chosen: draw_without_replacement(weights, 1, rng),
            keep: Keep::Best,
        })
    }
}

/// Parameters of [`Multi`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MultiParams {
    /// SGs drawn and recreated per iteration, at least 1 (default 8).
    pub count: usize,
    /// Softmax temperature, in standard deviations of the scores, > 0 (default 1).
    pub temperature: f64,
}

impl Default for MultiParams {
    fn default() -> Self {
        Self {
            count: 8,
            temperature: 1.0,
        }
    }
}

impl Params for MultiParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.at_least("count", self.count as u64, 1)?;
        c.positive("temperature", self.temperature)
    }
}

/// `k` SGs drawn from the softmax of the scores without replacement; all are recreated and
/// the best one is kept (the paper's RR baseline uses `k = 8`).
#[derive(Debug, Clone, Default)]
pub struct Multi {
    params: MultiParams,
}

impl Multi {
    /// The policy with `params`, or the first value out of range.
    pub fn new(params: MultiParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &MultiParams {
        &self.params
    }
}

impl Selector for Multi {
    fn name(&self) -> &str {
        "multi"
    }

    fn select(
        &mut self,
        _: &Problem,
        _: &WorkingSolution,
        _: &[SubGraph],
        scores: &[f64],
        rng: &mut SolverRng,
    ) -> Result<Selection, StrategyError> {
        let weights = softmax_weights(scores, self.params.temperature);
        Ok(Selection {
            chosen: draw_without_replacement(weights, self.params.count, rng),
            keep: Keep::Best,
        })
    }
}

/// Parameters of [`Disjoint`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DisjointParams {
    /// Most SGs recreated per iteration, at least 1 (default 16).
    pub max: usize,
}

impl Default for DisjointParams {
    fn default() -> Self {
        Self { max: 16 }
    }
}

impl Params for DisjointParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.at_least("max", self.max as u64, 1)
    }
}

/// Up to `max` pairwise disjoint SGs, highest scores first; all are recreated in one batch
/// and every improving one is kept (the paper's final NRR uses 16).
#[derive(Debug, Clone, Default)]
pub struct Disjoint {
    params: DisjointParams,
}

impl Disjoint {
    /// The policy with `params`, or the first value out of range.
    pub fn new(params: DisjointParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &DisjointParams {
        &self.params
    }
}

impl Selector for Disjoint {
    fn name(&self) -> &str {
        "disjoint"
    }

    fn select(
        &mut self,
        _: &Problem,
        _: &WorkingSolution,
        subgraphs: &[SubGraph],
        scores: &[f64],
        rng: &mut SolverRng,
    ) -> Result<Selection, StrategyError> {
        let mut chosen: Vec<usize> = Vec::with_capacity(self.params.max);
        for i in ranked(scores, rng) {
            if chosen.len() == self.params.max {
                break;
            }
            if chosen
                .iter()
                .all(|&c| !subgraphs[c].overlaps(&subgraphs[i]))
            {
                chosen.push(i);
            }
        }
        Ok(Selection {
            chosen,
            keep: Keep::AllImproving,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn draws_are_distinct_and_follow_weights() {
        let mut rng = SolverRng::seed_from_u64(3);
        let picks = draw_without_replacement(vec![1.0, 0.0, 5.0, 2.0], 4, &mut rng);
        let mut sorted = picks.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, vec![0, 1, 2, 3]);
        assert_eq!(picks[3], 1, "the zero-weight item comes last");
        let mut firsts = [0usize; 4];
        for _ in 0..4000 {
            firsts[draw_without_replacement(vec![1.0, 0.0, 5.0, 2.0], 1, &mut rng)[0]] += 1;
        }
        assert_eq!(firsts[1], 0);
        assert!((firsts[2] as f64 / 4000.0 - 5.0 / 8.0).abs() < 0.03);
    }

    #[test]
    fn softmax_is_scale_free() {
        let a = softmax_weights(&[1.0, 2.0, 3.0], 1.0);
        let b = softmax_weights(&[100.0, 200.0, 300.0], 1.0);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-12);
        }
    }
}
