//! Writing instances as CVRPLIB `.vrp` files (`EUC_2D` only).
//!
//! The output follows the CVRPLIB/TSPLIB layout used by the X instances:
//!
//! ```text
//! NAME : <name>
//! COMMENT : <comment>          (omitted when the comment is empty)
//! TYPE : CVRP
//! DIMENSION : <n + 1>
//! EDGE_WEIGHT_TYPE : EUC_2D
//! CAPACITY : <capacity>
//! NODE_COORD_SECTION
//! 1 <x> <y>                    (the depot, then the customers 2..=n+1, integer coordinates)
//! DEMAND_SECTION
//! 1 0                          (the depot's demand, then the customers')
//! DEPOT_SECTION
//! 1
//! -1
//! EOF
//! ```
//!
//! Node `i` of an [`Instance`] (`0` = depot) is CVRPLIB node `i + 1`. Only instances with
//! [`Metric::RoundedEuclidean`] and integral coordinates can be written, because that is exactly
//! what `EUC_2D` with integer coordinates means; explicit matrices are not written.

use crate::DataError;
use crate::atomic::write_file_atomic;
use nrr_core::{Instance, Metric};
use std::fmt::Write as _;
use std::path::Path;

/// Largest coordinate magnitude written: beyond 2^53 an `f64` no longer holds every integer.
const MAX_COORD: f64 = 9_007_199_254_740_992.0;

/// Formats `inst` as the text of a CVRPLIB `.vrp` file with `EDGE_WEIGHT_TYPE : EUC_2D`.
///
/// `comment` goes on the `COMMENT` line (the line is left out when `comment` is empty).
///
/// # Errors
///
/// [`DataError::Generator`] when the instance cannot be expressed as `EUC_2D`: its metric is not
/// [`Metric::RoundedEuclidean`], it has no coordinates, a coordinate is not an integer (or is
/// beyond ±2^53), or the name is empty or the name or comment contains a line break.
///
/// ```
/// use nalgebra::Point2;
/// use nrr_core::{Instance, Metric};
///
/// let inst = Instance::new(
///     "tiny",
///     vec![Point2::new(0.0, 0.0), Point2::new(3.0, 4.0)],
///     vec![0, 2],
///     5,
///     Metric::RoundedEuclidean,
/// )?;
/// let text = nrr_data::format_vrp(&inst, "hand made")?;
/// assert!(text.starts_with("NAME : tiny\nCOMMENT : hand made\nTYPE : CVRP\n"));
/// assert!(text.contains("NODE_COORD_SECTION\n1 0 0\n2 3 4\n"));
/// assert!(text.ends_with("DEPOT_SECTION\n1\n-1\nEOF\n"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn format_vrp(inst: &Instance, comment: &str) -> Result<String, DataError> {
    check_writable(inst, comment)?;
    let nodes = inst.num_nodes();
    // About 24 bytes per coordinate line and 10 per demand line.
    let mut out = String::with_capacity(256 + comment.len() + nodes * 34);
    // Writing into a String cannot fail, hence the ignored results.
    let _ = writeln!(out, "NAME : {}", inst.name());
    if !comment.is_empty() {
        let _ = writeln!(out, "COMMENT : {comment}");
    }
    out.push_str("TYPE : CVRP\n");
    let _ = writeln!(out, "DIMENSION : {nodes}");
    out.push_str("EDGE_WEIGHT_TYPE : EUC_2D\n");
    let _ = writeln!(out, "CAPACITY : {}", inst.capacity());
    out.push_str("NODE_COORD_SECTION\n");
    for (i, p) in inst.coords().iter().enumerate() {
        // Checked integral and within ±2^53 above, so the casts are exact.
        let _ = writeln!(out, "{} {} {}", i + 1, p.x as i64, p.y as i64);
    }
    out.push_str("DEMAND_SECTION\n");
    for (i, d) in inst.demands().iter().enumerate() {
        let _ = writeln!(out, "{} {d}", i + 1);
    }
    out.push_str("DEPOT_SECTION\n1\n-1\nEOF\n");
    Ok(out)
}

/// Writes `inst` to `path` as a CVRPLIB `.vrp` file (see [`format_vrp`]).
///
/// The file is written atomically: the text goes to a temporary file in the same directory,
/// which is flushed to disk and then renamed onto `path`. On any error the temporary file is
/// removed, so `path` either keeps its previous state or holds the complete new file. An
/// existing file at `path` is replaced. The directory must exist.
///
/// # Errors
///
/// [`DataError::Generator`] as for [`format_vrp`] (nothing is written then), and
/// [`DataError::Io`] naming `path` when the file cannot be created, written or renamed.
pub fn write_vrp(path: &Path, inst: &Instance, comment: &str) -> Result<(), DataError> {
    let text = format_vrp(inst, comment)?;
    write_file_atomic(path, text.as_bytes())
}

fn check_writable(inst: &Instance, comment: &str) -> Result<(), DataError> {
    let refuse = |why: String| {
        DataError::Generator(format!("cannot write '{}' as EUC_2D: {why}", inst.name()))
    };
    match inst.metric() {
        Metric::RoundedEuclidean => {}
        Metric::Euclidean => {
            return Err(refuse(
                "its metric is exact Euclidean, EUC_2D means rounded Euclidean".into(),
            ));
        }
        Metric::Explicit(_) => {
            return Err(refuse(
                "it has an explicit distance matrix (writing EXPLICIT is not supported)".into(),
            ));
        }
    }
    if !inst.has_coordinates() {
        return Err(refuse("it has no coordinates".into()));
    }
    if inst.name().is_empty() {
        return Err(refuse("the NAME is empty".into()));
    }
    if inst.name().contains(['\n', '\r']) {
        return Err(refuse("the NAME contains a line break".into()));
    }
    if comment.contains(['\n', '\r']) {
        return Err(refuse("the COMMENT contains a line break".into()));
    }
    for (node, p) in inst.coords().iter().enumerate() {
        for v in [p.x, p.y] {
            if v.fract() != 0.0 || v.abs() > MAX_COORD {
                return Err(refuse(format!(
                    "node {node} has coordinates ({}, {}), EUC_2D files hold integers",
                    p.x, p.y
                )));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::ExplicitMatrix;

    fn inst(coords: &[(f64, f64)], metric: Metric) -> Instance {
        let coords = coords.iter().map(|&(x, y)| Point2::new(x, y)).collect();
        Instance::new("t", coords, vec![0, 1, 2], 3, metric).unwrap()
    }

    #[test]
    fn formats_the_cvrplib_layout() {
        let i = inst(
            &[(0.0, 0.0), (10.0, -3.0), (100000.0, 7.0)],
            Metric::RoundedEuclidean,
        );
        let text = format_vrp(&i, "c").unwrap();
        let expected = "NAME : t\nCOMMENT : c\nTYPE : CVRP\nDIMENSION : 3\n\
            EDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 3\nNODE_COORD_SECTION\n1 0 0\n2 10 -3\n\
            3 100000 7\nDEMAND_SECTION\n1 0\n2 1\n3 2\nDEPOT_SECTION\n1\n-1\nEOF\n";
        assert_eq!(text, expected);
        assert!(!format_vrp(&i, "").unwrap().contains("COMMENT"));
    }

    #[test]
    fn refuses_what_euc_2d_cannot_express() {
        let frac = inst(
            &[(0.0, 0.0), (0.5, 0.0), (1.0, 1.0)],
            Metric::RoundedEuclidean,
        );
        let e = format_vrp(&frac, "").unwrap_err().to_string();
        assert!(e.contains("node 1") && e.contains("integers"), "{e}");
        let exact = inst(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)], Metric::Euclidean);
        assert!(format_vrp(&exact, "").is_err());
        let m = ExplicitMatrix::from_lower_row(3, vec![1.0, 2.0, 3.0]).unwrap();
        let explicit = Instance::from_matrix("m", m, vec![0, 1, 1], 2).unwrap();
        assert!(format_vrp(&explicit, "").is_err());
        let ok = inst(
            &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)],
            Metric::RoundedEuclidean,
        );
        assert!(format_vrp(&ok, "two\nlines").is_err());
        let unnamed = Instance::new(
            "",
            ok.coords().to_vec(),
            ok.demands().to_vec(),
            3,
            Metric::RoundedEuclidean,
        )
        .unwrap();
        assert!(format_vrp(&unnamed, "").is_err());
    }

    #[test]
    fn failed_writes_leave_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let ok = inst(
            &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)],
            Metric::RoundedEuclidean,
        );
        // The target is a directory: the rename fails and the temporary file is removed.
        let target = dir.path().join("sub");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), "x").unwrap();
        assert!(matches!(
            write_vrp(&target, &ok, ""),
            Err(DataError::Io { .. })
        ));
        // A missing directory fails before anything is created.
        assert!(write_vrp(&dir.path().join("missing/a.vrp"), &ok, "").is_err());
        // An unwritable instance writes nothing.
        let frac = inst(
            &[(0.0, 0.0), (0.5, 0.0), (1.0, 1.0)],
            Metric::RoundedEuclidean,
        );
        assert!(write_vrp(&dir.path().join("frac.vrp"), &frac, "").is_err());
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("sub")]);
        // A successful write replaces an existing file.
        let path = dir.path().join("a.vrp");
        std::fs::write(&path, "old").unwrap();
        write_vrp(&path, &ok, "").unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            format_vrp(&ok, "").unwrap()
        );
    }
}
