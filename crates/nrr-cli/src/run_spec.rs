//! One run as every command assembles it: a [`RunSpec`] (the method's label, its effective
//! configuration, the resources of its learned parts, the stop rule and the seed), built by
//! [`RunSpec::resolve`] from the flags that `nrr solve`, `nrr bench` and `nrr sg-data` share
//! ([`ConfigArgs`]): a preset (`--method`) or a file (`--config`), changed by the shorthand
//! flags and by `--set KEY=VALUE`, in that order, and the backend of the learned parts.

use anyhow::{Context, bail};
use nrr_bench::Provenance;
use nrr_config::{Preset, Resources, SolverConfig};
use nrr_core::Stop;
use nrr_neural::BackendKind;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// The git commit the binary was built from (`build.rs`), or `unknown`.
const COMMIT: &str = env!("NRR_COMMIT");

/// Where the configuration comes from and how it is changed: the flags every command that
/// runs the solver takes.
#[derive(clap::Args, Debug, Clone)]
pub struct ConfigArgs {
    /// Method (a preset configuration): savings, sweep, rr, nrr-heuristic or nrr (POMO
    /// recreate); `nrr config show NAME` prints it [default: nrr-heuristic]
    #[arg(long, conflicts_with = "config")]
    method: Option<Preset>,
    /// A configuration file (TOML, as `nrr config show` writes it) instead of a method.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Change one key of the configuration, e.g. `--set search.selector.max=8` or
    /// `--set search.recreate.kind=best-insertion` (setting a `kind` resets that section to
    /// the kind's defaults). Repeatable; applied in order, after the other flags.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Shorthand for `--set search.scorer.kind=K`: random, potential, recency, nsf or delegate
    /// (loop methods).
    #[arg(long, value_name = "K")]
    scorer: Option<String>,
    /// Shorthand for `--set search.scorer.model=PREFIX` (`--scorer nsf` or `delegate`): the path
    /// prefix of `<prefix>.json` and its ONNX graphs [default: the shipped nsf-sisr or
    /// delegate-sisr]
    #[arg(long, value_name = "PREFIX")]
    nsf_model: Option<PathBuf>,
    /// Shorthand for `--set search.scorer.exploration=W` (`--scorer nsf` or `delegate`).
    #[arg(long, value_name = "W")]
    nsf_exploration: Option<f64>,
    /// Shorthand for `--set search.subgraphs.target=N`: customers per sub-graph (sweep and
    /// add-nn SGs; the paper's n_target).
    #[arg(long, value_name = "N")]
    sg_target: Option<usize>,
    /// Shorthand for `--set search.recreate.model=PREFIX` (POMO recreate, `--method nrr`)
    /// [default: the shipped pomo-n100]
    #[arg(long, value_name = "PREFIX")]
    model: Option<PathBuf>,
    /// Shorthand for `--set search.recreate.starts=K` (POMO): start customers per sub-graph.
    #[arg(long, value_name = "K")]
    pomo_starts: Option<usize>,
    /// Shorthand for `--set search.recreate.samples=N` (POMO): sampled decoding with N
    /// rollouts per sub-graph.
    #[arg(long, value_name = "N")]
    pomo_samples: Option<usize>,
    /// Shorthand for `--set search.recreate.augment=true` (POMO): decode the 8 symmetric
    /// copies of every sub-graph too.
    #[arg(long)]
    pomo_aug: bool,
    /// Shorthand for `--set search.recreate.polish=K` (POMO): local search on the K cheapest
    /// rollouts of every sub-graph.
    #[arg(long, value_name = "K")]
    pomo_polish: Option<usize>,
    /// Inference backend of the learned parts (POMO, NSF, the delegate): tract (built in) or onnxruntime
    /// [default: tract]
    #[arg(long)]
    backend: Option<BackendKind>,
    /// ONNX Runtime library for `--backend onnxruntime` (libonnxruntime.so.1.31.1 from the
    /// PyPI wheel onnxruntime==1.31.1) [default: $ORT_DYLIB_PATH]
    #[arg(long)]
    ort_lib: Option<PathBuf>,
}

/// A shorthand flag as the `--set` it stands for.
struct Shorthand {
    flag: &'static str,
    /// The key below `search.`, `section.key`.
    key: &'static str,
    /// The kinds of the section the key exists for (any when empty).
    kinds: &'static [&'static str],
    value: String,
}

/// Where a configuration comes from: a preset or a TOML file.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A preset (`--method NAME`).
    Preset(Preset),
    /// A configuration file (`--config FILE`).
    File(PathBuf),
}

impl Source {
    /// An item of `nrr bench --methods`: a preset's name, else a configuration file (an item
    /// ending in `.toml` or naming an existing path; `./NAME` for a file named like a
    /// preset), else an error naming the item.
    pub fn parse_item(item: &str) -> anyhow::Result<Self> {
        if let Ok(preset) = item.parse::<Preset>() {
            return Ok(Source::Preset(preset));
        }
        let path = Path::new(item);
        if item.ends_with(".toml") || path.exists() {
            return Ok(Source::File(path.to_path_buf()));
        }
        let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
        bail!(
            "unknown method {item:?}: neither a preset ({}) nor a configuration file (.toml)",
            names.join(", ")
        )
    }

    /// The label of the runs: the preset's name, or the file's stem (`mine` for
    /// `configs/mine.toml`).
    pub fn label(&self) -> anyhow::Result<String> {
        match self {
            Source::Preset(preset) => Ok(preset.name().to_string()),
            Source::File(path) => path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .with_context(|| format!("{}: no file name to label its runs", path.display())),
        }
    }
}

/// When a run stops: the flags `--time` and `--iterations` (either, both, or neither where a
/// caller sets the budget itself, as `nrr bench` does for its runs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StopRule {
    /// Wall-time budget in seconds, counted from the start of the command (`--time`).
    pub time: Option<f64>,
    /// Iteration budget (`--iterations`).
    pub iterations: Option<u64>,
}

impl StopRule {
    fn check(&self) -> anyhow::Result<()> {
        if let Some(time) = self.time
            && !(time.is_finite() && time > 0.0)
        {
            bail!("--time must be a positive number of seconds, got {time}");
        }
        Ok(())
    }

    /// The engine's rule once `setup` of the time budget has passed: the rest of the time,
    /// a set `interrupt` flag, the iterations, whichever comes first (a single rule as it is).
    pub fn stop(&self, setup: Duration, interrupt: Option<Arc<AtomicBool>>) -> Stop {
        let time = self
            .time
            .map(|t| Stop::Time(Duration::from_secs_f64(t).saturating_sub(setup)));
        let mut rules: Vec<Stop> = time
            .into_iter()
            .chain(interrupt.map(Stop::Interrupt))
            .chain(self.iterations.map(Stop::Iterations))
            .collect();
        if rules.len() == 1 {
            rules.remove(0)
        } else {
            Stop::any(rules)
        }
    }
}

/// One run, resolved: everything the solver needs besides the instance.
pub struct RunSpec {
    /// The label of the run: the preset's name or the configuration file's stem.
    pub name: String,
    /// Where the configuration came from.
    pub source: Source,
    /// The effective configuration (after the shorthand flags and `--set`).
    pub config: SolverConfig,
    /// What the learned parts need: the backend and the model finder.
    pub resources: Resources<'static>,
    /// When the run stops.
    pub stop: StopRule,
    /// Seed of the run.
    pub seed: u64,
}

impl RunSpec {
    /// The run the flags describe, the one way `nrr solve`, `nrr bench` and `nrr sg-data`
    /// assemble a run: the preset or file, the shorthands, `--set`, the backend, the stop rule
    /// and the seed. A flag that does not apply to the configuration, a bad key or value, an
    /// unreadable file and a bad `--time` are errors naming them.
    pub fn resolve(args: &ConfigArgs, stop: StopRule, seed: u64) -> anyhow::Result<Self> {
        stop.check()?;
        let source = args.source();
        let name = source.label()?;
        let mut config = match &source {
            Source::File(path) => SolverConfig::from_toml_file(path)?,
            Source::Preset(preset) => preset.config(),
        };
        args.apply_shorthands(&name, &mut config)?;
        config.apply(args.set.iter().map(String::as_str))?;
        let neural = config.uses_models();
        if !neural && (args.backend.is_some() || args.ort_lib.is_some()) {
            bail!(
                "--backend and --ort-lib apply to the learned parts (POMO, NSF, the delegate) only, which {name} does not use"
            );
        }
        let resources = crate::models::resources(neural, args.backend, args.ort_lib.as_deref())?;
        Ok(Self {
            name,
            source,
            config,
            resources,
            stop,
            seed,
        })
    }

    /// The build, machine and configuration hash of this run in this process.
    pub fn provenance(&self) -> anyhow::Result<Provenance> {
        Ok(Provenance {
            version: env!("CARGO_PKG_VERSION").to_string(),
            commit: COMMIT.to_string(),
            threads: rayon::current_num_threads(),
            cpu: nrr_bench::cpu_model(),
            config_hash: nrr_bench::config_hash(&self.config.to_toml()?),
        })
    }
}

impl ConfigArgs {
    /// Where the configuration comes from: `--config`, else `--method` (default
    /// nrr-heuristic).
    fn source(&self) -> Source {
        match (&self.config, self.method) {
            (Some(path), _) => Source::File(path.clone()),
            (None, method) => Source::Preset(method.unwrap_or(Preset::NrrHeuristic)),
        }
    }

    /// Whether `--method` or `--config` was given.
    pub fn names_a_method(&self) -> bool {
        self.method.is_some() || self.config.is_some()
    }

    /// The same flags with the configuration taken from `source`.
    pub fn with_source(&self, source: Source) -> Self {
        let mut args = self.clone();
        (args.method, args.config) = match source {
            Source::Preset(preset) => (Some(preset), None),
            Source::File(path) => (None, Some(path)),
        };
        args
    }

    /// The shorthand flags given, as `--set` keys, in the order they are applied.
    fn shorthands(&self) -> Vec<Shorthand> {
        let path = |p: &Path| quoted(&p.to_string_lossy());
        let all = [
            (
                "--scorer",
                "scorer.kind",
                &[][..],
                self.scorer.as_deref().map(quoted),
            ),
            (
                "--nsf-model",
                "scorer.model",
                &["nsf", "delegate"][..],
                self.nsf_model.as_deref().map(path),
            ),
            (
                "--nsf-exploration",
                "scorer.exploration",
                &["nsf", "delegate"],
                self.nsf_exploration.map(|w| w.to_string()),
            ),
            (
                "--sg-target",
                "subgraphs.target",
                &["sweep", "adjacency", "add-nn"],
                self.sg_target.map(|n| n.to_string()),
            ),
            (
                "--model",
                "recreate.model",
                &["pomo"],
                self.model.as_deref().map(path),
            ),
            (
                "--pomo-starts",
                "recreate.starts",
                &["pomo"],
                self.pomo_starts.map(|k| k.to_string()),
            ),
            (
                "--pomo-samples",
                "recreate.samples",
                &["pomo"],
                self.pomo_samples.map(|n| n.to_string()),
            ),
            (
                "--pomo-aug",
                "recreate.augment",
                &["pomo"],
                self.pomo_aug.then(|| "true".to_string()),
            ),
            (
                "--pomo-polish",
                "recreate.polish",
                &["pomo"],
                self.pomo_polish.map(|k| k.to_string()),
            ),
        ];
        all.into_iter()
            .filter_map(|(flag, key, kinds, value)| {
                value.map(|value| Shorthand {
                    flag,
                    key,
                    kinds,
                    value,
                })
            })
            .collect()
    }

    fn apply_shorthands(&self, name: &str, config: &mut SolverConfig) -> anyhow::Result<()> {
        for s in self.shorthands() {
            let Some(search) = &config.search else {
                bail!(
                    "{} applies to loop methods only, not to {name}, which only constructs",
                    s.flag
                );
            };
            let (section, _) = s.key.split_once('.').expect("section.key");
            let kind = match section {
                "scorer" => search.scorer.kind(),
                "subgraphs" => search.subgraphs.kind(),
                _ => search.recreate.kind(),
            };
            if !s.kinds.is_empty() && !s.kinds.contains(&kind) {
                bail!(
                    "{} applies to the {} {section} only, not to {kind} ({name})",
                    s.flag,
                    s.kinds.join(" and ")
                );
            }
            config.set(&format!("search.{}", s.key), &s.value)?;
        }
        Ok(())
    }
}

/// `value` as a TOML string literal (paths and numbers given to string keys stay strings).
fn quoted(value: &str) -> String {
    toml::Value::String(value.to_string()).to_string()
}
