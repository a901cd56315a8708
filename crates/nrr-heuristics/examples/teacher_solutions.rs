//! Teacher solutions for the supervised warm start of the POMO policy (`training/sl_train.py`).
//!
//! Generates instances with `nrr-data`'s seeded generators (half `mixed`, half `uniform`, the
//! training distribution of `training/`), solves each whole as one sub-problem with the SISR
//! sub-solver of `nrr-heuristic` started from savings, and writes one JSON object per line:
//! `{"depot":[x,y],"cust":[[x,y],…],"demand":[…],"capacity":c,"routes":[[…],…],"cost":…,
//! "savings_cost":…}` with coordinates in the unit square (the generator's grid / 100000),
//! customers numbered 1..=n, and costs on the grid.
//!
//! ```text
//! cargo run --release -p nrr-heuristics --example teacher_solutions -- \
//!     --n 50 --count 50000 --seed 1 --iterations 20 --out training/data/teacher-n50.jsonl
//! ```

use nrr_core::{
    InitialSolution, Problem, Recreate, Solution, SolverRng, SubGraph, SubProblem, WorkingSolution,
};
use nrr_data::{Distribution, GeneratorConfig, generate};
use nrr_heuristics::Savings;
use nrr_heuristics::recreate::{IterationBudget, SisrRecreate};
use rand::SeedableRng;
use std::io::Write as _;
use std::path::PathBuf;

/// The generator's grid side: coordinates / GRID are in the unit square.
const GRID: f64 = 100_000.0;

fn main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let (mut n, mut count, mut seed, mut iterations) = (50usize, 1000u64, 1u64, 20.0f64);
    let mut out = PathBuf::from("teacher.jsonl");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--n" => n = value()?.parse()?,
            "--count" => count = value()?.parse()?,
            "--seed" => seed = value()?.parse()?,
            "--iterations" => iterations = value()?.parse()?,
            "--out" => out = PathBuf::from(value()?),
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let mixed = GeneratorConfig::new(Distribution::Mixed, n, seed);
    let uniform = GeneratorConfig::new(Distribution::Uniform, n, seed);
    let mut recreate =
        SisrRecreate::new().with_iterations(IterationBudget::PerCustomer(iterations));
    let mut rng = SolverRng::seed_from_u64(seed);
    let mut text = String::new();
    let (mut savings_total, mut teacher_total) = (0.0, 0.0);
    for i in 0..count {
        let config = if i % 2 == 0 { &mixed } else { &uniform };
        let problem = Problem::new(generate(config, i / 2)?.instance);
        let inst = problem.instance();
        let init = Savings::default().initial(&problem, &mut rng)?;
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
        let unit = |k: usize| [inst.coords()[k].x / GRID, inst.coords()[k].y / GRID];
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
