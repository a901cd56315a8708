//! Python objects as the engine's strategies: a scorer (`score(state, subgraphs)`), a recreate
//! (`recreate(subproblems)`) and an observer (a callable taking one event dictionary).
//!
//! The engine calls them on its own thread, which takes the GIL for each call. An exception
//! raised in Python is kept ([`Failure`]) and ends the run: the engine stops at the strategy's
//! error (an observer's stops the run through the interrupt flag) and `solve` raises the very
//! exception the Python code raised.

use crate::views::{NsfInputs, RunData, State, SubGraphs, SubProblemView};
use nrr_core::{
    Event, Observer, Problem, Recreate, ScoreContext, Scorer, SgOutcome, Solution, SolverRng,
    StrategyError, SubGraph, SubProblem, WorkingSolution,
};
use nrr_heuristics::PotentialScorer;
use nrr_neural::nsf::features::{sg_features, sg_members};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The neighbours per node of the node graph the SG meta features are computed on (the
/// features only use its unit-square frame; 25 is the shipped NSF's `k`, so a scorer asking
/// `state.node_graph()` gets the same graph).
const FEATURE_GRAPH_K: usize = 25;

/// The first exception a Python strategy or observer raised in a run.
pub struct Failure {
    error: Mutex<Option<PyErr>>,
    interrupt: Arc<AtomicBool>,
}

/// The engine's error for a call that raised in Python (the exception itself is re-raised by
/// `solve`; this message is seen only if it got lost).
#[derive(Debug)]
struct RaisedInPython(String);

impl std::fmt::Display for RaisedInPython {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "raised in Python: {}", self.0)
    }
}

impl std::error::Error for RaisedInPython {}

impl Failure {
    /// A failure slot that stops the run through `interrupt` when an exception is recorded.
    pub fn new(interrupt: Arc<AtomicBool>) -> Self {
        Self {
            error: Mutex::new(None),
            interrupt,
        }
    }

    /// Keeps `err` (the first one of the run), stops the run and returns the engine's error.
    fn record(&self, err: PyErr) -> StrategyError {
        let message = err.to_string();
        let mut slot = self.error.lock().expect("no panic while holding the lock");
        slot.get_or_insert(err);
        self.interrupt.store(true, Ordering::Relaxed);
        Box::new(RaisedInPython(message))
    }

    /// The exception recorded, if any.
    pub fn take(&self) -> Option<PyErr> {
        self.error
            .lock()
            .expect("no panic while holding the lock")
            .take()
    }
}

/// The name of a Python strategy: its `name` attribute, else its class name.
fn strategy_name(object: &Bound<'_, PyAny>) -> PyResult<String> {
    match object.getattr("name") {
        Ok(name) if name.is_instance_of::<pyo3::types::PyString>() => name.extract(),
        _ => Ok(object.get_type().name()?.to_string()),
    }
}

/// A Python object with `score(state, subgraphs) -> sequence of floats` as the engine's scorer.
pub struct PyScorer {
    object: Py<PyAny>,
    name: String,
    run: Arc<RunData>,
    failure: Arc<Failure>,
    /// The tour and SG memory the SG meta features need across calls, when the scorer asked
    /// for them (`needs_features = True`).
    signals: Option<PotentialScorer>,
    /// Whether the object has an `observe(indices, gains)` method to tell what the chosen SGs
    /// gained.
    observes: bool,
}

impl PyScorer {
    /// Wraps `object` (checked to have a callable `score`).
    pub fn new(
        object: &Bound<'_, PyAny>,
        run: Arc<RunData>,
        failure: Arc<Failure>,
    ) -> PyResult<Self> {
        require_method(object, "score", "scorer")?;
        let needs_features = match object.getattr("needs_features") {
            Ok(flag) => flag.is_truthy()?,
            Err(_) => false,
        };
        let observes = object
            .getattr("observe")
            .is_ok_and(|method| method.is_callable());
        Ok(Self {
            object: object.clone().unbind(),
            name: strategy_name(object)?,
            run,
            failure,
            signals: needs_features.then(PotentialScorer::default),
            observes,
        })
    }

    fn nsf_inputs(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
    ) -> PyResult<Option<NsfInputs>> {
        let Some(signals) = &mut self.signals else {
            return Ok(None);
        };
        let graph = self.run.graph(FEATURE_GRAPH_K)?;
        let features = sg_features(problem, state, subgraphs, context, &graph, signals);
        let (members, mask, width) = sg_members(state, subgraphs);
        Ok(Some(NsfInputs {
            features,
            members,
            mask,
            width,
        }))
    }

    fn call(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
    ) -> PyResult<Vec<f64>> {
        let nsf = self.nsf_inputs(problem, state, subgraphs, context)?;
        let tours = state.tours();
        let snapshot = State {
            run: self.run.clone(),
            tours: tours.iter().map(|t| t.customers().to_vec()).collect(),
            tour_costs: tours.iter().map(|t| t.cost()).collect(),
            tour_loads: tours.iter().map(|t| t.load()).collect(),
            cost: state.cost(),
            iteration: context.iteration,
            progress: context.progress,
        };
        let sgs = SubGraphs {
            tours: subgraphs.iter().map(|g| g.tours().to_vec()).collect(),
            sizes: subgraphs.iter().map(SubGraph::num_customers).collect(),
            nsf,
        };
        Python::attach(|py| {
            let out = self
                .object
                .bind(py)
                .call_method1("score", (snapshot, sgs))?;
            let numpy = py.import("numpy")?;
            let array = numpy.call_method1("asarray", (out, "float64"))?;
            let array = array.cast::<PyArray1<f64>>().map_err(|_| {
                PyValueError::new_err(format!(
                    "scorer {}: score must return one number per SG (a sequence of floats)",
                    self.name
                ))
            })?;
            let scores = array.readonly().as_slice()?.to_vec();
            if scores.len() != subgraphs.len() {
                return Err(PyValueError::new_err(format!(
                    "scorer {}: score returned {} scores for {} SGs",
                    self.name,
                    scores.len(),
                    subgraphs.len()
                )));
            }
            if let Some(i) = scores.iter().position(|s| !s.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "scorer {}: score {i} is {}, not a finite number",
                    self.name, scores[i]
                )));
            }
            Ok(scores)
        })
    }
}

impl Scorer for PyScorer {
    fn name(&self) -> &str {
        &self.name
    }

    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        _rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        self.call(problem, state, subgraphs, context)
            .map_err(|e| self.failure.record(e))
    }

    /// Calls `observe(indices, gains)` (two NumPy arrays: the chosen SGs' indices into the
    /// last `subgraphs`, what each recreation gained) when the object has it; an exception
    /// stops the run and is re-raised by `solve`.
    fn observe(
        &mut self,
        _: &Problem,
        _: &WorkingSolution,
        _: &[SubGraph],
        outcomes: &[SgOutcome],
    ) {
        if !self.observes {
            return;
        }
        let result = Python::attach(|py| {
            let indices: Vec<i64> = outcomes.iter().map(|o| o.subgraph as i64).collect();
            let gains: Vec<f64> = outcomes.iter().map(|o| o.gain).collect();
            self.object.bind(py).call_method1(
                "observe",
                (
                    PyArray1::from_vec(py, indices),
                    PyArray1::from_vec(py, gains),
                ),
            )?;
            Ok::<(), PyErr>(())
        });
        if let Err(e) = result {
            self.failure.record(e);
        }
    }
}

/// A Python object with `recreate(subproblems) -> routes` as the engine's recreate: one list
/// of routes (lists of sub-instance customers 1..m) per sub-problem, validated by the engine.
pub struct PyRecreate {
    object: Py<PyAny>,
    name: String,
    failure: Arc<Failure>,
}

impl PyRecreate {
    /// Wraps `object` (checked to have a callable `recreate`).
    pub fn new(object: &Bound<'_, PyAny>, failure: Arc<Failure>) -> PyResult<Self> {
        require_method(object, "recreate", "recreate")?;
        Ok(Self {
            object: object.clone().unbind(),
            name: strategy_name(object)?,
            failure,
        })
    }

    fn call(&self, batch: &[SubProblem]) -> PyResult<Vec<Solution>> {
        Python::attach(|py| {
            let views = PyList::new(
                py,
                batch.iter().map(|sub| SubProblemView { sub: sub.clone() }),
            )?;
            let out = self.object.bind(py).call_method1("recreate", (views,))?;
            let solutions: Vec<Vec<Vec<u32>>> = out.extract().map_err(|e| {
                PyValueError::new_err(format!(
                    "recreate {}: recreate must return one list of routes (lists of customers \
                     1..m) per sub-problem: {e}",
                    self.name
                ))
            })?;
            Ok(solutions.into_iter().map(Solution::new).collect())
        })
    }
}

impl Recreate for PyRecreate {
    fn name(&self) -> &str {
        &self.name
    }

    fn recreate(
        &mut self,
        batch: &[SubProblem],
        _deadline: Option<Instant>,
        _rng: &mut SolverRng,
    ) -> Result<Vec<Solution>, StrategyError> {
        self.call(batch).map_err(|e| self.failure.record(e))
    }
}

/// A Python callable given every event of the run as a dictionary (`kind`: `started`,
/// `new_best`, `iteration` or `restart`, and the event's fields; times in seconds).
pub struct PyObserver {
    callback: Py<PyAny>,
    failure: Arc<Failure>,
}

impl PyObserver {
    /// Wraps `callback` (checked to be callable).
    pub fn new(callback: &Bound<'_, PyAny>, failure: Arc<Failure>) -> PyResult<Self> {
        if !callback.is_callable() {
            return Err(PyValueError::new_err(
                "callback must be callable (it is given one event dictionary)",
            ));
        }
        Ok(Self {
            callback: callback.clone().unbind(),
            failure,
        })
    }

    fn call(&self, event: &Event) -> PyResult<()> {
        Python::attach(|py| {
            let d = PyDict::new(py);
            match *event {
                Event::Started { elapsed, cost } => {
                    d.set_item("kind", "started")?;
                    d.set_item("seconds", elapsed.as_secs_f64())?;
                    d.set_item("cost", cost)?;
                }
                Event::NewBest {
                    iteration,
                    elapsed,
                    cost,
                } => {
                    d.set_item("kind", "new_best")?;
                    d.set_item("iteration", iteration)?;
                    d.set_item("seconds", elapsed.as_secs_f64())?;
                    d.set_item("cost", cost)?;
                }
                Event::Iteration {
                    iteration,
                    elapsed,
                    current,
                    best,
                    accepted,
                    progress,
                } => {
                    d.set_item("kind", "iteration")?;
                    d.set_item("iteration", iteration)?;
                    d.set_item("seconds", elapsed.as_secs_f64())?;
                    d.set_item("current", current)?;
                    d.set_item("best", best)?;
                    d.set_item("accepted", accepted)?;
                    d.set_item("progress", progress)?;
                }
                Event::Restart { iteration, cost } => {
                    d.set_item("kind", "restart")?;
                    d.set_item("iteration", iteration)?;
                    d.set_item("cost", cost)?;
                }
                _ => return Ok(()),
            }
            self.callback.bind(py).call1((d,))?;
            Ok(())
        })
    }
}

impl Observer for PyObserver {
    fn observe(&mut self, event: &Event) {
        if let Err(e) = self.call(event) {
            // The exception ends the run (the interrupt flag) and `solve` raises it.
            let _ = self.failure.record(e);
        }
    }
}

fn require_method(object: &Bound<'_, PyAny>, method: &str, what: &str) -> PyResult<()> {
    match object.getattr(method) {
        Ok(m) if m.is_callable() => Ok(()),
        _ => Err(PyValueError::new_err(format!(
            "{what} must have a method {method}(...); {} has none",
            object.get_type().name()?
        ))),
    }
}
