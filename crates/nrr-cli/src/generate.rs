//! `nrr generate`: write seeded random instances as CVRPLIB `.vrp` files.

use anyhow::{Context, bail};
use nrr_data::{Distribution, GeneratorConfig, generate, write_vrp};
use std::path::{Path, PathBuf};

/// Arguments of `nrr generate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Coordinate distribution: `mixed` (the NRR paper's clustered + uniform mix, capacity 50)
    /// or `uniform` (unit square, capacity 30/40/50 by size).
    #[arg(long, default_value = "mixed", value_parser = parse_dist())]
    pub dist: Distribution,
    /// Number of customers per instance (the depot not counted).
    #[arg(long, value_name = "N")]
    pub n: usize,
    /// Number of instances; they get the indices 0..COUNT.
    #[arg(long, default_value_t = 1, value_name = "COUNT")]
    pub count: u64,
    /// Seed of the data set; instance `i` uses random stream `i` of this seed.
    #[arg(long, default_value_t = 0, value_name = "SEED")]
    pub seed: u64,
    /// Output directory, created if needed. Files are named like `mixed_n500_s333_007.vrp`.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Generates `args.count` instances into `args.out` and prints a one-line summary.
///
/// Arguments are checked before anything is written. Each file is written atomically; if a
/// write fails, the files this run had newly created are removed again (files that existed
/// before are left, since the run would have rewritten them identically) and so is the output
/// directory if this run created it and it is empty.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.n == 0 {
        bail!("--n must be at least 1 (the number of customers per instance)");
    }
    if args.count == 0 {
        bail!("--count must be at least 1");
    }
    let config = GeneratorConfig::new(args.dist, args.n, args.seed);
    // Catches what the generator refuses (e.g. n too large) before touching the disk.
    generate(&config, 0).context("cannot generate the instances")?;

    let dir_existed = args.out.exists();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create the output directory {}", args.out.display()))?;
    let mut created: Vec<PathBuf> = Vec::new();
    let result = write_all(&config, args.count, &args.out, &mut created);
    if let Err(err) = result {
        for path in &created {
            let _ = std::fs::remove_file(path);
        }
        if !dir_existed {
            let _ = std::fs::remove_dir(&args.out);
        }
        return Err(err);
    }
    let range = if args.count == 1 {
        format!("{}.vrp", config.instance_name(0))
    } else {
        format!(
            "{}.vrp .. {}.vrp",
            config.instance_name(0),
            config.instance_name(args.count - 1)
        )
    };
    println!(
        "wrote {} {} instance{} (n = {}, seed = {}) to {}: {range}",
        args.count,
        args.dist,
        if args.count == 1 { "" } else { "s" },
        args.n,
        args.seed,
        args.out.display()
    );
    Ok(())
}

/// Parser listing the possible values in `--help` and in error messages.
fn parse_dist() -> impl clap::builder::TypedValueParser<Value = Distribution> {
    use clap::builder::{PossibleValuesParser, TypedValueParser as _};
    PossibleValuesParser::new(["mixed", "uniform"]).map(|s| {
        s.parse::<Distribution>()
            .expect("a listed distribution parses")
    })
}

fn write_all(
    config: &GeneratorConfig,
    count: u64,
    dir: &Path,
    created: &mut Vec<PathBuf>,
) -> anyhow::Result<()> {
    for index in 0..count {
        let g =
            generate(config, index).with_context(|| format!("cannot generate instance {index}"))?;
        let path = dir.join(format!("{}.vrp", g.instance.name()));
        let existed = path.exists();
        write_vrp(&path, &g.instance, &g.comment).context("cannot write the instance file")?;
        if !existed {
            created.push(path);
        }
    }
    Ok(())
}
