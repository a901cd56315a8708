//! criterion benchmarks of the hot parts of a run (`cargo bench -p nrr-bench`):
//!
//! - `savings/uniform_{1000,4000,30000}`: the Clarke-Wright savings construction on generated
//!   uniform instances (neighbour lists built beforehand, not timed);
//! - `subgraphs_30k/*`: building the candidate SGs of a 30,000-customer savings solution
//!   (adjacency with the `nrr-heuristic` target of 200, sweep with 200 and with the paper's
//!   100, tour_knn);
//! - `recreate_sg100/*`: one recreate of a ~100-customer SG of X-n1001-k43 (SISR as configured
//!   in `nrr-heuristic`, and best insertion as in `rr`);
//! - `engine_iteration/*`: one full engine iteration of `nrr-heuristic` and `rr` on
//!   X-n1001-k43, starting from its savings solution.
//!
//! Each group takes 10 samples so that the whole run stays within a few minutes on 2 cores.

use criterion::measurement::WallTime;
use criterion::{BatchSize, BenchmarkGroup, Criterion, criterion_group, criterion_main};
use nrr_config::{NRR_HEURISTIC_SG_TARGET, NRR_HEURISTIC_SISR_PER_CUSTOMER, Preset, Resources};
use nrr_core::{
    InitialSolution, Problem, Recreate, Solution, SolverRng, Stop, SubGraphBuilder, SubProblem,
    WorkingSolution,
};
use nrr_data::{Distribution, GeneratorConfig, generate};
use nrr_heuristics::{
    AdjacencyParams, AdjacencySubGraphs, BestInsertion, IterationBudget, Savings, SisrParams,
    SisrRecreate, SweepSgParams, SweepSubGraphs, TourKnn,
};
use rand::SeedableRng;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

fn rng() -> SolverRng {
    SolverRng::seed_from_u64(1)
}

fn uniform(n: usize) -> Problem {
    let config = GeneratorConfig::new(Distribution::Uniform, n, 2024);
    Problem::new(generate(&config, 0).expect("generator").instance)
}

fn savings_solution(problem: &Problem) -> Solution {
    Savings::default()
        .initial(problem, &nrr_core::Halt::never(), &mut rng())
        .expect("savings")
}

/// X-n1001-k43 from the shared CVRPLIB folder, if it is there.
fn x1001() -> Option<Problem> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/cvrplib/X/X-n1001-k43.vrp");
    match nrr_data::read_vrp(&path) {
        Ok(inst) => Some(Problem::new(inst)),
        Err(e) => {
            eprintln!("skipping the X-n1001-k43 benchmarks: {e}");
            None
        }
    }
}

fn configure<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    group
}

fn savings(c: &mut Criterion) {
    let mut group = configure(c, "savings");
    for n in [1000, 4000, 30_000] {
        let problem = uniform(n);
        group.bench_function(format!("uniform_{n}"), |b| {
            b.iter(|| black_box(savings_solution(&problem)))
        });
    }
    group.finish();
}

fn subgraphs(c: &mut Criterion) {
    let problem = uniform(30_000);
    let solution = savings_solution(&problem);
    let state = WorkingSolution::from_solution(problem.instance(), &solution);
    let mut group = configure(c, "subgraphs_30k");
    let builders: Vec<(&str, Box<dyn SubGraphBuilder>)> = vec![
        (
            "adjacency_200",
            Box::new(
                AdjacencySubGraphs::new(AdjacencyParams {
                    target: NRR_HEURISTIC_SG_TARGET,
                    ..AdjacencyParams::default()
                })
                .expect("valid parameters"),
            ),
        ),
        (
            "sweep_disjoint_200",
            Box::new(
                SweepSubGraphs::new(SweepSgParams {
                    target: NRR_HEURISTIC_SG_TARGET,
                    ..SweepSgParams::default()
                })
                .expect("valid parameters"),
            ),
        ),
        ("sweep_disjoint_100", Box::new(SweepSubGraphs::default())),
        ("tour_knn_8", Box::new(TourKnn::default())),
    ];
    for (name, mut builder) in builders {
        let mut r = rng();
        group.bench_function(name, |b| {
            b.iter(|| black_box(builder.build(&problem, &state, &mut r).expect("sgs")))
        });
    }
    group.finish();
}

fn recreate(c: &mut Criterion) {
    let Some(problem) = x1001() else { return };
    let solution = savings_solution(&problem);
    let state = WorkingSolution::from_solution(problem.instance(), &solution);
    let sgs = SweepSubGraphs::default()
        .build(&problem, &state, &mut rng())
        .expect("sgs");
    let sg = sgs
        .iter()
        .min_by_key(|g| g.num_customers().abs_diff(100))
        .expect("at least one SG");
    let sub = [SubProblem::new(&problem, &state, sg)];
    let mut group = configure(c, "recreate_sg100");
    let mut sisr = SisrRecreate::new(SisrParams {
        iterations: IterationBudget::PerCustomer(NRR_HEURISTIC_SISR_PER_CUSTOMER),
        ..SisrParams::default()
    })
    .expect("valid parameters");
    let mut insertion = BestInsertion::default();
    let mut r = rng();
    group.bench_function(format!("sisr_{}_customers", sg.num_customers()), |b| {
        b.iter(|| black_box(sisr.recreate(&sub, None, &mut r).expect("sisr")))
    });
    group.bench_function(
        format!("best_insertion_{}_customers", sg.num_customers()),
        |b| b.iter(|| black_box(insertion.recreate(&sub, None, &mut r).expect("insertion"))),
    );
    group.finish();
}

fn engine_iteration(c: &mut Criterion) {
    let Some(problem) = x1001() else { return };
    let solution = savings_solution(&problem);
    let mut group = configure(c, "engine_iteration");
    for (name, method) in [
        ("nrr_heuristic_x1001", Preset::NrrHeuristic),
        ("rr_x1001", Preset::Rr),
    ] {
        group.bench_function(name, |b| {
            b.iter_batched(
                || solution.clone(),
                |start| {
                    let result = method
                        .config()
                        .engine(&problem, &Resources::default())
                        .expect("a loop method")
                        .with_initial_solution(start)
                        .with_stop(Stop::Iterations(1))
                        .with_seed(1)
                        .run()
                        .expect("run");
                    black_box(result.cost)
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, savings, subgraphs, recreate, engine_iteration);
criterion_main!(benches);
