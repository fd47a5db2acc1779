//! `coag._coag`: the native part of the Python package `coag` (PyO3).
//!
//! Each function calls the library function of [`coag::api`] that the
//! `coag` command line calls and returns its record as Python objects
//! (through `serde_json::Value`: every float the same bits as the CLI's
//! `--json`). `python/coag/__init__.py` wraps them with type hints,
//! docstrings and NumPy arrays.
//!
//! The long computations run in a worker thread with the GIL released,
//! while the calling thread waits, taking the GIL back every
//! [`SIGNAL_CHECK`] to let Python handle its signals: on Ctrl-C (a
//! `KeyboardInterrupt`, or whatever a signal handler raises) it sets the
//! computation's [`Stop`], waits for the worker to stop at its next check
//! and raises the handler's exception.

use coag::api::{self, Error, ErrorKind, OutputDir, Stop};
use coag::contact::PullOff;
use coag::critical_energy::Convention;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::Duration;

/// How often a waiting call lets Python handle its signals.
const SIGNAL_CHECK: Duration = Duration::from_millis(50);

pyo3::create_exception!(
    _coag,
    CoagError,
    PyValueError,
    "An input coag cannot use, or a run that failed: the message the `coag` \
     command line prints, with its parts as attributes `kind`, `file`, `line`, \
     `column`, `field` and `reason` (None where they do not apply)."
);

/// `e` as a [`CoagError`] with its parts as attributes (a
/// `KeyboardInterrupt` if it says the computation was interrupted).
fn py_error(py: Python<'_>, e: Error) -> PyErr {
    if e.kind == ErrorKind::Interrupted {
        return PyKeyboardInterrupt::new_err(e.message().to_string());
    }
    let err = CoagError::new_err(e.message().to_string());
    let set = || -> PyResult<()> {
        let v = err.value(py);
        let kind = match e.kind {
            ErrorKind::Scene => "scene",
            ErrorKind::Option => "option",
            ErrorKind::Simulation => "simulation",
            ErrorKind::File => "file",
            ErrorKind::Interrupted => "interrupted",
        };
        v.setattr("kind", kind)?;
        v.setattr("file", e.file.as_ref().map(|p| p.display().to_string()))?;
        v.setattr("line", e.line)?;
        v.setattr("column", e.column)?;
        v.setattr("field", e.field.clone())?;
        v.setattr("reason", e.reason.clone())?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

/// `v` as Python objects: objects as dicts, arrays as lists, numbers as
/// int (integers) or float (the same f64).
fn to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_u64().filter(|_| !n.is_f64()) {
                i.into_pyobject(py)?.into_any()
            } else if let Some(i) = n.as_i64().filter(|_| !n.is_f64()) {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(to_py(py, x)?)?;
            }
            list.into_any()
        }
        Value::Object(m) => {
            let dict = PyDict::new(py);
            for (k, x) in m {
                dict.set_item(k, to_py(py, x)?)?;
            }
            dict.into_any()
        }
    })
}

/// A record as Python objects.
fn record<'py, T: serde::Serialize>(py: Python<'py>, r: &T) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(r).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    to_py(py, &v)
}

/// Waits for the result on `rx` with the GIL released, `SIGNAL_CHECK` at
/// a time; `Err(rx)` on timeout, to wait again.
fn wait_released<T: Send>(py: Python<'_>, rx: Receiver<T>) -> Result<Option<T>, Receiver<T>> {
    py.detach(move || match rx.recv_timeout(SIGNAL_CHECK) {
        Ok(r) => Ok(Some(r)),
        Err(RecvTimeoutError::Timeout) => Err(rx),
        Err(RecvTimeoutError::Disconnected) => Ok(None),
    })
}

/// Runs `f` in a worker thread with the GIL released, stopping it on a
/// signal that raises in Python (Ctrl-C): see the module doc.
fn interruptible<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(Stop) -> Result<T, Error> + Send,
{
    let flag = AtomicBool::new(false);
    let (tx, mut rx) = mpsc::channel();
    std::thread::scope(|s| {
        let stop = Stop::on(&flag);
        s.spawn(move || {
            // the receiver may have gone on a signal: nothing to tell then
            // on a thread of rayon's pool, so that a step's parallel parts
            // are split from inside it, as in `coag run`
            let _ = tx.send(rayon::scope(|_| f(stop)));
        });
        loop {
            match wait_released(py, rx) {
                Ok(Some(r)) => return r.map_err(|e| py_error(py, e)),
                Ok(None) => {
                    return Err(PyRuntimeError::new_err(
                        "coag: the computation ended without a result",
                    ))
                }
                Err(back) => rx = back,
            }
            if let Err(signal) = py.check_signals() {
                flag.store(true, Ordering::Relaxed);
                // the worker stops at its next check; wait for it with
                // the GIL released (the scope joins it)
                py.detach(move || drop(rx.recv()));
                return Err(signal);
            }
        }
    })
}

fn pull_off(name: &str) -> Result<PullOff, Error> {
    match name {
        "displacement" => Ok(PullOff::Displacement),
        "force" => Ok(PullOff::Force),
        other => Err(Error::option(
            "pull_off",
            format!("--pull-off: expected 'displacement' or 'force', got '{other}'"),
        )),
    }
}

fn convention(name: &str) -> Result<Convention, Error> {
    match name {
        "equations" => Ok(Convention::Equations),
        "table2" => Ok(Convention::Table2),
        other => Err(Error::option(
            "convention",
            format!("--convention: expected 'equations' or 'table2', got '{other}'"),
        )),
    }
}

#[allow(clippy::too_many_arguments)]
fn collide_options(
    material: String,
    radius: f64,
    velocity: Option<f64>,
    radius2: Option<f64>,
    impact_parameter: f64,
    wall: bool,
    angle: f64,
    pull_off_name: &str,
    dim: u32,
    spin: Option<Vec<f64>>,
) -> Result<api::CollideOptions, Error> {
    Ok(api::CollideOptions {
        material,
        radius,
        radius2,
        wall,
        angle,
        velocity,
        impact_parameter,
        pull_off: pull_off(pull_off_name)?,
        dim,
        spin,
    })
}

/// The record of `coag collide --json`.
#[pyfunction]
#[pyo3(signature = (*, material, radius, velocity, radius2=None, impact_parameter=0.0, wall=false, angle=0.0, pull_off="displacement", dim=2, spin=None))]
#[allow(clippy::too_many_arguments)]
fn collide<'py>(
    py: Python<'py>,
    material: String,
    radius: f64,
    velocity: f64,
    radius2: Option<f64>,
    impact_parameter: f64,
    wall: bool,
    angle: f64,
    pull_off: &str,
    dim: u32,
    spin: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = collide_options(
        material,
        radius,
        Some(velocity),
        radius2,
        impact_parameter,
        wall,
        angle,
        pull_off,
        dim,
        spin,
    )
    .map_err(|e| py_error(py, e))?;
    let r = interruptible(py, |_stop| api::collide(&o))?;
    record(py, &r)
}

/// The record of `coag collide --critical --json`.
#[pyfunction]
#[pyo3(signature = (*, material, radius, radius2=None, impact_parameter=0.0, wall=false, angle=0.0, pull_off="displacement", dim=2, spin=None))]
#[allow(clippy::too_many_arguments)]
fn critical_velocity<'py>(
    py: Python<'py>,
    material: String,
    radius: f64,
    radius2: Option<f64>,
    impact_parameter: f64,
    wall: bool,
    angle: f64,
    pull_off: &str,
    dim: u32,
    spin: Option<Vec<f64>>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = collide_options(
        material,
        radius,
        None,
        radius2,
        impact_parameter,
        wall,
        angle,
        pull_off,
        dim,
        spin,
    )
    .map_err(|e| py_error(py, e))?;
    let r = interruptible(py, |stop| api::critical_velocity(&o, stop))?;
    record(py, &r)
}

/// The record of `coag energies --json`.
#[pyfunction]
#[pyo3(signature = (*, material, reduced_radius, convention="equations", xi_crit=coag::critical_energy::DEFAULT_XI_CRIT))]
fn energies<'py>(
    py: Python<'py>,
    material: String,
    reduced_radius: f64,
    convention: &str,
    xi_crit: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let run = || {
        api::energies(&api::EnergiesOptions {
            material,
            reduced_radius,
            convention: self::convention(convention)?,
            xi_crit,
        })
    };
    let r = run().map_err(|e| py_error(py, e))?;
    record(py, &r)
}

/// The record of `coag recipe --json`.
#[pyfunction]
#[pyo3(signature = (*, material, monomer_radius, contacts, big_mass=None, big_grains=None, small_mass=None, small_grains=None, first_grain_mass=None, speed=None, convention="equations", xi_crit=coag::critical_energy::DEFAULT_XI_CRIT))]
#[allow(clippy::too_many_arguments)]
fn recipe<'py>(
    py: Python<'py>,
    material: String,
    monomer_radius: f64,
    contacts: f64,
    big_mass: Option<f64>,
    big_grains: Option<f64>,
    small_mass: Option<f64>,
    small_grains: Option<f64>,
    first_grain_mass: Option<f64>,
    speed: Option<f64>,
    convention: &str,
    xi_crit: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let run = || {
        api::recipe(&api::RecipeOptions {
            material,
            monomer_radius,
            big_mass,
            big_grains,
            small_mass,
            small_grains,
            first_grain_mass,
            contacts,
            speed,
            convention: self::convention(convention)?,
            xi_crit,
        })
    };
    let r = run().map_err(|e| py_error(py, e))?;
    record(py, &r)
}

/// The summary of `coag run --json`. `output`: None for the scene's
/// `run.output`, False for none, a folder.
#[pyfunction]
#[pyo3(signature = (scene=None, *, sweep_index=0, output=None, trajectory=None))]
fn run<'py>(
    py: Python<'py>,
    scene: Option<PathBuf>,
    sweep_index: usize,
    output: Option<Bound<'py, PyAny>>,
    trajectory: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let output = match output {
        None => OutputDir::Scene,
        Some(o) if o.is_instance_of::<pyo3::types::PyBool>() => {
            if o.extract::<bool>()? {
                OutputDir::Scene
            } else {
                OutputDir::Off
            }
        }
        Some(o) => OutputDir::Dir(o.extract::<PathBuf>()?),
    };
    let o = api::RunOptions {
        scene,
        output,
        sweep_index,
        trajectory,
    };
    let out = interruptible(py, |stop| api::run(&o, &mut |_| {}, stop))?;
    record(py, &out.summary())
}

/// The records of `coag sweep` (a list of dicts, index order) and the
/// sweep folder.
#[pyfunction]
#[pyo3(signature = (scene, *, velocities=None, jobs=None, output=None, shard=(0, 1), merge=false))]
fn sweep<'py>(
    py: Python<'py>,
    scene: PathBuf,
    velocities: Option<Vec<f64>>,
    jobs: Option<usize>,
    output: Option<PathBuf>,
    shard: (usize, usize),
    merge: bool,
) -> PyResult<(Bound<'py, PyAny>, String)> {
    let o = api::SweepRunOptions {
        scene,
        velocities,
        shard,
        jobs,
        output,
        grid: Default::default(),
    };
    let (records, dir) = interruptible(py, |stop| {
        let prepared = api::PreparedSweep::new(&o)?;
        stop.check().map_err(|_| Error::interrupted())?;
        let records = if merge {
            prepared.merge()?
        } else {
            prepared.run(&|_, _| {}, stop)?
        };
        Ok((records, prepared.dir))
    })?;
    Ok((record(py, &records)?, dir.display().to_string()))
}

/// The scene file `path` as written (a dict), its fields checked.
#[pyfunction]
fn read_scene<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let scene = api::read_scene(&path).map_err(|e| py_error(py, e))?;
    let mut v = serde_json::to_value(&scene).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    if let Some(m) = v.as_object_mut() {
        m.insert("dimension".into(), u32::from(scene.dimension).into());
    }
    to_py(py, &v)
}

/// Every frame of a trajectory file: a list of dicts of `time` (or None),
/// `material` (list of str), and flat lists `position` and `velocity` (3
/// per grain), `radius`, `tag`, `body`.
#[pyfunction]
fn read_trajectory<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyList>> {
    let frames = py
        .detach(|| api::read_trajectory(&path))
        .map_err(|e| py_error(py, e))?;
    let out = PyList::empty(py);
    for f in &frames {
        let d = PyDict::new(py);
        d.set_item("time", f.time)?;
        let atoms = &f.atoms;
        d.set_item(
            "material",
            atoms
                .iter()
                .map(|a| a.material.as_str())
                .collect::<Vec<_>>(),
        )?;
        d.set_item(
            "position",
            atoms.iter().flat_map(|a| a.position).collect::<Vec<f64>>(),
        )?;
        d.set_item(
            "radius",
            atoms.iter().map(|a| a.radius).collect::<Vec<f64>>(),
        )?;
        d.set_item(
            "velocity",
            atoms.iter().flat_map(|a| a.velocity).collect::<Vec<f64>>(),
        )?;
        d.set_item("tag", atoms.iter().map(|a| a.tag).collect::<Vec<u32>>())?;
        d.set_item("body", atoms.iter().map(|a| a.body).collect::<Vec<usize>>())?;
        out.append(d)?;
    }
    Ok(out)
}

#[pymodule]
fn _coag(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CoagError", m.py().get_type::<CoagError>())?;
    m.add("DEFAULT_XI_CRIT", coag::critical_energy::DEFAULT_XI_CRIT)?;
    m.add("CRITICAL_TOLERANCE", api::CRITICAL_TOLERANCE)?;
    m.add("TRAJECTORY_PROPERTIES", coag::trajectory::PROPERTIES)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(collide, m)?)?;
    m.add_function(wrap_pyfunction!(critical_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(energies, m)?)?;
    m.add_function(wrap_pyfunction!(recipe, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(read_scene, m)?)?;
    m.add_function(wrap_pyfunction!(read_trajectory, m)?)?;
    Ok(())
}
