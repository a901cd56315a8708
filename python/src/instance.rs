//! `nrr.Instance`: a CVRP instance held by the engine, built from a `.vrp` file, from NumPy
//! arrays or from a `vrplib.read_instance` dictionary.

use crate::value_error;
use nalgebra::Point2;
use nrr_core::{ExplicitMatrix, Instance, Metric};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;

/// A CVRP instance: a depot, customers with integer demands, one vehicle capacity and a
/// metric. Node 0 is the depot; customer `c` (1..n) is numbered as in a CVRPLIB `.sol` file.
#[pyclass(frozen, name = "Instance", module = "nrr")]
pub struct PyInstance {
    pub(crate) inner: Arc<Instance>,
}

/// A NumPy array of `object` with this dtype, converted only where it is not one already
/// (`numpy.ascontiguousarray` copies nothing for a C-contiguous array of that dtype).
fn as_array<'py>(object: &Bound<'py, PyAny>, dtype: &str) -> PyResult<Bound<'py, PyAny>> {
    let numpy = object.py().import("numpy")?;
    numpy.call_method1("ascontiguousarray", (object, dtype))
}

/// The values of an integer array-like, refused (naming `what` and the position) where one is
/// not a whole number in `0..=u32::MAX`.
fn whole_numbers(object: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<u32>> {
    let values = as_array(object, "float64")?;
    let values = values.cast::<PyArray1<f64>>().map_err(|_| {
        PyValueError::new_err(format!("{what} must be a one-dimensional array of numbers"))
    })?;
    let values = values.readonly();
    let slice = values.as_slice()?;
    slice
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            if v.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&v) {
                Ok(v as u32)
            } else {
                Err(PyValueError::new_err(format!(
                    "{what}[{i}] is {v}: expected a whole number from 0 to {}",
                    u32::MAX
                )))
            }
        })
        .collect()
}

fn metric(rounding: &str) -> PyResult<Metric> {
    match rounding {
        "cvrplib" => Ok(Metric::RoundedEuclidean),
        "exact" => Ok(Metric::Euclidean),
        other => Err(PyValueError::new_err(format!(
            "rounding must be \"cvrplib\" (EUC_2D: each edge rounded to the nearest integer) or \
             \"exact\" (unrounded Euclidean), got {other:?}"
        ))),
    }
}

/// The vehicle capacity, refused unless it is a whole number from 1 to `u32::MAX`.
fn checked_capacity(capacity: i64) -> PyResult<u32> {
    u32::try_from(capacity)
        .ok()
        .filter(|&c| c > 0)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "capacity is {capacity}: expected a whole number from 1 to {}",
                u32::MAX
            ))
        })
}

/// `items` with the element at `depot` moved to the front (the engine's node 0).
fn depot_first<T: Clone>(items: &[T], depot: usize) -> Vec<T> {
    let mut out = Vec::with_capacity(items.len());
    out.push(items[depot].clone());
    out.extend(
        items
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != depot)
            .map(|(_, v)| v.clone()),
    );
    out
}

impl PyInstance {
    fn from_arrays(
        coords: &Bound<'_, PyAny>,
        demands: &Bound<'_, PyAny>,
        capacity: i64,
        depot: usize,
        rounding: &str,
        name: &str,
    ) -> PyResult<Self> {
        let metric = metric(rounding)?;
        let array = as_array(coords, "float64")?;
        let array = array.cast::<PyArray2<f64>>().map_err(|_| {
            PyValueError::new_err("coords must be a two-dimensional array of shape (nodes, 2)")
        })?;
        let array = array.readonly();
        if array.shape()[1] != 2 {
            return Err(PyValueError::new_err(format!(
                "coords has shape {:?}: expected (nodes, 2)",
                array.shape()
            )));
        }
        let points: Vec<Point2<f64>> = array
            .as_slice()?
            .chunks_exact(2)
            .map(|p| Point2::new(p[0], p[1]))
            .collect();
        let demands = whole_numbers(demands, "demands")?;
        let capacity = checked_capacity(capacity)?;
        if depot >= points.len() {
            return Err(PyValueError::new_err(format!(
                "depot {depot} is not a node: coords has {} rows",
                points.len()
            )));
        }
        if points.len() != demands.len() {
            let err = nrr_core::InstanceError::LengthMismatch {
                coords: points.len(),
                demands: demands.len(),
            };
            return Err(value_error(&err));
        }
        let instance = Instance::new(
            name,
            depot_first(&points, depot),
            depot_first(&demands, depot),
            capacity,
            metric,
        )
        .map_err(|e| value_error(&e))?;
        Ok(Self {
            inner: Arc::new(instance),
        })
    }
}

#[pymethods]
impl PyInstance {
    /// An instance from arrays: `coords` of shape `(nodes, 2)`, `demands` of shape `(nodes,)`
    /// (whole numbers, the depot's 0), one `capacity`; `depot` is the depot's row (the other
    /// rows become customers 1..n in their order); `rounding` is `"cvrplib"` (EUC_2D: every
    /// edge rounded to the nearest integer) or `"exact"`.
    #[new]
    #[pyo3(signature = (coords, demands, capacity, depot = 0, rounding = "cvrplib", name = "instance"))]
    fn new(
        coords: &Bound<'_, PyAny>,
        demands: &Bound<'_, PyAny>,
        capacity: i64,
        depot: usize,
        rounding: &str,
        name: &str,
    ) -> PyResult<Self> {
        Self::from_arrays(coords, demands, capacity, depot, rounding, name)
    }

    /// An instance from the dictionary `vrplib.read_instance` returns (`node_coord`, `demand`,
    /// `capacity`, `depot`, `edge_weight_type`; `EXPLICIT` instances by their `edge_weight`).
    #[staticmethod]
    fn from_vrplib(data: &Bound<'_, PyDict>) -> PyResult<Self> {
        let get = |key: &str| -> PyResult<Bound<'_, PyAny>> {
            data.get_item(key)?.ok_or_else(|| {
                PyValueError::new_err(format!("the vrplib dictionary has no {key:?}"))
            })
        };
        let name: String = match data.get_item("name")? {
            Some(n) => n.extract()?,
            None => "instance".into(),
        };
        let depots = whole_numbers(&get("depot")?, "depot")?;
        let [depot] = depots[..] else {
            return Err(PyValueError::new_err(format!(
                "{name}: {} depots; the engine solves single-depot CVRPs",
                depots.len()
            )));
        };
        let capacity: i64 = get("capacity")?.extract()?;
        let kind: String = match data.get_item("edge_weight_type")? {
            Some(k) => k.extract()?,
            None => "EUC_2D".into(),
        };
        match kind.as_str() {
            "EUC_2D" => Self::from_arrays(
                &get("node_coord")?,
                &get("demand")?,
                capacity,
                depot as usize,
                "cvrplib",
                &name,
            ),
            "EXPLICIT" => Self::from_matrix(
                &get("edge_weight")?,
                &get("demand")?,
                capacity,
                depot,
                &name,
            ),
            other => Err(PyValueError::new_err(format!(
                "{name}: EDGE_WEIGHT_TYPE {other} is not supported (EUC_2D or EXPLICIT)"
            ))),
        }
    }

    /// The instance's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Number of customers `n` (nodes 1..n; node 0 is the depot).
    #[getter]
    fn num_customers(&self) -> usize {
        self.inner.num_customers()
    }

    /// The vehicle capacity.
    #[getter]
    fn capacity(&self) -> u32 {
        self.inner.capacity()
    }

    /// Coordinates, shape `(n + 1, 2)`, the depot first (a copy).
    #[getter]
    fn coords<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        coords_array(py, &self.inner)
    }

    /// Demands, shape `(n + 1,)`, the depot's first (a copy).
    #[getter]
    fn demands<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        demands_array(py, &self.inner)
    }

    /// `"cvrplib"`, `"exact"` or `"explicit"`.
    #[getter]
    fn rounding(&self) -> &'static str {
        rounding_name(self.inner.metric())
    }

    /// The distance between nodes `a` and `b` as the engine computes it.
    fn distance(&self, a: usize, b: usize) -> PyResult<f64> {
        let nodes = self.inner.num_nodes();
        if a >= nodes || b >= nodes {
            return Err(PyValueError::new_err(format!(
                "nodes are 0..{}, got {a} and {b}",
                nodes - 1
            )));
        }
        Ok(self.inner.dist(a as u32, b as u32))
    }

    fn __repr__(&self) -> String {
        format!(
            "Instance(name={:?}, customers={}, capacity={}, rounding={:?})",
            self.inner.name(),
            self.inner.num_customers(),
            self.inner.capacity(),
            self.rounding()
        )
    }
}

impl PyInstance {
    fn from_matrix(
        matrix: &Bound<'_, PyAny>,
        demands: &Bound<'_, PyAny>,
        capacity: i64,
        depot: u32,
        name: &str,
    ) -> PyResult<Self> {
        if depot != 0 {
            return Err(PyValueError::new_err(format!(
                "{name}: an EXPLICIT instance's depot must be node 0, got {depot}"
            )));
        }
        let array = as_array(matrix, "float64")?;
        let array = array.cast::<PyArray2<f64>>().map_err(|_| {
            PyValueError::new_err("edge_weight must be a square two-dimensional array")
        })?;
        let array = array.readonly();
        let [rows, cols] = [array.shape()[0], array.shape()[1]];
        if rows != cols {
            return Err(PyValueError::new_err(format!(
                "edge_weight has shape ({rows}, {cols}): expected a square matrix"
            )));
        }
        let full = array.as_slice()?;
        let lower = (1..rows)
            .flat_map(|i| (0..i).map(move |j| (i, j)))
            .map(|(i, j)| full[i * rows + j])
            .collect();
        let matrix = ExplicitMatrix::from_lower_row(rows, lower).map_err(|e| value_error(&e))?;
        let capacity = checked_capacity(capacity)?;
        let demands = whole_numbers(demands, "demand")?;
        let instance =
            Instance::from_matrix(name, matrix, demands, capacity).map_err(|e| value_error(&e))?;
        Ok(Self {
            inner: Arc::new(instance),
        })
    }
}

/// The name of a metric as `Instance.rounding` gives it.
pub(crate) fn rounding_name(metric: &Metric) -> &'static str {
    match metric {
        Metric::RoundedEuclidean => "cvrplib",
        Metric::Euclidean => "exact",
        Metric::Explicit(_) => "explicit",
    }
}

/// The coordinates of `instance` as a `(nodes, 2)` array.
pub(crate) fn coords_array<'py>(
    py: Python<'py>,
    instance: &Instance,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = instance.coords().iter().flat_map(|p| [p.x, p.y]).collect();
    PyArray1::from_vec(py, flat).reshape([instance.num_nodes(), 2])
}

/// The demands of `instance` as a `(nodes,)` array.
pub(crate) fn demands_array<'py>(
    py: Python<'py>,
    instance: &Instance,
) -> Bound<'py, PyArray1<i64>> {
    let demands: Vec<i64> = instance.demands().iter().map(|&d| i64::from(d)).collect();
    PyArray1::from_vec(py, demands)
}

/// Reads a CVRPLIB `.vrp` file; a `ValueError` names the file, the line and the field, as the
/// `nrr` binary does.
#[pyfunction]
pub fn read_vrp(path: PathBuf) -> PyResult<PyInstance> {
    let instance = nrr_data::read_vrp(&path).map_err(|e| value_error(&e))?;
    Ok(PyInstance {
        inner: Arc::new(instance),
    })
}
