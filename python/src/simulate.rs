//! `Robot.simulate(...)`: a run as `flexrobot simulate` makes it (the same drives, integrator choice,
//! options and rows), returned as a `Trajectory` whose columns are the CSV's.

use crate::convert::{optional_vector, to_array1, to_array2};
use crate::errors;
use crate::robot::Robot;
use flexrobot::chain::{
    Controller, CsvTable, Drive, EndPoint, OutputTimes, Profile, Signal, Simulation,
    SimulationError, SimulationOptions, SimulationWarning,
};
use flexrobot::run::{Integrator, MethodError, MethodRequest, check_prescribed_start};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::ffi::CString;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// A run's rows in the columns of `flexrobot simulate --out`'s CSV: `tr["t"]`, `tr["tip_w:beam"]`, …
#[pyclass(module = "flexrobot", frozen)]
pub(crate) struct Trajectory {
    table: CsvTable,
    accepted_steps: usize,
    rejected_steps: usize,
    evaluations: usize,
    warnings: Vec<Py<RunWarning>>,
}

#[pymethods]
impl Trajectory {
    /// The column names, in the CSV's order.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.table.columns.clone()
    }

    /// The integrator's statistics: accepted and rejected steps, right-hand-side evaluations.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("accepted_steps", self.accepted_steps)?;
        d.set_item("rejected_steps", self.rejected_steps)?;
        d.set_item("evaluations", self.evaluations)?;
        Ok(d)
    }

    /// What the run should tell its reader (`RunWarning`s; each was also issued as a
    /// `DeflectionRangeWarning`).
    #[getter]
    fn warnings(&self, py: Python<'_>) -> Vec<Py<RunWarning>> {
        self.warnings.iter().map(|w| w.clone_ref(py)).collect()
    }

    /// The column `name` as a 1-D array (one value per output time).
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let c = self
            .table
            .columns
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| {
                PyKeyError::new_err(format!(
                    "no column `{name}`; the columns are {}",
                    self.table.columns.join(", ")
                ))
            })?;
        let column = self.table.column(c).unwrap_or_default();
        Ok(to_array1(py, &column))
    }

    fn __contains__(&self, name: &str) -> bool {
        self.table.columns.iter().any(|n| n == name)
    }

    /// The number of rows (output times).
    fn __len__(&self) -> usize {
        self.table.rows()
    }

    /// The column names (as a dict's keys).
    fn keys(&self) -> Vec<String> {
        self.columns()
    }

    /// The whole table as a 2-D array, rows × columns, in the CSV's column order.
    fn to_numpy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.table.columns.len();
        let rows = self.table.rows();
        let m = nalgebra::DMatrix::from_row_slice(rows, n, &self.table.values);
        Ok(to_array2(py, &m))
    }

    /// The table as a `pandas.DataFrame` with the CSV's columns (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas")?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("columns", self.columns())?;
        pandas.call_method("DataFrame", (self.to_numpy(py)?,), Some(&kwargs))
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory({} rows, {} columns)",
            self.table.rows(),
            self.table.columns.len()
        )
    }
}

/// A run's warning (the library's `SimulationWarning`): a flexible link whose tip deflection |[w(L),
/// v(L)]| / L peaked at `peak` (a fraction of its length) at `time` s, beyond `limit` (docs/model.md
/// §6.9). `str()` is the command line's message.
#[pyclass(module = "flexrobot", frozen, get_all)]
pub(crate) struct RunWarning {
    /// What it is about: `"deflection_beyond_range"`.
    kind: &'static str,
    /// The flexible link.
    link: String,
    /// The peak tip deflection as a fraction of the link's length.
    peak: f64,
    /// Time of the peak (s).
    time: f64,
    /// The measured range it exceeded, a fraction of the length.
    limit: f64,
    /// The message.
    message: String,
}

#[pymethods]
impl RunWarning {
    fn __str__(&self) -> String {
        self.message.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "RunWarning(kind={:?}, link={:?}, peak={:?}, time={:?}, limit={:?})",
            self.kind, self.link, self.peak, self.time, self.limit
        )
    }
}

impl RunWarning {
    /// The Python form of `w`; `None` for a kind this package does not know yet.
    fn of(w: &SimulationWarning) -> Option<Self> {
        match w {
            SimulationWarning::DeflectionBeyondRange {
                link,
                peak,
                time,
                limit,
                ..
            } => Some(Self {
                kind: "deflection_beyond_range",
                link: link.clone(),
                peak: *peak,
                time: *time,
                limit: *limit,
                message: w.to_string(),
            }),
            _ => None,
        }
    }
}

/// The run's warnings as `RunWarning`s, each issued with `warnings.warn(message,
/// DeflectionRangeWarning)` (an error when the warning filter turns it into one).
fn issue_warnings(py: Python<'_>, warnings: &[SimulationWarning]) -> PyResult<Vec<Py<RunWarning>>> {
    let category = py.get_type::<errors::DeflectionRangeWarning>();
    let mut out = Vec::with_capacity(warnings.len());
    for w in warnings.iter().filter_map(RunWarning::of) {
        let message = CString::new(w.message.clone()).map_err(|e| errors::bad(e.to_string()))?;
        PyErr::warn(py, category.as_any(), &message, 1)?;
        out.push(Py::new(py, w)?);
    }
    Ok(out)
}

/// The drives of `prescribe`, `torque` and `voltage`: joint name → profile text (`cycloidal:1.57,1`) or
/// a number (a constant).
fn drives(
    kind: &str,
    given: Option<&Bound<'_, PyDict>>,
    out: &mut Vec<(String, Drive, String)>,
) -> PyResult<()> {
    let Some(given) = given else {
        return Ok(());
    };
    for (joint, profile) in given.iter() {
        let joint: String = joint.extract()?;
        let text = match profile.extract::<f64>() {
            Ok(x) => format!("const:{x:?}"),
            Err(_) => profile.extract::<String>().map_err(|_| {
                errors::bad(format!(
                    "{kind}[{joint:?}]: expected a profile text (e.g. \"cycloidal:1.57,1\") or a number"
                ))
            })?,
        };
        if let Some((_, _, prev)) = out.iter().find(|(j, _, _)| *j == joint) {
            return Err(errors::bad(format!(
                "{kind}[{joint:?}]: joint `{joint}` already has a drive ({prev})"
            )));
        }
        let p = Profile::parse(&text)
            .map_err(|e| errors::bad(format!("{kind}[{joint:?}] = {text:?}: {e}")))?;
        let drive = match kind {
            "prescribe" => Drive::Prescribed(p),
            "torque" => Drive::Torque(Signal::from(p)),
            _ => Drive::Voltage(Signal::from(p)),
        };
        out.push((joint, drive, kind.to_string()));
    }
    Ok(())
}

/// A Python controller: `law(t, q, qd)` returning one value per controlled joint. Its exception (or a
/// pending interrupt) is kept and stops the run, which then raises it.
struct PythonLaw {
    law: Py<PyAny>,
    outputs: usize,
    failure: Mutex<Option<PyErr>>,
    failed: AtomicBool,
    polls: AtomicUsize,
}

impl PythonLaw {
    fn call(&self, t: f64, q: &[f64], qd: &[f64]) -> Vec<f64> {
        if self.failed.load(Ordering::Relaxed) {
            return vec![0.0; self.outputs];
        }
        Python::attach(|py| {
            let args = (t, to_array1(py, q), to_array1(py, qd));
            let result = self
                .law
                .bind(py)
                .call1(args)
                .and_then(|r| output_values(&r));
            match result {
                Ok(v) => v,
                Err(e) => {
                    self.fail(e);
                    vec![0.0; self.outputs]
                }
            }
        })
    }

    fn fail(&self, e: PyErr) {
        if let Ok(mut f) = self.failure.lock() {
            f.get_or_insert(e);
        }
        self.failed.store(true, Ordering::Relaxed);
    }

    /// The stop check: a kept failure, or (every 256th step) a pending `KeyboardInterrupt`.
    fn stop(&self) -> bool {
        if self.failed.load(Ordering::Relaxed) {
            return true;
        }
        if self
            .polls
            .fetch_add(1, Ordering::Relaxed)
            .is_multiple_of(256)
            && let Err(e) = Python::attach(|py| py.check_signals())
        {
            self.fail(e);
            return true;
        }
        false
    }
}

/// The controller's return value as floats: a number or a sequence (array) of numbers.
fn output_values(r: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(x) = r.extract::<f64>() {
        return Ok(vec![x]);
    }
    let np = r.py().import("numpy")?;
    let a = np.call_method1("asarray", (r, "float64"))?;
    let a = a.call_method1("reshape", (-1,))?;
    let a = a.cast_into::<PyArray1<f64>>()?;
    Ok(a.readonly().as_array().to_vec())
}

#[pymethods]
impl Robot {
    /// Simulates the robot from rest (or `q0`, `qd0`) to `t_end` s, as `flexrobot simulate` does.
    ///
    /// `prescribe`, `torque`, `voltage`: {joint: profile}, the profile a text of `flexrobot simulate
    /// --help` (`"cycloidal:1.5708,1"`, `"step:2"`, `"csv:FILE"`) or a number (a constant). `method`:
    /// None (DOP853, or RK4 with `fixed_step`), "dop853", "rodas", "exponential", "rosw", "galpha" or
    /// "auto" (the command line's rule). `controller(t, q, qd)` returns one value per joint of
    /// `controlled`, called every `sample_time` s and held (zero-order hold), added to those joints'
    /// torque or voltage. Returns a `Trajectory` indexed by the CSV's column names.
    ///
    /// Raises `ValueError` for bad input, `SimulationError` (with `.time`, `.coordinate`) for a run that
    /// did not finish, and the controller's own exception when it raised one.
    #[pyo3(signature = (
        t_end, *, prescribe = None, torque = None, voltage = None, gravity = true, method = None,
        rtol = 1e-8, atol = 1e-10, fixed_step = None, rho_inf = flexrobot::chain::DEFAULT_RHO_INFINITY,
        dt_out = None, q0 = None, qd0 = None, from_equilibrium = false, end_point = None,
        deflection_limit = Some(1.0), controller = None, controlled = None, sample_time = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn simulate(
        &self,
        py: Python<'_>,
        t_end: f64,
        prescribe: Option<&Bound<'_, PyDict>>,
        torque: Option<&Bound<'_, PyDict>>,
        voltage: Option<&Bound<'_, PyDict>>,
        gravity: bool,
        method: Option<&str>,
        rtol: f64,
        atol: f64,
        fixed_step: Option<f64>,
        rho_inf: f64,
        dt_out: Option<f64>,
        q0: Option<&Bound<'_, PyAny>>,
        qd0: Option<&Bound<'_, PyAny>>,
        from_equilibrium: bool,
        end_point: Option<&str>,
        deflection_limit: Option<f64>,
        controller: Option<Py<PyAny>>,
        controlled: Option<Vec<String>>,
        sample_time: Option<f64>,
    ) -> PyResult<Trajectory> {
        let model = self.model(gravity)?;
        let names = model.coordinate_names();
        let mut driven = Vec::new();
        drives("prescribe", prescribe, &mut driven)?;
        drives("torque", torque, &mut driven)?;
        drives("voltage", voltage, &mut driven)?;
        let integrator = method
            .map(|m| {
                Integrator::from_name(m).ok_or_else(|| {
                    errors::bad(format!(
                        "method {m:?}: expected dop853, rodas, exponential, rosw, galpha or auto"
                    ))
                })
            })
            .transpose()?;
        let voltage_joints: Vec<&str> = driven
            .iter()
            .filter(|(_, _, kind)| kind == "voltage")
            .map(|(j, _, _)| j.as_str())
            .collect();
        let choice = MethodRequest {
            method: integrator,
            fixed_step,
            rtol,
            atol,
            rho_inf,
            t_end,
            voltage_joints: &voltage_joints,
        }
        .choose(&model)
        .map_err(|e| match e {
            MethodError::FixedStepAdaptive(m) => errors::bad(format!(
                "fixed_step: method {:?} is adaptive (a fixed step applies to RK4, without a method, and to \
                 \"galpha\" or \"auto\")",
                m.name()
            )),
            MethodError::GalphaWithoutStep => errors::bad(
                "method \"galpha\": generalized-α runs at a fixed step; give it with fixed_step",
            ),
            other => errors::bad(other.to_string()),
        })?;
        let mut options = SimulationOptions::new(t_end)
            .method(choice.method)
            .output(OutputTimes::Even(dt_out.unwrap_or(t_end / 500.0)));
        options.deflection_limit = deflection_limit;
        options.q0 = optional_vector("q0", q0, names)?;
        options.qd0 = optional_vector("qd0", qd0, names)?;
        for (joint, drive, _) in &driven {
            if let Drive::Prescribed(profile) = drive {
                check_prescribed_start(
                    &model,
                    joint,
                    profile,
                    options.q0.as_deref(),
                    options.qd0.as_deref(),
                )
                .map_err(|e| {
                    errors::bad(format!(
                        "{}: {e} (give its entry as {} or leave {} out)",
                        e.option, e.start, e.option
                    ))
                })?;
            }
        }
        options.from_static_equilibrium = from_equilibrium;
        let end_point = end_point
            .map(|s| EndPoint::parse(s).map_err(|e| errors::bad(format!("end_point: {e}"))))
            .transpose()?;
        let law = match controller {
            None => None,
            Some(law) => {
                if !law.bind(py).is_callable() {
                    return Err(errors::bad(
                        "controller: expected a callable (t, q, qd) -> outputs",
                    ));
                }
                let joints = controlled.clone().unwrap_or_default();
                let sample_time = sample_time.ok_or_else(|| {
                    errors::bad("controller: give its sample time with sample_time (s)")
                })?;
                Some((
                    PythonLaw {
                        law,
                        outputs: joints.len(),
                        failure: Mutex::new(None),
                        failed: AtomicBool::new(false),
                        polls: AtomicUsize::new(1),
                    },
                    joints,
                    sample_time,
                ))
            }
        };
        if law.is_none() && (controlled.is_some() || sample_time.is_some()) {
            return Err(errors::bad(
                "controlled and sample_time apply to a controller; give controller too",
            ));
        }
        let interrupt = PythonLaw {
            law: py.None(),
            outputs: 0,
            failure: Mutex::new(None),
            failed: AtomicBool::new(false),
            polls: AtomicUsize::new(1),
        };
        // A drive's error names its argument, as the command line's names its option.
        type Failed = (Box<SimulationError>, Option<String>);
        let run = py.detach(|| -> Result<_, Failed> {
            let mut sim = Simulation::new(&model);
            for (joint, drive, kind) in driven {
                sim.drive(&joint, drive)
                    .map_err(|e| (Box::new(e), Some(format!("{kind}[{joint:?}]"))))?;
            }
            let plain = |e: SimulationError| (Box::new(e), None);
            if let Some(p) = &end_point {
                sim.end_point(p)
                    .map_err(|e| (Box::new(e), Some("end_point".to_string())))?;
            }
            if let Some((law, joints, sample_time)) = &law {
                let joints: Vec<&str> = joints.iter().map(String::as_str).collect();
                sim.controller(Controller::new(*sample_time, &joints, |t, q, qd| {
                    law.call(t, q, qd)
                }))
                .map_err(plain)?;
                sim.stop_when(|| law.stop());
            } else {
                sim.stop_when(|| interrupt.stop());
            }
            let mut table = CsvTable::new();
            let stats = sim.run_into(&options, &mut table).map_err(plain)?;
            Ok((table, stats))
        });
        // The controller's own exception (or an interrupt) first: it is why the run stopped.
        for kept in [law.as_ref().map(|(l, _, _)| l), Some(&interrupt)]
            .into_iter()
            .flatten()
        {
            if let Some(e) = kept.failure.lock().ok().and_then(|mut f| f.take()) {
                return Err(e);
            }
        }
        let (table, report) = run.map_err(|(e, place)| match place {
            Some(place) => errors::bad(format!("{place}: {e}")),
            None => errors::simulation_error(py, &e),
        })?;
        let warnings = issue_warnings(py, &report.warnings)?;
        Ok(Trajectory {
            table,
            accepted_steps: report.stats.accepted_steps,
            rejected_steps: report.stats.rejected_steps,
            evaluations: report.stats.evaluations,
            warnings,
        })
    }
}

/// Adds `Trajectory`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Trajectory>()?;
    m.add_class::<RunWarning>()?;
    Ok(())
}
