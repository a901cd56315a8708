//! Where the binary finds its shipped models when no `--model` / `--nsf-model` is given.

use anyhow::Context;
use nrr_config::{MODELS_ENV, Resources};
use nrr_neural::BackendKind;
use std::path::{Path, PathBuf};

/// The folders searched for a shipped model, in order: `$NRR_MODELS` alone when it is set;
/// otherwise `models/` beside the executable, `../share/nrr/models` of an installed binary,
/// the repository's `models/` for a binary in `target/<profile>/`, and `./models`.
fn model_dirs(exe: Option<&Path>, env: Option<PathBuf>) -> Vec<PathBuf> {
    if let Some(dir) = env {
        return vec![dir];
    }
    let mut dirs = Vec::new();
    if let Some(bin) = exe.and_then(Path::parent) {
        dirs.push(bin.join("models"));
        dirs.push(bin.join("../share/nrr/models"));
        dirs.push(bin.join("../../models"));
    }
    dirs.push(PathBuf::from("models"));
    dirs
}

/// The resources of a run: the shipped-model finder, and, when `neural` (the run uses a learned
/// part), the `backend` resolved with the ONNX Runtime library `ort_lib` (the default backend,
/// tract, when none is given).
pub fn resources(
    neural: bool,
    backend: Option<BackendKind>,
    ort_lib: Option<&Path>,
) -> anyhow::Result<Resources<'static>> {
    let resources = Resources::default().with_model_finder(configured_model);
    if !neural {
        return Ok(resources);
    }
    let backend = backend
        .unwrap_or_default()
        .resolve(ort_lib)
        .context("choosing the inference backend")?;
    Ok(resources.with_backend(backend))
}

/// A configured model: a path prefix when `<model>.json` exists or it names a folder,
/// otherwise a shipped model's name looked up in [`model_dirs`] ([`nrr_config::find_model`];
/// the form [`nrr_config::Resources::with_model_finder`] takes).
pub fn configured_model(model: &str) -> Result<PathBuf, String> {
    let exe = std::env::current_exe().ok();
    let env = std::env::var_os(MODELS_ENV).map(PathBuf::from);
    let from_env = env.is_some();
    nrr_config::find_model(model, &model_dirs(exe.as_deref(), env), from_env)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_search_order() {
        let exe = Path::new("/opt/nrr/bin/nrr");
        let dirs = model_dirs(Some(exe), None);
        assert_eq!(
            dirs,
            [
                PathBuf::from("/opt/nrr/bin/models"),
                PathBuf::from("/opt/nrr/bin/../share/nrr/models"),
                PathBuf::from("/opt/nrr/bin/../../models"),
                PathBuf::from("models"),
            ]
        );
        let only = model_dirs(Some(exe), Some(PathBuf::from("/data/m")));
        assert_eq!(only, [PathBuf::from("/data/m")]);
        assert_eq!(model_dirs(None, None), [PathBuf::from("models")]);
    }
}
