//! The `nrr` command-line tool.

use clap::{Parser, Subcommand};

mod bench;
mod config;
mod generate;
mod models;
mod npz_out;
mod plot;
mod run_spec;
mod sg_data;
mod sg_log;
mod signals;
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
    /// Print, list or check solver configurations (the presets behind `--method`).
    Config(config::Args),
    /// Run the paper's evaluation protocol: instances × methods × seeds, AUSC, gap tables.
    Bench(bench::Args),
    /// Draw SVG pictures: a solution's routes, run trajectories, per-instance gaps.
    Plot(plot::Args),
    /// Label every candidate sub-graph of sampled iterations with the improvement its
    /// recreation achieves: training data for the neural scoring function (`.npz`).
    SgData(sg_data::Args),
    /// Record every sub-graph a run recreated, with its trial features and gain: training
    /// data for the learned delegate scorer (`.npz`).
    SgLog(sg_log::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(args) => generate::run(args),
        Command::Solve(args) => solve::run(args),
        Command::Config(args) => config::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Plot(args) => plot::run(args),
        Command::SgData(args) => sg_data::run(args),
        Command::SgLog(args) => sg_log::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {}", error_chain(&err));
            std::process::ExitCode::FAILURE
        }
    }
}

/// The messages of an error and its causes joined by `: ` ([`nrr_core::error_chain`]).
fn error_chain(err: &anyhow::Error) -> String {
    nrr_core::error_chain(err.as_ref())
}

#[cfg(test)]
mod tests {
    use super::error_chain;

    #[test]
    fn a_cause_already_in_the_message_is_printed_once() {
        let io = std::io::Error::other("disk full");
        let err = anyhow::Error::from(nrr_data::DataError::Io {
            path: "best.sol".into(),
            source: io,
        })
        .context("--out cannot be written");
        assert_eq!(
            error_chain(&err),
            "--out cannot be written: best.sol: disk full"
        );
        let plain = anyhow::anyhow!("inner").context("outer");
        assert_eq!(error_chain(&plain), "outer: inner");
    }
}
