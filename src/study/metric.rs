//! What a study measures on each sample: end-point accuracy, out-of-plane deflection, settling, and the
//! natural frequencies.

use crate::study::error::StudyError;
use chain::flexlink::{tip_deflection, tip_foreshortening};
use chain::{ChainModel, ChainWorkspace, Suggestion, Trajectory, forward_kinematics};
use nalgebra::Vector3;
use std::fmt;

/// How reports spell a settling time that did not settle ([`Metric::is_not_settled`]).
pub const NOT_SETTLED: &str = "not settled";

/// A scalar figure of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Metric {
    /// max over time of |p(t) − p_rigid(t)| (m): the end point against where it would be on the
    /// undeformed robot at the same joint coordinates.
    PeakEndPointError,
    /// The same maximum over t ≥ the maneuver's `residual_from` (m): what is left after the motion.
    ResidualEndPointError,
    /// max over time and flexible links of |v(L)|, the tip deflection along the link's z axis (m): for
    /// the paper's rig, the out-of-plane vibration that a roll misalignment ζ_L excites.
    PeakOutOfPlane,
    /// The earliest time after which the end-point error stays within `band` metres (s). A run whose
    /// last sample is still outside the band has not settled: its value is `f64::INFINITY` (later than
    /// any time of the run), which [`Metric::is_not_settled`] recognises; it is the worst value a
    /// sweep can find, fails every requirement of `size`, reads "not settled" in text, null with a
    /// `not_settled` flag in JSON and an empty cell in CSV.
    SettlingTime {
        /// The band (m).
        band: f64,
    },
    /// The k-th (1-based) natural frequency (Hz) of the structure linearised about the undeformed rest
    /// state, gravity off, with the maneuver's prescribed joints held and the others free: the undamped
    /// K φ = ω² M φ of `chain::modal_analysis` (as `flexrobot modes --method symmetric`), rigid-body modes
    /// left out.
    NaturalFrequency(usize),
}

impl Metric {
    /// Parses `peak_error`, `residual_error`, `peak_out_of_plane`, `settling_time[:BAND]` or `fK`
    /// (K = 1, 2, …).
    ///
    /// # Errors
    /// [`StudyError::UnknownMetric`] or [`StudyError::Syntax`].
    pub fn parse(spec: &str) -> Result<Self, StudyError> {
        let s = spec.trim();
        let syntax = |reason: &str| StudyError::Syntax {
            spec: spec.to_string(),
            reason: reason.to_string(),
        };
        let (name, arg) = match s.split_once(':') {
            Some((n, a)) => (n, Some(a)),
            None => (s, None),
        };
        if let Some(Ok(k)) = name.strip_prefix('f').map(str::parse::<usize>) {
            if k == 0 {
                return Err(syntax("natural frequencies are numbered from f1"));
            }
            return Ok(Metric::NaturalFrequency(k));
        }
        let m = match name {
            "peak_error" | "peak_end_point_error" => Metric::PeakEndPointError,
            "residual_error" | "residual_end_point_error" => Metric::ResidualEndPointError,
            "peak_out_of_plane" => Metric::PeakOutOfPlane,
            "settling_time" => {
                let band = match arg {
                    Some(a) => a
                        .parse::<f64>()
                        .map_err(|_| syntax("the band after `settling_time:` is a number (m)"))?,
                    None => 1e-3,
                };
                if !(band.is_finite() && band > 0.0) {
                    return Err(syntax("the settling band must be positive (m)"));
                }
                return Ok(Metric::SettlingTime { band });
            }
            _ => {
                return Err(StudyError::UnknownMetric {
                    name: name.to_string(),
                    suggestion: Suggestion::nearest(
                        name,
                        [
                            "peak_error",
                            "residual_error",
                            "peak_out_of_plane",
                            "settling_time",
                            "f1",
                            "f2",
                        ],
                    ),
                });
            }
        };
        if arg.is_some() {
            return Err(syntax("this metric takes no argument"));
        }
        Ok(m)
    }

    /// The SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::SettlingTime { .. } => "s",
            Metric::NaturalFrequency(_) => "Hz",
            _ => "m",
        }
    }

    /// `true` if a larger value is worse (errors, deflections, times); a natural frequency is worse when
    /// lower.
    pub fn larger_is_worse(self) -> bool {
        !matches!(self, Metric::NaturalFrequency(_))
    }

    /// `true` if `value` of this metric means "not settled" (a settling time of `f64::INFINITY`).
    pub fn is_not_settled(self, value: f64) -> bool {
        matches!(self, Metric::SettlingTime { .. }) && value == f64::INFINITY
    }

    /// `value` with its unit for reports (`4.200000e-3 m`), or `not settled`.
    pub fn format_value(self, value: f64) -> String {
        if self.is_not_settled(value) {
            NOT_SETTLED.to_string()
        } else {
            format!("{value:.6e} {}", self.unit())
        }
    }

    /// `true` if the metric needs a simulation (frequencies need only the model).
    pub(crate) fn needs_simulation(self) -> bool {
        !matches!(self, Metric::NaturalFrequency(_))
    }
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Metric::PeakEndPointError => f.write_str("peak_error"),
            Metric::ResidualEndPointError => f.write_str("residual_error"),
            Metric::PeakOutOfPlane => f.write_str("peak_out_of_plane"),
            Metric::SettlingTime { band } => write!(f, "settling_time:{band}"),
            Metric::NaturalFrequency(k) => write!(f, "f{k}"),
        }
    }
}

/// The point whose accuracy is measured.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum EndPoint {
    /// The last body in the model's order: its beam tip if it is flexible, else its origin.
    Auto,
    /// The tip (x = L, deflected) of a flexible link.
    Tip(String),
    /// The origin of a link.
    Origin(String),
}

/// The end point resolved on a model: body index, and whether it is the beam tip.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ResolvedEndPoint {
    pub body: usize,
    pub tip: bool,
}

impl EndPoint {
    pub(crate) fn resolve(&self, model: &ChainModel) -> Result<ResolvedEndPoint, String> {
        let find = |name: &str| {
            model
                .bodies()
                .iter()
                .position(|b| b.name == name)
                .ok_or_else(|| {
                    format!(
                        "no link `{name}`{}",
                        Suggestion::nearest(name, model.bodies().iter().map(|b| b.name.as_str()))
                    )
                })
        };
        match self {
            EndPoint::Auto => {
                let body = model.bodies().len() - 1;
                Ok(ResolvedEndPoint {
                    body,
                    tip: model.bodies()[body].flexible.is_some(),
                })
            }
            EndPoint::Tip(name) => {
                let body = find(name)?;
                if model.bodies()[body].flexible.is_none() {
                    return Err(format!("link `{name}` is rigid: it has no beam tip"));
                }
                Ok(ResolvedEndPoint { body, tip: true })
            }
            EndPoint::Origin(name) => Ok(ResolvedEndPoint {
                body: find(name)?,
                tip: false,
            }),
        }
    }
}

/// The end point's position in the root frame (m) for coordinates `q`.
pub(crate) fn end_point_position(
    model: &ChainModel,
    ws: &mut ChainWorkspace<f64>,
    end: ResolvedEndPoint,
    q: &[f64],
    zeros: &[f64],
) -> Vector3<f64> {
    forward_kinematics(model, ws, q, zeros, zeros);
    let st = &ws.bodies[end.body];
    let body = &model.bodies()[end.body];
    match (&body.flexible, end.tip) {
        (Some(link), true) => {
            let o = body.modal_offset;
            let qp = &q[o..o + link.modes_w() + link.modes_v()];
            let [w, v] = tip_deflection(link, qp);
            let u = tip_foreshortening(link, qp);
            let local = Vector3::new(link.params().length + u, w, v);
            st.position_world + st.rotation_world * local
        }
        _ => st.position_world,
    }
}

/// The end-point error |p(q) − p(q with every modal coordinate zero)| (m) at each output time.
pub(crate) fn end_point_errors(
    model: &ChainModel,
    run: &Trajectory,
    end: ResolvedEndPoint,
) -> Vec<f64> {
    let nq = model.nq();
    let mut ws = ChainWorkspace::<f64>::new(model);
    let zeros = vec![0.0; nq];
    let modal: Vec<bool> = (0..nq)
        .map(|c| !run.joint_coordinates.contains(&c))
        .collect();
    let mut rigid = vec![0.0; nq];
    run.q
        .iter()
        .map(|q| {
            let p = end_point_position(model, &mut ws, end, q, &zeros);
            for c in 0..nq {
                rigid[c] = if modal[c] { 0.0 } else { q[c] };
            }
            let p0 = end_point_position(model, &mut ws, end, &rigid, &zeros);
            (p - p0).norm()
        })
        .collect()
}

/// Evaluates a simulation metric on a run (`errors` from [`end_point_errors`]).
pub(crate) fn from_run(
    metric: Metric,
    run: &Trajectory,
    errors: &[f64],
    residual_from: f64,
) -> f64 {
    let t = &run.times;
    match metric {
        Metric::PeakEndPointError => errors.iter().fold(0.0, |m: f64, &e| m.max(e)),
        Metric::ResidualEndPointError => errors
            .iter()
            .zip(t)
            .filter(|(_, t)| **t >= residual_from)
            .fold(0.0, |m: f64, (&e, _)| m.max(e)),
        Metric::PeakOutOfPlane => run
            .tip_deflections
            .iter()
            .flat_map(|row| row.iter().map(|d| d[1].abs()))
            .fold(0.0, f64::max),
        Metric::SettlingTime { band } => {
            // The first sample after the last one outside the band; none if the last is outside.
            match errors.iter().rposition(|&e| e > band) {
                None => t.first().copied().unwrap_or(0.0),
                Some(k) if k + 1 < t.len() => t[k + 1],
                Some(_) => f64::INFINITY,
            }
        }
        Metric::NaturalFrequency(_) => f64::NAN,
    }
}
