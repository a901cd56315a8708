//! Quality and speed of the recreate heuristics on sub-graph-sized CVRPs (~100 customers).
//!
//! Two sets of sub-instances:
//! - `X-kNN`: the depot and the 100 customers nearest to a random customer of a CVRPLIB X
//!   instance (default `X-n1001-k43`, read by a tiny local `EUC_2D` parser);
//! - `uniform`: 100 customers uniform on a `[0, 100000]²` grid, depot uniform, capacity 50,
//!   demands 1..=9 (what our sub-graphs look like).
//!
//! Each starts from a crude sweep split (customers by polar angle, cut when full; `--start
//! single` for one route per customer, `--start savings` for a savings solution). Printed per
//! method: mean cost, mean gap to the best cost any method found on that SG, mean time per SG
//! on one thread, then the wall time of one 16-SG batch through `Recreate::recreate`.
//!
//! ```text
//! cargo run --release -p nrr-heuristics --example subsolver_quality -- [--sgs 16] [--seed 1] [--start sweep|single|savings] [--vrp PATH]
//! ```

use nalgebra::Point2;
use nrr_core::{
    Instance, Metric, Problem, Recreate, Solution, SolverRng, SubGraph, SubProblem, WorkingSolution,
};
use nrr_heuristics::recreate::{
    BestInsertion, BestInsertionParams, InsertionOrder, IterationBudget, SisrParams, SisrRecreate,
};
use rand::{Rng, SeedableRng};
use std::time::Instant;

const SG_SIZE: usize = 100;

/// The depot and the `k` customers nearest to a random customer.
fn knn_subinstance(inst: &Instance, k: usize, rng: &mut SolverRng) -> Instance {
    let centre = inst.coord(rng.random_range(1..=inst.num_customers() as u32));
    let mut customers: Vec<u32> = inst.customers().collect();
    customers.sort_by(|&a, &b| {
        let (da, db) = (
            (inst.coord(a) - centre).norm(),
            (inst.coord(b) - centre).norm(),
        );
        da.total_cmp(&db).then(a.cmp(&b))
    });
    customers.truncate(k);
    inst.sub_instance("knn", &customers)
}

fn uniform_instance(n: usize, rng: &mut SolverRng) -> Instance {
    let mut point = || {
        Point2::new(
            rng.random_range(0..=100_000) as f64,
            rng.random_range(0..=100_000) as f64,
        )
    };
    let coords: Vec<Point2<f64>> = (0..=n).map(|_| point()).collect();
    let demands = (0..=n)
        .map(|i| if i == 0 { 0 } else { rng.random_range(1..=9) })
        .collect();
    Instance::new("uniform", coords, demands, 50, Metric::RoundedEuclidean).expect("valid")
}

/// Customers by polar angle around the depot, a new route whenever the next one does not fit.
fn sweep_split(inst: &Instance) -> Solution {
    let d = inst.depot();
    let angle = |c: u32| (inst.coord(c).y - d.y).atan2(inst.coord(c).x - d.x);
    let mut order: Vec<u32> = inst.customers().collect();
    order.sort_by(|&a, &b| angle(a).total_cmp(&angle(b)).then(a.cmp(&b)));
    let (mut routes, mut route, mut load) = (Vec::new(), Vec::new(), 0);
    for c in order {
        if load + inst.demand(c) > inst.capacity() {
            routes.push(std::mem::take(&mut route));
            load = 0;
        }
        route.push(c);
        load += inst.demand(c);
    }
    routes.push(route);
    Solution::new(routes)
}

type Method = (
    String,
    Box<dyn Fn(&Instance, &Solution, &mut SolverRng) -> Solution>,
);

/// The sub-solver with a fixed budget of `iterations`, its local search on or off.
fn sisr(iterations: u64, local_search: bool) -> SisrRecreate {
    SisrRecreate::new(SisrParams {
        iterations: IterationBudget::Fixed(iterations),
        local_search,
        ..SisrParams::default()
    })
    .expect("valid parameters")
}

fn methods() -> Vec<Method> {
    let mut out: Vec<Method> = vec![
        ("warm start".into(), Box::new(|_, s, _| s.clone())),
        (
            "best insertion (random)".into(),
            Box::new(|i, _, r| BestInsertion::default().solve(i, r)),
        ),
        (
            "best insertion (farthest)".into(),
            Box::new(|i, _, r| {
                BestInsertion::new(BestInsertionParams {
                    order: InsertionOrder::FarthestFirst,
                })
                .solve(i, r)
            }),
        ),
        (
            "savings (sub-instance)".into(),
            Box::new(|i, _, r| sisr(0, false).solve(i, None, None, r)),
        ),
        (
            "savings + LS".into(),
            Box::new(|i, _, r| sisr(0, true).solve(i, None, None, r)),
        ),
        (
            "warm start + LS".into(),
            Box::new(|i, s, r| sisr(0, true).solve(i, Some(s), None, r)),
        ),
    ];
    for iters in [250u64, 500, 1000, 2000, 5000, 10000] {
        out.push((
            format!("SISR {iters} it"),
            Box::new(move |i, s, r| sisr(iters, true).solve(i, Some(s), None, r)),
        ));
    }
    out.push((
        "SISR default (20/cust)".into(),
        Box::new(|i, s, r| SisrRecreate::default().solve(i, Some(s), None, r)),
    ));
    out
}

/// The warm start handed to the recreators: `sweep`, `single` (one route per customer) or
/// `savings` (Clarke-Wright on the sub-instance, like the engine's first iterations).
fn start_solution(inst: &Instance, kind: &str) -> Solution {
    match kind {
        "single" => Solution::new(inst.customers().map(|c| vec![c]).collect()),
        "savings" => sisr(0, false).solve(inst, None, None, &mut SolverRng::seed_from_u64(0)),
        _ => sweep_split(inst),
    }
}

fn evaluate(label: &str, instances: &[Instance], start: &str, seed: u64) {
    let starts: Vec<Solution> = instances.iter().map(|i| start_solution(i, start)).collect();
    let methods = methods();
    let mut costs = vec![vec![0.0; instances.len()]; methods.len()];
    let mut times = vec![0.0; methods.len()];
    for (k, (inst, start)) in instances.iter().zip(&starts).enumerate() {
        for (mi, (name, solve)) in methods.iter().enumerate() {
            let mut rng = SolverRng::seed_from_u64(seed ^ (k as u64) << 8);
            let t = Instant::now();
            let sol = solve(inst, start, &mut rng);
            times[mi] += t.elapsed().as_secs_f64() * 1e3;
            sol.validate(inst).unwrap_or_else(|e| panic!("{name}: {e}"));
            costs[mi][k] = sol.cost(inst);
        }
    }
    let best: Vec<f64> = (0..instances.len())
        .map(|k| costs.iter().map(|c| c[k]).fold(f64::INFINITY, f64::min))
        .collect();
    let routes: f64 =
        starts.iter().map(|s| s.num_routes() as f64).sum::<f64>() / starts.len() as f64;
    println!(
        "\n{label}: {} SGs of {SG_SIZE} customers ({start} start: {routes:.1} routes)",
        instances.len()
    );
    println!(
        "{:<28} {:>12} {:>9} {:>10}",
        "method", "mean cost", "gap %", "ms / SG"
    );
    for (mi, (name, _)) in methods.iter().enumerate() {
        let n = instances.len() as f64;
        let mean = costs[mi].iter().sum::<f64>() / n;
        let gap = costs[mi]
            .iter()
            .zip(&best)
            .map(|(c, b)| (c / b - 1.0) * 100.0)
            .sum::<f64>()
            / n;
        println!("{name:<28} {mean:>12.1} {gap:>9.2} {:>10.2}", times[mi] / n);
    }

    // One batch through the Recreate trait (rayon over all cores).
    let batch: Vec<SubProblem> = instances
        .iter()
        .zip(&starts)
        .map(|(inst, start)| {
            let problem = Problem::new(inst.clone());
            let state = WorkingSolution::from_solution(inst, start);
            let sg = SubGraph::new(&state, (0..state.tours().len()).collect());
            SubProblem::new(&problem, &state, &sg)
        })
        .collect();
    let mut rng = SolverRng::seed_from_u64(seed);
    let t = Instant::now();
    let sols = SisrRecreate::default()
        .recreate(&batch, None, &mut rng)
        .expect("recreate");
    let wall = t.elapsed().as_secs_f64() * 1e3;
    let mean: f64 = batch
        .iter()
        .zip(&sols)
        .map(|(b, s)| s.cost(b.instance()))
        .sum::<f64>()
        / batch.len() as f64;
    println!(
        "batch of {} through Recreate::recreate (SISR default, {} threads): {wall:.1} ms wall, mean cost {mean:.1}",
        batch.len(),
        rayon::current_num_threads()
    );
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let sgs: usize = arg("--sgs").and_then(|v| v.parse().ok()).unwrap_or(16);
    let start = arg("--start").unwrap_or_else(|| "sweep".into());
    let seed: u64 = arg("--seed").and_then(|v| v.parse().ok()).unwrap_or(1);
    let path = arg("--vrp").unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/cvrplib/X/X-n1001-k43.vrp"
        )
        .into()
    });

    let mut rng = SolverRng::seed_from_u64(seed);
    match nrr_data::read_vrp(path.as_ref()) {
        Ok(inst) => {
            let subs: Vec<Instance> = (0..sgs)
                .map(|_| knn_subinstance(&inst, SG_SIZE, &mut rng))
                .collect();
            evaluate(&format!("X-kNN ({path})"), &subs, &start, seed);
        }
        Err(e) => eprintln!("skipping the X set: {e}"),
    }
    let subs: Vec<Instance> = (0..sgs)
        .map(|_| uniform_instance(SG_SIZE, &mut rng))
        .collect();
    evaluate("uniform [0,100000]², Q = 50, q = 1..9", &subs, &start, seed);
    Ok(())
}
