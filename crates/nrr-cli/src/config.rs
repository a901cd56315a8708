//! `nrr config`: the preset configurations as TOML, to start a configuration file from.

use anyhow::Context;
use nrr_config::{Preset, SolverConfig};
use std::path::PathBuf;

/// Arguments of `nrr config`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand, Debug)]
enum Command {
    /// Print a preset (the configuration of `nrr solve --method NAME`) as TOML; `nrr solve
    /// --config FILE` reads it back.
    Show {
        /// The preset: savings, sweep, rr, nrr-heuristic or nrr.
        name: Preset,
        /// Change keys before printing, as `nrr solve --set` does.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// List the presets.
    List,
    /// Check a configuration file: print it as `nrr solve --config` understands it, with
    /// every default filled in.
    Check {
        /// The TOML file.
        file: PathBuf,
    },
}

/// Runs `nrr config`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.command {
        Command::Show { name, set } => {
            let mut config = name.config();
            config
                .apply(set.iter().map(String::as_str))
                .with_context(|| format!("changing the preset {name}"))?;
            print!("{}", config.to_toml()?);
        }
        Command::List => {
            for preset in Preset::ALL {
                let config = preset.config();
                let what = match &config.search {
                    None => "construction only".to_string(),
                    Some(s) => format!(
                        "{} SGs, {} scores, {} recreate",
                        s.subgraphs.kind(),
                        s.scorer.kind(),
                        s.recreate.kind()
                    ),
                };
                println!("{:<14} {what}", preset.name());
            }
        }
        Command::Check { file } => {
            let config = SolverConfig::from_toml_file(&file)?;
            print!("{}", config.to_toml()?);
        }
    }
    Ok(())
}
