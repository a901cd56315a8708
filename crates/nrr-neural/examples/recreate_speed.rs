//! SG recreations per second of [`PomoRecreate`] on 16 sweep SGs of ~100 customers.
//!
//! The SGs come from the savings solution of a CVRPLIB instance (default X-n1001-k43 of
//! `../shared/data/cvrplib/X`), cut by the disjoint sweep with `n_target = 100`, exactly as the
//! `nrr` method ruins them. Run with
//!
//! ```text
//! cargo run --release -p nrr-neural --example recreate_speed -- \
//!     [--backend tract|onnxruntime] [--ort-lib PATH] [--starts 100] [--aug] \
//!     [--sampling N] [--batch-rollouts N] [--sgs 16] [--target 100] [--reps 3] \
//!     [--model PREFIX] [--polish K] [INSTANCE]
//! ```

use nrr_core::WorkingSolution;
use nrr_core::{InitialSolution, Problem, Recreate, SolverRng, SubGraphBuilder, SubProblem};
use nrr_heuristics::recreate::LocalSearchPolish;
use nrr_heuristics::{Savings, SweepSgParams, SweepSubGraphs};
use nrr_neural::{BackendKind, PomoModel, PomoParams, PomoRecreate};
use rand::SeedableRng;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut instance = root.join("../shared/data/cvrplib/X/X-n1001-k43.vrp");
    let (mut backend, mut ort_lib) = (BackendKind::Tract, None);
    let (mut starts, mut aug, mut sampling) = (100usize, false, None);
    let (mut batch_rollouts, mut sgs, mut target, mut reps) = (None, 16usize, 100usize, 3usize);
    let (mut model_path, mut polish) = (root.join("models/pomo-n50"), 0usize);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--backend" => backend = value()?.parse()?,
            "--ort-lib" => ort_lib = Some(PathBuf::from(value()?)),
            "--starts" => starts = value()?.parse()?,
            "--aug" => aug = true,
            "--sampling" => sampling = Some(value()?.parse()?),
            "--batch-rollouts" => batch_rollouts = Some(value()?.parse()?),
            "--sgs" => sgs = value()?.parse()?,
            "--target" => target = value()?.parse()?,
            "--reps" => reps = value()?.parse()?,
            "--model" => model_path = PathBuf::from(value()?),
            "--polish" => polish = value()?.parse()?,
            _ => instance = PathBuf::from(a),
        }
    }

    let problem = Problem::new(nrr_data::read_vrp(&instance)?);
    let mut rng = SolverRng::seed_from_u64(1);
    let init = Savings::default().initial(&problem, &nrr_core::Halt::never(), &mut rng)?;
    let state = WorkingSolution::from_solution(problem.instance(), &init);
    let graphs = SweepSubGraphs::new(SweepSgParams {
        target,
        ..SweepSgParams::default()
    })?
    .build(&problem, &state, &mut rng)?;
    let mut batch: Vec<SubProblem> = graphs
        .iter()
        .take(sgs)
        .map(|g| SubProblem::new(&problem, &state, g))
        .collect();
    if batch.len() < sgs {
        // Not enough disjoint SGs: add overlapping ones from sweeps with other start angles.
        let more = SweepSubGraphs::new(SweepSgParams {
            target,
            disjoint: false,
            ..SweepSgParams::default()
        })?
        .build(&problem, &state, &mut rng)?;
        let have: Vec<u64> = graphs.iter().map(|g| g.key()).collect();
        batch.extend(
            more.iter()
                .filter(|g| !have.contains(&g.key()))
                .take(sgs - batch.len())
                .map(|g| SubProblem::new(&problem, &state, g)),
        );
    }
    let sizes: Vec<usize> = batch.iter().map(|s| s.instance().num_customers()).collect();

    let t = Instant::now();
    let backend = backend.resolve(ort_lib.as_deref())?;
    let model = PomoModel::load(&model_path, &backend)?;
    let load_s = t.elapsed().as_secs_f64();
    let params = PomoParams {
        starts: Some(starts),
        augment: aug,
        polish,
        samples: sampling,
        batch_rollouts: batch_rollouts.unwrap_or(PomoRecreate::DEFAULT_BATCH_ROLLOUTS),
        ..PomoParams::default()
    };
    let mut recreate = PomoRecreate::new(model, params)?;
    println!(
        "{}: {} SGs, sizes {:?}; backend {}, model loaded in {load_s:.2} s",
        problem.instance().name(),
        batch.len(),
        sizes,
        backend.name()
    );
    // Warm-up (first-run allocations, tract's plan for the input set).
    recreate.recreate(&batch, None, &mut rng)?;
    let before = recreate.stats().clone();
    let polish_before = recreate.polish_time();
    let t = Instant::now();
    let mut ratio = 0.0;
    let mut better = 0;
    for _ in 0..reps {
        let out = recreate.best_rollouts(&batch, None, &mut rng)?;
        for (sub, best) in batch.iter().zip(&out) {
            let cost = best.as_ref().map_or(sub.current_cost(), |b| b.1);
            ratio += cost / sub.current_cost();
            better += usize::from(cost < sub.current_cost());
        }
    }
    let secs = t.elapsed().as_secs_f64();
    let s = recreate.stats();
    let per = |d: std::time::Duration, b: std::time::Duration| (d - b).as_secs_f64() / reps as f64;
    println!(
        "starts {starts} aug {aug} sampling {sampling:?} polish {polish}: {:.3} s per call of {} SGs = {:.2} SG/s \
         (encoder {:.3} s, decoder {:.3} s in {} steps, host {:.3} s, local search {:.3} s per call); \
         best rollout / savings tours {:.4} on average, cheaper in {better} of {} SGs",
        secs / reps as f64,
        batch.len(),
        (reps * batch.len()) as f64 / secs,
        per(s.encoder_time, before.encoder_time),
        per(s.decoder_time, before.decoder_time),
        (s.decoder_steps - before.decoder_steps) / reps as u64,
        per(s.host_time, before.host_time),
        (recreate.polish_time() - polish_before).as_secs_f64() / reps as f64,
        ratio / (reps * batch.len()) as f64,
        reps * batch.len(),
    );
    if polish > 0 {
        // The control: the same local search on the savings tours themselves.
        let (mut ratio, mut better, mut ls_better) = (0.0, 0, 0);
        let out = recreate.best_rollouts(&batch, None, &mut rng)?;
        for (sub, best) in batch.iter().zip(&out) {
            let (_, cost) = LocalSearchPolish::new(sub.instance()).polish(sub.current());
            ratio += cost / sub.current_cost();
            better += usize::from(cost < sub.current_cost());
            ls_better += usize::from(best.as_ref().is_some_and(|b| b.1 < cost));
        }
        println!(
            "control, local search on the savings tours: {:.4} on average, cheaper in {better} of {}; \
             polished rollouts beat it in {ls_better}",
            ratio / batch.len() as f64,
            batch.len()
        );
    }
    Ok(())
}
