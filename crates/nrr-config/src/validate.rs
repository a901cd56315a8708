//! Value ranges of a configuration: each section's values are checked by the parameter type of
//! its strategy ([`nrr_core::params::Params`]), with the keys named under the section, before
//! anything is built.

use crate::sections::*;
use crate::{ConfigError, SolverConfig};
use nrr_core::params::{Check, ParamError, Params};

impl From<ParamError> for ConfigError {
    fn from(e: ParamError) -> Self {
        ConfigError::Invalid {
            key: e.key,
            message: e.message,
        }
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

fn validate_construction(prefix: &str, construction: &Construction) -> Result<(), ParamError> {
    match construction {
        Construction::Savings(p) => p.validate_under(prefix),
        Construction::Sweep(p) => p.validate_under(prefix),
    }
}

fn validate_init(init: &InitConfig) -> Result<(), ParamError> {
    validate_construction("init.construction", &init.construction)?;
    for (k, c) in init.extra_starts.iter().enumerate() {
        validate_construction(&format!("init.extra_starts[{k}]"), c)?;
    }
    Check::under("init").at_least_if_set(
        "extra_starts_max_customers",
        init.extra_starts_max_customers,
        1,
    )?;
    if let Some(ls) = &init.local_search {
        ls.validate_under("init.local_search")?;
    }
    if let Some(a) = &init.alternative {
        validate_construction("init.alternative.construction", &a.construction)?;
        a.params.validate_under("init.alternative")?;
    }
    if let Some(f) = &init.fewer_routes {
        f.validate_under("init.fewer_routes")?;
    }
    Ok(())
}

/// The ranges of the `search.scorer` section (also checked by [`ScorerConfig::build`]).
pub(crate) fn validate_scorer(scorer: &ScorerConfig) -> Result<(), ParamError> {
    validate_scorer_at("search.scorer", scorer)
}

/// The ranges of a scorer section at `prefix` (a fallback or by-count scorer's nested ones
/// below it).
fn validate_scorer_at(prefix: &str, scorer: &ScorerConfig) -> Result<(), ParamError> {
    match scorer {
        ScorerConfig::Random | ScorerConfig::Recency => Ok(()),
        ScorerConfig::Potential(p) => p.validate_under(prefix),
        ScorerConfig::Nsf(p) => p.validate_under(prefix),
        ScorerConfig::Delegate(p) => p.validate_under(prefix),
        ScorerConfig::Fallback { primary, fallback } => {
            validate_scorer_at(&format!("{prefix}.primary"), primary)?;
            validate_scorer_at(&format!("{prefix}.fallback"), fallback)
        }
        ScorerConfig::ByCount {
            min_candidates,
            max_candidates,
            max_recreations,
            few,
            many,
        } => {
            let count = |c: usize| u64::try_from(c).unwrap_or(u64::MAX);
            let check = Check::under(prefix);
            check.at_least("min_candidates", count(*min_candidates), 1)?;
            check.at_least(
                "max_candidates",
                count(*max_candidates),
                count(*min_candidates),
            )?;
            check.positive("max_recreations", *max_recreations)?;
            validate_scorer_at(&format!("{prefix}.few"), few)?;
            validate_scorer_at(&format!("{prefix}.many"), many)
        }
    }
}

/// The ranges of the `search.recreate` section (also checked by [`RecreateConfig::build`]).
pub(crate) fn validate_recreate(recreate: &RecreateConfig) -> Result<(), ParamError> {
    let prefix = "search.recreate";
    match recreate {
        RecreateConfig::BestInsertion(p) => p.validate_under(prefix),
        RecreateConfig::Sisr(p) => p.validate_under(prefix),
        RecreateConfig::Pomo(p) => p.validate_under(prefix),
    }
}

fn validate_search(s: &SearchConfig) -> Result<(), ParamError> {
    let prefix = "search.subgraphs";
    match &s.subgraphs {
        SubGraphsConfig::Sweep(p) => p.validate_under(prefix)?,
        SubGraphsConfig::Adjacency(p) => p.validate_under(prefix)?,
        SubGraphsConfig::TourKnn(p) => p.validate_under(prefix)?,
        SubGraphsConfig::AddNn(p) => p.validate_under(prefix)?,
    }
    validate_scorer(&s.scorer)?;
    let prefix = "search.selector";
    match &s.selector {
        SelectorConfig::Greedy => {}
        SelectorConfig::Sampling(p) => p.validate_under(prefix)?,
        SelectorConfig::Multi(p) => p.validate_under(prefix)?,
        SelectorConfig::Disjoint(p) => p.validate_under(prefix)?,
    }
    validate_recreate(&s.recreate)?;
    let prefix = "search.acceptance";
    match &s.acceptance {
        AcceptanceConfig::SimulatedAnnealing(p) => p.validate_under(prefix)?,
        AcceptanceConfig::HillClimbing => {}
        AcceptanceConfig::Threshold(p) => p.validate_under(prefix)?,
    }
    if let Some(r) = &s.restart {
        r.validate_under("search.restart")?;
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
        let e = error_of(Preset::NrrHeuristic, "search.selector.max", "0");
        assert!(e.contains("search.selector.max"), "{e}");
        let e = error_of(Preset::NrrHeuristic, "search.restart.after", "0");
        assert!(e.contains("search.restart.after"), "{e}");
        let e = error_of(Preset::NrrHeuristic, "init.alternative.within", "-1");
        assert!(e.contains("init.alternative.within"), "{e}");
        let e = error_of(Preset::NrrHeuristic, "init.construction.mu", "[]");
        assert!(e.contains("init.construction.mu"), "{e}");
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

    #[test]
    fn the_alternative_section_rejects_unknown_keys() {
        let mut config = Preset::NrrHeuristic.config();
        let e = config.set("init.alternative.withn", "0.1").unwrap_err();
        assert!(e.to_string().contains("withn"), "{e}");
        config
            .set("init.alternative.construction.kind", "savings")
            .unwrap();
        let text = config.to_toml().unwrap();
        assert_eq!(crate::SolverConfig::from_toml(&text).unwrap(), config);
    }

    #[test]
    fn extra_starts_are_read_checked_and_built() {
        let config = Preset::NrrHeuristic.config();
        let text = config.to_toml().unwrap();
        assert!(text.contains("[[init.extra_starts]]"), "{text}");
        assert_eq!(crate::SolverConfig::from_toml(&text).unwrap(), config);
        let bad = text.replacen("mu = 2.0", "mu = -2.0", 1);
        let e = crate::SolverConfig::from_toml(&bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains("init.extra_starts[0].mu"), "{e}");
        let name = config.initial().unwrap().name().to_string();
        assert!(name.contains("cheapest(savings+ls,savings+ls)"), "{name}");
    }
}
