//! Teacher solutions for the supervised warm start of the POMO policy (`training/sl_train.py`).
//!
//! Generates instances with `nrr-data`'s seeded generators (half `mixed`, half `uniform`, the
//! training distribution of `training/`), solves each whole as one sub-problem with the SISR
//! sub-solver of `nrr-heuristic` started from savings, and writes one JSON object per line:
//! `{"depot":[x,y],"cust":[[x,y],…],"demand":[…],"capacity":c,"routes":[[…],…],"cost":…,
//! "savings_cost":…}` with coordinates in the unit square (the generator's grid / 100000),
//! customers numbered 1..=n, and costs on the grid.
//!
//! `--shape wedge` writes sub-graph-shaped instances instead, like the ones the engine hands
//! to a recreate: a `mixed` instance of 300–3000 customers is generated, and the `n`
//! customers of a random angular window around its depot (consecutive by polar angle, as a
//! sweep sub-graph collects them) form the sub-instance with the same depot; the capacity is
//! the generator's times a random factor in [1, 3] (routes of ~10–30 customers, as in the X
//! set). Coordinates are then in the model's frame (`nrr_neural::to_frame`, exactly as the
//! recreate maps a sub-graph) and costs on the grid.
//!
//! ```text
//! cargo run --release -p nrr-neural --example teacher_solutions -- \
//!     --n 50 --count 50000 --seed 1 --iterations 20 [--shape whole|wedge] \
//!     --out training/data/teacher-n50.jsonl
//! ```

use nrr_core::{
    InitialSolution, Instance, Metric, Problem, Recreate, Solution, SolverRng, SubGraph,
    SubProblem, WorkingSolution,
};
use nrr_data::{Distribution, GeneratorConfig, generate};
use nrr_heuristics::Savings;
use nrr_heuristics::recreate::{IterationBudget, SisrParams, SisrRecreate};
use rand::{Rng, SeedableRng};
use std::io::Write as _;
use std::path::PathBuf;

/// The generator's grid side: coordinates / GRID are in the unit square.
const GRID: f64 = 100_000.0;

fn main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let (mut n, mut count, mut seed, mut iterations) = (50usize, 1000u64, 1u64, 20.0f64);
    let mut out = PathBuf::from("teacher.jsonl");
    let mut wedge = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--n" => n = value()?.parse()?,
            "--count" => count = value()?.parse()?,
            "--seed" => seed = value()?.parse()?,
            "--iterations" => iterations = value()?.parse()?,
            "--out" => out = PathBuf::from(value()?),
            "--shape" => {
                wedge = match value()?.as_str() {
                    "whole" => false,
                    "wedge" => true,
                    other => return Err(format!("--shape: whole or wedge, not {other}").into()),
                }
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let mixed = GeneratorConfig::new(Distribution::Mixed, n, seed);
    let uniform = GeneratorConfig::new(Distribution::Uniform, n, seed);
    let mut recreate = SisrRecreate::new(SisrParams {
        iterations: IterationBudget::PerCustomer(iterations),
        ..SisrParams::default()
    })?;
    let mut rng = SolverRng::seed_from_u64(seed);
    let mut text = String::new();
    let (mut savings_total, mut teacher_total) = (0.0, 0.0);
    for i in 0..count {
        let problem = if wedge {
            Problem::new(wedge_instance(n, seed, i, &mut rng)?)
        } else {
            let config = if i % 2 == 0 { &mixed } else { &uniform };
            Problem::new(generate(config, i / 2)?.instance)
        };
        let inst = problem.instance();
        let init = Savings::default().initial(&problem, &nrr_core::Halt::never(), &mut rng)?;
        let state = WorkingSolution::from_solution(inst, &init);
        let all = (0..state.tours().len()).collect();
        let sub = SubProblem::new(&problem, &state, &SubGraph::new(&state, all));
        let solution = recreate
            .recreate(std::slice::from_ref(&sub), None, &mut rng)?
            .remove(0);
        let solution = Solution::new(sub.lift(&solution)?);
        solution.validate(inst)?;
        let cost = solution.cost(inst);
        let savings_cost = init.cost(inst);
        savings_total += savings_cost;
        teacher_total += cost;
        let frame = if wedge {
            Some(nrr_neural::to_frame(inst)?)
        } else {
            None
        };
        let unit = |k: usize| match &frame {
            Some(f) if k == 0 => f.depot.map(f64::from),
            Some(f) => f.customers[k - 1].map(f64::from),
            None => [inst.coords()[k].x / GRID, inst.coords()[k].y / GRID],
        };
        let line = serde_json::json!({
            "depot": unit(0),
            "cust": (1..=inst.num_customers()).map(unit).collect::<Vec<_>>(),
            "demand": &inst.demands()[1..],
            "capacity": inst.capacity(),
            "routes": solution.routes(),
            "cost": cost,
            "savings_cost": savings_cost,
        });
        text.push_str(&line.to_string());
        text.push('\n');
    }
    let mut file = std::fs::File::create(&out)?;
    file.write_all(text.as_bytes())?;
    println!(
        "{count} instances (n = {n}) to {}: teacher {:.2} % below savings",
        out.display(),
        100.0 * (savings_total - teacher_total) / savings_total
    );
    Ok(())
}

/// Instance `index` of the wedge shape: `n` customers of a larger generated `mixed` instance
/// that are consecutive by polar angle around its depot, with a scaled capacity.
fn wedge_instance(
    n: usize,
    seed: u64,
    index: u64,
    rng: &mut SolverRng,
) -> Result<Instance, Box<dyn std::error::Error + Send + Sync>> {
    let big_n = rng.random_range(300..=3000).max(n);
    let big = generate(
        &GeneratorConfig::new(Distribution::Mixed, big_n, seed),
        index,
    )?
    .instance;
    let depot = big.coords()[0];
    let mut by_angle: Vec<(f64, usize)> = (1..=big_n)
        .map(|c| {
            let p = big.coords()[c];
            ((p.y - depot.y).atan2(p.x - depot.x), c)
        })
        .collect();
    by_angle.sort_by(|a, b| a.0.total_cmp(&b.0));
    let first = rng.random_range(0..big_n);
    let chosen = (0..n).map(|k| by_angle[(first + k) % big_n].1);
    let mut coords = vec![depot];
    let mut demands = vec![0];
    for c in chosen {
        coords.push(big.coords()[c]);
        demands.push(big.demand(c as u32));
    }
    let capacity = (f64::from(big.capacity()) * rng.random_range(1.0..3.0)).round() as u32;
    Ok(Instance::new(
        format!("wedge-{index}"),
        coords,
        demands,
        capacity,
        Metric::RoundedEuclidean,
    )?)
}
