//! POMO greedy multi-start (and ×8 augmentation) against Clarke–Wright savings and against the
//! SISR sub-solver of `nrr-heuristic` on generated instances solved whole: the validation
//! protocol of the POMO issue, in Rust.
//!
//! ```text
//! RAYON_NUM_THREADS=1 cargo run --release -p nrr-neural --example pomo_vs_savings -- \
//!     [--n 50] [--count 200] [--dist mixed|uniform] [--seed 12345] [--backend tract|onnxruntime] \
//!     [--model PREFIX] [--sisr 5,20,50] [--polish K]
//! ```
//! `--polish K` also runs both POMO variants with the `K` cheapest rollouts of every instance
//! improved by the local search (`PomoRecreate::with_polish`).
//! Costs are on the generator's integer grid (`[0, 100000]²`, rounded distances). `--sisr`
//! lists SISR iteration budgets per customer; each runs from the savings solution, so its time
//! can be set beside POMO's (run with `RAYON_NUM_THREADS=1` for a one-core comparison: the
//! POMO backends use one thread).

use nrr_core::{
    InitialSolution, Problem, Recreate, SolverRng, SubGraph, SubProblem, TourId, WorkingSolution,
};
use nrr_data::{Distribution, GeneratorConfig, generate};
use nrr_heuristics::Savings;
use nrr_heuristics::recreate::{IterationBudget, SisrParams, SisrRecreate};
use nrr_neural::{BackendKind, PomoModel, PomoParams, PomoRecreate};
use rand::SeedableRng;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let (mut n, mut count, mut seed) = (50usize, 200u64, 12345u64);
    let (mut dist, mut backend, mut ort_lib) = (Distribution::Mixed, BackendKind::Tract, None);
    let mut model_path = root.join("models/pomo-n50");
    let mut sisr: Vec<f64> = Vec::new();
    let mut polish_values = vec![0usize];
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--n" => n = value()?.parse()?,
            "--count" => count = value()?.parse()?,
            "--seed" => seed = value()?.parse()?,
            "--dist" => {
                dist = match value()?.as_str() {
                    "uniform" => Distribution::Uniform,
                    _ => Distribution::Mixed,
                }
            }
            "--backend" => backend = value()?.parse()?,
            "--ort-lib" => ort_lib = Some(PathBuf::from(value()?)),
            "--model" => model_path = PathBuf::from(value()?),
            "--sisr" => {
                sisr = value()?
                    .split(',')
                    .map(str::parse)
                    .collect::<Result<_, _>>()?
            }
            "--polish" => polish_values.push(value()?.parse()?),
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let backend = backend.resolve(ort_lib.as_deref())?;
    let config = GeneratorConfig::new(dist, n, seed);
    let mut rng = SolverRng::seed_from_u64(1);
    let mut batch = Vec::new();
    for i in 0..count {
        let problem = Problem::new(generate(&config, i)?.instance);
        let init = Savings::default().initial(&problem, &nrr_core::Halt::never(), &mut rng)?;
        let state = WorkingSolution::from_solution(problem.instance(), &init);
        let all: Vec<TourId> = (0..state.tours().len()).collect();
        batch.push(SubProblem::new(
            &problem,
            &state,
            &SubGraph::new(&state, all),
        ));
    }
    let savings: f64 = batch.iter().map(|s| s.current_cost()).sum::<f64>() / count as f64;
    println!(
        "{count} {} instances, n = {n}: savings {savings:.1}",
        dist.as_str()
    );
    for (polish, aug) in polish_values.iter().flat_map(|&p| [(p, false), (p, true)]) {
        let model = PomoModel::load(&model_path, &backend)?;
        let params = PomoParams {
            augment: aug,
            polish,
            ..PomoParams::default()
        };
        let mut pomo = PomoRecreate::new(model, params)?;
        let t = Instant::now();
        let mut total = 0.0;
        for chunk in batch.chunks(16) {
            for (sub, best) in chunk.iter().zip(pomo.best_rollouts(chunk, None, &mut rng)?) {
                total += best.map_or(sub.current_cost(), |b| b.1);
            }
        }
        let mean = total / count as f64;
        let ls = match polish {
            0 => String::new(),
            k => format!(" + local search of the {k} best"),
        };
        println!(
            "POMO greedy multi-start{}{ls}: {mean:.1} ({:+.2} % vs savings) in {:.1} s",
            if aug { " x8 aug" } else { "" },
            100.0 * (savings - mean) / savings,
            t.elapsed().as_secs_f64()
        );
    }
    for per_customer in sisr {
        let mut recreate = SisrRecreate::new(SisrParams {
            iterations: IterationBudget::PerCustomer(per_customer),
            ..SisrParams::default()
        })?;
        let t = Instant::now();
        let mut total = 0.0;
        for chunk in batch.chunks(16) {
            for (sub, sol) in chunk.iter().zip(recreate.recreate(chunk, None, &mut rng)?) {
                sol.validate(sub.instance())?;
                total += sol.cost(sub.instance());
            }
        }
        let mean = total / count as f64;
        println!(
            "SISR {per_customer} iterations/customer from savings: {mean:.1} ({:+.2} % vs savings) in {:.1} s",
            100.0 * (savings - mean) / savings,
            t.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
