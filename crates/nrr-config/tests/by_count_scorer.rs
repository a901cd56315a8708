//! The `by-count` scorer kind: parsing, defaults, nested keys in errors, building it (the
//! shipped delegate compiled in) and runs that it leaves exactly as `few`'s where no call's
//! count of SGs is in its range.

use nrr_config::sections::{DelegateParams, ScorerConfig};
use nrr_config::{ConfigError, Preset, Resources, SolverConfig};
use nrr_core::{Problem, RunResult, Stop};
use std::path::Path;

fn scorer_of(config: &SolverConfig) -> &ScorerConfig {
    &config.search.as_ref().expect("a loop").scorer
}

/// `nrr-heuristic` on tour-knn SGs (one per tour: 28 on X-n101-k25's start, of which it
/// recreates up to 16 disjoint ones) with `scorer`.
fn heuristic_with(scorer: ScorerConfig) -> SolverConfig {
    let mut config = Preset::NrrHeuristic.config();
    config
        .set("search.subgraphs.kind", "tour-knn")
        .expect("a known kind");
    config.search.as_mut().expect("a loop").scorer = scorer;
    config
}

fn x101() -> Problem {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/cvrplib/X/X-n101-k25.vrp");
    Problem::new(nrr_data::read_vrp(&path).expect("benchmark instance parses"))
}

fn run(config: &SolverConfig, problem: &Problem) -> RunResult {
    config
        .solve(
            problem,
            &Resources::default(),
            Stop::Iterations(20),
            3,
            vec![],
        )
        .unwrap()
}

#[test]
fn the_by_count_kind_parses_with_its_defaults_and_checks_its_threshold() {
    let config = SolverConfig::from_toml(
        r#"
        [init.construction]
        kind = "savings"
        [search.subgraphs]
        kind = "tour-knn"
        [search.scorer]
        kind = "by-count"
        [search.selector]
        kind = "multi"
        [search.recreate]
        kind = "best-insertion"
        [search.acceptance]
        kind = "threshold"
        "#,
    )
    .unwrap();
    let expected = ScorerConfig::ByCount {
        min_candidates: nrr_config::DELEGATE_MIN_CANDIDATES,
        max_candidates: nrr_config::DELEGATE_MAX_CANDIDATES,
        max_recreations: nrr_config::DELEGATE_MAX_RECREATIONS,
        few: Box::new(ScorerConfig::Random),
        many: Box::new(ScorerConfig::Delegate(DelegateParams::default())),
    };
    assert_eq!(scorer_of(&config), &expected);
    assert_eq!(expected.kind(), "by-count");
    assert!(config.uses_models());
    let again = SolverConfig::from_toml(&config.to_toml().unwrap()).unwrap();
    assert_eq!(again, config);

    let mut config = config;
    config.set("search.scorer.many.kind", "potential").unwrap();
    assert!(!config.uses_models());
    let refused = |config: &mut SolverConfig, key: &str, value: &str, message: &str| {
        let e = config.set(key, value).expect_err("refused");
        assert!(e.to_string().contains(message), "{e}");
    };
    refused(
        &mut config,
        "search.scorer.min_candidates",
        "0",
        "search.scorer.min_candidates: must be at least 1",
    );
    refused(
        &mut config,
        "search.scorer.max_candidates",
        "299",
        "search.scorer.max_candidates: must be at least 300",
    );
    refused(
        &mut config,
        "search.scorer.max_recreations",
        "0",
        "search.scorer.max_recreations: must be a number > 0",
    );
    // A key the random scorer does not have is refused, not dropped (in `set` and in a file).
    let e = config
        .set("search.scorer.few.noise", "-1")
        .expect_err("random has no noise");
    assert!(e.to_string().contains("search.scorer.few.noise"), "{e}");
    let mut text = config.to_toml().unwrap();
    text = text.replace(
        "[search.scorer.few]\n",
        "[search.scorer.few]\nnoise = 0.5\n",
    );
    let e = SolverConfig::from_toml(&text).expect_err("refused");
    assert!(
        matches!(&e, ConfigError::Invalid { key, .. } if key == "search.scorer.few.noise"),
        "{e}"
    );
}

#[test]
fn outside_the_range_a_run_is_exactly_the_few_scorers_run() {
    let problem = x101();
    let random = run(&heuristic_with(ScorerConfig::Random), &problem);
    let delegate = ScorerConfig::Delegate(DelegateParams::default());
    let by_count_until = |min_candidates, max_candidates, max_recreations| ScorerConfig::ByCount {
        min_candidates,
        max_candidates,
        max_recreations,
        few: Box::new(ScorerConfig::Random),
        many: Box::new(delegate.clone()),
    };
    let by_count =
        |min_candidates, max_candidates| by_count_until(min_candidates, max_candidates, 1e9);
    if !cfg!(feature = "neural") {
        let e = heuristic_with(by_count(300, 1500))
            .engine(&problem, &Resources::default())
            .err()
            .expect("the delegate needs the feature");
        assert!(matches!(e, ConfigError::NeuralDisabled { .. }), "{e}");
        return;
    }
    // The default resources find no `delegate-sisr.json` here: the built-in copy is used.
    let below = run(&heuristic_with(by_count(300, 1500)), &problem);
    assert_eq!(below.solution, random.solution);
    assert_eq!(below.cost, random.cost);
    // Above the range (X-n101-k25's calls have ~28 SGs), too.
    let beyond = run(&heuristic_with(by_count(1, 2)), &problem);
    assert_eq!(beyond.solution, random.solution);
    // With a range every call is in, the run is the delegate's.
    let above = run(&heuristic_with(by_count(1, 1500)), &problem);
    let learned = run(&heuristic_with(delegate.clone()), &problem);
    assert_eq!(above.solution, learned.solution);
    assert_ne!(
        above.solution, random.solution,
        "the delegate chose otherwise"
    );
    // With the delegate stopped once it has recreated its ~28 candidates once over (two
    // calls of 16), random scores take over from the third call: the run is neither.
    let stopped = run(&heuristic_with(by_count_until(1, 1500, 1.0)), &problem);
    assert_ne!(stopped.solution, above.solution);
    assert_ne!(stopped.solution, random.solution);
    for r in [&below, &above, &stopped] {
        r.solution.validate(problem.instance()).unwrap();
        assert_eq!(r.cost, r.solution.cost(problem.instance()));
    }
}

#[test]
fn a_delegate_model_named_but_missing_is_still_an_error() {
    if !cfg!(feature = "neural") {
        return;
    }
    let scorer = ScorerConfig::ByCount {
        min_candidates: 300,
        max_candidates: 1500,
        max_recreations: 40.0,
        few: Box::new(ScorerConfig::Random),
        many: Box::new(ScorerConfig::Delegate(DelegateParams {
            model: "/nonexistent/delegate-sisr".into(),
            ..DelegateParams::default()
        })),
    };
    let e = scorer.build(&Resources::default()).err().expect("refused");
    assert!(matches!(e, ConfigError::Model { .. }), "{e}");
    assert!(e.to_string().contains("/nonexistent/delegate-sisr"), "{e}");
}
