//! Where a configured model is found: its path prefix as given, or a shipped model's name looked
//! up in a list of folders (the `nrr` binary's and the Python package's, each with its own list).

use std::path::PathBuf;

/// The environment variable naming a folder of models; when it is set, it is the only place a
/// shipped model is looked for.
pub const MODELS_ENV: &str = "NRR_MODELS";

/// A configured model as the path prefix of its files: `model` itself when `<model>.json`
/// exists or it names a folder (more than one path component); otherwise a shipped model's
/// name, found in the first of `dirs` holding `<model>.json`; otherwise an error listing every
/// folder looked in (`from_env`: they are `$NRR_MODELS`). The form
/// [`Resources::with_model_finder`](crate::Resources::with_model_finder) takes, once `dirs`
/// is chosen.
///
/// ```
/// use std::path::PathBuf;
/// let found = nrr_config::find_model("nsf-sisr", &[PathBuf::from("../../models")], false);
/// assert_eq!(found, Ok(PathBuf::from("../../models/nsf-sisr")));
/// let err = nrr_config::find_model("nope", &[PathBuf::from("../../models")], false).unwrap_err();
/// assert!(err.contains("not in any of these folders"));
/// ```
pub fn find_model(model: &str, dirs: &[PathBuf], from_env: bool) -> Result<PathBuf, String> {
    let path = PathBuf::from(model);
    if path.with_extension("json").is_file() || path.components().count() > 1 {
        return Ok(path);
    }
    if let Some(dir) = dirs
        .iter()
        .find(|d| d.join(model).with_extension("json").is_file())
    {
        return Ok(dir.join(model));
    }
    let looked: Vec<String> = dirs.iter().map(|d| format!("  {}", d.display())).collect();
    let hint = if from_env {
        format!("(only {MODELS_ENV}, which is set)")
    } else {
        format!("(set {MODELS_ENV} to a folder of models, or pass the model's path)")
    };
    Err(format!(
        "the shipped model {model} ({model}.json and its ONNX graphs) is not in any of these \
         folders {hint}:\n{}",
        looked.join("\n")
    ))
}
