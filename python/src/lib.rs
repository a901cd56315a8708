//! The native part of the Python package `nrr` (imported as `nrr._nrr`; the Python package
//! `python/nrr` wraps it and is what users import).
//!
//! - [`instance`]: `Instance` (from a `.vrp` file, NumPy arrays or a `vrplib` dictionary);
//! - [`solve`]: one run of a preset or configuration, the GIL released while the engine runs,
//!   Ctrl-C polled on the calling thread;
//! - [`strategies`]: Python objects as the engine's scorer, recreate and observer;
//! - [`views`]: what those Python objects are handed (the state, the SGs, the sub-problems).
//!
//! Errors become Python exceptions with the message the `nrr` binary prints
//! ([`nrr_core::error_chain`]): bad input is a `ValueError`.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

mod instance;
mod solve;
mod strategies;
mod views;

/// `err` as a `ValueError` carrying the message the `nrr` binary prints for it.
fn value_error(err: &(dyn std::error::Error + 'static)) -> PyErr {
    PyValueError::new_err(nrr_core::error_chain(err))
}

/// The preset `name` changed by `set` (`KEY=VALUE`, in order, as `--set` takes them).
fn preset_config(name: &str, set: &[String]) -> PyResult<nrr_config::SolverConfig> {
    let preset: nrr_config::Preset = name.parse().map_err(|e| value_error(&e))?;
    let mut config = preset.config();
    config
        .apply(set.iter().map(String::as_str))
        .map_err(|e| value_error(&e))?;
    Ok(config)
}

/// A preset's configuration, changed by `set`, as TOML: what `nrr config show NAME --set ...`
/// prints.
#[pyfunction]
#[pyo3(signature = (name, set = Vec::new()))]
fn config_show(name: &str, set: Vec<String>) -> PyResult<String> {
    preset_config(name, &set)?
        .to_toml()
        .map_err(|e| value_error(&e))
}

/// A preset's configuration, changed by `set`, as JSON (the Python wrapper makes it a
/// dictionary that `solve(config=...)` takes back).
#[pyfunction]
#[pyo3(signature = (name, set = Vec::new()))]
fn config_json(name: &str, set: Vec<String>) -> PyResult<String> {
    serde_json::to_string(&preset_config(name, &set)?).map_err(|e| value_error(&e))
}

/// The preset names, in the order `nrr config list` prints them.
#[pyfunction]
fn config_presets() -> Vec<&'static str> {
    nrr_config::Preset::ALL.iter().map(|p| p.name()).collect()
}

/// A TOML configuration checked and with every default filled in, as TOML (what
/// `nrr config check FILE` prints), or a `ValueError` naming the key.
#[pyfunction]
fn config_check(text: &str) -> PyResult<String> {
    let config = nrr_config::SolverConfig::from_toml(text).map_err(|e| value_error(&e))?;
    config.to_toml().map_err(|e| value_error(&e))
}

/// The module `nrr._nrr`.
#[pymodule]
fn _nrr(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<instance::PyInstance>()?;
    m.add_class::<views::State>()?;
    m.add_class::<views::SubGraphs>()?;
    m.add_class::<views::SubProblemView>()?;
    m.add_function(wrap_pyfunction!(instance::read_vrp, m)?)?;
    m.add_function(wrap_pyfunction!(solve::solve, m)?)?;
    m.add_function(wrap_pyfunction!(config_show, m)?)?;
    m.add_function(wrap_pyfunction!(config_presets, m)?)?;
    m.add_function(wrap_pyfunction!(config_check, m)?)?;
    m.add_function(wrap_pyfunction!(config_json, m)?)?;
    m.add(
        "NODE_FEATURES",
        nrr_neural::nsf::features::NODE_FEATURES.to_vec(),
    )?;
    m.add(
        "SG_FEATURES",
        nrr_neural::nsf::features::SG_FEATURES.to_vec(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
