//! Keys that serde accepts and drops: a parameterless section (`kind = "random"`) takes any key
//! without complaint, so every key given is looked for in the configuration it gave.

use crate::{ConfigError, SolverConfig};

/// The dotted key of the first value of `given` that `parsed` (the configuration `given` was
/// read into, serialised back) does not hold, if any. A value is looked into only where both
/// sides hold a table there (or arrays of tables of the same length): a literal may be written
/// in a form that serialises differently.
pub(crate) fn first_ignored_key(given: &toml::Table, parsed: &toml::Table) -> Option<String> {
    fn walk(path: &str, given: &toml::Table, parsed: &toml::Table) -> Option<String> {
        for (key, value) in given {
            let here = if path.is_empty() {
                key.clone()
            } else {
                format!("{path}.{key}")
            };
            let Some(kept) = parsed.get(key) else {
                return Some(here);
            };
            match (value, kept) {
                (toml::Value::Table(g), toml::Value::Table(p)) => {
                    if let Some(found) = walk(&here, g, p) {
                        return Some(found);
                    }
                }
                (toml::Value::Array(g), toml::Value::Array(p)) if g.len() == p.len() => {
                    for (i, (g, p)) in g.iter().zip(p).enumerate() {
                        if let (Some(g), Some(p)) = (g.as_table(), p.as_table())
                            && let Some(found) = walk(&format!("{here}[{i}]"), g, p)
                        {
                            return Some(found);
                        }
                    }
                }
                _ => {}
            }
        }
        None
    }
    walk("", given, parsed)
}

/// A [`ConfigError::Invalid`] for the first key of `given` that `config` dropped.
pub(crate) fn check_no_ignored_key(
    given: &toml::Table,
    config: &SolverConfig,
) -> Result<(), ConfigError> {
    let parsed = toml::Table::try_from(config).map_err(|e| ConfigError::Parse {
        file: None,
        message: e.to_string(),
    })?;
    match first_ignored_key(given, &parsed) {
        Some(key) => Err(ConfigError::Invalid {
            key,
            message: "is not a key of its section (unknown field)".into(),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_the_configuration_does_not_hold_is_named() {
        let given: toml::Table =
            toml::from_str("a = 1\n[s]\nkind = \"random\"\nnoise = 2\n[[l]]\nx = 1\n").unwrap();
        let parsed: toml::Table =
            toml::from_str("a = 1\n[s]\nkind = \"random\"\n[[l]]\nx = 1\n").unwrap();
        assert_eq!(
            first_ignored_key(&given, &parsed).as_deref(),
            Some("s.noise")
        );
        assert_eq!(first_ignored_key(&parsed, &parsed), None);
        let listed: toml::Table = toml::from_str("[[l]]\nx = 1\ny = 2\n").unwrap();
        assert_eq!(
            first_ignored_key(&listed, &parsed).as_deref(),
            Some("l[0].y")
        );
    }
}
