//! `nrr-data`: CVRPLIB `.vrp`/`.sol` reading and writing, and seeded instance generators.
#![deny(missing_docs)]

mod error;

pub use error::DataError;
mod sol;
mod vrp_read;
pub use sol::{SolFile, format_sol, parse_sol, read_sol, write_sol};
pub use vrp_read::{parse_vrp, read_vrp};
mod generate;
mod vrp_write;
pub use generate::{
    Distribution, GRID_SIZE, GeneratedInstance, GeneratorConfig, MAX_DEMAND, MIXED_CAPACITY,
    MIXED_FRACTION_BETA, MIXED_FRACTION_CUTOFF, MIXED_MAX_COMPONENTS, MIXED_VARIANCE_RANGE,
    MixedDraws, UnitSample, generate, instance_rng, sample_unit, to_grid, uniform_capacity,
};
pub use vrp_write::{format_vrp, write_vrp};
mod bks;
pub use bks::{Bks, bks_from_table, find_bks};
mod atomic;
pub use atomic::{check_writable, write_file_atomic};
