//! What the engine hands a strategy written in Python: the current solution ([`State`]), the
//! candidate SGs ([`SubGraphs`]) and the sub-problems to rebuild ([`SubProblemView`]).
//!
//! Each is a snapshot copied out of the engine for one call (the tours change every
//! iteration); what stays the same over a run (coordinates, demands, node graphs) is built once
//! per run and shared ([`RunData`]).

use crate::instance::{PyInstance, coords_array, demands_array, rounding_name};
use crate::value_error;
use nrr_core::{Instance, SubProblem};
use nrr_neural::nsf::features::{NodeGraph, SG_FEATURES};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyAttributeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// What every call of one run shares: the instance, its coordinates and demands as NumPy
/// arrays (built once), and the node graphs asked for so far, by `k`.
pub struct RunData {
    pub(crate) instance: Arc<Instance>,
    coords: Py<PyArray2<f64>>,
    demands: Py<PyArray1<i64>>,
    graphs: Mutex<HashMap<usize, Arc<NodeGraph>>>,
}

impl RunData {
    /// The shared data of a run on `instance`.
    pub fn new(py: Python<'_>, instance: Arc<Instance>) -> PyResult<Self> {
        let coords = coords_array(py, &instance)?;
        coords.readwrite().make_nonwriteable();
        let demands = demands_array(py, &instance);
        demands.readwrite().make_nonwriteable();
        Ok(Self {
            coords: coords.unbind(),
            demands: demands.unbind(),
            instance,
            graphs: Mutex::new(HashMap::new()),
        })
    }

    /// The node features and kNN graph with `k` neighbours (the NSF's encoder input), built on
    /// the first request for that `k`.
    pub fn graph(&self, k: usize) -> PyResult<Arc<NodeGraph>> {
        let mut graphs = self.graphs.lock().expect("no panic while holding the lock");
        if let Some(g) = graphs.get(&k) {
            return Ok(g.clone());
        }
        let graph = Arc::new(NodeGraph::new(&self.instance, k).map_err(|e| value_error(&e))?);
        graphs.insert(k, graph.clone());
        Ok(graph)
    }
}

/// Node features `(nodes, 9)` and the kNN graph `(nodes, k)`, as NumPy arrays.
type NodeGraphArrays<'py> = (Bound<'py, PyArray2<f32>>, Bound<'py, PyArray2<i64>>);

/// A list of one-dimensional `int64` arrays, one per row.
fn list_of_arrays<'py>(
    py: Python<'py>,
    rows: impl Iterator<Item = Vec<i64>>,
) -> PyResult<Bound<'py, PyList>> {
    PyList::new(py, rows.map(|r| PyArray1::from_vec(py, r)))
}

/// The current solution when a Python scorer is called: the instance's arrays, the tours, the
/// search's progress. A snapshot: it stays as it was after the call.
#[pyclass(frozen, module = "nrr")]
pub struct State {
    pub(crate) run: Arc<RunData>,
    pub(crate) tours: Vec<Vec<u32>>,
    pub(crate) tour_costs: Vec<f64>,
    pub(crate) tour_loads: Vec<u64>,
    pub(crate) cost: f64,
    pub(crate) iteration: u64,
    pub(crate) progress: f64,
}

#[pymethods]
impl State {
    /// The instance.
    #[getter]
    fn instance(&self) -> PyInstance {
        PyInstance {
            inner: self.run.instance.clone(),
        }
    }

    /// Coordinates, shape `(n + 1, 2)`, node 0 the depot (read-only, the same array every
    /// call of the run).
    #[getter]
    fn coords(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.run.coords.clone_ref(py)
    }

    /// Demands, shape `(n + 1,)` (read-only, the same array every call of the run).
    #[getter]
    fn demands(&self, py: Python<'_>) -> Py<PyArray1<i64>> {
        self.run.demands.clone_ref(py)
    }

    /// The vehicle capacity.
    #[getter]
    fn capacity(&self) -> u32 {
        self.run.instance.capacity()
    }

    /// The tours: one `int64` array of customers (1..n, in visiting order) per tour; a SG's
    /// `tours` index this list.
    #[getter]
    fn tours<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        list_of_arrays(
            py,
            self.tours
                .iter()
                .map(|t| t.iter().map(|&c| i64::from(c)).collect()),
        )
    }

    /// Each tour's cost, shape `(tours,)`.
    #[getter]
    fn tour_costs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.tour_costs)
    }

    /// Each tour's load, shape `(tours,)`.
    #[getter]
    fn tour_loads<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.tour_loads.iter().map(|&l| l as i64).collect())
    }

    /// The current solution's cost.
    #[getter]
    fn cost(&self) -> f64 {
        self.cost
    }

    /// Iterations done so far.
    #[getter]
    fn iteration(&self) -> u64 {
        self.iteration
    }

    /// Share of the run's budget used, in `[0, 1]`.
    #[getter]
    fn progress(&self) -> f64 {
        self.progress
    }

    /// The NSF's encoder input: node features `(n + 1, 9)` float32 (columns
    /// `nrr.NODE_FEATURES`) and each node's `k` nearest customers `(n + 1, k)` int64. Built once
    /// per run and `k`.
    #[pyo3(signature = (k = 25))]
    fn node_graph<'py>(&self, py: Python<'py>, k: usize) -> PyResult<NodeGraphArrays<'py>> {
        let graph = self.run.graph(k)?;
        let features = PyArray1::from_slice(py, &graph.features)
            .reshape([graph.nodes, graph.features.len() / graph.nodes])?;
        let knn = PyArray1::from_slice(py, &graph.knn).reshape([graph.nodes, graph.k])?;
        Ok((features, knn))
    }

    fn __repr__(&self) -> String {
        format!(
            "State(iteration={}, tours={}, cost={})",
            self.iteration,
            self.tours.len(),
            self.cost
        )
    }
}

/// What the NSF's SG head reads of one scoring call.
pub struct NsfInputs {
    /// `[sgs, SG_FEATURES.len()]`, row-major.
    pub features: Vec<f32>,
    /// `[sgs, width]`: members as node ids, padded with 0.
    pub members: Vec<i64>,
    /// `[sgs, width]`: 1 for a member, 0 for padding.
    pub mask: Vec<f32>,
    /// The largest SG.
    pub width: usize,
}

/// The candidate SGs of one scoring call: each a set of whole tours of the [`State`].
#[pyclass(frozen, module = "nrr")]
pub struct SubGraphs {
    pub(crate) tours: Vec<Vec<usize>>,
    pub(crate) sizes: Vec<usize>,
    pub(crate) nsf: Option<NsfInputs>,
}

impl SubGraphs {
    fn nsf(&self, what: &str) -> PyResult<&NsfInputs> {
        self.nsf.as_ref().ok_or_else(|| {
            PyAttributeError::new_err(format!(
                "SubGraphs.{what} is computed only for a scorer with `needs_features = True`"
            ))
        })
    }
}

#[pymethods]
impl SubGraphs {
    fn __len__(&self) -> usize {
        self.tours.len()
    }

    /// Each SG's tours, as indices into `State.tours` (one `int64` array per SG).
    #[getter]
    fn tours<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        list_of_arrays(
            py,
            self.tours
                .iter()
                .map(|t| t.iter().map(|&i| i as i64).collect()),
        )
    }

    /// Customers per SG, shape `(sgs,)`.
    #[getter]
    fn sizes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.sizes.iter().map(|&s| s as i64).collect())
    }

    /// The SG meta features the NSF reads, `(sgs, 16)` float32, columns `nrr.SG_FEATURES`
    /// (only for a scorer with `needs_features = True`: some depend on every earlier call).
    #[getter]
    fn features<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let nsf = self.nsf("features")?;
        PyArray1::from_slice(py, &nsf.features).reshape([self.tours.len(), SG_FEATURES.len()])
    }

    /// Members as node ids, `(sgs, width)` int64 padded with 0, `width` the largest SG (only
    /// for a scorer with `needs_features = True`).
    #[getter]
    fn members<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let nsf = self.nsf("members")?;
        PyArray1::from_slice(py, &nsf.members).reshape([self.tours.len(), nsf.width])
    }

    /// 1 where `members` holds a member, 0 where it is padding, `(sgs, width)` float32 (only
    /// for a scorer with `needs_features = True`).
    #[getter]
    fn mask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let nsf = self.nsf("mask")?;
        PyArray1::from_slice(py, &nsf.mask).reshape([self.tours.len(), nsf.width])
    }

    fn __repr__(&self) -> String {
        format!("SubGraphs(len={})", self.tours.len())
    }
}

/// One ruined SG as a standalone CVRP, handed to a Python recreate: the depot (node 0) and the
/// SG's customers renumbered 1..m, the same capacity and metric, and its current routes.
#[pyclass(frozen, name = "SubProblem", module = "nrr")]
pub struct SubProblemView {
    pub(crate) sub: SubProblem,
}

#[pymethods]
impl SubProblemView {
    /// The sub-instance (node 0 the depot, customers 1..m).
    #[getter]
    fn instance(&self) -> PyInstance {
        PyInstance {
            inner: Arc::new(self.sub.instance().clone()),
        }
    }

    /// Number of customers `m`.
    #[getter]
    fn num_customers(&self) -> usize {
        self.sub.instance().num_customers()
    }

    /// Coordinates of the sub-instance, `(m + 1, 2)`, the depot first.
    #[getter]
    fn coords<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        coords_array(py, self.sub.instance())
    }

    /// Demands of the sub-instance, `(m + 1,)`.
    #[getter]
    fn demands<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        demands_array(py, self.sub.instance())
    }

    /// The vehicle capacity.
    #[getter]
    fn capacity(&self) -> u32 {
        self.sub.instance().capacity()
    }

    /// `"cvrplib"`, `"exact"` or `"explicit"`.
    #[getter]
    fn rounding(&self) -> &'static str {
        rounding_name(self.sub.instance().metric())
    }

    /// Node `k` of the sub-instance is node `global_ids[k]` of the whole instance
    /// (`global_ids[0] == 0`, the depot), `(m + 1,)` int64.
    #[getter]
    fn global_ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let ids = std::iter::once(0)
            .chain(self.sub.global_ids().iter().map(|&g| i64::from(g)))
            .collect();
        PyArray1::from_vec(py, ids)
    }

    /// The SG's routes now, in sub-instance customers (lists of 1..m).
    #[getter]
    fn current_routes(&self) -> Vec<Vec<u32>> {
        self.sub.current().routes().to_vec()
    }

    /// Their cost.
    #[getter]
    fn current_cost(&self) -> f64 {
        self.sub.current_cost()
    }

    /// Share of the run's budget used when the SG was cut, in `[0, 1]`.
    #[getter]
    fn progress(&self) -> f64 {
        self.sub.progress()
    }

    /// The run's wall-time budget in seconds, `None` for a run bounded by iterations.
    #[getter]
    fn time_budget(&self) -> Option<f64> {
        self.sub.time_budget().map(|d| d.as_secs_f64())
    }

    /// The full distance matrix of the sub-instance, `(m + 1, m + 1)` float64, as the engine
    /// computes it (EUC_2D rounded per edge for CVRPLIB instances).
    fn distances<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let inst = self.sub.instance();
        let nodes = inst.num_nodes();
        let flat: Vec<f64> = (0..nodes as u32)
            .flat_map(|a| (0..nodes as u32).map(move |b| inst.dist(a, b)))
            .collect();
        PyArray1::from_vec(py, flat).reshape([nodes, nodes])
    }

    /// The cost of `routes` (lists of sub-instance customers) under the sub-instance's metric.
    fn cost(&self, routes: Vec<Vec<u32>>) -> PyResult<f64> {
        let m = self.sub.instance().num_customers() as u32;
        if let Some(&bad) = routes.iter().flatten().find(|&&c| c == 0 || c > m) {
            return Err(PyValueError::new_err(format!(
                "customer {bad} is not one of 1..{m}"
            )));
        }
        Ok(nrr_core::Solution::new(routes).cost(self.sub.instance()))
    }

    fn __repr__(&self) -> String {
        format!(
            "SubProblem(customers={}, routes={}, cost={})",
            self.sub.instance().num_customers(),
            self.sub.current().num_routes(),
            self.sub.current_cost()
        )
    }
}
