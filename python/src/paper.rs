//! `flexrobot.paper(out_dir)`: the paper's Experiments 1 and 2 as `flexrobot paper --out DIR` runs and
//! writes them ([`flexrobot::paper::Study`]).

use crate::convert::{to_array1, to_array2, vector};
use crate::errors;
use crate::robot::Robot;
use flexrobot::chain::{ChainModel, RobotDescription};
use flexrobot::control::DiscreteController;
use flexrobot::paper::{
    PaperError, Sensors, Study, StudyParameters, design_controller, design_model, run_experiment,
};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The paper study's error as the command line sorts it.
fn paper_error(e: PaperError) -> PyErr {
    match e {
        PaperError::Option { .. } => errors::bad(e.to_string()),
        other => errors::failed(format!("paper study failed: {other}")),
    }
}

/// The LQG servo of `flexrobot paper` designed on a rig (the ζ_L = 0 rig in the paper), with the rig's
/// sensors: `measure(q)` gives y = [θ_b, ε_1, ε_2] and `step(r, y)` the voltage, as the study's closed
/// loop calls them every `sample_time` s.
#[pyclass(module = "flexrobot")]
pub(crate) struct PaperServo {
    description: RobotDescription,
    sensors: Sensors,
    controller: DiscreteController,
    parameters: StudyParameters,
    joint: String,
}

#[pymethods]
impl PaperServo {
    /// Designs the servo on `robot` with the study's default parameters (docs/model.md §5.3).
    #[new]
    fn new(robot: &Robot) -> PyResult<Self> {
        let description = robot.description.clone();
        let model = ChainModel::new(&description, [0.0; 3])
            .map_err(|e| errors::bad(format!("{}: {e}", robot.path.display())))?;
        let parameters = StudyParameters::default();
        let design = design_model(&description, &model).map_err(paper_error)?;
        let sensors =
            Sensors::new(&description, &model, design.coordinates).map_err(paper_error)?;
        let controller = design_controller(&design, &sensors, &parameters).map_err(paper_error)?;
        let joint = model
            .bodies()
            .iter()
            .find(|b| b.coordinate == Some(design.coordinates[0]))
            .map(|b| b.joint.clone())
            .unwrap_or_default();
        Ok(Self {
            description,
            sensors,
            controller,
            parameters,
            joint,
        })
    }

    /// The sample time (s).
    #[getter]
    fn sample_time(&self) -> f64 {
        self.parameters.sample_time
    }

    /// The reference step of the experiments (rad of the end-point angle).
    #[getter]
    fn reference(&self) -> f64 {
        self.parameters.step
    }

    /// The output interval of the experiments' rows (s).
    #[getter]
    fn output_interval(&self) -> f64 {
        self.parameters.output_interval
    }

    /// The joint whose motor voltage the servo sets.
    #[getter]
    fn joint(&self) -> String {
        self.joint.clone()
    }

    /// The regulator's gain K (u = −Kx on the plant augmented with the integral state).
    #[getter]
    fn regulator_gain<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        to_array2(py, &self.controller.regulator().k)
    }

    /// The measurements y = [θ_b, ε_1, ε_2] at the coordinates `q` (length nq).
    fn measure<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let model =
            ChainModel::new(&self.description, [0.0; 3]).map_err(|e| errors::bad(e.to_string()))?;
        let q = vector("q", q, model.coordinate_names())?;
        Ok(to_array1(py, &self.sensors.measure(&q)))
    }

    /// One sample of the servo: the voltage for the reference `r` (length 1) and measurements `y`
    /// (length 3); the servo's state advances.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        r: Vec<f64>,
        y: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let u = self
            .controller
            .step(&r, &y)
            .map_err(|e| errors::bad(format!("step: {e}")))?;
        Ok(to_array1(py, u))
    }

    /// Returns the servo to rest (zero estimate and integral).
    fn reset(&mut self) {
        self.controller.reset();
    }

    /// The study's own closed-loop run of `robot` under this servo (reset first) to `t_end` s, as
    /// `flexrobot paper` simulates an experiment: a dict of arrays `t`, `theta_b`, `theta_e`, `q1`,
    /// `q2`, `p1`, `p2`, `u`, `i`.
    #[pyo3(signature = (robot, *, t_end = 4.0))]
    fn experiment<'py>(
        &self,
        py: Python<'py>,
        robot: &Robot,
        t_end: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let p = StudyParameters {
            t_end,
            ..self.parameters.clone()
        };
        let run = py
            .detach(|| run_experiment("experiment", &robot.description, &self.controller, &p))
            .map_err(paper_error)?;
        let d = PyDict::new(py);
        for (name, v) in [
            ("t", &run.t),
            ("theta_b", &run.theta_b),
            ("theta_e", &run.theta_e),
            ("q1", &run.q[0]),
            ("q2", &run.q[1]),
            ("p1", &run.p[0]),
            ("p2", &run.p[1]),
            ("u", &run.voltage),
            ("i", &run.current),
        ] {
            d.set_item(name, to_array1(py, v))?;
        }
        Ok(d)
    }
}

/// Designs the LQG servo on the ζ_L = 0 rig, simulates Experiments 1 and 2 to `t_end` s and writes their
/// CSV files and figures into `out_dir` (created if absent), all or none, as `flexrobot paper` does.
/// Returns a dict: `report` (the printed report), `files` (the paths written), `regulator_gain` (the
/// LQR gain K of the servo, u = −Kx on the plant augmented with the integral state) and
/// `kalman_gain` (the predictor gain of its Kalman filter).
#[pyfunction]
#[pyo3(signature = (out_dir, *, t_end = 4.0))]
fn paper<'py>(py: Python<'py>, out_dir: PathBuf, t_end: f64) -> PyResult<Bound<'py, PyDict>> {
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(errors::bad(format!(
            "t_end {t_end}: must be positive and finite"
        )));
    }
    let parameters = StudyParameters {
        t_end,
        ..StudyParameters::default()
    };
    let run = py.detach(|| {
        let study = Study::run(parameters)?;
        let files = study.write(&out_dir)?;
        Ok::<_, PaperError>((study, files))
    });
    let (study, files) = run.map_err(paper_error)?;
    let d = PyDict::new(py);
    d.set_item("report", study.report.to_string())?;
    d.set_item(
        "files",
        files
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "regulator_gain",
        to_array2(py, &study.controller.regulator().k),
    )?;
    d.set_item(
        "kalman_gain",
        to_array2(py, &study.controller.filter().predictor_gain),
    )?;
    Ok(d)
}

/// Adds `paper` and `PaperServo`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PaperServo>()?;
    m.add_function(wrap_pyfunction!(paper, m)?)?;
    Ok(())
}
