//! The one place where core errors and panics become Python exceptions.
//!
//! The exception classes live in `multigoal.exceptions` (pure Python, so that they can derive
//! from two built-ins at once); this file maps every `PlanError` variant onto one of them and
//! fills its attributes.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use multigoal_core::termination::Termination;

use multigoal_core::problem::QueryError;
use multigoal_core::{PlanError, PointProblem};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Where the last panic happened, recorded by the quiet hook (a panic on a rayon worker
/// reaches `run` on another thread, so this is shared, not thread-local).
static LAST_PANIC_AT: Mutex<Option<String>> = Mutex::new(None);

/// Replaces the default panic hook, which prints a multi-line report to stderr, with one that
/// only records where the panic happened: the panic becomes one `InternalError` that says so.
/// With `MULTIGOAL_TRACEBACK` set the default report is printed as well, for debugging.
pub fn install_quiet_panic_hook() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let at = info.location().map(|l| format!("{}:{}", l.file(), l.line()));
        if let Ok(mut last) = LAST_PANIC_AT.lock() {
            *last = at;
        }
        if std::env::var_os("MULTIGOAL_TRACEBACK").is_some() {
            default(info);
        }
    }));
}

/// Runs core work without the GIL; errors become exceptions and a panic becomes
/// `multigoal.exceptions.InternalError` instead of crossing into Python.
pub fn run<T: Send>(py: Python<'_>, work: impl FnOnce() -> multigoal_core::Result<T> + Send) -> PyResult<T> {
    let result = py.detach(|| catch_unwind(AssertUnwindSafe(work)));
    finish(py, result)
}

/// `InternalError` for a panic payload, with where it happened when the hook saw it.
fn panic_error(py: Python<'_>, payload: &(dyn std::any::Any + Send)) -> PyErr {
    let text = payload
        .downcast_ref::<&str>()
        .map(ToString::to_string)
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string());
    let at =
        LAST_PANIC_AT.lock().ok().and_then(|mut last| last.take()).map(|l| format!(" (at {l})")).unwrap_or_default();
    make(py, "InternalError", &format!("internal error in the planner core: {text}{at}"), None)
}

fn make(py: Python<'_>, class: &str, message: &str, kwargs: Option<&Bound<'_, PyDict>>) -> PyErr {
    let built =
        py.import("multigoal.exceptions").and_then(|m| m.getattr(class)).and_then(|cls| cls.call((message,), kwargs));
    match built {
        Ok(instance) => PyErr::from_value(instance),
        Err(err) => err,
    }
}

fn reason(problem: &PointProblem) -> &'static str {
    match problem {
        PointProblem::OffMap { .. } => "off_map",
        PointProblem::InObstacle => "obstacle",
        PointProblem::TooClose { .. } | PointProblem::TooCloseForRobot { .. } => "too_close",
        PointProblem::Duplicate { .. } => "duplicate",
        PointProblem::Unreachable { .. } => "unreachable",
    }
}

fn fill(err: &PlanError, kw: &Bound<'_, PyDict>) -> PyResult<&'static str> {
    Ok(match err {
        PlanError::EmptyMap { width, height } => {
            kw.set_item("width", width)?;
            kw.set_item("height", height)?;
            "MapSizeError"
        }
        PlanError::MapTooLarge { width, height, limit } => {
            kw.set_item("width", width)?;
            kw.set_item("height", height)?;
            kw.set_item("limit", limit)?;
            "MapSizeError"
        }
        PlanError::ShapeMismatch { .. } => "MapFormatError",
        PlanError::InvalidParameter { name, .. } => {
            // the attribute names the input as the API spells it (`open_tours`); GA options keep
            // their prefixed name, as they are keys of the `ga` dict
            let keyword = multigoal_core::options::option(name)
                .filter(|o| !o.name.starts_with("ga_"))
                .map_or(*name, |o| o.keyword);
            kw.set_item("name", keyword)?;
            "InvalidParameterError"
        }
        PlanError::NotEnoughFreeCells { what, requested, .. } => {
            kw.set_item("name", if *what == "goals" { "random_goals" } else { "robots" })?;
            kw.set_item("value", requested)?;
            "InvalidParameterError"
        }
        PlanError::InvalidGoal { index, cell, problem } => {
            kw.set_item("index", index)?;
            kw.set_item("goal", (cell.x, cell.y))?;
            kw.set_item("reason", reason(problem))?;
            match problem {
                PointProblem::Duplicate { first } => kw.set_item("other", first)?,
                PointProblem::Unreachable { from } => kw.set_item("other", from.clone())?,
                _ => {}
            }
            "InvalidGoalError"
        }
        PlanError::TooFewGoals { count, .. } => {
            kw.set_item("reason", "too_few")?;
            kw.set_item("other", count)?;
            "InvalidGoalError"
        }
        PlanError::TooManyGoals { count, limit } => {
            kw.set_item("reason", "too_many")?;
            kw.set_item("other", (count, limit))?;
            "InvalidGoalError"
        }
        PlanError::NotExecutable { robots, .. } => {
            kw.set_item("robots", robots.clone())?;
            "ExecutionError"
        }
        PlanError::InvalidPoint { role, cell, problem } => {
            kw.set_item("role", role)?;
            kw.set_item("point", (cell.x, cell.y))?;
            kw.set_item("reason", reason(problem))?;
            "InvalidPointError"
        }
    })
}

/// The Python exception for a core error.
pub fn to_pyerr(py: Python<'_>, err: &PlanError) -> PyErr {
    let kw = PyDict::new(py);
    match fill(err, &kw) {
        Ok(class) => make(py, class, &err.to_string(), Some(&kw)),
        Err(e) => e,
    }
}

/// The exception for a bad batch of queries: the pair's error, its message prefixed with
/// `pair <index>: ` and the index kept as the attribute `index`.
pub fn query_error(py: Python<'_>, err: &QueryError) -> PyErr {
    let Some(index) = err.index else { return to_pyerr(py, &err.error) };
    let kw = PyDict::new(py);
    match fill(&err.error, &kw) {
        Ok(class) => {
            let e = make(py, class, &format!("pair {index}: {}", err.error), Some(&kw));
            if let Err(failed) = e.value(py).setattr("index", index) {
                return failed;
            }
            e
        }
        Err(e) => e,
    }
}

/// How often a long run looks for Ctrl-C: the main thread waits this long for the result, then
/// lets Python check its signals.
const SIGNAL_POLL: std::time::Duration = std::time::Duration::from_millis(50);

/// Runs long core work on a worker thread (of rayon's pool) under a [`Termination`] with the time limit and a
/// cancel flag. The calling thread waits without the GIL and checks Python's signals every
/// [`SIGNAL_POLL`]: on Ctrl-C it sets the flag, waits for the work to stop (every long loop
/// polls the flag) and raises `KeyboardInterrupt`.
pub fn run_stoppable<T: Send>(
    py: Python<'_>,
    time_limit: Option<f64>,
    work: impl FnOnce(&Termination) -> multigoal_core::Result<T> + Send,
) -> PyResult<T> {
    let flag = Arc::new(AtomicBool::new(false));
    let stop = Termination::within_seconds(time_limit).with_cancel(flag.clone());
    // a job on rayon's pool, whose threads persist: no thread is started per call
    rayon::in_place_scope(|scope| {
        let (tx, mut rx) = std::sync::mpsc::channel();
        let stop_ref = &stop;
        scope.spawn(move |_| {
            let _ = tx.send(catch_unwind(AssertUnwindSafe(|| work(stop_ref))));
        });
        loop {
            // the receiver is moved in and out: it may be used by one thread at a time only
            let (got, back) = py.detach(move || (rx.recv_timeout(SIGNAL_POLL), rx));
            rx = back;
            match got {
                Ok(result) => return finish(py, result),
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(interrupt) = py.check_signals() {
                        flag.store(true, Ordering::Relaxed);
                        // the work sees the flag within one poll of its loop; its result is dropped
                        let _ = py.detach(move || rx.recv());
                        return Err(interrupt);
                    }
                }
                Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(make(
                        py,
                        "InternalError",
                        "internal error in the planner core: the worker thread ended without a result",
                        None,
                    ));
                }
            }
        }
    })
}

type Caught<T> = std::thread::Result<multigoal_core::Result<T>>;

fn finish<T>(py: Python<'_>, result: Caught<T>) -> PyResult<T> {
    match result {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(err)) => Err(to_pyerr(py, &err)),
        Err(payload) => Err(panic_error(py, payload.as_ref())),
    }
}
