//! Summary statistics over run records: the paper's Table 1 (cost, gap) and Table 2 (AUSC) per
//! method and data set, and a per-instance table, as Markdown and JSON.

use crate::record::RunRecord;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

/// Mean and population standard deviation of some values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanStd {
    /// The mean.
    pub mean: f64,
    /// The population standard deviation (0 for a single value), as `numpy.std` computes it.
    pub std: f64,
    /// How many values.
    pub count: usize,
}

impl MeanStd {
    /// The statistics of `values`; `None` when there are none.
    ///
    /// ```
    /// let s = nrr_bench::MeanStd::of(&[1.0, 3.0]).unwrap();
    /// assert_eq!((s.mean, s.std, s.count), (2.0, 1.0, 2));
    /// ```
    pub fn of(values: &[f64]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        Some(Self {
            mean,
            std: var.sqrt(),
            count: values.len(),
        })
    }

    fn format(&self, decimals: usize) -> String {
        if self.count > 1 {
            format!("{:.*} ± {:.*}", decimals, self.mean, decimals, self.std)
        } else {
            format!("{:.*}", decimals, self.mean)
        }
    }
}

/// One method on one data set, like a cell of the paper's Table 1 and Table 2.
///
/// Every statistic is taken over seeds: for each seed, the mean over the data set's instances
/// run with that seed; then the mean and standard deviation of those per-seed means.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GroupStats {
    /// Data set.
    pub dataset: String,
    /// Method.
    pub method: String,
    /// Number of distinct instances with at least one run.
    pub instances: usize,
    /// The seeds with at least one run.
    pub seeds: Vec<u64>,
    /// Number of runs.
    pub runs: usize,
    /// Final cost.
    pub cost: MeanStd,
    /// Gap in percent to each instance's reference ([`InstanceStats::reference`]).
    pub gap_percent: MeanStd,
    /// Whether some instance of the data set has no BKS (its gap is to the best found).
    pub gap_to_best_found: bool,
    /// The paper's AUSC (0.5 s grid).
    pub ausc: MeanStd,
    /// The AUSC with exact steps.
    pub ausc_exact: MeanStd,
    /// Seconds to the first solution (runs without one are left out).
    pub time_to_first_s: Option<MeanStd>,
    /// Iterations.
    pub iterations: MeanStd,
    /// The largest peak resident memory of any run, in KiB (its `peak_rss_kib`, else its
    /// `maxrss_kib`).
    pub peak_rss_kib: Option<u64>,
}

/// One method on one instance, over seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InstanceMethodStats {
    /// Method.
    pub method: String,
    /// Number of runs (seeds).
    pub runs: usize,
    /// Final cost.
    pub cost: MeanStd,
    /// Gap in percent to the instance's reference.
    pub gap_percent: MeanStd,
    /// The paper's AUSC.
    pub ausc: MeanStd,
}

/// One instance: its reference cost and each method's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InstanceStats {
    /// Data set.
    pub dataset: String,
    /// Instance name.
    pub instance: String,
    /// Number of customers.
    pub n: usize,
    /// Budget in seconds (of its runs; the largest if they differ).
    pub budget_s: f64,
    /// Best known cost, if known.
    pub bks: Option<f64>,
    /// What gaps are measured against: the BKS, else the best cost of any run in the records.
    pub reference: f64,
    /// Whether [`InstanceStats::reference`] is the BKS.
    pub reference_is_bks: bool,
    /// Savings cost (the AUSC cap is 1.1 times this).
    pub savings_cost: f64,
    /// Per method, in the summary's method order.
    pub methods: Vec<InstanceMethodStats>,
}

/// Everything `summary.md` and `summary.json` show.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The command that produced the results (for the reader), if known.
    pub command: Option<String>,
    /// Number of runs summarised.
    pub runs: usize,
    /// Methods, in table order.
    pub methods: Vec<String>,
    /// Per data set and method, data sets in name order.
    pub groups: Vec<GroupStats>,
    /// Per instance, by data set, then size, then name.
    pub instances: Vec<InstanceStats>,
}

fn gap(cost: f64, reference: f64) -> f64 {
    100.0 * (cost - reference) / reference
}

/// Summarises `records`. Methods appear in `method_order` first (those with runs), then any
/// others in order of first appearance. The gap of a run is to its instance's BKS, or, for an
/// instance without one, to the best cost any run of that instance in `records` found.
pub fn summarise(records: &[RunRecord], method_order: &[String]) -> Summary {
    let mut methods: Vec<String> = method_order
        .iter()
        .filter(|m| records.iter().any(|r| &r.method == *m))
        .cloned()
        .collect();
    for r in records {
        if !methods.contains(&r.method) {
            methods.push(r.method.clone());
        }
    }
    let rank = |m: &str| methods.iter().position(|x| x == m).unwrap_or(usize::MAX);

    // Reference cost per (dataset, instance).
    let mut by_instance: BTreeMap<(String, String), Vec<&RunRecord>> = BTreeMap::new();
    for r in records {
        by_instance
            .entry((r.dataset.clone(), r.instance.clone()))
            .or_default()
            .push(r);
    }
    let mut instances = Vec::new();
    let mut reference: BTreeMap<(String, String), f64> = BTreeMap::new();
    for ((dataset, instance), runs) in &by_instance {
        let bks = runs.iter().find_map(|r| r.bks);
        let best = runs.iter().map(|r| r.cost).fold(f64::INFINITY, f64::min);
        let reference_cost = bks.unwrap_or(best);
        reference.insert((dataset.clone(), instance.clone()), reference_cost);
        let mut per_method: BTreeMap<usize, Vec<&RunRecord>> = BTreeMap::new();
        for r in runs {
            per_method.entry(rank(&r.method)).or_default().push(r);
        }
        let stats = |rs: &[&RunRecord], f: &dyn Fn(&RunRecord) -> f64| {
            MeanStd::of(&rs.iter().map(|r| f(r)).collect::<Vec<_>>()).expect("non-empty")
        };
        instances.push(InstanceStats {
            dataset: dataset.clone(),
            instance: instance.clone(),
            n: runs[0].n,
            budget_s: runs.iter().map(|r| r.budget_s).fold(0.0, f64::max),
            bks,
            reference: reference_cost,
            reference_is_bks: bks.is_some(),
            savings_cost: runs[0].savings_cost,
            methods: per_method
                .values()
                .map(|rs| InstanceMethodStats {
                    method: rs[0].method.clone(),
                    runs: rs.len(),
                    cost: stats(rs, &|r| r.cost),
                    gap_percent: stats(rs, &|r| gap(r.cost, reference_cost)),
                    ausc: stats(rs, &|r| r.ausc),
                })
                .collect(),
        });
    }
    instances.sort_by(|a, b| (&a.dataset, a.n, &a.instance).cmp(&(&b.dataset, b.n, &b.instance)));

    // Per (dataset, method): per-seed means over instances, then mean ± std over seeds.
    let mut groups_map: BTreeMap<(String, usize), Vec<&RunRecord>> = BTreeMap::new();
    for r in records {
        groups_map
            .entry((r.dataset.clone(), rank(&r.method)))
            .or_default()
            .push(r);
    }
    let mut groups = Vec::new();
    for ((dataset, _), runs) in groups_map {
        let seeds: BTreeSet<u64> = runs.iter().map(|r| r.seed).collect();
        let over_seeds = |f: &dyn Fn(&RunRecord) -> Option<f64>| {
            let per_seed: Vec<f64> = seeds
                .iter()
                .filter_map(|&s| {
                    let vals: Vec<f64> = runs
                        .iter()
                        .filter(|r| r.seed == s)
                        .filter_map(|r| f(r))
                        .collect();
                    MeanStd::of(&vals).map(|m| m.mean)
                })
                .collect();
            MeanStd::of(&per_seed)
        };
        let reference_of = |r: &RunRecord| reference[&(r.dataset.clone(), r.instance.clone())];
        let names: BTreeSet<&str> = runs.iter().map(|r| r.instance.as_str()).collect();
        groups.push(GroupStats {
            dataset: dataset.clone(),
            method: runs[0].method.clone(),
            instances: names.len(),
            seeds: seeds.iter().copied().collect(),
            runs: runs.len(),
            cost: over_seeds(&|r| Some(r.cost)).expect("non-empty"),
            gap_percent: over_seeds(&|r| Some(gap(r.cost, reference_of(r)))).expect("non-empty"),
            gap_to_best_found: runs.iter().any(|r| r.bks.is_none()),
            ausc: over_seeds(&|r| Some(r.ausc)).expect("non-empty"),
            ausc_exact: over_seeds(&|r| Some(r.ausc_exact)).expect("non-empty"),
            time_to_first_s: over_seeds(&|r| r.time_to_first_s),
            iterations: over_seeds(&|r| Some(r.iterations as f64)).expect("non-empty"),
            peak_rss_kib: runs
                .iter()
                .filter_map(|r| r.peak_rss_kib.or(r.maxrss_kib))
                .max(),
        });
    }

    Summary {
        command: None,
        runs: records.len(),
        methods,
        groups,
        instances,
    }
}

fn mib(kib: Option<u64>) -> String {
    kib.map_or_else(|| "–".into(), |k| format!("{:.0}", k as f64 / 1024.0))
}

/// The Markdown text of `summary.md`: Table 1 (cost and gap), Table 2 (AUSC) and the
/// per-instance table.
pub fn markdown(summary: &Summary) -> String {
    let mut md = String::from("# Benchmark summary\n\n");
    if let Some(cmd) = &summary.command {
        let _ = writeln!(md, "Produced by:\n\n```\n{cmd}\n```\n");
    }
    let datasets: BTreeSet<&str> = summary.groups.iter().map(|g| g.dataset.as_str()).collect();
    let _ = writeln!(
        md,
        "{} runs on {} instances ({} data set{}), methods {}.\n",
        summary.runs,
        summary.instances.len(),
        datasets.len(),
        if datasets.len() == 1 { "" } else { "s" },
        summary.methods.join(", ")
    );
    md.push_str(
        "Each number is the mean over a data set's instances for one seed, then the mean ± \
         population standard deviation of those per-seed means over seeds (no ± with one seed). \
         Gap: `100 · (cost − BKS) / BKS`; † marks data sets where some instances have no BKS and \
         are measured against the best cost any run here found. Times are on the clock of the \
         trajectory (that of `nrr solve`'s engine, which starts once the instance is read). \
         Peak RSS: the largest of any run.\n\n",
    );

    md.push_str("## Table 1: cost and gap\n\n");
    md.push_str(
        "| data set | method | instances | seeds | cost | gap % | first solution (s) | \
         iterations | peak RSS (MiB) |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for g in &summary.groups {
        let _ = writeln!(
            md,
            "| {}{} | {} | {} | {} | {} | {} | {} | {} | {} |",
            g.dataset,
            if g.gap_to_best_found { " †" } else { "" },
            g.method,
            g.instances,
            g.seeds.len(),
            g.cost.format(1),
            g.gap_percent.format(2),
            g.time_to_first_s
                .map_or_else(|| "–".into(), |t| t.format(3)),
            g.iterations.format(0),
            mib(g.peak_rss_kib),
        );
    }

    md.push_str("\n## Table 2: AUSC\n\n");
    md.push_str(
        "Area under the search curve, cap 1.1 × savings cost (higher is better). Paper: the \
         best cost sampled every 0.5 s, trapezoidal rule (as `shared/tools/ausc.py`); exact: the \
         steps of the best cost integrated exactly.\n\n",
    );
    md.push_str("| data set | method | AUSC (paper, 0.5 s grid) | AUSC (exact steps) |\n");
    md.push_str("| --- | --- | ---: | ---: |\n");
    for g in &summary.groups {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            g.dataset,
            g.method,
            g.ausc.format(4),
            g.ausc_exact.format(4)
        );
    }

    md.push_str("\n## Per instance\n\nMean cost over seeds (mean gap %); * = no BKS, gap to the best found. AUSC cap: 1.1 × the savings reference cost.\n\n");
    let _ = write!(
        md,
        "| data set | instance | n | budget (s) | BKS | savings reference |"
    );
    for m in &summary.methods {
        let _ = write!(md, " {m} |");
    }
    md.push_str("\n| --- | --- | ---: | ---: | ---: | ---: |");
    for _ in &summary.methods {
        md.push_str(" ---: |");
    }
    md.push('\n');
    for inst in &summary.instances {
        let _ = write!(
            md,
            "| {} | {}{} | {} | {} | {} | {:.0} |",
            inst.dataset,
            inst.instance,
            if inst.reference_is_bks { "" } else { " *" },
            inst.n,
            inst.budget_s,
            inst.bks.map_or_else(|| "–".into(), |b| format!("{b}")),
            inst.savings_cost,
        );
        for m in &summary.methods {
            match inst.methods.iter().find(|s| &s.method == m) {
                Some(s) => {
                    let _ = write!(md, " {:.1} ({:.2}) |", s.cost.mean, s.gap_percent.mean);
                }
                None => md.push_str(" – |"),
            }
        }
        md.push('\n');
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::record;

    fn fixture() -> Vec<RunRecord> {
        let mut rs = Vec::new();
        // Data set X with BKS 100 (a) and 200 (b); methods m1, m2; seeds 1 and 2.
        for (inst, bks, costs) in [
            ("a", 100.0, [102.0, 104.0, 101.0, 101.0]),
            ("b", 200.0, [210.0, 206.0, 202.0, 204.0]),
        ] {
            for (k, (method, seed)) in [("m1", 1), ("m1", 2), ("m2", 1), ("m2", 2)]
                .into_iter()
                .enumerate()
            {
                let mut r = record("X", inst, method, seed, 5.0, costs[k]);
                r.bks = Some(bks);
                r.ausc = 0.01 * (k + 1) as f64;
                r.iterations = 10 * seed;
                r.peak_rss_kib = Some(1000 * (k as u64 + 1));
                rs.push(r);
            }
        }
        // Data set G without BKS: best found is 50 (m2, seed 1).
        rs.push(record("G", "g", "m1", 1, 5.0, 55.0));
        rs.push(record("G", "g", "m2", 1, 5.0, 50.0));
        rs
    }

    #[test]
    fn mean_and_population_std() {
        let s = MeanStd::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert_eq!((s.mean, s.std, s.count), (5.0, 2.0, 8));
        assert_eq!(MeanStd::of(&[3.0]).unwrap().std, 0.0);
        assert!(MeanStd::of(&[]).is_none());
    }

    #[test]
    fn tables_over_seeds_and_gap_to_best_found() {
        let order = ["m2".to_string(), "m1".to_string(), "absent".to_string()];
        let s = summarise(&fixture(), &order);
        assert_eq!(s.methods, ["m2", "m1"]);
        assert_eq!(s.runs, 10);
        let g = |d: &str, m: &str| {
            s.groups
                .iter()
                .find(|g| g.dataset == d && g.method == m)
                .unwrap()
        };
        // m1 on X: seed 1 mean (102 + 210) / 2 = 156, seed 2 (104 + 206) / 2 = 155.
        let x1 = g("X", "m1");
        assert_eq!(
            (x1.instances, x1.runs, x1.seeds.clone()),
            (2, 4, vec![1, 2])
        );
        assert_eq!((x1.cost.mean, x1.cost.std), (155.5, 0.5));
        // Gaps: seed 1 (2 % + 5 %) / 2 = 3.5 %, seed 2 (4 % + 3 %) / 2 = 3.5 %.
        assert!((x1.gap_percent.mean - 3.5).abs() < 1e-12);
        assert!(x1.gap_percent.std < 1e-12);
        // AUSC of m1: seed 1 runs have k = 0 → 0.01, seed 2 k = 1 → 0.02.
        assert!((x1.ausc.mean - 0.015).abs() < 1e-12);
        assert!((x1.ausc.std - 0.005).abs() < 1e-12);
        assert_eq!(x1.iterations.mean, 15.0);
        assert_eq!(x1.peak_rss_kib, Some(2000));
        assert!(!x1.gap_to_best_found);
        // m2 on X: seed 1 (1 % + 1 %) / 2, seed 2 (1 % + 2 %) / 2 → 1.25 ± 0.25.
        let x2 = g("X", "m2");
        assert!((x2.gap_percent.mean - 1.25).abs() < 1e-12);
        assert!((x2.gap_percent.std - 0.25).abs() < 1e-12);
        // G has no BKS: m1's 55 is 10 % above the best found (50).
        let g1 = g("G", "m1");
        assert!(g1.gap_to_best_found);
        assert!((g1.gap_percent.mean - 10.0).abs() < 1e-12);
        assert_eq!(g("G", "m2").gap_percent.mean, 0.0);
        // Groups: data sets in name order, methods in the given order.
        let order: Vec<(&str, &str)> = s
            .groups
            .iter()
            .map(|g| (g.dataset.as_str(), g.method.as_str()))
            .collect();
        assert_eq!(order, [("G", "m2"), ("G", "m1"), ("X", "m2"), ("X", "m1")]);

        let ig = &s.instances[0];
        assert_eq!(
            (ig.instance.as_str(), ig.reference, ig.reference_is_bks),
            ("g", 50.0, false)
        );
        let ia = s.instances.iter().find(|i| i.instance == "a").unwrap();
        assert_eq!(ia.reference, 100.0);
        assert_eq!(ia.methods[0].method, "m2");
        assert_eq!(ia.methods[0].cost.mean, 101.0);
        assert_eq!(ia.methods[1].cost.mean, 103.0);
        assert_eq!(ia.methods[1].cost.std, 1.0);
    }

    #[test]
    fn markdown_has_both_tables_and_the_per_instance_rows() {
        let mut s = summarise(&fixture(), &[]);
        s.command = Some("nrr bench --instances X".into());
        let md = markdown(&s);
        assert!(md.contains("nrr bench --instances X"));
        assert!(md.contains("## Table 1: cost and gap"));
        assert!(md.contains("## Table 2: AUSC"));
        assert!(
            md.contains("| X | m1 | 2 | 2 | 155.5 ± 0.5 | 3.50 ± 0.00 |"),
            "{md}"
        );
        assert!(md.contains("| G † | m1 | 1 | 1 | 55.0 | 10.00 |"), "{md}");
        assert!(
            md.contains("| G | g * | 10 | 5 | – | 100 | 55.0 (10.00) | 50.0 (0.00) |"),
            "{md}"
        );
        // Round trip through JSON.
        let json = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<Summary>(&json).unwrap(), s);
    }
}
