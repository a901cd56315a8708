//! The `nrr` command-line tool.

use clap::{Parser, Subcommand};

mod bench;
mod generate;
mod plot;
mod sg_data;
mod solve;

/// Neural Ruin Recreate: a CVRP solver for 100 to 30,000 customers.
#[derive(Parser)]
#[command(name = "nrr", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Generate seeded random CVRP instances as CVRPLIB `.vrp` files.
    Generate(generate::Args),
    /// Solve one CVRPLIB instance and report cost, gap to BKS and iterations.
    Solve(solve::Args),
    /// Run the paper's evaluation protocol: instances × methods × seeds, AUSC, gap tables.
    Bench(bench::Args),
    /// Draw SVG pictures: a solution's routes, run trajectories, per-instance gaps.
    Plot(plot::Args),
    /// Label every candidate sub-graph of sampled iterations with the improvement its
    /// recreation achieves: training data for the neural scoring function (`.npz`).
    SgData(sg_data::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(args) => generate::run(args),
        Command::Solve(args) => solve::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Plot(args) => plot::run(args),
        Command::SgData(args) => sg_data::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
