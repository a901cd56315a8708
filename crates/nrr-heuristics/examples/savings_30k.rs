//! Times the savings initial solution on a generated 30,000-customer uniform instance
//! (coordinates on [0, 100000]², demands 1..=9, capacity 50).
//!
//! `cargo run --release -p nrr-heuristics --example savings_30k [n]`

use nalgebra::Point2;
use nrr_core::{
    InitialSolution, Instance, Metric, Problem, ScoreContext, Scorer, SolverRng, SubGraphBuilder,
    WorkingSolution,
};
use nrr_heuristics::{
    AddNn, PotentialScorer, Savings, Sweep, SweepSgParams, SweepSubGraphs, TourKnn,
};
use rand::{Rng, SeedableRng};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error + Send + Sync>> {
    let n: usize = std::env::args().nth(1).map_or(Ok(30_000), |a| a.parse())?;
    let mut rng = SolverRng::seed_from_u64(30_000);
    let coords = (0..=n)
        .map(|_| {
            Point2::new(
                rng.random_range(0.0..100_000.0),
                rng.random_range(0.0..100_000.0),
            )
        })
        .collect();
    let demands = (0..=n)
        .map(|i| if i == 0 { 0 } else { rng.random_range(1..=9) })
        .collect();
    let inst = Instance::new("uniform", coords, demands, 50, Metric::RoundedEuclidean)?;

    let t = Instant::now();
    let problem = Problem::new(inst);
    println!(
        "neighbour lists (k = 40): {:.3} s",
        t.elapsed().as_secs_f64()
    );

    let t = Instant::now();
    let sol = Savings::default().initial(&problem, &nrr_core::Halt::never(), &mut rng)?;
    let savings_time = t.elapsed().as_secs_f64();
    sol.validate(problem.instance())?;
    println!(
        "savings: {:.3} s, cost {:.0}, {} routes",
        savings_time,
        sol.cost(problem.instance()),
        sol.num_routes()
    );

    let state = WorkingSolution::from_solution(problem.instance(), &sol);
    let builders: Vec<Box<dyn SubGraphBuilder>> = vec![
        Box::new(SweepSubGraphs::default()),
        Box::new(
            SweepSubGraphs::new(SweepSgParams {
                disjoint: false,
                ..SweepSgParams::default()
            })
            .expect("valid parameters"),
        ),
        Box::new(TourKnn::default()),
        Box::new(AddNn::default()),
    ];
    for mut builder in builders {
        let t = Instant::now();
        let sgs = builder.build(&problem, &state, &mut rng)?;
        let build = t.elapsed().as_secs_f64();
        let mut scorer = PotentialScorer::default();
        let t = Instant::now();
        for iteration in 0..10 {
            let context = ScoreContext::new(iteration, 0.0);
            scorer.score(&problem, &state, &sgs, context, &mut rng)?;
        }
        println!(
            "{:>8}: {} SGs in {:.2} ms, potential scoring {:.2} ms per call",
            builder.name(),
            sgs.len(),
            1e3 * build,
            1e3 * t.elapsed().as_secs_f64() / 10.0
        );
    }

    let t = Instant::now();
    let sol = Sweep::default().initial(&problem, &nrr_core::Halt::never(), &mut rng)?;
    let sweep_time = t.elapsed().as_secs_f64();
    sol.validate(problem.instance())?;
    println!(
        "sweep:   {:.3} s, cost {:.0}, {} routes",
        sweep_time,
        sol.cost(problem.instance()),
        sol.num_routes()
    );
    Ok(())
}
