//! A per-run correction of an offline model's SG scores from the gains the run observes: a
//! ridge regression of the model's error on the SG features, refitted after every engine
//! call, with older calls weighted down ([`OnlineCorrection`]). It adapts a model trained on
//! other instances to the one being solved (a contextual-bandit style correction).

use nalgebra::{SMatrix, SVector};
use nrr_heuristics::TRIAL_FEATURES;

/// Features plus one constant column.
const DIM: usize = TRIAL_FEATURES.len() + 1;

/// Ridge penalty on the correction's weights, in units of one observation.
const RIDGE: f64 = 1.0;

/// Column of `cost_ratio` in [`TRIAL_FEATURES`].
const COST_RATIO: usize = 3;

/// The delegate's regression target of one recreated SG: `ln(1 + 1000 · max(gain, 0) ·
/// cost_ratio / sg_cost)`, the gain per customer recreated in per mille of the solution's cost
/// per customer (what `training/delegate` trains the shipped model to predict); `row` is the
/// SG's feature row, `sg_cost` its cost before the recreation.
pub fn delegate_target(gain: f64, sg_cost: f64, row: &[f32]) -> f64 {
    let ratio = f64::from(row[COST_RATIO]);
    (1000.0 * gain.max(0.0) * ratio / sg_cost.max(1e-9)).ln_1p()
}

/// Learns, over one run, a linear correction `w · [1, features]` of a model's scores such that
/// score + correction approaches the target observed when an SG is recreated.
///
/// After every call the statistics of the earlier ones are multiplied by `1 − 1 / memory`,
/// so the fit follows the run as it moves from easy gains to hard ones. Deterministic: same
/// observations, same weights.
///
/// ```
/// use nrr_neural::online::OnlineCorrection;
/// let mut online = OnlineCorrection::new(50.0);
/// // The model said 0 for both SGs; the first (feature 0 = 1) gained 2, the second nothing.
/// let rows = [[1.0f32; 15], [0.0f32; 15]];
/// for _ in 0..20 {
///     online.learn(rows.iter().map(|r| (&r[..], 2.0 * f64::from(r[0]))));
/// }
/// let mut scores = [0.0, 0.0];
/// online.correct(rows.as_flattened(), &mut scores);
/// assert!(scores[0] > scores[1] + 1.0);
/// ```
#[derive(Debug, Clone)]
pub struct OnlineCorrection {
    keep: f64,
    gram: SMatrix<f64, DIM, DIM>,
    moment: SVector<f64, DIM>,
    weights: SVector<f64, DIM>,
}

impl OnlineCorrection {
    /// A correction that remembers about `memory` calls (> 1; larger is slower to adapt).
    pub fn new(memory: f64) -> Self {
        Self {
            keep: 1.0 - 1.0 / memory.max(1.0),
            gram: SMatrix::zeros(),
            moment: SVector::zeros(),
            weights: SVector::zeros(),
        }
    }

    fn column(row: &[f32]) -> SVector<f64, DIM> {
        SVector::from_iterator(std::iter::once(1.0).chain(row.iter().map(|&v| f64::from(v))))
    }

    /// Adds the current correction to each score (`rows`: one row of [`TRIAL_FEATURES`] per
    /// score, row-major).
    pub fn correct(&self, rows: &[f32], scores: &mut [f64]) {
        for (row, s) in rows.chunks(TRIAL_FEATURES.len()).zip(scores) {
            *s += self.weights.dot(&Self::column(row));
        }
    }

    /// One call's observations, `(feature row, observed target − model score)` per recreated
    /// SG; refits the weights (kept as they were if the system cannot be solved).
    pub fn learn<'a>(&mut self, observed: impl IntoIterator<Item = (&'a [f32], f64)>) {
        self.gram *= self.keep;
        self.moment *= self.keep;
        for (row, error) in observed {
            let z = Self::column(row);
            self.gram += z * z.transpose();
            self.moment += z * error;
        }
        let system = self.gram + SMatrix::<f64, DIM, DIM>::identity() * RIDGE;
        if let Some(cholesky) = system.cholesky() {
            let w = cholesky.solve(&self.moment);
            if w.iter().all(|v| v.is_finite()) {
                self.weights = w;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two SGs that differ in feature `k` only.
    fn pair(k: usize) -> [[f32; 15]; 2] {
        let mut rows = [[0.5f32; 15]; 2];
        rows[0][k] = 1.0;
        rows[1][k] = 0.0;
        rows
    }

    fn ranking(online: &OnlineCorrection, rows: &[[f32; 15]; 2]) -> [f64; 2] {
        let mut scores = [0.0; 2];
        online.correct(rows.as_flattened(), &mut scores);
        scores
    }

    #[test]
    fn the_correction_follows_the_observed_errors_and_forgets_old_ones() {
        let rows = pair(11);
        let mut online = OnlineCorrection::new(5.0);
        assert_eq!(ranking(&online, &rows), [0.0, 0.0]);
        for _ in 0..30 {
            online.learn([(&rows[0][..], 1.0), (&rows[1][..], -1.0)]);
        }
        let [a, b] = ranking(&online, &rows);
        assert!(a > b + 1.0, "{a} {b}");
        // The relationship turns; a memory of five calls follows within a few dozen.
        for _ in 0..30 {
            online.learn([(&rows[0][..], -1.0), (&rows[1][..], 1.0)]);
        }
        let [a, b] = ranking(&online, &rows);
        assert!(b > a + 1.0, "{a} {b}");
    }

    #[test]
    fn the_target_is_the_gain_per_customer_in_per_mille_of_the_cost_per_customer() {
        let mut row = [0.0f32; 15];
        row[COST_RATIO] = 2.0;
        // An SG costing 1,000 with twice the solution's cost per customer holds 500 / c̄
        // customers' worth; gaining 1 is 2 per mille of c̄ per customer.
        assert!((delegate_target(1.0, 1000.0, &row) - 2f64.ln_1p()).abs() < 1e-12);
        assert_eq!(delegate_target(-5.0, 1000.0, &row), 0.0);
    }
}
