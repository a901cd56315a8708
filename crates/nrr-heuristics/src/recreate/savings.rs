//! Clarke-Wright parallel savings on a dense [`DistanceMatrix`] (a warm start for small
//! sub-instances; the global initial solution lives elsewhere).

use super::matrix::DistanceMatrix;

/// The parallel savings solution of the matrix's instance: start from one route per customer
/// and merge route ends by decreasing saving `d(0,i) + d(0,j) - d(i,j)` while capacity allows.
/// `O(n² log n)`; deterministic (ties by pair index).
pub(crate) fn savings_routes(m: &DistanceMatrix) -> Vec<Vec<u32>> {
    let n = m.num_customers();
    let mut pairs: Vec<(f64, u32, u32)> = Vec::with_capacity(n * n.saturating_sub(1) / 2);
    for i in 1..=n as u32 {
        for j in (i + 1)..=n as u32 {
            let s = m.get(0, i) + m.get(0, j) - m.get(i, j);
            if s > 0.0 {
                pairs.push((s, i, j));
            }
        }
    }
    pairs.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then((a.1, a.2).cmp(&(b.1, b.2))));

    let mut routes: Vec<Vec<u32>> = (1..=n as u32).map(|c| vec![c]).collect();
    let mut loads: Vec<u32> = (1..=n as u32).map(|c| m.demand(c)).collect();
    let mut route_of: Vec<usize> = (0..=n).map(|c| c.saturating_sub(1)).collect();
    let cap = m.capacity();
    for &(_, i, j) in &pairs {
        let (ri, rj) = (route_of[i as usize], route_of[j as usize]);
        if ri == rj || loads[ri] + loads[rj] > cap {
            continue;
        }
        let at_end = |r: &Vec<u32>, c: u32| r.first() == Some(&c) || r.last() == Some(&c);
        if !at_end(&routes[ri], i) || !at_end(&routes[rj], j) {
            continue;
        }
        // Orient: route of i ends with i, route of j starts with j; append j's to i's.
        let mut a = std::mem::take(&mut routes[ri]);
        let mut b = std::mem::take(&mut routes[rj]);
        if a.last() != Some(&i) {
            a.reverse();
        }
        if b.first() != Some(&j) {
            b.reverse();
        }
        for &c in &b {
            route_of[c as usize] = ri;
        }
        a.extend_from_slice(&b);
        routes[ri] = a;
        loads[ri] += loads[rj];
        loads[rj] = 0;
    }
    routes.retain(|r| !r.is_empty());
    routes
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::{Instance, Metric, Solution};

    #[test]
    fn savings_is_feasible_and_merges_a_line() {
        // Customers on a ray from the depot: savings chains them while capacity allows.
        let coords = (0..=6).map(|i| Point2::new(10.0 * i as f64, 0.0)).collect();
        let inst = Instance::new(
            "line",
            coords,
            vec![0, 1, 1, 1, 1, 1, 1],
            3,
            Metric::RoundedEuclidean,
        )
        .unwrap();
        let m = DistanceMatrix::new(&inst);
        let sol = Solution::new(savings_routes(&m));
        sol.validate(&inst).unwrap();
        assert_eq!(sol.num_routes(), 2);
        assert_eq!(sol.cost(&inst), 60.0 + 120.0);
    }
}
