//! Tests of the seeded generators and the `.vrp` writer: determinism, the specified
//! distributions (statistics over many points with fixed seeds), and the file round trip.
//!
//! Tolerances are about four standard errors of the estimated quantity, so they are stable for
//! any seed, yet tight enough to catch a wrong parameter (noted next to each check).

use nrr_core::Metric;
use nrr_data::{
    Distribution, GRID_SIZE, GeneratorConfig, MIXED_CAPACITY, UnitSample, format_vrp, generate,
    parse_vrp, read_vrp, sample_unit, to_grid, write_vrp,
};
use rand::SeedableRng;
use rand_distr::Distribution as _;
use std::path::Path;

fn mixed(n: usize, seed: u64) -> GeneratorConfig {
    GeneratorConfig::new(Distribution::Mixed, n, seed)
}

fn uniform(n: usize, seed: u64) -> GeneratorConfig {
    GeneratorConfig::new(Distribution::Uniform, n, seed)
}

fn text(config: &GeneratorConfig, index: u64) -> String {
    let g = generate(config, index).unwrap();
    format_vrp(&g.instance, &g.comment).unwrap()
}

fn mean_var(values: impl IntoIterator<Item = f64>) -> (f64, f64, usize) {
    let v: Vec<f64> = values.into_iter().collect();
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var, v.len())
}

fn assert_close(what: &str, found: f64, expected: f64, tol: f64) {
    assert!(
        (found - expected).abs() <= tol,
        "{what}: found {found}, expected {expected} ± {tol}"
    );
}

/// 64-bit FNV-1a, to pin generated files without storing them.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// `P(f < c)` and `E[f · 1{f ≥ c}]` for `f ~ Beta(1/2, 9)`, exactly: with `f = t²` the density
/// `f^(-1/2) (1 - f)^8 / B` becomes the polynomial `2 (1 - t²)^8 / B` in `t`.
fn beta_half_nine_cut(c: f64) -> (f64, f64) {
    let binom = [1.0, 8.0, 28.0, 56.0, 70.0, 56.0, 28.0, 8.0, 1.0];
    let integral = |upper: f64, extra: i32| -> f64 {
        // ∫_0^upper 2 t^(2·extra) (1 - t²)^8 dt
        binom
            .iter()
            .enumerate()
            .map(|(k, b)| {
                let p = 2 * (k as i32 + extra) + 1;
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                2.0 * sign * b * upper.powi(p) / f64::from(p)
            })
            .sum()
    };
    let beta_fn = integral(1.0, 0);
    let below = integral(c.sqrt(), 0) / beta_fn;
    let mean_below = integral(c.sqrt(), 1) / beta_fn;
    (below, 0.5 / 9.5 - mean_below)
}

#[test]
fn same_seed_gives_byte_identical_files() {
    let dir = tempfile::tempdir().unwrap();
    for config in [mixed(200, 333), uniform(100, 1)] {
        for index in [0, 7] {
            let g1 = generate(&config, index).unwrap();
            let g2 = generate(&config, index).unwrap();
            assert_eq!(g1, g2);
            let a = dir.path().join("a.vrp");
            let b = dir.path().join("b.vrp");
            write_vrp(&a, &g1.instance, &g1.comment).unwrap();
            write_vrp(&b, &g2.instance, &g2.comment).unwrap();
            assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
            assert_eq!(
                std::fs::read_to_string(&a).unwrap(),
                text(&config, index),
                "write_vrp writes format_vrp's text"
            );
        }
    }
}

#[test]
fn generated_files_are_pinned() {
    // Fixed by the specification, rand 0.9 / rand_chacha 0.9 / rand_distr 0.5 and the file
    // layout. If this fails, generated data sets changed: bump the spec tag in generate.rs.
    let mixed_text = text(&mixed(20, 1), 3);
    let uniform_text = text(&uniform(20, 1), 3);
    let pinned = [
        (fnv1a(mixed_text.as_bytes()), 9_628_083_826_526_089_624),
        (fnv1a(uniform_text.as_bytes()), 3_186_322_444_333_668_124),
    ];
    for (i, (found, expected)) in pinned.into_iter().enumerate() {
        assert_eq!(
            found,
            expected,
            "file {i} changed:\n{}",
            [&mixed_text, &uniform_text][i]
        );
    }
}

#[test]
fn seeds_and_indices_give_different_instances() {
    for dist in [Distribution::Mixed, Distribution::Uniform] {
        let base = GeneratorConfig::new(dist, 50, 10);
        let other_seed = GeneratorConfig::new(dist, 50, 11);
        let a = generate(&base, 0).unwrap().instance;
        let b = generate(&base, 1).unwrap().instance;
        let c = generate(&other_seed, 0).unwrap().instance;
        assert_ne!(a.coords(), b.coords());
        assert_ne!(a.coords(), c.coords());
        assert_ne!(b.coords(), c.coords());
        assert_ne!(a.demands(), b.demands());
        assert_ne!(a.demands(), c.demands());
        assert_ne!(text(&base, 0), text(&base, 1));
    }
    // The instance does not depend on how many others are generated, and a different n is a
    // different data set.
    assert_ne!(text(&mixed(50, 10), 0), text(&mixed(51, 10), 0));
}

#[test]
fn names_and_comments_record_the_parameters() {
    let config = mixed(500, 333);
    let g = generate(&config, 7).unwrap();
    assert_eq!(g.instance.name(), "mixed_n500_s333_007");
    assert_eq!(config.instance_name(1234), "mixed_n500_s333_1234");
    assert_eq!(uniform(20, 0).instance_name(0), "uniform_n20_s0_000");
    let draws = sample_unit(&config, 7).unwrap().mixed.unwrap();
    for needle in [
        "nrr-generate/1".to_string(),
        "dist=mixed".into(),
        "n=500".into(),
        "seed=333".into(),
        "index=7".into(),
        "capacity=50".into(),
        format!("K={}", draws.num_components()),
        format!("n_uniform={}", draws.num_uniform),
    ] {
        assert!(g.comment.contains(&needle), "{needle} not in {}", g.comment);
    }
    assert!(!g.comment.contains(':'));
    let u = generate(&uniform(10, 2), 0).unwrap();
    assert!(
        u.comment
            .starts_with("nrr-generate/1 dist=uniform n=10 seed=2 index=0 ")
    );
}

/// Checks the grid instance against its unit-square sample and returns the sample.
fn check_grid(config: &GeneratorConfig, index: u64) -> UnitSample {
    let sample = sample_unit(config, index).unwrap();
    let inst = generate(config, index).unwrap().instance;
    assert_eq!(inst.metric(), &Metric::RoundedEuclidean);
    assert_eq!(inst.num_customers(), config.n);
    assert_eq!(inst.capacity(), sample.capacity);
    assert_eq!(inst.coord(0), to_grid(sample.depot));
    let grid = f64::from(GRID_SIZE);
    for (i, p) in inst.coords().iter().enumerate() {
        for v in [p.x, p.y] {
            assert!(
                v.fract() == 0.0 && (0.0..=grid).contains(&v),
                "node {i}: {p}"
            );
        }
        if i > 0 {
            assert_eq!(*p, to_grid(sample.customers[i - 1]));
            assert_eq!(inst.demand(i as u32), sample.demands[i - 1]);
        }
    }
    assert_eq!(inst.demand(0), 0);
    sample
}

#[test]
fn uniform_matches_its_specification() {
    let n = 50;
    let mut coords = Vec::new();
    let mut depots = Vec::new();
    let mut demands = Vec::new();
    for index in 0..200 {
        let s = check_grid(&uniform(n, 42), index);
        assert_eq!(s.capacity, 40);
        assert!(s.mixed.is_none());
        depots.push(s.depot);
        coords.extend(s.customers);
        demands.extend(s.demands);
    }
    // 10,000 customers: SE of the mean 0.0029, of the variance 0.00075.
    for axis in 0..2 {
        let (mean, var, _) = mean_var(coords.iter().map(|p| p[axis]));
        assert_close("uniform customer mean", mean, 0.5, 0.012);
        assert_close("uniform customer variance", var, 1.0 / 12.0, 0.003);
        let (mean, var, _) = mean_var(depots.iter().map(|p| p[axis]));
        assert_close("uniform depot mean", mean, 0.5, 0.08);
        assert_close("uniform depot variance", var, 1.0 / 12.0, 0.03);
    }
    assert!(
        coords
            .iter()
            .all(|p| (0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y))
    );
    check_demands(&demands);
    assert_eq!(sample_unit(&uniform(20, 1), 0).unwrap().capacity, 30);
    assert_eq!(sample_unit(&uniform(100, 1), 0).unwrap().capacity, 50);
}

/// Demands in 1..=9 with mean 5 and each value about 1/9 of the time (1..=10 would have
/// mean 5.5; SE of the mean over 10,000 draws is 0.026).
fn check_demands(demands: &[u32]) {
    assert!(demands.len() >= 10_000);
    assert!(demands.iter().all(|d| (1..=9).contains(d)));
    let (mean, var, _) = mean_var(demands.iter().map(|&d| f64::from(d)));
    assert_close("demand mean", mean, 5.0, 0.1);
    assert_close("demand variance", var, 80.0 / 12.0, 0.3);
    for value in 1..=9 {
        let freq = demands.iter().filter(|&&d| d == value).count() as f64 / demands.len() as f64;
        assert_close("demand frequency", freq, 1.0 / 9.0, 0.013);
    }
}

#[test]
fn beta_reference_values_agree_with_monte_carlo() {
    let (p_zero, mean_cut) = beta_half_nine_cut(0.04);
    assert_close("P(f < 0.04)", p_zero, 0.602_127, 1e-5);
    assert_close("E[f cut]", mean_cut, 0.045_278, 1e-5);
    let beta = rand_distr::Beta::new(0.5, 9.0).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    let draws: Vec<f64> = (0..200_000).map(|_| beta.sample(&mut rng)).collect();
    let zero = draws.iter().filter(|&&f| f < 0.04).count() as f64 / draws.len() as f64;
    let cut_mean = draws.iter().filter(|&&f| f >= 0.04).sum::<f64>() / draws.len() as f64;
    assert_close("MC P(f < 0.04)", zero, p_zero, 0.005);
    assert_close("MC E[f cut]", cut_mean, mean_cut, 0.0008);
}

#[test]
fn mixed_matches_its_specification() {
    let n = 100;
    let instances = 2000;
    let samples: Vec<UnitSample> = (0..instances)
        .map(|i| sample_unit(&mixed(n, 2024), i).unwrap())
        .collect();
    let mut demands = Vec::new();
    let mut uniform_points = Vec::new();
    let mut means = Vec::new();
    let mut variances = Vec::new();
    let mut ks = Vec::new();
    let mut component_pos = Vec::new();
    for s in &samples {
        let d = s.mixed.as_ref().unwrap();
        assert_eq!(s.capacity, MIXED_CAPACITY);
        assert_eq!(s.customers.len(), n);
        // Depot in the inner square exactly when drawn there.
        let inside = |v: f64| (1.0 / 3.0..=2.0 / 3.0).contains(&v);
        assert_eq!(d.depot_inner, inside(s.depot.x) && inside(s.depot.y));
        assert!((0.0..1.0).contains(&s.depot.x) && (0.0..1.0).contains(&s.depot.y));
        // Uniform fraction, its cut-off and the count of uniform customers.
        assert!((0.0..1.0).contains(&d.fraction_raw));
        let expected_fraction = if d.fraction_raw < 0.04 {
            0.0
        } else {
            d.fraction_raw
        };
        assert_eq!(d.fraction, expected_fraction);
        assert_eq!(d.num_uniform, (d.fraction * n as f64).round() as usize);
        // Mixture parameters.
        let k = d.num_components();
        assert!((1..=9).contains(&k), "K = {k}");
        assert_eq!(d.variances.len(), k);
        ks.push(k);
        means.extend(d.means.iter().flatten().copied());
        variances.extend(d.variances.iter().flatten().copied());
        let g = n - d.num_uniform;
        assert_eq!(d.components.len(), g);
        assert!(d.components.iter().all(|&c| (c as usize) < k));
        if k > 1 {
            component_pos.extend(d.components.iter().map(|&c| f64::from(c) / (k - 1) as f64));
        }
        // GMM customers are min-max normalised: the extremes are exactly 0 and 1.
        let gmm = &s.customers[..g];
        for axis in 0..2 {
            let lo = gmm.iter().map(|p| p[axis]).fold(f64::INFINITY, f64::min);
            let hi = gmm
                .iter()
                .map(|p| p[axis])
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!((lo, hi), (0.0, 1.0));
        }
        uniform_points.extend_from_slice(&s.customers[g..]);
        demands.extend_from_slice(&s.demands);
    }
    let count = instances as f64;

    // Depot inner with probability 1/2: SE 0.011.
    let inner = samples
        .iter()
        .filter(|s| s.mixed.as_ref().unwrap().depot_inner)
        .count() as f64;
    assert_close("P(depot inner)", inner / count, 0.5, 0.045);

    // K uniform in 1..=9: mean 5 (SE 0.058; 1..=10 would give 5.5), every value present.
    let (k_mean, _, _) = mean_var(ks.iter().map(|&k| k as f64));
    assert_close("mean K", k_mean, 5.0, 0.23);
    for k in 1..=9 {
        let freq = ks.iter().filter(|&&x| x == k).count() as f64 / count;
        assert_close("K frequency", freq, 1.0 / 9.0, 0.03);
    }
    // Means N(0, 1) per axis (~20,000 values: SE 0.007 and 0.01).
    let (m_mean, m_var, m_count) = mean_var(means);
    assert!(m_count > 15_000);
    assert_close("component mean, mean", m_mean, 0.0, 0.03);
    assert_close("component mean, variance", m_var, 1.0, 0.045);
    // Variances U(0.05, 0.1): mean 0.075 (SE 0.0001), spread (0.05)²/12.
    assert!(variances.iter().all(|v| (0.05..0.1).contains(v)));
    let (v_mean, v_var, _) = mean_var(variances);
    assert_close("component variance, mean", v_mean, 0.075, 0.0005);
    assert_close(
        "component variance, variance",
        v_var,
        0.0025 / 12.0,
        0.00002,
    );
    // Components picked uniformly: the relative position c / (K - 1) averages 1/2.
    let (pos_mean, _, _) = mean_var(component_pos);
    assert_close("component choice", pos_mean, 0.5, 0.01);

    // Uniform fraction: f ~ Beta(0.5, 9) cut below 0.04. SD of f ≈ 0.07, so over 2,000
    // instances SE ≈ 0.0016 for the means and 0.011 for P(f = 0). Beta(0.5, 5) would give
    // E ≈ 0.085 and P ≈ 0.47; Beta(0.5, 12) E ≈ 0.032 and P ≈ 0.67; no cut E = 0.053.
    let (p_zero, mean_cut) = beta_half_nine_cut(0.04);
    let draws: Vec<_> = samples.iter().map(|s| s.mixed.as_ref().unwrap()).collect();
    let (raw_mean, _, _) = mean_var(draws.iter().map(|d| d.fraction_raw));
    assert_close("mean raw Beta draw", raw_mean, 0.5 / 9.5, 0.0065);
    let (f_mean, _, _) = mean_var(draws.iter().map(|d| d.fraction));
    assert_close("mean uniform fraction", f_mean, mean_cut, 0.0065);
    let (realised, _, _) = mean_var(draws.iter().map(|d| d.num_uniform as f64 / n as f64));
    assert_close("mean realised fraction", realised, mean_cut, 0.0065);
    let zero = draws.iter().filter(|d| d.num_uniform == 0).count() as f64 / count;
    assert_close("P(no uniform customer)", zero, p_zero, 0.045);

    // The uniform customers really are U[0,1]² (several thousand points).
    assert!(uniform_points.len() > 5000, "{}", uniform_points.len());
    for axis in 0..2 {
        let (mean, var, _) = mean_var(uniform_points.iter().map(|p| p[axis]));
        assert_close("mixed uniform-part mean", mean, 0.5, 0.02);
        assert_close("mixed uniform-part variance", var, 1.0 / 12.0, 0.005);
    }
    check_demands(&demands);

    // Grid instances: integer coordinates in [0, 100000], matching the unit samples.
    for index in 0..100 {
        check_grid(&mixed(n, 2024), index);
    }
}

#[test]
fn outer_depots_avoid_the_inner_square() {
    let mut outer = Vec::new();
    for index in 0..1000 {
        let s = sample_unit(&mixed(5, 7), index).unwrap();
        if !s.mixed.unwrap().depot_inner {
            outer.push(s.depot);
        }
    }
    assert!(outer.len() > 400);
    // The band is symmetric around the centre: mean 1/2 per axis. Its variance is
    // (1/12 - (1/9)(1/108)) / (8/9) = 0.0925 (the inner square's share removed).
    for axis in 0..2 {
        let (mean, var, _) = mean_var(outer.iter().map(|p| p[axis]));
        assert_close("outer depot mean", mean, 0.5, 0.06);
        assert_close("outer depot variance", var, 0.0925, 0.012);
    }
}

#[test]
fn small_and_degenerate_sizes() {
    for n in [1, 2, 3] {
        for index in 0..100 {
            let s = check_grid(&mixed(n, 3), index);
            let d = s.mixed.unwrap();
            let g = n - d.num_uniform;
            if g == 1 {
                assert_eq!(s.customers[0].coords.as_slice(), &[0.5, 0.5]);
            }
        }
        check_grid(&uniform(n, 3), 0);
    }
    assert!(generate(&mixed(0, 1), 0).is_err());
    assert!(sample_unit(&uniform(0, 1), 0).is_err());
}

fn round_trip(config: &GeneratorConfig, index: u64, dir: &Path) {
    let g = generate(config, index).unwrap();
    let path = dir.join(format!("{}.vrp", g.instance.name()));
    write_vrp(&path, &g.instance, &g.comment).unwrap();
    let read = read_vrp(&path).unwrap();
    assert_eq!(read, g.instance);
    let parsed = parse_vrp(&format_vrp(&g.instance, &g.comment).unwrap(), &path).unwrap();
    assert_eq!(parsed, g.instance);
}

#[test]
fn written_files_read_back_identically() {
    let dir = tempfile::tempdir().unwrap();
    round_trip(&mixed(500, 333), 7, dir.path());
    round_trip(&mixed(1, 333), 0, dir.path());
    round_trip(&uniform(100, 5), 0, dir.path());
    round_trip(&uniform(20, 5), 3, dir.path());
}
