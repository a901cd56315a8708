//! Value ranges of a configuration: checked before anything is built, so that no strategy
//! setter ever has to clamp a configured value.

use crate::sections::*;
use crate::{ConfigError, SolverConfig};

/// Largest `deepen_after` accepted, in seconds (about 31 years: any real budget).
const MAX_DEEPEN_AFTER_S: f64 = 1e9;
/// Largest `deepen_power` accepted (beyond it the iteration budget of a long run overflows
/// any useful size).
const MAX_DEEPEN_POWER: f64 = 4.0;

/// Collects the first range violation, named by its dotted key.
struct Check<'p> {
    prefix: &'p str,
}

fn invalid(key: String, message: String) -> ConfigError {
    ConfigError::Invalid { key, message }
}

impl Check<'_> {
    /// The keys of the SG closing rule shared by the sweep and adjacency SGs.
    fn closing_rule(
        &self,
        target: usize,
        tolerance: f64,
        min_tours: usize,
        max_customers: Option<usize>,
        max_share: f64,
    ) -> Result<(), ConfigError> {
        self.at_least("target", target as u64, 1)?;
        self.range("tolerance", tolerance, 0.0, 1.0)?;
        self.at_least("min_tours", min_tours as u64, 1)?;
        if let Some(m) = max_customers {
            self.at_least("max_customers", m as u64, 1)?;
        }
        self.range("max_share", max_share, 0.0, 1.0)
    }

    fn key(&self, name: &str) -> String {
        format!("{}.{name}", self.prefix)
    }

    fn at_least(&self, name: &str, value: u64, min: u64) -> Result<(), ConfigError> {
        if value < min {
            return Err(invalid(
                self.key(name),
                format!("must be at least {min}, got {value}"),
            ));
        }
        Ok(())
    }

    fn range(&self, name: &str, value: f64, min: f64, max: f64) -> Result<(), ConfigError> {
        if !(value.is_finite() && value >= min && value <= max) {
            let bounds = if max == f64::MAX {
                format!("a number >= {min}")
            } else {
                format!("a number in [{min}, {max}]")
            };
            return Err(invalid(
                self.key(name),
                format!("must be {bounds}, got {value}"),
            ));
        }
        Ok(())
    }

    fn non_negative(&self, name: &str, value: f64) -> Result<(), ConfigError> {
        self.range(name, value, 0.0, f64::MAX)
    }

    fn positive(&self, name: &str, value: f64) -> Result<(), ConfigError> {
        if !(value.is_finite() && value > 0.0) {
            return Err(invalid(
                self.key(name),
                format!("must be a number > 0, got {value}"),
            ));
        }
        Ok(())
    }
}

impl SolverConfig {
    /// Checks every value against its range; the error names the first key out of range.
    ///
    /// [`Self::from_toml`] and [`Self::set`] call it; a configuration built in code is checked
    /// when it is built.
    pub fn validate(&self) -> Result<(), ConfigError> {
        validate_init(&self.init)?;
        if let Some(search) = &self.search {
            validate_search(search)?;
        }
        Ok(())
    }
}

fn validate_construction(
    prefix: &'static str,
    construction: &Construction,
) -> Result<(), ConfigError> {
    let c = Check { prefix };
    match construction {
        Construction::Savings(p) => {
            if let Some(k) = p.neighbours {
                c.at_least("neighbours", k as u64, 1)?;
            }
            c.non_negative("lambda", p.lambda)?;
            let mus = p.mu.values();
            if mus.is_empty() {
                return Err(invalid(c.key("mu"), "must list at least one weight".into()));
            }
            for mu in mus {
                c.non_negative("mu", mu)?;
            }
        }
        Construction::Sweep(_) => {}
    }
    Ok(())
}

fn validate_init(init: &InitConfig) -> Result<(), ConfigError> {
    validate_construction("init.construction", &init.construction)?;
    if let Some(ls) = &init.local_search {
        Check {
            prefix: "init.local_search",
        }
        .at_least("neighbours", ls.neighbours as u64, 1)?;
    }
    if let Some(a) = &init.alternative {
        validate_construction("init.alternative.construction", &a.construction)?;
        let c = Check {
            prefix: "init.alternative",
        };
        c.non_negative("within", a.within)?;
    }
    if let Some(f) = &init.fewer_routes {
        let c = Check {
            prefix: "init.fewer_routes",
        };
        c.non_negative("steps_per_customer", f.steps_per_customer)?;
        c.non_negative("max_increase", f.max_increase)?;
    }
    Ok(())
}

/// The ranges of the `search.scorer` section (also checked by [`ScorerConfig::build`]).
pub(crate) fn validate_scorer(scorer: &ScorerConfig) -> Result<(), ConfigError> {
    let c = Check {
        prefix: "search.scorer",
    };
    match scorer {
        ScorerConfig::Random => {}
        ScorerConfig::Potential(p) => {
            c.non_negative("geometry_weight", p.geometry_weight)?;
            c.non_negative("mix_weight", p.mix_weight)?;
            c.non_negative("staleness_weight", p.staleness_weight)?;
            c.non_negative("slack_weight", p.slack_weight)?;
            c.non_negative("noise", p.noise)?;
            c.positive("half_life", p.half_life)?;
        }
        ScorerConfig::Nsf(p) => {
            c.non_negative("exploration", p.exploration)?;
            if p.model.is_empty() {
                return Err(invalid(c.key("model"), "must name a model".into()));
            }
        }
    }
    Ok(())
}

fn validate_search(s: &SearchConfig) -> Result<(), ConfigError> {
    let c = Check {
        prefix: "search.subgraphs",
    };
    match &s.subgraphs {
        SubGraphsConfig::Sweep(p) => {
            c.closing_rule(
                p.target,
                p.tolerance,
                p.min_tours,
                p.max_customers,
                p.max_share,
            )?;
            c.at_least("starts", p.starts as u64, 1)?;
        }
        SubGraphsConfig::Adjacency(p) => {
            c.closing_rule(
                p.target,
                p.tolerance,
                p.min_tours,
                p.max_customers,
                p.max_share,
            )?;
            c.at_least("links", p.links as u64, 1)?;
        }
        SubGraphsConfig::TourKnn(_) => {}
        SubGraphsConfig::AddNn(p) => c.at_least("target", p.target as u64, 1)?,
    }
    validate_scorer(&s.scorer)?;
    let c = Check {
        prefix: "search.selector",
    };
    match s.selector {
        SelectorConfig::Greedy => {}
        SelectorConfig::Sampling { temperature } => c.positive("temperature", temperature)?,
        SelectorConfig::Multi { count, temperature } => {
            c.at_least("count", count as u64, 1)?;
            c.positive("temperature", temperature)?;
        }
        SelectorConfig::Disjoint { max } => c.at_least("max", max as u64, 1)?,
    }
    validate_recreate(&s.recreate)?;
    let c = Check {
        prefix: "search.acceptance",
    };
    match s.acceptance {
        AcceptanceConfig::SimulatedAnnealing { initial, final_ } => {
            c.non_negative("initial", initial)?;
            c.non_negative("final", final_)?;
        }
        AcceptanceConfig::HillClimbing => {}
        AcceptanceConfig::Threshold { initial } => c.non_negative("initial", initial)?,
    }
    if let Some(r) = &s.restart {
        Check {
            prefix: "search.restart",
        }
        .at_least("after", r.after, 1)?;
    }
    Ok(())
}

pub(crate) fn validate_recreate(r: &RecreateConfig) -> Result<(), ConfigError> {
    let c = Check {
        prefix: "search.recreate",
    };
    match r {
        RecreateConfig::BestInsertion(_) => {}
        RecreateConfig::Sisr(p) => {
            match p.iterations {
                Iterations::Fixed(n) => c.at_least("iterations.fixed", n, 1)?,
                Iterations::PerCustomer(x) => c.positive("iterations.per_customer", x)?,
            }
            c.range("avg_removed", p.avg_removed, 1.0, f64::MAX)?;
            c.range("max_string_len", p.max_string_len, 1.0, f64::MAX)?;
            c.non_negative("string_share", p.string_share)?;
            c.range("split_rate", p.split_rate, 0.0, 1.0)?;
            c.range("split_depth", p.split_depth, 0.0, 1.0)?;
            c.range("blink_rate", p.blink_rate, 0.0, 0.999)?;
            c.non_negative("start_temperature", p.start_temperature)?;
            c.non_negative("end_temperature", p.end_temperature)?;
            c.range("run_cooling", p.run_cooling, 0.0, 1.0)?;
            c.range("warm_up", p.warm_up, 0.0, 1.0)?;
            c.range("deepen_after", p.deepen_after, 0.0, MAX_DEEPEN_AFTER_S)?;
            c.range("deepen_power", p.deepen_power, 0.0, MAX_DEEPEN_POWER)?;
            c.at_least("neighbours", p.neighbours as u64, 1)?;
        }
        RecreateConfig::Pomo(p) => {
            if p.model.is_empty() {
                return Err(invalid(c.key("model"), "must name a model".into()));
            }
            if let Some(k) = p.starts {
                c.at_least("starts", k as u64, 1)?;
            }
            if let Some(n) = p.samples {
                c.at_least("samples", n as u64, 1)?;
            }
            c.at_least("batch_rollouts", p.batch_rollouts as u64, 1)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::{ConfigError, Preset};

    fn error_of(preset: Preset, key: &str, value: &str) -> String {
        let mut config = preset.config();
        match config.set(key, value) {
            Err(e @ ConfigError::Set { .. }) => e.to_string(),
            other => panic!("{key}={value}: {other:?}"),
        }
    }

    #[test]
    fn out_of_range_values_are_named_not_clamped() {
        let e = error_of(Preset::NrrHeuristic, "search.subgraphs.target", "0");
        assert!(
            e.contains("search.subgraphs.target") && e.contains("at least 1"),
            "{e}"
        );
        let e = error_of(Preset::NrrHeuristic, "search.recreate.blink_rate", "1.5");
        assert!(e.contains("[0, 0.999]") && e.contains("1.5"), "{e}");
        let e = error_of(Preset::Rr, "search.acceptance.initial", "-1");
        assert!(e.contains(">= 0"), "{e}");
        let e = error_of(
            Preset::NrrHeuristic,
            "search.recreate.iterations.per_customer",
            "0",
        );
        assert!(e.contains("> 0"), "{e}");
        let e = error_of(Preset::Nrr, "search.recreate.starts", "0");
        assert!(e.contains("search.recreate.starts"), "{e}");
        let e = error_of(Preset::NrrHeuristic, "search.subgraphs.tolerance", "nan");
        assert!(e.contains("tolerance"), "{e}");
        let e = error_of(Preset::NrrHeuristic, "search.recreate.deepen_after", "-60");
        assert!(
            e.contains("search.recreate.deepen_after") && e.contains("-60"),
            "{e}"
        );
        let e = error_of(Preset::NrrHeuristic, "search.recreate.deepen_power", "5");
        assert!(e.contains("[0, 4]"), "{e}");
    }

    #[test]
    fn adjacency_sgs_are_checked_like_the_sweep() {
        let mut config = Preset::NrrHeuristic.config();
        config.set("search.subgraphs.kind", "adjacency").unwrap();
        config.set("search.subgraphs.min_tours", "16").unwrap();
        for (key, value, says) in [
            ("links", "0", "at least 1"),
            ("max_share", "2", "[0, 1]"),
            ("target", "0", "at least 1"),
        ] {
            let key = format!("search.subgraphs.{key}");
            match config.clone().set(&key, value) {
                Err(e @ ConfigError::Set { .. }) => {
                    let e = e.to_string();
                    assert!(e.contains(&key) && e.contains(says), "{e}");
                }
                other => panic!("{key}={value}: {other:?}"),
            }
        }
    }
}
