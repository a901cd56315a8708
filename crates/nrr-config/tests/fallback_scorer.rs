//! The `fallback` scorer kind: parsing, TOML round trip, nested keys in errors and `set`,
//! `uses_models`, building and running.

use nrr_config::sections::{NsfParams, PotentialParams, ScorerConfig};
use nrr_config::{ConfigError, Preset, Resources, SolverConfig};
use nrr_core::{Problem, Stop};
use std::path::Path;

/// A whole configuration whose scorer section is `scorer` (TOML lines).
fn with_scorer(scorer: &str) -> String {
    format!(
        r#"
        [init.construction]
        kind = "savings"
        [search.subgraphs]
        kind = "tour-knn"
        {scorer}
        [search.selector]
        kind = "multi"
        [search.recreate]
        kind = "best-insertion"
        [search.acceptance]
        kind = "threshold"
        "#
    )
}

fn scorer_of(config: &SolverConfig) -> &ScorerConfig {
    &config.search.as_ref().expect("a loop").scorer
}

const NSF_OR_POTENTIAL: &str = r#"
    [search.scorer]
    kind = "fallback"
    [search.scorer.primary]
    kind = "nsf"
    model = "models/nsf-sisr"
    [search.scorer.fallback]
    kind = "potential"
    noise = 0.0
"#;

#[test]
fn the_fallback_kind_parses_and_round_trips_through_toml() {
    let config = SolverConfig::from_toml(&with_scorer(NSF_OR_POTENTIAL)).unwrap();
    let nsf = NsfParams {
        model: "models/nsf-sisr".into(),
        ..NsfParams::default()
    };
    let potential = PotentialParams {
        noise: 0.0,
        ..PotentialParams::default()
    };
    let expected = ScorerConfig::Fallback {
        primary: Box::new(ScorerConfig::Nsf(nsf)),
        fallback: Box::new(ScorerConfig::Potential(potential)),
    };
    assert_eq!(scorer_of(&config), &expected);
    assert_eq!(expected.kind(), "fallback");

    let text = config.to_toml().unwrap();
    assert!(text.contains("[search.scorer.primary]"), "{text}");
    assert!(text.contains("[search.scorer.fallback]"), "{text}");
    assert_eq!(SolverConfig::from_toml(&text).unwrap(), config);

    // Named alone, the kind is NSF with the default potential score behind it.
    let alone = SolverConfig::from_toml(&with_scorer("[search.scorer]\nkind = \"fallback\"\n"));
    let ScorerConfig::Fallback { primary, fallback } = scorer_of(&alone.unwrap()).clone() else {
        panic!("not a fallback scorer")
    };
    assert_eq!(*primary, ScorerConfig::Nsf(NsfParams::default()));
    assert_eq!(
        *fallback,
        ScorerConfig::Potential(PotentialParams::default())
    );
}

#[test]
fn errors_in_nested_scorer_sections_name_the_nested_key() {
    let error = |scorer: &str| {
        SolverConfig::from_toml(&with_scorer(scorer))
            .unwrap_err()
            .to_string()
    };
    // Out of range.
    let e = error(&NSF_OR_POTENTIAL.replace("noise = 0.0", "noise = -1.0"));
    assert!(e.starts_with("search.scorer.fallback.noise:"), "{e}");
    let e = error(&NSF_OR_POTENTIAL.replace("model = \"models/nsf-sisr\"", "exploration = -2"));
    assert!(e.starts_with("search.scorer.primary.exploration:"), "{e}");
    let e = error(&NSF_OR_POTENTIAL.replace("model = \"models/nsf-sisr\"", "model = \"\""));
    assert!(e.starts_with("search.scorer.primary.model:"), "{e}");
    // A wrong type, an unknown key in a nested section and one beside them.
    let e = error(&NSF_OR_POTENTIAL.replace("noise = 0.0", "noise = \"none\""));
    assert!(
        e.contains("the value of search.scorer.fallback.noise"),
        "{e}"
    );
    let e = error(&NSF_OR_POTENTIAL.replace("model =", "modle ="));
    assert!(e.contains("modle"), "{e}");
    let e =
        error(&NSF_OR_POTENTIAL.replace("kind = \"fallback\"", "kind = \"fallback\"\nretries = 2"));
    assert!(e.contains("retries"), "{e}");
}

#[test]
fn set_reaches_the_nested_sections_and_uses_models_sees_a_nested_nsf() {
    let mut config = Preset::Rr.config();
    assert!(!config.uses_models());
    config.set("search.scorer.kind", "fallback").unwrap();
    assert!(config.uses_models(), "NSF is the default primary");
    config
        .set("search.scorer.primary.model", "models/nsf-other")
        .unwrap();
    config.set("search.scorer.fallback.noise", "0").unwrap();
    let ScorerConfig::Fallback { primary, fallback } = scorer_of(&config) else {
        panic!("not a fallback scorer")
    };
    let ScorerConfig::Nsf(nsf) = primary.as_ref() else {
        panic!("not NSF")
    };
    assert_eq!(nsf.model, "models/nsf-other");
    let ScorerConfig::Potential(potential) = fallback.as_ref() else {
        panic!("not potential")
    };
    assert_eq!(potential.noise, 0.0);

    // An out-of-range nested value is refused, naming it, and changes nothing.
    let before = config.clone();
    let e = config
        .set("search.scorer.fallback.half_life", "0")
        .unwrap_err();
    assert!(matches!(e, ConfigError::Set { .. }), "{e}");
    assert!(
        e.to_string().contains("search.scorer.fallback.half_life"),
        "{e}"
    );
    assert_eq!(config, before);

    // The model only counts where it is in a section that is built.
    config.set("search.scorer.primary.kind", "random").unwrap();
    assert!(!config.uses_models());
    config
        .set("search.scorer.fallback.kind", "fallback")
        .unwrap();
    assert!(
        config.uses_models(),
        "a fallback nested in a fallback, NSF first"
    );
}

#[test]
fn a_fallback_scorer_builds_and_a_never_failing_primary_changes_nothing() {
    let built = ScorerConfig::Fallback {
        primary: Box::new(ScorerConfig::Random),
        fallback: Box::new(ScorerConfig::Potential(PotentialParams::default())),
    }
    .build(&Resources::default())
    .unwrap();
    assert_eq!(built.name(), "fallback");

    // Nested values are checked when built from code, too.
    let potential = PotentialParams {
        noise: -1.0,
        ..PotentialParams::default()
    };
    let bad = ScorerConfig::Fallback {
        primary: Box::new(ScorerConfig::Random),
        fallback: Box::new(ScorerConfig::Potential(potential)),
    };
    let e = bad.build(&Resources::default()).err().expect("refused");
    assert!(
        matches!(&e, ConfigError::Invalid { key, .. } if key == "search.scorer.fallback.noise")
    );

    // A nested NSF model is loaded (or refused) like a top-level one.
    let nsf = NsfParams {
        model: "/nonexistent/nsf-x".into(),
        ..NsfParams::default()
    };
    let learned = ScorerConfig::Fallback {
        primary: Box::new(ScorerConfig::Nsf(nsf)),
        fallback: Box::new(ScorerConfig::Random),
    };
    let e = learned.build(&Resources::default()).err().expect("refused");
    if cfg!(feature = "neural") {
        assert!(matches!(e, ConfigError::Model { .. }), "{e}");
    } else {
        assert!(matches!(e, ConfigError::NeuralDisabled { .. }), "{e}");
    }

    // rr's random scores behind a fallback that is never needed: the same run.
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/cvrplib/X/X-n101-k25.vrp");
    let problem = Problem::new(nrr_data::read_vrp(&path).expect("benchmark instance parses"));
    let run = |config: &SolverConfig| {
        config
            .solve(
                &problem,
                &Resources::default(),
                Stop::Iterations(20),
                3,
                vec![],
            )
            .unwrap()
    };
    let plain = Preset::Rr.config();
    let mut wrapped = plain.clone();
    wrapped.set("search.scorer.kind", "fallback").unwrap();
    wrapped.set("search.scorer.primary.kind", "random").unwrap();
    let (a, b) = (run(&plain), run(&wrapped));
    assert_eq!(a.solution, b.solution);
    assert_eq!(a.cost, b.cost);
}
