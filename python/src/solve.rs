//! `nrr._nrr.solve`: one run of a preset or configuration on an instance, as `nrr solve` does
//! it (the same configuration, stop rule and seed give the same routes), with Python
//! strategies and a callback in it.

use crate::instance::PyInstance;
use crate::strategies::{Failure, PyObserver, PyRecreate, PyScorer};
use crate::value_error;
use crate::views::RunData;
use nrr_config::{ConfigError, Preset, Resources, SolverConfig};
use nrr_core::{Engine, EngineError, InitialSolution, Observer, Problem, RunResult, Stop};
use nrr_neural::BackendKind;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// How often the calling thread looks for Ctrl-C while the engine runs.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// A configured model: its path prefix, or a shipped model's name looked for in
/// `$NRR_MODELS` alone when it is set, else in the `models/` folder of the checkout the package
/// was built from, then `./models` ([`nrr_config::find_model`]).
fn find_model(model: &str) -> Result<PathBuf, String> {
    let env = std::env::var_os(nrr_config::MODELS_ENV).map(PathBuf::from);
    let from_env = env.is_some();
    let dirs = env.map_or_else(
        || {
            vec![
                PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../models")),
                PathBuf::from("models"),
            ]
        },
        |dir| vec![dir],
    );
    nrr_config::find_model(model, &dirs, from_env)
}

/// The configuration a call names: a preset, a JSON text or a TOML file (one of them; the
/// preset nrr-heuristic when none is given), changed by `set` (`KEY=VALUE`, in order).
fn resolve_config(
    method: Option<&str>,
    config_json: Option<&str>,
    config_file: Option<PathBuf>,
    set: &[String],
) -> Result<(String, SolverConfig), ConfigError> {
    let (label, mut resolved) = match (method, config_json, config_file) {
        (None, Some(json), None) => ("config".to_string(), from_json(json)?),
        (None, None, Some(path)) => {
            let label = path
                .file_stem()
                .map_or("config".into(), |s| s.to_string_lossy().into_owned());
            (label, SolverConfig::from_toml_file(&path)?)
        }
        (method, None, None) => {
            let preset: Preset = method.unwrap_or("nrr-heuristic").parse()?;
            (preset.name().to_string(), preset.config())
        }
        _ => unreachable!("checked by the caller"),
    };
    resolved.apply(set.iter().map(String::as_str))?;
    Ok((label, resolved))
}

/// A configuration given as JSON (a Python dictionary), read as the same TOML would be.
fn from_json(json: &str) -> Result<SolverConfig, ConfigError> {
    let fail = |message: String| ConfigError::Parse {
        file: None,
        message,
    };
    let value: serde_json::Value = serde_json::from_str(json).map_err(|e| fail(e.to_string()))?;
    let text = toml::to_string(&value).map_err(|e| {
        fail(format!(
            "the configuration is not a table of TOML values: {e}"
        ))
    })?;
    SolverConfig::from_toml(&text)
}

/// The resources of the run's learned parts: the model finder and the backend.
fn resources(
    config: &SolverConfig,
    backend: Option<&str>,
    ort_lib: Option<PathBuf>,
    label: &str,
) -> PyResult<Resources<'static>> {
    let resources = Resources::default().with_model_finder(find_model);
    if !config.uses_models() {
        if backend.is_some() || ort_lib.is_some() {
            return Err(PyValueError::new_err(format!(
                "backend and ort_lib apply to the learned parts (POMO, NSF, the delegate) only, which {label} \
                 does not use"
            )));
        }
        return Ok(resources);
    }
    let kind = match backend {
        None | Some("tract") => BackendKind::Tract,
        Some("onnxruntime") => BackendKind::OnnxRuntime,
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "backend must be \"tract\" or \"onnxruntime\", got {other:?}"
            )));
        }
    };
    let backend = kind.resolve(ort_lib.as_deref()).map_err(|e| {
        PyValueError::new_err(format!(
            "choosing the inference backend: {}",
            nrr_core::error_chain(&e)
        ))
    })?;
    Ok(resources.with_backend(backend))
}

/// The stop rule `nrr solve` builds: the rest of `time` after `setup`, the interrupt flag, the
/// iterations, whichever comes first.
fn stop_rule(
    time: Option<f64>,
    iterations: Option<u64>,
    setup: Duration,
    interrupt: Arc<AtomicBool>,
) -> Stop {
    let time = time.map(|t| Stop::Time(Duration::from_secs_f64(t).saturating_sub(setup)));
    Stop::any(
        time.into_iter()
            .chain(Some(Stop::Interrupt(interrupt)))
            .chain(iterations.map(Stop::Iterations)),
    )
}

/// A run's error as a Python exception: a strategy's bad result is a `ValueError`, anything
/// else a `RuntimeError`, both with the message the `nrr` binary prints.
fn run_error(err: &ConfigError) -> PyErr {
    let message = nrr_core::error_chain(err);
    match err {
        ConfigError::Engine(EngineError::Infeasible { .. } | EngineError::Contract { .. }) => {
            PyValueError::new_err(message)
        }
        _ => PyRuntimeError::new_err(message),
    }
}

/// Runs the engine on a thread of its own while this thread (which holds no GIL meanwhile)
/// looks for Ctrl-C every [`SIGNAL_POLL`]; a `KeyboardInterrupt` sets `interrupt`, which stops
/// the run at its next check, and is returned beside the run's result.
fn run_watched(
    py: Python<'_>,
    threads: Option<usize>,
    interrupt: &AtomicBool,
    run: impl FnOnce() -> Result<RunResult, ConfigError> + Send,
) -> PyResult<(Result<RunResult, ConfigError>, Option<PyErr>)> {
    let pool = match threads {
        Some(0) => return Err(PyValueError::new_err("threads must be at least 1")),
        Some(t) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?,
        ),
        None => None,
    };
    let mut keyboard = None;
    let outcome = py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = mpsc::channel();
            let worker = scope.spawn(move || {
                let result = match &pool {
                    Some(pool) => pool.install(run),
                    None => run(),
                };
                let _ = done.send(());
                result
            });
            loop {
                match finished.recv_timeout(SIGNAL_POLL) {
                    Err(mpsc::RecvTimeoutError::Timeout) => Python::attach(|py| {
                        if let Err(e) = py.check_signals() {
                            interrupt.store(true, Ordering::Relaxed);
                            keyboard.get_or_insert(e);
                        }
                    }),
                    _ => break worker.join(),
                }
            }
        })
    });
    match outcome {
        Ok(result) => Ok((result, keyboard)),
        Err(panic) => {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!(
                "the engine panicked: {message}"
            )))
        }
    }
}

/// What the engine's thread runs.
enum Job<'a> {
    /// A construction-only configuration.
    Construct(Box<dyn InitialSolution + 'a>),
    /// The loop, every strategy and the stop rule set.
    Loop(Engine<'a>),
}

/// One run; the Python wrapper `nrr.solve` documents the arguments and builds its `Result`
/// from the dictionary returned here.
#[pyfunction]
#[pyo3(signature = (
    instance, *, method = None, config_json = None, config_file = None, set = Vec::new(),
    time = Some(10.0), iterations = None, seed = 1, threads = None, backend = None,
    ort_lib = None, scorer = None, recreate = None, callback = None
))]
#[allow(clippy::too_many_arguments)]
pub fn solve<'py>(
    py: Python<'py>,
    instance: &PyInstance,
    method: Option<&str>,
    config_json: Option<&str>,
    config_file: Option<PathBuf>,
    set: Vec<String>,
    time: Option<f64>,
    iterations: Option<u64>,
    seed: u64,
    threads: Option<usize>,
    backend: Option<&str>,
    ort_lib: Option<PathBuf>,
    scorer: Option<Bound<'py, PyAny>>,
    recreate: Option<Bound<'py, PyAny>>,
    callback: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let started = Instant::now();
    let sources = [
        method.is_some(),
        config_json.is_some(),
        config_file.is_some(),
    ];
    if sources.iter().filter(|&&s| s).count() > 1 {
        return Err(PyValueError::new_err(
            "give one of method, config (a dict or TOML text) or a configuration file",
        ));
    }
    if let Some(t) = time
        && !(t.is_finite() && t > 0.0)
    {
        return Err(PyValueError::new_err(format!(
            "time must be a positive number of seconds, got {t}"
        )));
    }
    if time.is_none() && iterations.is_none() {
        return Err(PyValueError::new_err(
            "give time or iterations (or both): a run needs a limit",
        ));
    }
    let (label, config) =
        resolve_config(method, config_json, config_file, &set).map_err(|e| value_error(&e))?;
    if config.is_construction() && (scorer.is_some() || recreate.is_some()) {
        return Err(PyValueError::new_err(format!(
            "scorer and recreate apply to loop methods only, not to {label}, which only constructs"
        )));
    }
    let resources = resources(&config, backend, ort_lib, &label)?;

    let interrupt = Arc::new(AtomicBool::new(false));
    let failure = Arc::new(Failure::new(interrupt.clone()));
    let scorer = scorer
        .map(|s| {
            let run_data = Arc::new(RunData::new(py, instance.inner.clone())?);
            PyScorer::new(&s, run_data, failure.clone())
        })
        .transpose()?;
    let recreate = recreate
        .map(|r| PyRecreate::new(&r, failure.clone()))
        .transpose()?;
    let observer = callback
        .map(|c| PyObserver::new(&c, failure.clone()))
        .transpose()?;

    let problem = py.detach(|| Problem::new((*instance.inner).clone()));
    let setup = started.elapsed();
    let stop = stop_rule(time, iterations, setup, interrupt.clone());
    let observers: Vec<Box<dyn Observer>> = observer
        .into_iter()
        .map(|o| Box::new(o) as Box<dyn Observer>)
        .collect();
    // Built here (loading models, if any), run on the engine's thread.
    let job = if config.is_construction() {
        Job::Construct(config.initial().map_err(|e| value_error(&e))?)
    } else {
        let mut engine = config
            .engine(&problem, &resources)
            .map_err(|e| value_error(&e))?;
        if let Some(s) = scorer {
            engine = engine.with_scorer(s);
        }
        if let Some(r) = recreate {
            engine = engine.with_recreate(r);
        }
        Job::Loop(engine.with_stop(stop).with_seed(seed))
    };
    let problem = &problem;
    let run = move || -> Result<RunResult, ConfigError> {
        Ok(match job {
            Job::Construct(init) => nrr_core::construct(init, problem, seed, observers)?,
            Job::Loop(mut engine) => {
                for o in observers {
                    engine = engine.add_observer(o);
                }
                engine.run()?
            }
        })
    };
    let threads_used = threads.unwrap_or_else(rayon::current_num_threads);
    let (result, keyboard) = run_watched(py, threads, &interrupt, run)?;
    if let Some(err) = failure.take() {
        return Err(err);
    }
    let result = match (result, keyboard) {
        (Ok(result), _) => result,
        (Err(_), Some(keyboard)) => return Err(keyboard),
        (Err(e), None) => return Err(run_error(&e)),
    };

    let out = PyDict::new(py);
    out.set_item("method", label)?;
    out.set_item("seed", seed)?;
    out.set_item("cost", result.cost)?;
    out.set_item("initial_cost", result.initial_cost)?;
    out.set_item("routes", result.solution.routes().to_vec())?;
    let points: Vec<f64> = result
        .trajectory
        .points
        .iter()
        .flat_map(|p| [p.seconds, p.best_cost])
        .collect();
    let rows = points.len() / 2;
    out.set_item(
        "trajectory",
        PyArray1::from_vec(py, points).reshape([rows, 2])?,
    )?;
    let stats = PyDict::new(py);
    let s = &result.stats;
    stats.set_item("iterations", s.iterations)?;
    stats.set_item("accepted", s.accepted)?;
    stats.set_item("improvements", s.improvements)?;
    stats.set_item("restarts", s.restarts)?;
    stats.set_item("subgraphs_recreated", s.subgraphs_recreated)?;
    for (key, d) in [
        ("init_seconds", s.time_init),
        ("subgraphs_seconds", s.time_construct),
        ("score_seconds", s.time_score),
        ("select_seconds", s.time_select),
        ("recreate_seconds", s.time_recreate),
        ("accept_seconds", s.time_accept),
    ] {
        stats.set_item(key, d.as_secs_f64())?;
    }
    stats.set_item("run_seconds", result.elapsed.as_secs_f64())?;
    stats.set_item("setup_seconds", setup.as_secs_f64())?;
    stats.set_item("seconds", started.elapsed().as_secs_f64())?;
    stats.set_item("threads", threads_used)?;
    stats.set_item("interrupted", interrupt.load(Ordering::Relaxed))?;
    out.set_item("stats", stats)?;
    let json =
        serde_json::to_string(&config).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    out.set_item("config_json", json)?;
    Ok(out)
}
