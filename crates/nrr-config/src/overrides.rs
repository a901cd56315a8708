//! Changing one key of a configuration: `nrr solve --set KEY=VALUE`.

use crate::{ConfigError, SolverConfig};

impl SolverConfig {
    /// Sets the dotted `key` (e.g. `search.recreate.iterations.per_customer`) to `value`, a
    /// TOML literal (`200`, `0.5`, `true`, `{ fixed = 1000 }`, `"text"`) or, if it is none,
    /// the text itself as a string.
    ///
    /// Setting a section's `kind` replaces the whole section by that kind with its default
    /// parameters (`search.recreate.kind=best-insertion`); set its parameters after it. A
    /// section that is absent (an optional one like `search.restart`) is created. The result is
    /// checked like a parsed file: an unknown key, a wrong type or a value out of range is an
    /// error naming it, and the configuration is then left unchanged.
    ///
    /// ```
    /// use nrr_config::{Preset, sections::RecreateConfig};
    /// let mut config = Preset::NrrHeuristic.config();
    /// config.set("search.recreate.kind", "best-insertion")?;
    /// config.set("search.recreate.order", "farthest-first")?;
    /// assert!(matches!(config.search.unwrap().recreate, RecreateConfig::BestInsertion(_)));
    /// let mut config = Preset::NrrHeuristic.config();
    /// assert!(config.set("search.recreate.starts", "8").is_err()); // a POMO key, not SISR's
    /// # Ok::<(), nrr_config::ConfigError>(())
    /// ```
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        let fail = |message: String| ConfigError::Set {
            assignment: format!("{key}={value}"),
            message,
        };
        let parts: Vec<&str> = key.split('.').map(str::trim).collect();
        if parts.iter().any(|p| p.is_empty()) {
            return Err(fail("the key has an empty part".into()));
        }
        let (last, path) = parts.split_last().expect("split gives at least one part");
        let mut root = toml::Table::try_from(&*self).map_err(|e| fail(e.to_string()))?;
        let mut table = &mut root;
        for (depth, part) in path.iter().enumerate() {
            let entry = table
                .entry(part.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = entry.as_table_mut().ok_or_else(|| {
                fail(format!(
                    "{} is a value, not a section",
                    parts[..=depth].join(".")
                ))
            })?;
        }
        if *last == "kind" {
            table.clear();
        }
        table.insert(last.to_string(), parse_value(value));
        let changed: SolverConfig = root
            .clone()
            .try_into()
            .map_err(|e: toml::de::Error| fail(e.message().trim_end().to_string()))?;
        crate::ignored::check_no_ignored_key(&root, &changed).map_err(|e| fail(e.to_string()))?;
        changed.validate().map_err(|e| fail(e.to_string()))?;
        *self = changed;
        Ok(())
    }

    /// Applies `KEY=VALUE` assignments in order ([`Self::set`]).
    pub fn apply<'s>(
        &mut self,
        assignments: impl IntoIterator<Item = &'s str>,
    ) -> Result<(), ConfigError> {
        for assignment in assignments {
            let Some((key, value)) = assignment.split_once('=') else {
                return Err(ConfigError::Set {
                    assignment: assignment.to_string(),
                    message: "expected KEY=VALUE".into(),
                });
            };
            self.set(key.trim(), value.trim())?;
        }
        Ok(())
    }
}

/// `value` as a TOML literal, or as a string when it is not one.
fn parse_value(value: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()))
}

#[cfg(test)]
mod tests {
    use crate::Preset;
    use crate::sections::*;

    #[test]
    fn numbers_booleans_tables_and_bare_strings() {
        let mut c = Preset::NrrHeuristic.config();
        c.apply([
            "search.subgraphs.kind=sweep",
            "search.subgraphs.target=150",
            "search.subgraphs.disjoint = false",
            "search.recreate.iterations={ fixed = 500 }",
            "init.construction.lambda=2",
            "search.restart.from=fresh",
        ])
        .unwrap();
        let s = c.search.as_ref().unwrap();
        let SubGraphsConfig::Sweep(sg) = &s.subgraphs else {
            panic!()
        };
        assert_eq!((sg.target, sg.disjoint), (150, false));
        let RecreateConfig::Sisr(sisr) = &s.recreate else {
            panic!()
        };
        assert_eq!(sisr.iterations, IterationBudget::Fixed(500));
        assert_eq!(s.restart.as_ref().unwrap().from, RestartFrom::Fresh);
        let Construction::Savings(savings) = &c.init.construction else {
            panic!()
        };
        assert_eq!(savings.lambda, 2.0);
        // The radial weight: one number or a list.
        c.set("init.construction.mu", "1.5").unwrap();
        let Construction::Savings(savings) = &c.init.construction else {
            panic!()
        };
        assert_eq!(savings.mu, RadialWeights::One(1.5));
        c.set("init.construction.mu", "[0, 2.0]").unwrap();
        let Construction::Savings(savings) = &c.init.construction else {
            panic!()
        };
        assert_eq!(savings.mu.values(), vec![0.0, 2.0]);
        assert!(c.set("init.construction.mu", "[]").is_err());
        assert!(c.set("init.construction.mu", "[1.0, -1.0]").is_err());
        assert!(c.set("init.construction.mu", "\"x\"").is_err());
    }

    #[test]
    fn a_kind_resets_its_section_and_a_missing_optional_section_is_created() {
        let mut c = Preset::Rr.config();
        c.set("search.scorer.kind", "potential").unwrap();
        c.set("search.scorer.noise", "0").unwrap();
        let s = c.search.as_ref().unwrap();
        let ScorerConfig::Potential(p) = &s.scorer else {
            panic!()
        };
        assert_eq!(p.noise, 0.0);
        assert_eq!(p.half_life, PotentialParams::default().half_life);
        c.set("init.local_search.neighbours", "10").unwrap();
        assert_eq!(c.init.local_search.as_ref().unwrap().neighbours, 10);
        // An absent optional section is created by setting one of its keys.
        assert!(c.init.fewer_routes.is_none());
        c.set("init.fewer_routes.max_increase", "0.01").unwrap();
        let f = c.init.fewer_routes.as_ref().unwrap();
        assert_eq!((f.max_increase, f.steps_per_customer), (0.01, 20.0));
        assert!(c.set("init.fewer_routes.max_increase", "-1").is_err());
        c.set("init.alternative.within", "0.2").unwrap();
        let a = c.init.alternative.as_ref().unwrap();
        assert!(matches!(a.construction, Construction::Sweep(_)) && a.params.within == 0.2);
        c.set("init.alternative.construction.kind", "savings")
            .unwrap();
        assert!(c.set("init.alternative.construction.lambda", "-1").is_err());
        assert!(c.set("init.alternative.within", "-0.1").is_err());
    }

    #[test]
    fn bad_assignments_name_the_problem_and_change_nothing() {
        let before = Preset::NrrHeuristic.config();
        let mut c = before.clone();
        for (assignment, expected) in [
            ("search.recreate.starts=4", "unknown field `starts`"),
            ("search.subgraphs.target=many", "invalid type"),
            ("search.selector.kind=best", "unknown variant `best`"),
            (
                "search.subgraphs.target.x=1",
                "search.subgraphs.target is a value",
            ),
            ("search..target=1", "empty part"),
            ("target", "expected KEY=VALUE"),
        ] {
            let e = c.apply([assignment]).unwrap_err().to_string();
            assert!(e.contains(expected), "{assignment}: {e}");
            assert_eq!(c, before);
        }
        let mut savings = Preset::Savings.config();
        let e = savings
            .set("search.selector.max", "4")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing field"), "{e}");
    }
}
