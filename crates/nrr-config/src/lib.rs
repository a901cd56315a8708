//! One description of a solver for the library, the `nrr` binary and `nrr bench`.
//!
//! A [`SolverConfig`] names every strategy of the ruin-recreate loop with its parameters (the
//! initial solution, the SGs, the scorer, the selector, the recreate, the acceptance rule and
//! the restart rule). It is plain serde data: written and read as TOML
//! ([`SolverConfig::to_toml`], [`SolverConfig::from_toml`]), changed key by key
//! ([`SolverConfig::set`], what `nrr solve --set` does), and turned into an engine with
//! [`SolverConfig::engine`] or run with [`SolverConfig::solve`]. The named methods (`savings`,
//! `sweep`, `rr`, `nrr-heuristic`, `nrr`) are [`Preset`]s of it.
//!
//! The learned parts (the POMO recreate, the NSF scorer) are described here like the others;
//! building them needs the cargo feature `neural`, and without it they are a
//! [`ConfigError::NeuralDisabled`].
//!
//! ```
//! use nrr_config::{Preset, Resources};
//! use nrr_core::{Problem, Stop};
//!
//! let problem = Problem::new(nrr_data::read_vrp("../../data/A-n32-k5.vrp".as_ref())?);
//! let mut config = Preset::NrrHeuristic.config();
//! config.set("search.selector.max", "4")?;
//! let text = config.to_toml()?;
//! assert_eq!(nrr_config::SolverConfig::from_toml(&text)?, config);
//! let result = config.solve(&problem, &Resources::default(), Stop::Iterations(5), 1, Vec::new())?;
//! assert!(result.cost <= result.initial_cost);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod build;
mod error;
mod ignored;
mod models;
mod overrides;
mod presets;
pub mod sections;
mod validate;

pub use build::Resources;
pub use error::ConfigError;
pub use models::{MODELS_ENV, find_model};
pub use presets::{
    DELEGATE_MAX_CANDIDATES, DELEGATE_MAX_RECREATIONS, DELEGATE_MIN_CANDIDATES,
    NRR_HEURISTIC_SG_MAX_CUSTOMERS, NRR_HEURISTIC_SG_MAX_SHARE, NRR_HEURISTIC_SG_MIN_TOURS,
    NRR_HEURISTIC_SG_TARGET, NRR_HEURISTIC_SISR_PER_CUSTOMER, NRR_SG_TARGET, Preset, RESTART_AFTER,
};
pub use sections::{InitConfig, SearchConfig};

use serde::{Deserialize, Serialize};
use std::path::Path;

/// A complete solver: how the first solution is built and, unless it only constructs, the
/// ruin-recreate loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct SolverConfig {
    /// The initial solution.
    pub init: InitConfig,
    /// The ruin-recreate loop; absent for a construction heuristic alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchConfig>,
}

impl SolverConfig {
    /// A configuration that only runs `init`.
    pub fn construction(init: InitConfig) -> Self {
        Self { init, search: None }
    }

    /// A configuration with the loop `search` after `init`.
    pub fn with_search(init: InitConfig, search: SearchConfig) -> Self {
        Self {
            init,
            search: Some(search),
        }
    }

    /// Whether the configuration only constructs a solution (no loop).
    pub fn is_construction(&self) -> bool {
        self.search.is_none()
    }

    /// Whether building it needs the learned models (the POMO recreate, the NSF or delegate
    /// scorer, also as a part of a fallback or by-count scorer).
    pub fn uses_models(&self) -> bool {
        fn learned(scorer: &sections::ScorerConfig) -> bool {
            match scorer {
                sections::ScorerConfig::Nsf(_) | sections::ScorerConfig::Delegate(_) => true,
                sections::ScorerConfig::Fallback { primary, fallback } => {
                    learned(primary) || learned(fallback)
                }
                sections::ScorerConfig::ByCount { few, many, .. } => learned(few) || learned(many),
                sections::ScorerConfig::Random
                | sections::ScorerConfig::Potential(_)
                | sections::ScorerConfig::Recency => false,
            }
        }
        self.search.as_ref().is_some_and(|s| {
            matches!(s.recreate, sections::RecreateConfig::Pomo(_)) || learned(&s.scorer)
        })
    }

    /// Parses a TOML configuration and checks its values ([`Self::validate`]).
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let config: Self = toml::from_str(text).map_err(|e| ConfigError::Parse {
            file: None,
            message: match culprit(text) {
                Some(key) => format!("{}\n(the value of {key})", e.to_string().trim_end()),
                None => e.to_string(),
            },
        })?;
        if let Ok(given) = toml::from_str::<toml::Table>(text) {
            ignored::check_no_ignored_key(&given, &config)?;
        }
        config.validate()?;
        Ok(config)
    }

    /// Reads a TOML configuration file; errors name the file (and the line, for syntax and
    /// unknown keys).
    pub fn from_toml_file(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Read {
            path: path.to_path_buf(),
            source: e,
        })?;
        Self::from_toml(&text).map_err(|e| match e {
            ConfigError::Parse { message, .. } => ConfigError::Parse {
                file: Some(path.to_path_buf()),
                message,
            },
            ConfigError::Invalid { key, message } => ConfigError::Parse {
                file: Some(path.to_path_buf()),
                message: format!("{key}: {message}"),
            },
            other => other,
        })
    }

    /// The configuration as TOML; [`Self::from_toml`] reads it back to an equal value.
    pub fn to_toml(&self) -> Result<String, ConfigError> {
        toml::to_string(self).map_err(|e| ConfigError::Parse {
            file: None,
            message: e.to_string(),
        })
    }
}

/// Whether a table deserialises as the section type it is checked for.
type Check = fn(&toml::Table) -> bool;

/// The dotted key of the value a parse error is about, where the TOML parser cannot say: the
/// `kind`-tagged sections are buffered before their variant is read, which loses the position
/// of their keys. Each key of a failing section is tried alone with the section's `kind`.
fn culprit(text: &str) -> Option<String> {
    fn check<T: serde::de::DeserializeOwned>(t: &toml::Table) -> bool {
        T::deserialize(toml::Value::Table(t.clone())).is_ok()
    }
    let root: toml::Table = toml::from_str(text).ok()?;
    let sections: [(&str, &str, Check); 6] = [
        ("init", "construction", check::<sections::Construction>),
        ("search", "subgraphs", check::<sections::SubGraphsConfig>),
        ("search", "scorer", check::<sections::ScorerConfig>),
        ("search", "selector", check::<sections::SelectorConfig>),
        ("search", "recreate", check::<sections::RecreateConfig>),
        ("search", "acceptance", check::<sections::AcceptanceConfig>),
    ];
    for (parent, name, ok) in sections {
        let Some(table) = root.get(parent)?.get(name).and_then(|v| v.as_table()) else {
            continue;
        };
        if let Some(key) = culprit_in(&format!("{parent}.{name}"), table, ok) {
            return Some(key);
        }
    }
    None
}

/// The key of the section `table` at `path` whose value `ok` rejects: looked for first in the
/// nested sections of the same type (tables with a `kind`: a fallback scorer's `primary` and
/// `fallback`), then each key tried alone with the section's `kind`.
fn culprit_in(path: &str, table: &toml::Table, ok: Check) -> Option<String> {
    if ok(table) {
        return None;
    }
    for (key, value) in table {
        if let Some(nested) = value.as_table().filter(|t| t.contains_key("kind"))
            && let Some(found) = culprit_in(&format!("{path}.{key}"), nested, ok)
        {
            return Some(found);
        }
    }
    let kind = table.get("kind").cloned();
    for (key, value) in table.iter().filter(|(k, _)| *k != "kind") {
        let mut alone = toml::Table::new();
        if let Some(kind) = &kind {
            alone.insert("kind".into(), kind.clone());
        }
        alone.insert(key.clone(), value.clone());
        if !ok(&alone) {
            return Some(format!("{path}.{key}"));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_round_trips_through_toml() {
        for preset in Preset::ALL {
            let config = preset.config();
            config.validate().unwrap();
            let text = config.to_toml().unwrap();
            assert_eq!(SolverConfig::from_toml(&text).unwrap(), config, "{text}");
        }
    }

    #[test]
    fn a_section_may_name_only_its_kind() {
        let text = r#"
            [init.construction]
            kind = "sweep"
            [search.subgraphs]
            kind = "tour-knn"
            [search.scorer]
            kind = "random"
            [search.selector]
            kind = "multi"
            [search.recreate]
            kind = "sisr"
            [search.acceptance]
            kind = "threshold"
        "#;
        let config = SolverConfig::from_toml(text).unwrap();
        let search = config.search.unwrap();
        assert_eq!(
            search.selector,
            sections::SelectorConfig::Multi(sections::MultiParams {
                count: 8,
                temperature: 1.0
            })
        );
        assert_eq!(
            search.recreate,
            sections::RecreateConfig::Sisr(sections::SisrParams::default())
        );
        assert_eq!(search.tabu_tenure, nrr_core::Engine::DEFAULT_TABU_TENURE);
        assert!(search.restart.is_none());
    }

    #[test]
    fn unknown_keys_and_kinds_are_errors_that_name_them() {
        let typo = "[init.construction]\nkind = \"savings\"\nlamda = 2.0\n";
        let e = SolverConfig::from_toml(typo).unwrap_err().to_string();
        assert!(e.contains("lamda"), "{e}");
        let kind = "[init.construction]\nkind = \"christofides\"\n";
        let e = SolverConfig::from_toml(kind).unwrap_err().to_string();
        assert!(e.contains("christofides") && e.contains("savings"), "{e}");
        let section = "[init.construction]\nkind = \"savings\"\n[serach]\n";
        let e = SolverConfig::from_toml(section).unwrap_err().to_string();
        assert!(e.contains("serach"), "{e}");
    }

    #[test]
    fn a_file_error_names_the_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(
            &path,
            "[init.construction]\nkind = \"savings\"\nlambda = \"x\"\n",
        )
        .unwrap();
        let e = SolverConfig::from_toml_file(&path).unwrap_err().to_string();
        assert!(e.contains("bad.toml"), "{e}");
        assert!(e.contains("the value of init.construction.lambda"), "{e}");
        std::fs::write(
            &path,
            "[init.construction]\nkind = \"savings\"\n\n[search\n",
        )
        .unwrap();
        let e = SolverConfig::from_toml_file(&path).unwrap_err().to_string();
        assert!(e.contains("bad.toml") && e.contains("line 4"), "{e}");
        let e = SolverConfig::from_toml_file(&dir.path().join("none.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("none.toml"), "{e}");
    }
}
