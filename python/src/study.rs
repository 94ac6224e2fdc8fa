//! The design study's Rust side: `flexrobot.sweep` and `flexrobot.compare` (python/flexrobot/study.py)
//! build their studies here from the command line's option texts, with the library functions `flexrobot
//! sweep` and `flexrobot compare` call, so that the same arguments give the same numbers and messages.
//!
//! A sweep is split into batches of sample indices that Python hands to its executors (threads of this
//! process or Dask workers); [`StudyDesign::evaluate`] evaluates one batch with the GIL released and
//! returns the journal lines of its samples ([`flexrobot::study::Design::journal_line`]), which the driver
//! appends to the study's file as they arrive. The file is the CLI's `--resume` journal, so either can
//! finish a study the other began.

use crate::errors::SimulationError;
use flexrobot::chain::LoadOptions;
use flexrobot::study::{
    Candidate, CompareOptions, Design, EndPoint, ManeuverText, Metric, Parameter, Sample, Sampling,
    StudyError, compare,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};

/// Samples evaluated by this process since it started (each call of `Design::evaluate`): lets a test
/// see that a resumed study does not recompute what its file holds.
static EVALUATIONS: AtomicU64 = AtomicU64::new(0);

/// A study error as the command line reports it: failed runs and modal analyses are `SimulationError`
/// (exit 1), set-up errors `ValueError` (exit 2).
fn study_error(e: StudyError) -> PyErr {
    match e {
        StudyError::Simulation { .. } | StudyError::Modes { .. } => {
            SimulationError::new_err(e.to_string())
        }
        StudyError::EndPoint(_) => PyValueError::new_err(format!("--end-point: {e}")),
        e => PyValueError::new_err(e.to_string()),
    }
}

/// The maneuver options, as `flexrobot sweep` and `flexrobot compare` take them.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct ManeuverSpec {
    prescribe: Vec<String>,
    torque: Vec<String>,
    voltage: Vec<String>,
    t_end: f64,
    residual_from: Option<f64>,
    gravity: bool,
    rtol: f64,
    from_equilibrium: bool,
    end_point: Option<String>,
}

impl ManeuverSpec {
    fn text(&self) -> ManeuverText {
        ManeuverText {
            prescribe: self.prescribe.clone(),
            torque: self.torque.clone(),
            voltage: self.voltage.clone(),
            t_end: self.t_end,
            residual_from: self.residual_from,
            gravity: if self.gravity {
                [0.0, 0.0, -9.81]
            } else {
                [0.0; 3]
            },
            rtol: self.rtol,
            from_equilibrium: self.from_equilibrium,
        }
    }

    fn end_point(&self) -> PyResult<EndPoint> {
        match self.end_point.as_deref() {
            None => Ok(EndPoint::Last),
            Some(s) => {
                EndPoint::parse(s).map_err(|e| PyValueError::new_err(format!("--end-point: {e}")))
            }
        }
    }
}

fn loading(strict: bool, joint_dynamics: bool) -> LoadOptions {
    LoadOptions::default()
        .strict(strict)
        .joint_dynamics(joint_dynamics)
}

/// One design study (`flexrobot sweep`): the robot file's text, the parameters, the sampling, the
/// maneuver and the metrics, checked once. Built in the driver to check the study, and again in each
/// worker from the same small picklable arguments.
#[pyclass(module = "flexrobot._core", frozen)]
struct StudyDesign {
    design: Design,
    sampling: Sampling,
    points: Vec<Vec<f64>>,
}

#[pymethods]
impl StudyDesign {
    /// `sampling` is `"grid"` (`count` values per axis), `"lhs"` or `"mc"` (`count` samples, `seed`).
    #[new]
    #[pyo3(signature = (source, name, params, metrics, sampling, count, seed, maneuver, strict, joint_dynamics))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        source: String,
        name: String,
        params: Vec<String>,
        metrics: Vec<String>,
        sampling: &str,
        count: usize,
        seed: u64,
        maneuver: ManeuverSpec,
        strict: bool,
        joint_dynamics: bool,
    ) -> PyResult<Self> {
        let params = params
            .iter()
            .map(|s| Parameter::parse(s).map_err(|e| format!("--param {e}")))
            .collect::<Result<Vec<_>, _>>()
            .map_err(PyValueError::new_err)?;
        let metrics = metrics
            .iter()
            .map(|s| Metric::parse(s).map_err(|e| format!("--metric {e}")))
            .collect::<Result<Vec<_>, _>>()
            .map_err(PyValueError::new_err)?;
        let sampling = match sampling {
            "grid" => Sampling::Grid { per_axis: count },
            "lhs" => Sampling::LatinHypercube {
                samples: count,
                seed,
            },
            "mc" => Sampling::MonteCarlo {
                samples: count,
                seed,
            },
            other => {
                return Err(PyValueError::new_err(format!(
                    "sampling `{other}`: expected grid, lhs or mc"
                )));
            }
        };
        let m = maneuver
            .text()
            .maneuver()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let end_point = maneuver.end_point()?;
        let built = py.detach(|| {
            let design = Design::new_with_loading(
                &source,
                &name,
                &params,
                m,
                &metrics,
                end_point,
                loading(strict, joint_dynamics),
            )?;
            let points = design.sample_values(&sampling)?;
            Ok::<_, StudyError>((design, points))
        });
        let (design, points) = built.map_err(study_error)?;
        Ok(Self {
            design,
            sampling,
            points,
        })
    }

    /// The number of samples of the sampling.
    #[getter]
    fn sample_count(&self) -> usize {
        self.points.len()
    }

    /// The parameter values of every sample, in sampling order (SI units).
    fn sample_values(&self) -> Vec<Vec<f64>> {
        self.points.clone()
    }

    /// The parameter labels, as the CLI's CSV header names them before their units.
    #[getter]
    fn parameters(&self) -> Vec<String> {
        self.design.parameter_labels()
    }

    /// The metric names.
    #[getter]
    fn metrics(&self) -> Vec<String> {
        self.design
            .metrics()
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// The journal's header lines (the CLI's `--resume` file).
    fn journal_header(&self) -> PyResult<String> {
        self.design
            .journal_header(&self.sampling)
            .map_err(study_error)
    }

    /// The journal `text` checked against this study and rewritten whole (an incomplete last line
    /// dropped), with the indices of the samples it holds.
    fn read_journal(&self, text: &str) -> PyResult<(Vec<usize>, String)> {
        let finished = self.finished(text)?;
        let mut whole = self.journal_header()?;
        for (index, sample) in &finished {
            whole.push_str(&self.design.journal_line(*index, sample));
        }
        Ok((finished.iter().map(|(i, _)| *i).collect(), whole))
    }

    /// Evaluates the samples at `indices` on `threads` threads with the GIL released, and returns
    /// their journal lines in the order they finished. A failed sample keeps its error, as in the CLI.
    fn evaluate(
        &self,
        py: Python<'_>,
        indices: Vec<usize>,
        threads: usize,
    ) -> PyResult<Vec<String>> {
        if let Some(&bad) = indices.iter().find(|&&i| i >= self.points.len()) {
            return Err(PyValueError::new_err(format!(
                "sample {bad}: the sampling has {} samples",
                self.points.len()
            )));
        }
        let lines = py.detach(|| {
            let next = AtomicUsize::new(0);
            let work = || {
                let mut lines = Vec::new();
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&index) = indices.get(k) else {
                        return lines;
                    };
                    let values = self.points[index].clone();
                    EVALUATIONS.fetch_add(1, Ordering::Relaxed);
                    let outcome = self.design.evaluate(&values).map_err(|e| e.to_string());
                    lines.push(self.design.journal_line(index, &Sample { values, outcome }));
                }
            };
            std::thread::scope(|s| {
                let handles: Vec<_> = (1..threads.clamp(1, indices.len().max(1)))
                    .map(|_| s.spawn(work))
                    .collect();
                let mut lines = work();
                for h in handles {
                    // A worker that panicked has no lines; the driver then finds its samples missing.
                    lines.extend(h.join().unwrap_or_default());
                }
                lines
            })
        });
        Ok(lines)
    }

    /// The finished samples of the journal `text`, in sampling order: `(index, values, metrics, error)`,
    /// metrics `None` for a failed sample.
    #[allow(clippy::type_complexity)]
    fn samples(
        &self,
        text: &str,
    ) -> PyResult<Vec<(usize, Vec<f64>, Option<Vec<f64>>, Option<String>)>> {
        let mut finished = self.finished(text)?;
        finished.sort_by_key(|(i, _)| *i);
        Ok(finished
            .into_iter()
            .map(|(i, s)| match s.outcome {
                Ok(m) => (i, s.values, Some(m), None),
                Err(e) => (i, s.values, None, Some(e)),
            })
            .collect())
    }

    /// The complete study of the journal `text` as the CLI writes it: its `--out` CSV and its `--json`
    /// text (samples and worst cases). Raises `SimulationError` when every sample failed, as the CLI
    /// fails, and `ValueError` when a sample is missing.
    fn report(&self, text: &str) -> PyResult<(String, String)> {
        let finished = self.finished(text)?;
        if finished.len() != self.points.len() {
            return Err(PyValueError::new_err(format!(
                "the journal holds {} of the {} samples",
                finished.len(),
                self.points.len()
            )));
        }
        let result = self
            .design
            .sweep_resuming(&self.sampling, &finished, &|_, _| {}, &|_, _| {})
            .map_err(study_error)?;
        if result.failures() == result.samples.len() {
            let first = result
                .samples
                .first()
                .and_then(|s| s.outcome.as_ref().err());
            return Err(SimulationError::new_err(format!(
                "every sample failed; the first: {}",
                first.map_or("(none)", String::as_str)
            )));
        }
        let json = serde_json::to_string_pretty(&result.to_json())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok((result.to_csv(), json))
    }
}

impl StudyDesign {
    fn finished(&self, text: &str) -> PyResult<Vec<(usize, Sample)>> {
        let finished = self
            .design
            .read_journal(&self.sampling, text)
            .map_err(study_error)?;
        self.design
            .check_finished(&self.points, &finished)
            .map_err(study_error)?;
        Ok(finished)
    }
}

/// The samples this process has evaluated since it started.
#[pyfunction]
fn study_evaluations() -> u64 {
    EVALUATIONS.load(Ordering::Relaxed)
}

/// `flexrobot compare`: one maneuver on the designs `(name, robot text)`; returns the CLI's table and
/// its `--json` text.
#[pyfunction]
#[pyo3(signature = (designs, maneuver, free, frequencies, strict, joint_dynamics))]
fn compare_designs(
    py: Python<'_>,
    designs: Vec<(String, String)>,
    maneuver: ManeuverSpec,
    free: Vec<String>,
    frequencies: usize,
    strict: bool,
    joint_dynamics: bool,
) -> PyResult<(String, String)> {
    if frequencies == 0 {
        return Err(PyValueError::new_err("--frequencies 0: list at least one"));
    }
    let candidates: Vec<Candidate> = designs
        .into_iter()
        .map(|(name, source)| Candidate { name, source })
        .collect();
    let options = CompareOptions {
        end_point: maneuver.end_point()?,
        frequencies,
        free,
        loading: loading(strict, joint_dynamics),
    };
    let m = maneuver
        .text()
        .maneuver()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let result = py
        .detach(|| compare(&candidates, &m, &options))
        .map_err(study_error)?;
    let json = serde_json::to_string_pretty(&result.to_json())
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((result.to_text(), json))
}

/// Adds the study's class and functions.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<StudyDesign>()?;
    m.add_function(wrap_pyfunction!(study_evaluations, m)?)?;
    m.add_function(wrap_pyfunction!(compare_designs, m)?)?;
    Ok(())
}
