//! The `nrr` command-line tool.

use clap::{Parser, Subcommand};

mod generate;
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
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(args) => generate::run(args),
        Command::Solve(args) => solve::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
