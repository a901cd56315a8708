//! Parses a `.vrp` file and builds 50-nearest-neighbour lists, printing how long each took.
//!
//! `cargo run --release -p nrr-data --example parse_stats -- path/to/file.vrp`

use nrr_core::NeighbourLists;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Some(path) = std::env::args_os().nth(1).map(PathBuf::from) else {
        eprintln!("usage: parse_stats FILE.vrp");
        std::process::exit(2);
    };
    let start = Instant::now();
    let inst = nrr_data::read_vrp(&path)?;
    let parsed = start.elapsed();
    let start = Instant::now();
    let neighbours = NeighbourLists::build(&inst, 50);
    let built = start.elapsed();
    println!("instance:        {}", inst.name());
    println!("customers:       {}", inst.num_customers());
    println!("parse time:      {:.3} ms", parsed.as_secs_f64() * 1e3);
    println!(
        "neighbours k={}: {:.3} ms ({} KiB)",
        neighbours.k(),
        built.as_secs_f64() * 1e3,
        neighbours.memory_bytes() / 1024
    );
    Ok(())
}
