//! Strategy parameters: each built-in strategy is constructed from one serde `Params` type that
//! holds its defaults, documents each value's range and checks it with one policy — a value
//! out of range is rejected with its key named, never clamped.
//!
//! The configuration (`nrr-config`) embeds these types as they are, so a parameter is written
//! once: its field, its default and its check live beside the strategy that reads it.
//!
//! ```
//! use nrr_core::params::{Check, ParamError, Params};
//! use serde::{Deserialize, Serialize};
//!
//! /// The parameters of a made-up strategy.
//! #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
//! #[serde(default, deny_unknown_fields)]
//! struct MyParams {
//!     /// Share of something, in [0, 1].
//!     share: f64,
//! }
//!
//! impl Params for MyParams {
//!     fn check(&self, c: &mut Check) -> Result<(), ParamError> {
//!         c.range("share", self.share, 0.0, 1.0)
//!     }
//! }
//!
//! let e = MyParams { share: 2.0 }.validate().unwrap_err();
//! assert_eq!(e.key, "share");
//! assert_eq!(e.to_string(), "share must be a number in [0, 1], got 2");
//! let e = MyParams { share: 2.0 }.validate_under("search.mine").unwrap_err();
//! assert_eq!(e.key, "search.mine.share");
//! ```

use serde::Serialize;
use serde::de::DeserializeOwned;

/// A parameter out of its range: the dotted key and what is wrong with the value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{key} {message}")]
pub struct ParamError {
    /// The dotted key of the value (`blink_rate`, or `search.recreate.blink_rate` under a
    /// configuration section).
    pub key: String,
    /// What is wrong, e.g. `must be a number in [0, 1], got 1.5`.
    pub message: String,
}

impl ParamError {
    /// The same error with its key placed under `prefix` (`search.recreate` +
    /// `blink_rate` → `search.recreate.blink_rate`).
    #[must_use]
    pub fn under(mut self, prefix: &str) -> Self {
        if !prefix.is_empty() {
            self.key = format!("{prefix}.{}", self.key);
        }
        self
    }
}

/// The range checks of a parameter set, naming each value by its key.
#[derive(Debug, Clone, Default)]
pub struct Check {
    prefix: String,
}

impl Check {
    /// Checks whose keys stand under `prefix` (empty: the bare field names).
    pub fn under(prefix: &str) -> Self {
        Self {
            prefix: prefix.to_string(),
        }
    }

    /// The dotted key of the field `name`.
    pub fn key(&self, name: &str) -> String {
        if self.prefix.is_empty() {
            name.to_string()
        } else {
            format!("{}.{name}", self.prefix)
        }
    }

    /// An error about the field `name`.
    pub fn fail(&self, name: &str, message: impl Into<String>) -> ParamError {
        ParamError {
            key: self.key(name),
            message: message.into(),
        }
    }

    /// Checks the nested parameter set `params` under the field `name`.
    pub fn nested(&mut self, name: &str, params: &impl Params) -> Result<(), ParamError> {
        params.check(&mut Check::under(&self.key(name)))
    }

    /// `value` must be at least `min`.
    pub fn at_least(&self, name: &str, value: u64, min: u64) -> Result<(), ParamError> {
        if value < min {
            return Err(self.fail(name, format!("must be at least {min}, got {value}")));
        }
        Ok(())
    }

    /// `value`, where set, must be at least `min` (an optional count: unset means no bound).
    pub fn at_least_if_set(
        &self,
        name: &str,
        value: Option<usize>,
        min: u64,
    ) -> Result<(), ParamError> {
        value.map_or(Ok(()), |v| self.at_least(name, v as u64, min))
    }

    /// `value` must be a finite number in `[min, max]` (`f64::MAX`: no upper bound).
    pub fn range(&self, name: &str, value: f64, min: f64, max: f64) -> Result<(), ParamError> {
        if !(value.is_finite() && value >= min && value <= max) {
            let bounds = if max == f64::MAX {
                format!("a number >= {min}")
            } else {
                format!("a number in [{min}, {max}]")
            };
            return Err(self.fail(name, format!("must be {bounds}, got {value}")));
        }
        Ok(())
    }

    /// `value` must be a finite number `>= 0`.
    pub fn non_negative(&self, name: &str, value: f64) -> Result<(), ParamError> {
        self.range(name, value, 0.0, f64::MAX)
    }

    /// `value` must be a finite number `> 0`.
    pub fn positive(&self, name: &str, value: f64) -> Result<(), ParamError> {
        if !(value.is_finite() && value > 0.0) {
            return Err(self.fail(name, format!("must be a number > 0, got {value}")));
        }
        Ok(())
    }
}

/// A strategy's parameter set: serde data with defaults and one range check.
pub trait Params: Default + Clone + Serialize + DeserializeOwned {
    /// Checks every value against its documented range with `c`, returning the first one
    /// out of range.
    fn check(&self, c: &mut Check) -> Result<(), ParamError>;

    /// Checks every value; the error names the first key out of range.
    fn validate(&self) -> Result<(), ParamError> {
        self.check(&mut Check::default())
    }

    /// [`Params::validate`] with the keys under `prefix`, as a configuration names them.
    fn validate_under(&self, prefix: &str) -> Result<(), ParamError> {
        self.check(&mut Check::under(prefix))
    }
}
