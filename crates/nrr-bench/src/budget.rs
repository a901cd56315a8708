//! Time budgets: the paper's table by instance size, or a fixed number of seconds.

use std::fmt;
use std::str::FromStr;

/// The paper's time budget in seconds for an instance of `customers` customers:
/// N ≤ 500 → 60 s, N ≤ 1000 → 120 s, N ≤ 2000 → 240 s, otherwise 480 s (so the X instances with
/// 501 to 1000 customers get 120 s, as in the paper).
///
/// ```
/// assert_eq!(nrr_bench::paper_budget(500), 60.0);
/// assert_eq!(nrr_bench::paper_budget(1000), 120.0);
/// assert_eq!(nrr_bench::paper_budget(4000), 480.0);
/// ```
pub fn paper_budget(customers: usize) -> f64 {
    match customers {
        0..=500 => 60.0,
        501..=1000 => 120.0,
        1001..=2000 => 240.0,
        _ => 480.0,
    }
}

/// How long each run may take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Budget {
    /// [`paper_budget`] of the instance's size.
    Paper,
    /// The same number of seconds for every instance (positive and finite).
    Seconds(f64),
}

impl Budget {
    /// The budget in seconds for an instance of `customers` customers.
    pub fn seconds(self, customers: usize) -> f64 {
        match self {
            Budget::Paper => paper_budget(customers),
            Budget::Seconds(s) => s,
        }
    }
}

impl fmt::Display for Budget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Budget::Paper => f.write_str("paper"),
            Budget::Seconds(s) => write!(f, "{s}"),
        }
    }
}

impl FromStr for Budget {
    type Err = String;

    /// `paper` or a positive number of seconds.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.eq_ignore_ascii_case("paper") {
            return Ok(Budget::Paper);
        }
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(Budget::Seconds(v)),
            _ => Err(format!(
                "budget {s:?} is neither `paper` nor a positive number of seconds"
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_table_boundaries() {
        let table = [
            (1, 60.0),
            (100, 60.0),
            (500, 60.0),
            (501, 120.0),
            (1000, 120.0),
            (1001, 240.0),
            (2000, 240.0),
            (2001, 480.0),
            (4000, 480.0),
            (30_000, 480.0),
        ];
        for (n, secs) in table {
            assert_eq!(paper_budget(n), secs, "n = {n}");
            assert_eq!(Budget::Paper.seconds(n), secs);
        }
        assert_eq!(Budget::Seconds(7.5).seconds(30_000), 7.5);
    }

    #[test]
    fn parses_and_prints() {
        assert_eq!("paper".parse(), Ok(Budget::Paper));
        assert_eq!("PAPER".parse(), Ok(Budget::Paper));
        assert_eq!("30".parse(), Ok(Budget::Seconds(30.0)));
        assert_eq!("0.5".parse(), Ok(Budget::Seconds(0.5)));
        for bad in ["0", "-3", "inf", "NaN", "soon", ""] {
            assert!(bad.parse::<Budget>().is_err(), "{bad}");
        }
        assert_eq!(Budget::Paper.to_string(), "paper");
        assert_eq!(Budget::Seconds(30.0).to_string(), "30");
    }
}
