//! Best known solution (BKS) lookup for an instance file: `bks.csv` or a `.sol` beside it.

use crate::error::DataError;
use crate::sol::read_sol;
use std::path::{Path, PathBuf};

/// A best known cost and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Bks {
    /// The best known cost.
    pub cost: f64,
    /// The file it was read from.
    pub source: PathBuf,
}

/// Looks up the BKS of the instance at `vrp_path`: first the `bks` column of a `bks.csv`
/// (columns `name,...,bks,...`) in the same directory, then the `Cost` line of a `.sol` with
/// the same stem. `Ok(None)` when neither exists or names the instance.
pub fn find_bks(vrp_path: &Path) -> Result<Option<Bks>, DataError> {
    let Some(stem) = vrp_path.file_stem().and_then(|s| s.to_str()) else {
        return Ok(None);
    };
    let dir = vrp_path.parent().unwrap_or(Path::new("."));
    let table = dir.join("bks.csv");
    if table.is_file()
        && let Some(cost) = bks_from_table(&table, stem)?
    {
        return Ok(Some(Bks {
            cost,
            source: table,
        }));
    }
    let sol = dir.join(format!("{stem}.sol"));
    if sol.is_file()
        && let Some(cost) = read_sol(&sol)?.cost
    {
        return Ok(Some(Bks { cost, source: sol }));
    }
    Ok(None)
}

/// The `bks` value of row `name` in a CVRPLIB-style `bks.csv`.
pub fn bks_from_table(table: &Path, name: &str) -> Result<Option<f64>, DataError> {
    let parse_err =
        |line: usize, message: String| DataError::parse(table, line, "bks.csv", message);
    let mut reader = csv::Reader::from_path(table).map_err(|e| match e.into_kind() {
        csv::ErrorKind::Io(source) => DataError::Io {
            path: table.to_path_buf(),
            source,
        },
        other => parse_err(0, format!("{other:?}")),
    })?;
    let headers = reader
        .headers()
        .map_err(|e| parse_err(1, e.to_string()))?
        .clone();
    let column = |wanted: &str| headers.iter().position(|h| h.trim() == wanted);
    let (Some(name_col), Some(bks_col)) = (column("name"), column("bks")) else {
        return Err(parse_err(1, "needs the columns `name` and `bks`".into()));
    };
    for (i, record) in reader.records().enumerate() {
        let line = i + 2;
        let record = record.map_err(|e| parse_err(line, e.to_string()))?;
        if record.get(name_col).map(str::trim) == Some(name) {
            let value = record.get(bks_col).unwrap_or("").trim();
            return value
                .parse::<f64>()
                .map(Some)
                .map_err(|_| parse_err(line, format!("bks value {value:?} is not a number")));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(rel: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/data/cvrplib")
            .join(rel)
    }

    #[test]
    fn finds_table_values_and_prefers_them_over_sol() {
        // X-n1001-k43: the ledger BKS (72346) is better than the .sol file's Cost (72355).
        let bks = find_bks(&data("X/X-n1001-k43.vrp")).unwrap().unwrap();
        assert_eq!(bks.cost, 72346.0);
        assert!(bks.source.ends_with("bks.csv"));
        let bks = find_bks(&data("Belgium/Flanders2.vrp")).unwrap().unwrap();
        assert!(bks.cost > 4_000_000.0);
    }

    #[test]
    fn falls_back_to_sol_and_to_none() {
        let dir = tempfile::tempdir().unwrap();
        let vrp = dir.path().join("toy.vrp");
        assert_eq!(find_bks(&vrp).unwrap(), None);
        std::fs::write(dir.path().join("toy.sol"), "Route #1: 1 2\nCost 42\n").unwrap();
        assert_eq!(find_bks(&vrp).unwrap().unwrap().cost, 42.0);
        std::fs::write(dir.path().join("bks.csv"), "name,bks\ntoy,oops\n").unwrap();
        let err = find_bks(&vrp).unwrap_err().to_string();
        assert!(err.contains("bks.csv:2"), "{err}");
    }
}
