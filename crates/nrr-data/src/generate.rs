//! Seeded, deterministic random CVRP instance generators (`uniform` and `mixed`).
//!
//! This text is the specification. A port (e.g. the Python data pipeline used for model training)
//! must sample from the same distributions; it need not reproduce the random streams bit for bit.
//!
//! # Common rules
//!
//! * **Random stream.** Instance `index` of a data set with seed `seed` uses
//!   `rand_chacha::ChaCha8Rng::seed_from_u64(seed)` followed by `set_stream(index)`, so that every
//!   instance is reproducible on its own and instances are independent of each other. The draws are
//!   taken in the order listed below. "U\[a, b)" is `Rng::random_range(a..b)` for floats (a plain
//!   `Rng::random::<f64>()` for U\[0, 1)), "U{a..=b}" is `Rng::random_range(a..=b)` for integers,
//!   N(0, 1) is `rand_distr::StandardNormal` and Beta is `rand_distr::Beta`.
//! * **Unit square first.** Points are first drawn in the unit square \[0, 1\]² ([`sample_unit`]
//!   returns them). The written instance puts node `i` at `(round(x · 100000), round(y · 100000))`
//!   on the integer grid \[0, 100000\]² ([`GRID_SIZE`]), rounding half away from zero (points are
//!   almost surely not at a half-integer; Python's `round` rounds halves to even, use
//!   `math.floor(v + 0.5)` for an exact match), with [`Metric::RoundedEuclidean`] (CVRPLIB
//!   `EUC_2D`). Node `0` is the depot, nodes `1..=n` the customers.
//! * **Demands.** Every customer's demand is drawn U{1..=9} after all coordinates, customer 1
//!   first. The depot's demand is 0.
//! * **Name.** `<dist>_n<n>_s<seed>_<index>` with the index zero-padded to three digits, e.g.
//!   `mixed_n500_s333_007` ([`GeneratorConfig::instance_name`]).
//!
//! # `uniform`
//!
//! The distribution of Nazari et al. / Kool et al. / POMO:
//!
//! 1. depot x, then y, each U\[0, 1);
//! 2. for each customer in order: x, then y, each U\[0, 1);
//! 3. demands U{1..=9};
//! 4. capacity by size: n ≤ 20 → 30, n ≤ 50 → 40, otherwise 50 (the Kool et al. convention
//!    extended to every n; no draw).
//!
//! # `mixed`
//!
//! The clustered-plus-uniform distribution of the NRR paper (appendix "Dataset generation"):
//!
//! 1. **Depot.** One Bernoulli(0.5) draw (`random_bool(0.5)`). If true ("inner"): x, then y,
//!    each U\[1/3, 2/3). Otherwise ("outer band"): draw x, then y, each U\[0, 1), and repeat
//!    until the point is not inside the closed square \[1/3, 2/3\]² (rejection sampling,
//!    acceptance 8/9).
//! 2. **Components.** K ~ U{1..=9}. (The paper text says "between 1 and 10"; like the reference
//!    code's `randint(1, 10)`, and DESIGN.md, we take 1..=9.)
//! 3. **Means.** For each component k = 0..K in order: μ_k,x then μ_k,y, each N(0, 1).
//! 4. **Variances.** For each component in order: σ²_k,x then σ²_k,y, each U\[0.05, 0.1)
//!    (a diagonal covariance; the standard deviation is the square root).
//! 5. **Uniform fraction.** f ~ Beta(0.5, 9); if f < 0.04 then f = 0. The number of uniform
//!    customers is `u = round(f · n)` (half away from zero), the number of GMM customers
//!    `g = n − u`.
//! 6. **GMM customers** (customers `1..=g`): for each, the component k ~ U{0..K−1} (uniform,
//!    not weighted), then ε_x, ε_y ~ N(0, 1), and the raw point is
//!    `(μ_k,x + σ_k,x · ε_x, μ_k,y + σ_k,y · ε_y)`.
//! 7. **Normalisation.** The g raw GMM points are min–max normalised per axis over the GMM points
//!    of this instance: `x' = (x − min x) / (max x − min x)`, so the extremes land exactly on 0
//!    and 1. When the range on an axis is zero (in particular when g = 1) every point gets 0.5 on
//!    that axis. The depot and the uniform customers are not involved.
//! 8. **Uniform customers** (customers `g+1..=n`): x, then y, each U\[0, 1).
//! 9. **Demands** U{1..=9}; **capacity 50** for every n.
//!
//! Demands follow the paper text ("random integers between 1 and 9", capacity 50). The
//! reference code draws wider demand weights; we deliberately follow the paper.
//!
//! # Comment
//!
//! The `COMMENT` of a generated file records the generator, its parameters and the realised
//! draws, e.g. `nrr-generate/1 dist=mixed n=500 seed=333 index=7 grid=0..100000 demand=1..9
//! capacity=50 depot=inner K=3 beta=0.5,9 f_raw=0.013210 f=0 n_uniform=0`.
//! The line uses no `:` so that simple `KEY : VALUE` readers are not confused.

use crate::DataError;
use nalgebra::Point2;
use nrr_core::{Instance, Metric};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Beta, Distribution as _, StandardNormal};
use std::fmt;
use std::str::FromStr;

/// Side of the integer coordinate grid: generated coordinates lie in `[0, GRID_SIZE]²`.
pub const GRID_SIZE: u32 = 100_000;

/// Demands are drawn uniformly from `1..=MAX_DEMAND`.
pub const MAX_DEMAND: u32 = 9;

/// Capacity of every `mixed` instance.
pub const MIXED_CAPACITY: u32 = 50;

/// Parameters `(α, β)` of the Beta distribution of the `mixed` uniform fraction.
pub const MIXED_FRACTION_BETA: (f64, f64) = (0.5, 9.0);

/// Uniform fractions below this are set to zero in `mixed`.
pub const MIXED_FRACTION_CUTOFF: f64 = 0.04;

/// Largest number of GMM components in `mixed` (K is drawn from `1..=MIXED_MAX_COMPONENTS`).
pub const MIXED_MAX_COMPONENTS: u32 = 9;

/// Range `[low, high)` of the per-axis variances of the `mixed` GMM components.
pub const MIXED_VARIANCE_RANGE: (f64, f64) = (0.05, 0.1);

/// Version tag written in the comment; bump it whenever the specification changes.
const SPEC_TAG: &str = "nrr-generate/1";

/// The coordinate distribution of a generator.
///
/// Parses from and displays as `"uniform"` / `"mixed"` (parsing ignores ASCII case).
///
/// ```
/// use nrr_data::Distribution;
///
/// let d: Distribution = "mixed".parse()?;
/// assert_eq!(d, Distribution::Mixed);
/// assert_eq!(Distribution::Uniform.to_string(), "uniform");
/// assert!("gaussian".parse::<Distribution>().is_err());
/// # Ok::<(), nrr_data::DataError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Distribution {
    /// Depot and customers uniform in the unit square; capacity 30/40/50 by size.
    Uniform,
    /// The NRR paper's mix: depot inner/outer, a Gaussian mixture plus a Beta-distributed
    /// fraction of uniform customers; capacity 50.
    Mixed,
}

impl Distribution {
    /// The lower-case name used on the command line and in file names.
    pub fn as_str(self) -> &'static str {
        match self {
            Distribution::Uniform => "uniform",
            Distribution::Mixed => "mixed",
        }
    }
}

impl fmt::Display for Distribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Distribution {
    type Err = DataError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.eq_ignore_ascii_case("uniform") {
            Ok(Distribution::Uniform)
        } else if s.eq_ignore_ascii_case("mixed") {
            Ok(Distribution::Mixed)
        } else {
            Err(DataError::Generator(format!(
                "unknown distribution '{s}' (expected 'uniform' or 'mixed')"
            )))
        }
    }
}

/// What to generate: the distribution, the number of customers and the data set's seed.
///
/// The instance index is passed separately to [`generate`], so one configuration describes a
/// whole data set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct GeneratorConfig {
    /// Coordinate distribution.
    pub dist: Distribution,
    /// Number of customers (the depot not counted); at least 1.
    pub n: usize,
    /// Seed of the data set.
    pub seed: u64,
}

impl GeneratorConfig {
    /// A configuration for `n` customers of distribution `dist` with seed `seed`.
    pub fn new(dist: Distribution, n: usize, seed: u64) -> Self {
        Self { dist, n, seed }
    }

    /// The name of instance `index`, e.g. `mixed_n500_s333_007` (also the file stem).
    pub fn instance_name(&self, index: u64) -> String {
        format!("{}_n{}_s{}_{index:03}", self.dist, self.n, self.seed)
    }

    /// The vehicle capacity of the generated instances.
    pub fn capacity(&self) -> u32 {
        match self.dist {
            Distribution::Uniform => uniform_capacity(self.n),
            Distribution::Mixed => MIXED_CAPACITY,
        }
    }

    fn check(&self) -> Result<(), DataError> {
        if self.n == 0 {
            return Err(DataError::Generator(
                "the number of customers n must be at least 1".into(),
            ));
        }
        // Node ids (depot included) must fit in a `NodeId` (u32).
        if self.n >= u32::MAX as usize {
            return Err(DataError::Generator(format!(
                "n = {} customers is too many (at most {})",
                self.n,
                u32::MAX - 1
            )));
        }
        Ok(())
    }
}

/// The capacity of a `uniform` instance with `n` customers: 30 up to 20 customers, 40 up to 50,
/// otherwise 50.
pub fn uniform_capacity(n: usize) -> u32 {
    match n {
        0..=20 => 30,
        21..=50 => 40,
        _ => 50,
    }
}

/// The realised random parameters of a `mixed` instance (for statistics and debugging).
#[derive(Debug, Clone, PartialEq)]
pub struct MixedDraws {
    /// Whether the depot was drawn in the inner square `[1/3, 2/3]²` (else in the outer band).
    pub depot_inner: bool,
    /// Component means `(μ_x, μ_y)`, one per component (so `means.len()` is K).
    pub means: Vec<[f64; 2]>,
    /// Per-axis variances `(σ²_x, σ²_y)`, one per component.
    pub variances: Vec<[f64; 2]>,
    /// The Beta(0.5, 9) draw before the cut-off.
    pub fraction_raw: f64,
    /// The uniform fraction used: `fraction_raw`, or 0 when that is below 0.04.
    pub fraction: f64,
    /// Number of uniform customers, `round(fraction · n)`; they are the last customers.
    pub num_uniform: usize,
    /// Component of each GMM customer, in customer order (`n − num_uniform` entries).
    pub components: Vec<u32>,
}

impl MixedDraws {
    /// Number of GMM components K.
    pub fn num_components(&self) -> usize {
        self.means.len()
    }
}

/// An instance before scaling to the grid: unit-square points, demands and capacity.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitSample {
    /// The depot, in `[0, 1]²`.
    pub depot: Point2<f64>,
    /// The customers in order (customer `c` is `customers[c - 1]`), in `[0, 1]²`.
    pub customers: Vec<Point2<f64>>,
    /// The customers' demands, in the same order, each in `1..=9`.
    pub demands: Vec<u32>,
    /// The vehicle capacity.
    pub capacity: u32,
    /// The `mixed` generator's realised parameters (`None` for `uniform`).
    pub mixed: Option<MixedDraws>,
}

/// A generated instance with the `COMMENT` describing how it was made.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedInstance {
    /// The instance on the integer grid, [`Metric::RoundedEuclidean`], named after
    /// [`GeneratorConfig::instance_name`].
    pub instance: Instance,
    /// Generator, parameters and realised draws, for the file's `COMMENT` line.
    pub comment: String,
}

/// The random stream of instance `index` of the data set with seed `seed`.
pub fn instance_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}

/// Draws instance `index` of `config` in the unit square (see the module documentation).
///
/// # Errors
///
/// [`DataError::Generator`] when `config.n` is 0 or does not fit a node id.
pub fn sample_unit(config: &GeneratorConfig, index: u64) -> Result<UnitSample, DataError> {
    config.check()?;
    let mut rng = instance_rng(config.seed, index);
    let n = config.n;
    let (depot, customers, mixed) = match config.dist {
        Distribution::Uniform => {
            let depot = unit_point(&mut rng);
            let customers = (0..n).map(|_| unit_point(&mut rng)).collect();
            (depot, customers, None)
        }
        Distribution::Mixed => {
            let (depot, customers, draws) = sample_mixed_coords(&mut rng, n);
            (depot, customers, Some(draws))
        }
    };
    let demands = (0..n).map(|_| rng.random_range(1..=MAX_DEMAND)).collect();
    Ok(UnitSample {
        depot,
        customers,
        demands,
        capacity: config.capacity(),
        mixed,
    })
}

/// Generates instance `index` of `config`: [`sample_unit`] scaled to the integer grid
/// `[0, 100000]²`, with its name and comment.
///
/// The result depends only on `config` and `index`.
///
/// # Errors
///
/// [`DataError::Generator`] when `config.n` is 0 or does not fit a node id.
///
/// ```
/// use nrr_data::{Distribution, GeneratorConfig, generate};
///
/// let config = GeneratorConfig::new(Distribution::Mixed, 100, 333);
/// let g = generate(&config, 7)?;
/// assert_eq!(g.instance.name(), "mixed_n100_s333_007");
/// assert_eq!(g.instance.num_customers(), 100);
/// assert_eq!(g.instance.capacity(), 50);
/// assert!(g.instance.coords().iter().all(|p| (0.0..=100000.0).contains(&p.x)));
/// assert!(g.comment.starts_with("nrr-generate/1 dist=mixed n=100 seed=333 index=7 "));
/// // Deterministic: the same configuration and index give the same instance.
/// assert_eq!(generate(&config, 7)?, g);
/// assert_ne!(generate(&config, 8)?.instance.coords(), g.instance.coords());
/// # Ok::<(), nrr_data::DataError>(())
/// ```
pub fn generate(config: &GeneratorConfig, index: u64) -> Result<GeneratedInstance, DataError> {
    let sample = sample_unit(config, index)?;
    let comment = make_comment(config, index, &sample);
    let coords = std::iter::once(sample.depot)
        .chain(sample.customers.iter().copied())
        .map(to_grid)
        .collect();
    let demands = std::iter::once(0)
        .chain(sample.demands.iter().copied())
        .collect();
    let instance = Instance::new(
        config.instance_name(index),
        coords,
        demands,
        sample.capacity,
        Metric::RoundedEuclidean,
    )
    .map_err(|e| DataError::Generator(format!("generated an invalid instance: {e}")))?;
    Ok(GeneratedInstance { instance, comment })
}

/// Maps a unit-square point to the integer grid: each coordinate times 100000, rounded half away
/// from zero.
pub fn to_grid(p: Point2<f64>) -> Point2<f64> {
    let s = f64::from(GRID_SIZE);
    Point2::new((p.x * s).round(), (p.y * s).round())
}

fn unit_point(rng: &mut ChaCha8Rng) -> Point2<f64> {
    let x = rng.random::<f64>();
    let y = rng.random::<f64>();
    Point2::new(x, y)
}

fn in_inner_square(p: Point2<f64>) -> bool {
    let inside = |v: f64| (1.0 / 3.0..=2.0 / 3.0).contains(&v);
    inside(p.x) && inside(p.y)
}

fn sample_mixed_coords(
    rng: &mut ChaCha8Rng,
    n: usize,
) -> (Point2<f64>, Vec<Point2<f64>>, MixedDraws) {
    // 1. Depot.
    let depot_inner = rng.random_bool(0.5);
    let depot = if depot_inner {
        let x = rng.random_range(1.0 / 3.0..2.0 / 3.0);
        let y = rng.random_range(1.0 / 3.0..2.0 / 3.0);
        Point2::new(x, y)
    } else {
        loop {
            let p = unit_point(rng);
            if !in_inner_square(p) {
                break p;
            }
        }
    };
    // 2.-4. Mixture.
    let k = rng.random_range(1..=MIXED_MAX_COMPONENTS) as usize;
    let mut normal = || -> f64 { StandardNormal.sample(&mut *rng) };
    let means: Vec<[f64; 2]> = (0..k).map(|_| [normal(), normal()]).collect();
    let (lo, hi) = MIXED_VARIANCE_RANGE;
    let variances: Vec<[f64; 2]> = (0..k)
        .map(|_| [rng.random_range(lo..hi), rng.random_range(lo..hi)])
        .collect();
    // 5. Uniform fraction.
    let (alpha, beta) = MIXED_FRACTION_BETA;
    let fraction_raw: f64 = Beta::new(alpha, beta)
        .expect("valid Beta parameters")
        .sample(rng);
    let fraction = if fraction_raw < MIXED_FRACTION_CUTOFF {
        0.0
    } else {
        fraction_raw
    };
    let num_uniform = ((fraction * n as f64).round() as usize).min(n);
    let num_gmm = n - num_uniform;
    // 6. GMM customers.
    let mut components = Vec::with_capacity(num_gmm);
    let mut customers = Vec::with_capacity(n);
    for _ in 0..num_gmm {
        let c = rng.random_range(0..k as u32);
        let ex: f64 = StandardNormal.sample(rng);
        let ey: f64 = StandardNormal.sample(rng);
        let (m, v) = (means[c as usize], variances[c as usize]);
        components.push(c);
        customers.push(Point2::new(
            m[0] + v[0].sqrt() * ex,
            m[1] + v[1].sqrt() * ey,
        ));
    }
    // 7. Min-max normalisation of the GMM points.
    min_max_normalise(&mut customers);
    // 8. Uniform customers.
    customers.extend((0..num_uniform).map(|_| unit_point(rng)));
    let draws = MixedDraws {
        depot_inner,
        means,
        variances,
        fraction_raw,
        fraction,
        num_uniform,
        components,
    };
    (depot, customers, draws)
}

/// Rescales each axis of `points` to `[0, 1]`; an axis with zero range goes to 0.5.
fn min_max_normalise(points: &mut [Point2<f64>]) {
    for axis in 0..2 {
        let (min, max) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[axis]), hi.max(p[axis]))
            });
        let range = max - min;
        for p in points.iter_mut() {
            p[axis] = if range > 0.0 {
                ((p[axis] - min) / range).clamp(0.0, 1.0)
            } else {
                0.5
            };
        }
    }
}

fn make_comment(config: &GeneratorConfig, index: u64, sample: &UnitSample) -> String {
    let mut s = format!(
        "{SPEC_TAG} dist={} n={} seed={} index={index} grid=0..{GRID_SIZE} demand=1..{MAX_DEMAND} \
         capacity={}",
        config.dist, config.n, config.seed, sample.capacity
    );
    if let Some(d) = &sample.mixed {
        let (alpha, beta) = MIXED_FRACTION_BETA;
        s.push_str(&format!(
            " depot={} K={} beta={alpha},{beta} f_raw={:.6} f={} n_uniform={}",
            if d.depot_inner { "inner" } else { "outer" },
            d.num_components(),
            d.fraction_raw,
            if d.fraction == 0.0 {
                "0".to_string()
            } else {
                format!("{:.6}", d.fraction)
            },
            d.num_uniform
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalisation_handles_degenerate_axes() {
        let mut one = vec![Point2::new(-3.0, 7.0)];
        min_max_normalise(&mut one);
        assert_eq!(one, vec![Point2::new(0.5, 0.5)]);
        let mut pts = vec![
            Point2::new(-1.0, 2.0),
            Point2::new(3.0, 2.0),
            Point2::new(0.0, 2.0),
        ];
        min_max_normalise(&mut pts);
        assert_eq!(
            pts,
            vec![
                Point2::new(0.0, 0.5),
                Point2::new(1.0, 0.5),
                Point2::new(0.25, 0.5)
            ]
        );
        let mut none: Vec<Point2<f64>> = Vec::new();
        min_max_normalise(&mut none);
    }

    #[test]
    fn capacities_follow_the_convention() {
        assert_eq!(uniform_capacity(1), 30);
        assert_eq!(uniform_capacity(20), 30);
        assert_eq!(uniform_capacity(21), 40);
        assert_eq!(uniform_capacity(50), 40);
        assert_eq!(uniform_capacity(51), 50);
        assert_eq!(uniform_capacity(30_000), 50);
        let mixed = GeneratorConfig::new(Distribution::Mixed, 10, 0);
        assert_eq!(mixed.capacity(), 50);
    }

    #[test]
    fn tiny_mixed_instances_are_valid() {
        for n in 1..=3 {
            for index in 0..200 {
                let config = GeneratorConfig::new(Distribution::Mixed, n, 5);
                let g = generate(&config, index).unwrap();
                assert_eq!(g.instance.num_customers(), n);
            }
        }
    }

    #[test]
    fn rejects_zero_customers() {
        let config = GeneratorConfig::new(Distribution::Uniform, 0, 1);
        let e = generate(&config, 0).unwrap_err().to_string();
        assert!(e.contains("at least 1"), "{e}");
    }
}
