//! The solver configuration of `nrr solve`: a preset (`--method`) or a file (`--config`),
//! changed by the shorthand flags and by `--set KEY=VALUE`, in that order.

use anyhow::bail;
use nrr_config::{Preset, Resources, SolverConfig};
use nrr_neural::BackendKind;
use std::path::{Path, PathBuf};

/// Where the configuration comes from and how it is changed.
#[derive(clap::Args, Debug)]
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
    /// Shorthand for `--set search.scorer.kind=K`: random, potential or nsf (loop methods).
    #[arg(long, value_name = "K")]
    scorer: Option<String>,
    /// Shorthand for `--set search.scorer.model=PREFIX` (`--scorer nsf`): the path prefix of
    /// `<prefix>.json` and its two ONNX graphs [default: the shipped nsf-sisr]
    #[arg(long, value_name = "PREFIX")]
    nsf_model: Option<PathBuf>,
    /// Shorthand for `--set search.scorer.exploration=W` (`--scorer nsf`).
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
    /// Inference backend of the learned parts (POMO, NSF): tract (built in) or onnxruntime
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

/// The configuration to run and its name (the preset, or `config` for a file).
pub struct Chosen {
    /// `--method`'s name, or `config`.
    pub name: String,
    /// The effective configuration.
    pub config: SolverConfig,
}

impl ConfigArgs {
    /// The configuration the flags describe; a flag that does not apply to it is an error.
    pub fn chosen(&self) -> anyhow::Result<Chosen> {
        let (name, mut config) = match (&self.config, self.method) {
            (Some(path), _) => ("config".to_string(), SolverConfig::from_toml_file(path)?),
            (None, method) => {
                let preset = method.unwrap_or(Preset::NrrHeuristic);
                (preset.name().to_string(), preset.config())
            }
        };
        self.apply_shorthands(&name, &mut config)?;
        config.apply(self.set.iter().map(String::as_str))?;
        if !config.uses_models() && (self.backend.is_some() || self.ort_lib.is_some()) {
            bail!(
                "--backend and --ort-lib apply to the learned parts (POMO, NSF) only, which {name} does not use"
            );
        }
        Ok(Chosen { name, config })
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
                &["nsf"][..],
                self.nsf_model.as_deref().map(path),
            ),
            (
                "--nsf-exploration",
                "scorer.exploration",
                &["nsf"],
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

    /// What the learned parts of `config` need: the backend and the model finder.
    pub fn resources(&self, config: &SolverConfig) -> anyhow::Result<Resources<'static>> {
        crate::models::resources(config.uses_models(), self.backend, self.ort_lib.as_deref())
    }
}

/// `value` as a TOML string literal (paths and numbers given to string keys stay strings).
fn quoted(value: &str) -> String {
    toml::Value::String(value.to_string()).to_string()
}
