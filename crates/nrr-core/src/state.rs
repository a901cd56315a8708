//! The engine's working solution: tours with their cost, load, centre and key kept incremental.

use crate::instance::{Instance, NodeId};
use crate::neighbours::NeighbourLists;
use crate::solution::{Solution, route_cost, route_load};
use nalgebra::Point2;

/// Index of a tour inside a [`WorkingSolution`]; valid until the solution next changes.
pub type TourId = usize;

/// The instance together with what every strategy may need to look up quickly.
#[derive(Debug, Clone)]
pub struct Problem {
    instance: Instance,
    neighbours: NeighbourLists,
}

impl Problem {
    /// Number of nearest neighbours kept per node by [`Problem::new`].
    pub const DEFAULT_NEIGHBOURS: usize = 40;

    /// Wraps an instance and builds its neighbour lists ([`Problem::DEFAULT_NEIGHBOURS`]).
    pub fn new(instance: Instance) -> Self {
        Self::with_neighbours(instance, Self::DEFAULT_NEIGHBOURS)
    }

    /// Wraps an instance with `k` nearest neighbours per node.
    pub fn with_neighbours(instance: Instance, k: usize) -> Self {
        let neighbours = NeighbourLists::build(&instance, k);
        Self {
            instance,
            neighbours,
        }
    }

    /// The instance.
    pub fn instance(&self) -> &Instance {
        &self.instance
    }

    /// The nearest-neighbour lists.
    pub fn neighbours(&self) -> &NeighbourLists {
        &self.neighbours
    }
}

/// One tour of the working solution with its cached summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Tour {
    customers: Vec<NodeId>,
    cost: f64,
    load: u64,
    centre: Point2<f64>,
    key: u64,
}

impl Tour {
    /// Builds a tour and computes its summary (`O(len)`).
    pub fn new(inst: &Instance, customers: Vec<NodeId>) -> Self {
        let cost = route_cost(inst, &customers);
        let load = route_load(inst, &customers);
        let sum = customers
            .iter()
            .fold(nalgebra::Vector2::zeros(), |acc, &c| {
                acc + inst.coord(c).coords
            });
        let centre = Point2::from(sum / customers.len().max(1) as f64);
        let key = tour_key(&customers);
        Self {
            customers,
            cost,
            load,
            centre,
            key,
        }
    }

    /// The customers in visiting order.
    pub fn customers(&self) -> &[NodeId] {
        &self.customers
    }

    /// Number of customers.
    pub fn len(&self) -> usize {
        self.customers.len()
    }

    /// Whether the tour visits nobody (never the case inside a [`WorkingSolution`]).
    pub fn is_empty(&self) -> bool {
        self.customers.is_empty()
    }

    /// Depot-to-depot cost.
    pub fn cost(&self) -> f64 {
        self.cost
    }

    /// Total demand.
    pub fn load(&self) -> u64 {
        self.load
    }

    /// Geometric centre of its customers.
    pub fn centre(&self) -> Point2<f64> {
        self.centre
    }

    /// A hash of the visiting sequence, the same for both directions.
    pub fn key(&self) -> u64 {
        self.key
    }
}

fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// Order-sensitive hash of a tour, identical for a tour and its reverse.
fn tour_key(customers: &[NodeId]) -> u64 {
    let hash = |it: &mut dyn Iterator<Item = &NodeId>| {
        it.fold(0x1234_5678u64, |h, &c| splitmix(h ^ c as u64))
    };
    let fwd = hash(&mut customers.iter());
    let bwd = hash(&mut customers.iter().rev());
    fwd.min(bwd)
}

/// The current solution as the engine sees it: tours with incremental summaries, so that an
/// iteration costs time in proportion to the tours it touches, not to `n`.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkingSolution {
    tours: Vec<Tour>,
    cost: f64,
}

impl WorkingSolution {
    /// Builds the working form of a solution (empty routes are dropped).
    pub fn from_solution(inst: &Instance, solution: &Solution) -> Self {
        let tours: Vec<Tour> = solution
            .routes()
            .iter()
            .filter(|r| !r.is_empty())
            .map(|r| Tour::new(inst, r.clone()))
            .collect();
        let cost = tours.iter().map(Tour::cost).sum();
        Self { tours, cost }
    }

    /// The tours.
    pub fn tours(&self) -> &[Tour] {
        &self.tours
    }

    /// One tour.
    pub fn tour(&self, id: TourId) -> &Tour {
        &self.tours[id]
    }

    /// Total cost (sum of the cached tour costs).
    pub fn cost(&self) -> f64 {
        self.cost
    }

    /// Copies the routes out as a [`Solution`].
    pub fn to_solution(&self) -> Solution {
        Solution::new(self.tours.iter().map(|t| t.customers.clone()).collect())
    }

    /// Removes the given tours and adds the new routes (empty ones are skipped).
    ///
    /// Costs `O(removed + added)` plus moving tour ids: afterwards tour ids are reassigned.
    pub fn replace(&mut self, inst: &Instance, remove: &[TourId], add: Vec<Vec<NodeId>>) {
        let mut remove = remove.to_vec();
        remove.sort_unstable_by(|a, b| b.cmp(a));
        remove.dedup();
        for id in remove {
            let tour = self.tours.swap_remove(id);
            self.cost -= tour.cost;
        }
        for route in add.into_iter().filter(|r| !r.is_empty()) {
            let tour = Tour::new(inst, route);
            self.cost += tour.cost;
            self.tours.push(tour);
        }
    }
}
