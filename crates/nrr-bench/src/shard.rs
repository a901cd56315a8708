//! Splitting a benchmark over machines: shard `K/N` runs every `N`-th run of the list.

use std::fmt;
use std::str::FromStr;

/// The `K`-th of `N` disjoint slices of a run list (`1 ≤ K ≤ N`), as a scheduler's job array
/// numbers its tasks: run `i` (0-based, in [`crate::all_jobs`] order) belongs to shard
/// `i mod N + 1`. Dealing the runs out in turn keeps the shards' sizes and budgets even.
///
/// ```
/// use nrr_bench::Shard;
/// let shard: Shard = "2/3".parse().unwrap();
/// assert_eq!((shard.index(), shard.count()), (2, 3));
/// assert_eq!(shard.select(&[10, 11, 12, 13, 14]), [11, 14]);
/// assert!("0/3".parse::<Shard>().is_err() && "4/3".parse::<Shard>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// Shard `index` of `count` (1-based), or `None` unless `1 ≤ index ≤ count`.
    pub fn new(index: usize, count: usize) -> Option<Self> {
        (1..=count)
            .contains(&index)
            .then_some(Self { index, count })
    }

    /// `K`, 1-based.
    pub fn index(self) -> usize {
        self.index
    }

    /// `N`.
    pub fn count(self) -> usize {
        self.count
    }

    /// This shard's items of `all`, in order.
    pub fn select<T: Clone>(self, all: &[T]) -> Vec<T> {
        all.iter()
            .skip(self.index - 1)
            .step_by(self.count)
            .cloned()
            .collect()
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `K/N` with `1 ≤ K ≤ N`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("\"{s}\" is not K/N with 1 ≤ K ≤ N (e.g. 2/8)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        Shard::new(k, n).ok_or_else(bad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shards_of_a_list_are_disjoint_and_cover_it() {
        let all: Vec<usize> = (0..23).collect();
        for n in 1..=5 {
            let mut seen: Vec<usize> = (1..=n)
                .flat_map(|k| Shard::new(k, n).unwrap().select(&all))
                .collect();
            seen.sort_unstable();
            assert_eq!(seen, all, "N = {n}");
            let sizes: Vec<usize> = (1..=n)
                .map(|k| Shard::new(k, n).unwrap().select(&all).len())
                .collect();
            assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1);
        }
    }

    #[test]
    fn parsing() {
        assert_eq!("1/1".parse(), Ok(Shard { index: 1, count: 1 }));
        assert_eq!(" 3 / 4".parse::<Shard>().unwrap().to_string(), "3/4");
        for bad in ["", "1", "0/2", "3/2", "a/2", "1/0", "-1/2", "1/2/3"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
