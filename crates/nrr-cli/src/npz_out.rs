//! The output folder of `nrr sg-data` and `nrr sg-log`: one `<instance>.npz` per instance, an
//! existing file skipped (so a killed run resumes), each written through a temporary file.

use anyhow::Context;
use ndarray::ArrayView1;
use ndarray_npy::{NpzWriter, WritableElement, WriteNpzError};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Creates `out` if needed and checks that files can be written there.
pub fn prepare(out: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    nrr_data::check_writable(&out.join("probe.npz"))
        .with_context(|| format!("the output folder {} cannot be written", out.display()))
}

/// The instance's name and its file under `out`, or `None` (said on stderr) when that file
/// exists already.
pub fn target(out: &Path, instance: &Path) -> anyhow::Result<Option<(String, PathBuf)>> {
    let stem = instance
        .file_stem()
        .and_then(|s| s.to_str())
        .with_context(|| format!("{} has no file name", instance.display()))?;
    let target = out.join(format!("{stem}.npz"));
    if target.exists() {
        eprintln!("{stem}: {} exists, skipped", target.display());
        return Ok(None);
    }
    Ok(Some((stem.to_string(), target)))
}

/// Adds each named vector as a one-dimensional array.
pub fn add_columns<'a, T: WritableElement + 'a, const N: usize>(
    npz: &mut NpzWriter<BufWriter<File>>,
    columns: [(&str, &'a [T]); N],
) -> Result<(), WriteNpzError> {
    for (name, v) in columns {
        npz.add_array(name, &ArrayView1::from(v))?;
    }
    Ok(())
}

/// Writes the arrays `fill` adds into `target`, through a temporary file in its folder, so
/// that a killed run leaves no partial file under the final name.
pub fn write(
    target: &Path,
    fill: impl FnOnce(&mut NpzWriter<BufWriter<File>>) -> Result<(), WriteNpzError>,
) -> anyhow::Result<()> {
    let dir = target.parent().unwrap_or(Path::new("."));
    let tmp = tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("cannot create a file in {}", dir.display()))?;
    let mut npz = NpzWriter::new(BufWriter::new(tmp.reopen()?));
    let err = |e: WriteNpzError| anyhow::anyhow!("writing {}: {e}", target.display());
    fill(&mut npz).map_err(err)?;
    npz.finish().map_err(err)?;
    tmp.persist(target)
        .with_context(|| format!("cannot write {}", target.display()))?;
    Ok(())
}
