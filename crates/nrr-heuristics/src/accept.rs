//! Acceptance rules: simulated annealing (Metropolis), greedy, threshold accepting.
//!
//! Temperatures and thresholds are given as fractions of the *cost per customer* of the
//! current solution, so one setting fits instances of any size and coordinate scale.

use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{AcceptContext, Acceptance, SolverRng};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Cost per customer of the current solution: the unit of temperatures and thresholds.
fn cost_scale(context: &AcceptContext) -> f64 {
    (context.current / context.num_customers.max(1) as f64).max(f64::MIN_POSITIVE)
}

/// Geometric interpolation from `start` to `end` as `progress` goes from 0 to 1.
fn geometric(start: f64, end: f64, progress: f64) -> f64 {
    if start <= 0.0 || end <= 0.0 {
        return start + (end - start) * progress;
    }
    start * (end / start).powf(progress)
}

/// Simulated annealing with the Metropolis rule: a better or equal candidate is always
/// accepted, a worse one with probability `exp(-Δ / T)`.
///
/// `T` cools geometrically over the budget from `initial · c̄` to `final · c̄`, where `c̄` is the
/// current cost per customer (defaults: 0.05 and 0.0005).
///
/// ```
/// use nrr_core::{AcceptContext, Acceptance, SolverRng};
/// use nrr_heuristics::accept::SimulatedAnnealing;
/// use rand::SeedableRng;
///
/// let mut sa = SimulatedAnnealing::default();
/// let mut rng = SolverRng::seed_from_u64(1);
/// let better = AcceptContext::new(99.0, 100.0, 100.0, 0.5, 10);
/// assert!(sa.accept(better, &mut rng));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimulatedAnnealing {
    params: SimulatedAnnealingParams,
}

/// Parameters of [`SimulatedAnnealing`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulatedAnnealingParams {
    /// Start temperature as a fraction of the cost per customer, >= 0 (default 0.05).
    pub initial: f64,
    /// End temperature as a fraction of the cost per customer, >= 0 (default 0.0005).
    #[serde(rename = "final")]
    pub final_: f64,
}

impl Default for SimulatedAnnealingParams {
    fn default() -> Self {
        Self {
            initial: 0.05,
            final_: 0.0005,
        }
    }
}

impl Params for SimulatedAnnealingParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.non_negative("initial", self.initial)?;
        c.non_negative("final", self.final_)
    }
}

impl SimulatedAnnealing {
    /// The rule with `params`, or the first value out of range.
    pub fn new(params: SimulatedAnnealingParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &SimulatedAnnealingParams {
        &self.params
    }

    /// The temperature at a given context.
    pub fn temperature(&self, context: &AcceptContext) -> f64 {
        let p = &self.params;
        geometric(p.initial, p.final_, context.progress) * cost_scale(context)
    }
}

impl Acceptance for SimulatedAnnealing {
    fn name(&self) -> &str {
        "sa"
    }

    fn accept(&mut self, context: AcceptContext, rng: &mut SolverRng) -> bool {
        let delta = context.candidate - context.current;
        if delta <= 0.0 {
            return true;
        }
        let t = self.temperature(&context);
        t > 0.0 && rng.random::<f64>() < (-delta / t).exp()
    }
}

/// Accepts a candidate only if it is not worse than the current solution.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct HillClimbing;

impl Acceptance for HillClimbing {
    fn name(&self) -> &str {
        "greedy"
    }

    fn accept(&mut self, context: AcceptContext, _: &mut SolverRng) -> bool {
        context.candidate <= context.current
    }
}

/// Threshold accepting (Dueck & Scheuer): accepts any candidate worse by less than a threshold
/// that shrinks linearly from `initial · c̄` to 0 over the budget (default 0.02).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ThresholdAccepting {
    params: ThresholdParams,
}

/// Parameters of [`ThresholdAccepting`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThresholdParams {
    /// Start threshold as a fraction of the cost per customer, >= 0 (default 0.02).
    pub initial: f64,
}

impl Default for ThresholdParams {
    fn default() -> Self {
        Self { initial: 0.02 }
    }
}

impl Params for ThresholdParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.non_negative("initial", self.initial)
    }
}

impl ThresholdAccepting {
    /// The rule with `params`, or the first value out of range.
    pub fn new(params: ThresholdParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &ThresholdParams {
        &self.params
    }
}

impl Acceptance for ThresholdAccepting {
    fn name(&self) -> &str {
        "threshold"
    }

    fn accept(&mut self, context: AcceptContext, _: &mut SolverRng) -> bool {
        let threshold = self.params.initial * (1.0 - context.progress) * cost_scale(&context);
        context.candidate - context.current <= threshold
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn ctx(candidate: f64, progress: f64) -> AcceptContext {
        AcceptContext::new(candidate, 1000.0, 1000.0, progress, 100)
    }

    #[test]
    fn metropolis_rate_matches_exp() {
        let mut sa = SimulatedAnnealing::new(SimulatedAnnealingParams {
            initial: 0.1,
            final_: 0.1,
        })
        .unwrap();
        let mut rng = SolverRng::seed_from_u64(7);
        // T = 0.1 * 10 = 1; delta = 1 -> p = e^-1
        let hits = (0..20_000)
            .filter(|_| sa.accept(ctx(1001.0, 0.3), &mut rng))
            .count();
        let rate = hits as f64 / 20_000.0;
        assert!((rate - (-1.0f64).exp()).abs() < 0.015, "rate {rate}");
    }

    #[test]
    fn temperature_cools_geometrically() {
        let sa = SimulatedAnnealing::new(SimulatedAnnealingParams {
            initial: 0.1,
            final_: 0.001,
        })
        .unwrap();
        assert!((sa.temperature(&ctx(0.0, 0.0)) - 1.0).abs() < 1e-12);
        assert!((sa.temperature(&ctx(0.0, 0.5)) - 0.1).abs() < 1e-12);
        assert!((sa.temperature(&ctx(0.0, 1.0)) - 0.01).abs() < 1e-12);
    }

    #[test]
    fn greedy_and_threshold() {
        let mut rng = SolverRng::seed_from_u64(0);
        assert!(HillClimbing.accept(ctx(1000.0, 0.0), &mut rng));
        assert!(!HillClimbing.accept(ctx(1000.5, 0.0), &mut rng));
        let mut ta = ThresholdAccepting::new(ThresholdParams { initial: 0.1 }).unwrap(); // 1.0 at the start
        assert!(ta.accept(ctx(1000.9, 0.0), &mut rng));
        assert!(!ta.accept(ctx(1000.9, 0.5), &mut rng));
        assert!(ta.accept(ctx(999.0, 1.0), &mut rng));
    }
}
