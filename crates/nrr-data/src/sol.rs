//! Reading and writing CVRPLIB `.sol` solution files.
//!
//! The format is one line `Route #k: c1 c2 ...` per route, then `Cost N`. The numbers are
//! CVRPLIB customer numbers, which are exactly our [`nrr_core::NodeId`]s (customer `c` is
//! node `c + 1` of the `.vrp`); the depot is implicit at both ends of each route.

use crate::DataError;
use crate::atomic::write_file_atomic;
use crate::vrp_read::excerpt;
use nrr_core::{NodeId, Route, Solution};
use std::fmt::Write as _;
use std::path::Path;

/// The content of a `.sol` file: the routes and the cost the file claims.
///
/// The claimed cost is not checked here; compare it with [`Solution::cost`] against the
/// instance (some published CVRPLIB files disagree with their own routes).
#[derive(Debug, Clone, PartialEq)]
pub struct SolFile {
    /// The routes, in file order.
    pub solution: Solution,
    /// The value of the `Cost` line, if the file has one.
    pub cost: Option<f64>,
}

/// Reads a CVRPLIB `.sol` file. See [`parse_sol`] for what is accepted.
pub fn read_sol(path: &Path) -> Result<SolFile, DataError> {
    let bytes = std::fs::read(path).map_err(|source| DataError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_sol(&String::from_utf8_lossy(&bytes), path)
}

/// Parses the text of a CVRPLIB `.sol` file; `file` only labels error messages.
///
/// Accepted: `Route #k: c1 c2 ...` lines (the label `k` is not checked against the order),
/// one `Cost N` line (case-insensitive, an optional colon after `Cost`), blank lines, CRLF and
/// trailing whitespace. Other lines that start with a letter (e.g. `Time 12.5` written by some
/// solvers) are ignored; anything else is an error naming the line. A missing `Cost` line gives
/// `cost: None`.
///
/// ```
/// use std::path::Path;
/// use nrr_data::parse_sol;
///
/// let sol = parse_sol("Route #1: 3 1\r\nRoute #2: 2 \r\ncost 27\r\n", Path::new("t.sol"))?;
/// assert_eq!(sol.solution.routes(), &[vec![3, 1], vec![2]]);
/// assert_eq!(sol.cost, Some(27.0));
/// # Ok::<(), nrr_data::DataError>(())
/// ```
pub fn parse_sol(text: &str, file: &Path) -> Result<SolFile, DataError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut routes: Vec<Route> = Vec::new();
    let mut cost: Option<(f64, usize)> = None;
    for (index, raw) in text.split('\n').enumerate() {
        let line = index + 1;
        let content = raw.trim();
        let Some(first) = content.split_ascii_whitespace().next() else {
            continue;
        };
        if let Some(rest) = strip_prefix_ignore_case(content, "route") {
            routes.push(parse_route(rest, file, line)?);
        } else if first.trim_end_matches(':').eq_ignore_ascii_case("cost") {
            if let Some((_, first_line)) = cost {
                return Err(DataError::parse(
                    file,
                    line,
                    "Cost",
                    format!("given twice (first on line {first_line})"),
                ));
            }
            let value = content
                .get(first.len()..)
                .unwrap_or("")
                .trim_start()
                .trim_start_matches(':')
                .trim();
            match value.parse::<f64>() {
                Ok(v) => cost = Some((v, line)),
                Err(_) => {
                    return Err(DataError::parse(
                        file,
                        line,
                        "Cost",
                        format!("\"{}\" is not a number", excerpt(value)),
                    ));
                }
            }
        } else if !first
            .as_bytes()
            .first()
            .is_some_and(u8::is_ascii_alphabetic)
        {
            return Err(DataError::parse(
                file,
                line,
                "line",
                format!(
                    "expected `Route #k: customers` or `Cost N`, found \"{}\"",
                    excerpt(content)
                ),
            ));
        }
    }
    Ok(SolFile {
        solution: Solution::new(routes),
        cost: cost.map(|c| c.0),
    })
}

/// Parses what follows `Route` on a line: `#k: c1 c2 ...`.
fn parse_route(rest: &str, file: &Path, line: usize) -> Result<Route, DataError> {
    let Some((label, customers)) = rest.split_once(':') else {
        return Err(DataError::parse(
            file,
            line,
            "Route",
            "expected `Route #k: customers` (no colon found)",
        ));
    };
    let label = label.trim();
    let number = label.strip_prefix('#').unwrap_or(label).trim();
    if number.parse::<usize>().is_err() {
        return Err(DataError::parse(
            file,
            line,
            "Route",
            format!("route label \"{}\" is not `#` and a number", excerpt(label)),
        ));
    }
    let field = format!("Route #{number}");
    customers
        .split_ascii_whitespace()
        .map(|token| {
            token.parse::<NodeId>().map_err(|_| {
                DataError::parse(
                    file,
                    line,
                    field.as_str(),
                    format!(
                        "customer \"{}\" is not a non-negative integer",
                        excerpt(token)
                    ),
                )
            })
        })
        .collect()
}

/// Formats a solution in the CVRPLIB `.sol` format.
///
/// An integral cost is written without decimals (`Cost 1234`); any other value is written
/// with the shortest decimal form that reads back to the same `f64`.
///
/// ```
/// use nrr_core::Solution;
/// use nrr_data::format_sol;
///
/// let sol = Solution::new(vec![vec![3, 1], vec![2]]);
/// assert_eq!(format_sol(&sol, 27.0), "Route #1: 3 1\nRoute #2: 2\nCost 27\n");
/// assert_eq!(format_sol(&sol, 26.5).lines().last(), Some("Cost 26.5"));
/// ```
pub fn format_sol(solution: &Solution, cost: f64) -> String {
    let mut out = String::new();
    for (i, route) in solution.routes().iter().enumerate() {
        // Writing to a String cannot fail.
        let _ = write!(out, "Route #{}:", i + 1);
        for c in route {
            let _ = write!(out, " {c}");
        }
        out.push('\n');
    }
    // `Display` for f64 prints integral values without a fraction and otherwise the shortest
    // round-tripping decimal, never an exponent. Normalise -0.
    let cost = if cost == 0.0 { 0.0 } else { cost };
    let _ = writeln!(out, "Cost {cost}");
    out
}

/// Writes a solution as a CVRPLIB `.sol` file (see [`format_sol`]).
///
/// The text goes to a temporary file in the same directory, which is then renamed over
/// `path`, so a failed write never leaves a partial file behind.
pub fn write_sol(path: &Path, solution: &Solution, cost: f64) -> Result<(), DataError> {
    write_file_atomic(path, format_sol(solution, cost).as_bytes())
}

fn strip_prefix_ignore_case<'t>(s: &'t str, prefix: &str) -> Option<&'t str> {
    let head = s.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| s.get(prefix.len()..))
        .flatten()
}
