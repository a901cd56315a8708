//! The area under the search curve (AUSC) of the paper's appendix.
//!
//! The best cost `c(t)` of a run is a step function of time: it holds until the next
//! improvement. It is capped at `c_s = 1.1 × savings cost`, and before the first solution it is
//! `c_s`. Over `[0, T]` (the run's budget),
//!
//! ```text
//! AUSC = (∫ c_s dt − ∫ min(c(t), c_s) dt) / ∫ c_s dt
//! ```
//!
//! so 0 means "never better than the cap" and larger is better (sooner and lower). The
//! integrals use the trapezoidal rule, in one of two conventions:
//!
//! - [`ausc`]: the paper's. The step function is sampled on a grid of `step` seconds (0.5 s in
//!   the reference code for the X set, [`PAPER_GRID_STEP`]) and the samples are joined by the
//!   trapezoidal rule, so an improvement at time `t` ramps in over the grid cell that contains
//!   `t`. This is exactly what `shared/tools/ausc.py` computes.
//! - [`ausc_exact`]: the same quantity on the recorded points themselves, with a point inserted
//!   just before each improvement ([`step_curve`]) so that the trapezoidal rule integrates the
//!   steps exactly. It is the limit of [`ausc`] as `step → 0`, and the better number for
//!   budgets of a few seconds, where a 0.5 s grid is coarse.

use nrr_core::TrajectoryPoint;

/// The cap is this factor times the savings cost.
pub const CAP_FACTOR: f64 = 1.1;

/// The grid step of the paper's reference code for the X instances, in seconds.
pub const PAPER_GRID_STEP: f64 = 0.5;

/// The cap `c_s = 1.1 × savings_cost`.
pub fn cap(savings_cost: f64) -> f64 {
    CAP_FACTOR * savings_cost
}

fn sorted(points: &[TrajectoryPoint]) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = points.iter().map(|p| (p.seconds, p.best_cost)).collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts
}

fn trapezoid(curve: &[(f64, f64)]) -> f64 {
    curve
        .windows(2)
        .map(|w| (w[1].0 - w[0].0) * (w[0].1 + w[1].1) / 2.0)
        .sum()
}

fn valid(savings_cost: f64, budget: f64) -> bool {
    savings_cost.is_finite() && savings_cost > 0.0 && budget.is_finite() && budget > 0.0
}

/// The capped best-cost step function of a trajectory on `[0, budget]` as a polyline: it
/// starts at `(0, cap)`, has two points at the time of each improvement (the old value just
/// before it, then the new value) and ends at `(budget, last value)`. Points after `budget`
/// are ignored, points before 0 count at 0, and the input need not be sorted.
///
/// ```
/// use nrr_core::TrajectoryPoint;
/// let p = |seconds, best_cost| TrajectoryPoint { seconds, best_cost };
/// let curve = nrr_bench::step_curve(&[p(1.0, 90.0), p(3.0, 80.0)], 100.0, 4.0);
/// assert_eq!(
///     curve,
///     [(0.0, 100.0), (1.0, 100.0), (1.0, 90.0), (3.0, 90.0), (3.0, 80.0), (4.0, 80.0)]
/// );
/// ```
pub fn step_curve(points: &[TrajectoryPoint], cap: f64, budget: f64) -> Vec<(f64, f64)> {
    let mut curve = vec![(0.0, cap)];
    let mut current = cap;
    for (t, cost) in sorted(points) {
        if t > budget {
            break;
        }
        if cost < current {
            let t = t.max(0.0);
            curve.push((t, current));
            curve.push((t, cost));
            current = cost;
        }
    }
    curve.push((budget.max(0.0), current));
    curve
}

/// The paper's AUSC of a trajectory (see the module documentation): the capped step function
/// sampled at `0, step, 2·step, …` and at `budget`, integrated by the trapezoidal rule, as
/// `shared/tools/ausc.py TRAJECTORY.csv SAVINGS_COST BUDGET STEP` computes it. A point at
/// exactly a grid time counts at that time.
///
/// Returns 0 when `savings_cost` or `budget` is not positive and finite, or `step` is not.
///
/// ```
/// use nrr_core::TrajectoryPoint;
/// // Savings cost 100 (cap 110); 99 from the start for 4 s: (110 − 99) / 110 = 0.1.
/// let run = [TrajectoryPoint { seconds: 0.0, best_cost: 99.0 }];
/// assert!((nrr_bench::ausc(&run, 100.0, 4.0, 0.5) - 0.1).abs() < 1e-12);
/// ```
pub fn ausc(points: &[TrajectoryPoint], savings_cost: f64, budget: f64, step: f64) -> f64 {
    if !(valid(savings_cost, budget) && step.is_finite() && step > 0.0) {
        return 0.0;
    }
    let cap = cap(savings_cost);
    let pts = sorted(points);
    let cells = (budget / step) as usize;
    let mut grid: Vec<f64> = (0..=cells).map(|i| i as f64 * step).collect();
    if grid.last().is_some_and(|&last| last < budget) {
        grid.push(budget);
    }
    let (mut j, mut current) = (0, cap);
    let mut sampled = Vec::with_capacity(grid.len());
    let mut flat = Vec::with_capacity(grid.len());
    for &t in &grid {
        while j < pts.len() && pts[j].0 <= t {
            current = current.min(pts[j].1);
            j += 1;
        }
        sampled.push((t, current.min(cap)));
        flat.push((t, cap));
    }
    let base = trapezoid(&flat);
    (base - trapezoid(&sampled)) / base
}

/// The AUSC with the step function integrated exactly: the trapezoidal rule on
/// [`step_curve`] (the recorded points, with a point just before each improvement).
///
/// Returns 0 when `savings_cost` or `budget` is not positive and finite.
///
/// ```
/// use nrr_core::TrajectoryPoint;
/// // Cap 110 until 1 s, then 55 until 2 s: (220 − 110 − 55) / 220 = 0.25.
/// let run = [TrajectoryPoint { seconds: 1.0, best_cost: 55.0 }];
/// assert!((nrr_bench::ausc_exact(&run, 100.0, 2.0) - 0.25).abs() < 1e-12);
/// ```
pub fn ausc_exact(points: &[TrajectoryPoint], savings_cost: f64, budget: f64) -> f64 {
    if !valid(savings_cost, budget) {
        return 0.0;
    }
    let cap = cap(savings_cost);
    let base = cap * budget;
    (base - trapezoid(&step_curve(points, cap, budget))) / base
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(seconds: f64, best_cost: f64) -> TrajectoryPoint {
        TrajectoryPoint { seconds, best_cost }
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn constant_at_the_cap_is_zero() {
        let run = [p(0.0, cap(100.0))];
        assert_eq!(ausc(&run, 100.0, 10.0, 0.5), 0.0);
        assert_eq!(ausc_exact(&run, 100.0, 10.0), 0.0);
    }

    #[test]
    fn constant_below_the_cap() {
        // Savings 100 → cap 110; 99 from t = 0: (110 − 99) / 110 = 0.1 in both conventions.
        let run = [p(0.0, 99.0)];
        assert!(close(ausc(&run, 100.0, 10.0, 0.5), 0.1));
        assert!(close(ausc_exact(&run, 100.0, 10.0), 0.1));
    }

    #[test]
    fn a_step_on_a_grid_point() {
        // Cap 110 until 2 s, then 99 until 4 s. Exact: (440 − 220 − 198) / 440 = 0.05.
        // Grid 0.5: the cell [1.5, 2] averages 110 and 99, so the area is
        // 1.5·110 + 0.5·104.5 + 2·99 = 415.25 and the AUSC (440 − 415.25) / 440 = 0.05625.
        let run = [p(0.0, 110.0), p(2.0, 99.0)];
        assert!(close(ausc_exact(&run, 100.0, 4.0), 0.05));
        assert!(close(ausc(&run, 100.0, 4.0, 0.5), 0.05625));
    }

    #[test]
    fn a_step_between_grid_points() {
        // Improvement at 1.2 s. Exact: 1.2·110 + 2.8·99 = 409.2 → 30.8 / 440 = 0.07.
        // Grid 0.5: 1·110 + 0.5·104.5 + 2.5·99 = 409.75 → 30.25 / 440 = 0.06875.
        let run = [p(0.0, 110.0), p(1.2, 99.0)];
        assert!(close(ausc_exact(&run, 100.0, 4.0), 0.07));
        assert!(close(ausc(&run, 100.0, 4.0, 0.5), 0.06875));
    }

    #[test]
    fn never_below_the_cap_is_zero() {
        // A construction worse than 1.1 × savings (e.g. sweep) that improves but stays above.
        let run = [p(0.3, 140.0), p(1.7, 125.0), p(3.1, 111.0)];
        assert_eq!(ausc(&run, 100.0, 5.0, 0.5), 0.0);
        assert_eq!(ausc_exact(&run, 100.0, 5.0), 0.0);
        assert_eq!(ausc(&[], 100.0, 5.0, 0.5), 0.0);
        assert_eq!(ausc_exact(&[], 100.0, 5.0), 0.0);
    }

    #[test]
    fn late_first_solution_counts_the_cap_before_it() {
        // Cap 110 for 1 s, then 55 for 1 s: (220 − 110 − 55) / 220 = 0.25. On the grid the
        // cell [0.5, 1] ramps from 110 to 55: (220 − 55 − 41.25 − 55) / 220 = 0.3125.
        let run = [p(1.0, 55.0)];
        assert!(close(ausc_exact(&run, 100.0, 2.0), 0.25));
        assert!(close(ausc(&run, 100.0, 2.0, 0.5), 0.3125));
    }

    #[test]
    fn unsorted_input_points_after_the_budget_and_worse_points() {
        let run = [p(3.0, 90.0), p(0.0, 100.0), p(9.0, 1.0), p(4.0, 95.0)];
        let sorted = [p(0.0, 100.0), p(3.0, 90.0)];
        assert_eq!(
            ausc_exact(&run, 100.0, 5.0),
            ausc_exact(&sorted, 100.0, 5.0)
        );
        assert_eq!(ausc(&run, 100.0, 5.0, 0.5), ausc(&sorted, 100.0, 5.0, 0.5));
        // (550 − 3·100 − 2·90) / 550
        assert!(close(ausc_exact(&run, 100.0, 5.0), 70.0 / 550.0));
    }

    #[test]
    fn grid_converges_to_exact() {
        let run = [
            p(0.013, 108.0),
            p(0.41, 101.0),
            p(1.337, 97.5),
            p(2.9, 96.0),
        ];
        let exact = ausc_exact(&run, 100.0, 3.7);
        let fine = ausc(&run, 100.0, 3.7, 1e-4);
        assert!((exact - fine).abs() < 1e-4, "{exact} vs {fine}");
        let coarse = ausc(&run, 100.0, 3.7, 0.5);
        assert!((exact - coarse).abs() > 1e-4);
    }

    #[test]
    fn degenerate_inputs_give_zero() {
        let run = [p(0.0, 50.0)];
        assert_eq!(ausc(&run, 0.0, 5.0, 0.5), 0.0);
        assert_eq!(ausc(&run, 100.0, 0.0, 0.5), 0.0);
        assert_eq!(ausc(&run, 100.0, 5.0, 0.0), 0.0);
        assert_eq!(ausc_exact(&run, f64::NAN, 5.0), 0.0);
    }

    #[test]
    fn budget_not_a_multiple_of_the_step() {
        // Grid 0, 0.5, 1.0 and then 1.2; 99 from the start: still exactly 0.1.
        let run = [p(0.0, 99.0)];
        assert!(close(ausc(&run, 100.0, 1.2, 0.5), 0.1));
    }
}
