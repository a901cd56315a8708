//! `nrr-data`: CVRPLIB `.vrp`/`.sol` reading and writing, and seeded instance generators.
#![deny(missing_docs)]

mod error;

pub use error::DataError;
