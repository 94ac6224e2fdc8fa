//! What a study measures on each sample: end-point accuracy in world axes (norm, horizontal, vertical, per
//! axis, out of the plane of the motion), a link's own tip deflection, settling, and the natural
//! frequencies. The end point is `chain::EndPoint`; its deviation from the rigid pose is the
//! simulation's (`chain::Trajectory::end_point_deviations`).

use crate::study::error::StudyError;
use chain::{Suggestion, Trajectory};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use std::fmt;

/// A component of the end-point deviation d = p − p_rigid (world axes) that an error metric measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Component {
    /// |d|.
    Norm,
    /// |d_xy|, the horizontal part (z is up).
    Horizontal,
    /// |d_z|, the vertical part.
    Vertical,
    /// |d_x|.
    X,
    /// |d_y|.
    Y,
    /// |d_z| under its axis name.
    Z,
    /// |d·n|, n the normal of the plane of the motion ([`plane_normal`]): out of that plane, whatever a
    /// link's roll.
    OutOfPlane,
}

impl Component {
    const ALL: [(Component, &'static str); 7] = [
        (Component::Norm, ""),
        (Component::Horizontal, "_h"),
        (Component::Vertical, "_v"),
        (Component::X, "_x"),
        (Component::Y, "_y"),
        (Component::Z, "_z"),
        (Component::OutOfPlane, "_out_of_plane"),
    ];

    fn suffix(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(c, _)| *c == self)
            .map_or("", |(_, s)| s)
    }

    /// The measured size of deviation `d` with the plane normal `n`.
    fn of(self, d: &Vector3<f64>, n: &Vector3<f64>) -> f64 {
        match self {
            Component::Norm => d.norm(),
            Component::Horizontal => d[0].hypot(d[1]),
            Component::Vertical | Component::Z => d[2].abs(),
            Component::X => d[0].abs(),
            Component::Y => d[1].abs(),
            Component::OutOfPlane => d.dot(n).abs(),
        }
    }
}

/// How reports spell a settling time that did not settle ([`Metric::is_not_settled`]).
pub const NOT_SETTLED: &str = "not settled";

/// A scalar figure of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Metric {
    /// max over time of a component of d = p(t) − p_rigid(t) (m), in world axes: the end point against
    /// where it would be on the undeformed robot at the same joint coordinates (`peak_error`,
    /// `peak_error_h`, `peak_error_v`, `peak_error_x|y|z`, `peak_out_of_plane`).
    PeakError(Component),
    /// The same maximum over t ≥ the maneuver's `residual_from` (m): what is left after the motion
    /// (`residual_error`, `residual_error_h`, …, `residual_out_of_plane`).
    ResidualError(Component),
    /// max over time and flexible links of |v(L)|, the tip deflection along each link's own z axis (m,
    /// `peak_tip_v`): in a rolled link's frame, not in world axes.
    PeakTipV,
    /// The earliest time after which the end-point error |d| stays within `band` metres (s). A run whose
    /// last sample is still outside the band has not settled: its value is `f64::INFINITY` (later than
    /// any time of the run), which [`Metric::is_not_settled`] recognises; it is the worst value a
    /// sweep can find, fails every requirement of `size`, reads "not settled" in text, null with a
    /// `not_settled` flag in JSON and an empty cell in CSV.
    SettlingTime {
        /// The band (m).
        band: f64,
    },
    /// The k-th (1-based) natural frequency (Hz) of the undeformed structure linearised at the
    /// maneuver's start pose (each prescribed joint at its profile's value at t = 0), gravity off, with
    /// the prescribed joints held and the others free: the undamped K φ = ω² M φ of
    /// `chain::modal_analysis` (as `flexrobot modes --eigen symmetric`), rigid-body modes left out.
    NaturalFrequency(usize),
}

/// The metric names `Metric::parse` takes, for help texts.
pub const METRIC_NAMES: &str = "peak_error, peak_error_h, peak_error_v, peak_error_x, peak_error_y, \
     peak_error_z, peak_out_of_plane, residual_error (and residual_error_h, _v, _x, _y, _z), \
     residual_out_of_plane, peak_tip_v, settling_time[:BAND], f1, f2, …";

impl Metric {
    /// Parses one of [`METRIC_NAMES`]: `peak_error[_h|_v|_x|_y|_z]`, `peak_out_of_plane`,
    /// `residual_error[_h|…]`, `residual_out_of_plane`, `peak_tip_v`, `settling_time[:BAND]` or `fK`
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
        let component = |rest: &str| {
            Component::ALL
                .iter()
                .find(|(_, s)| *s == rest)
                .map(|(c, _)| *c)
        };
        let error = name
            .strip_prefix("peak")
            .map(|r| (true, r))
            .or_else(|| name.strip_prefix("residual").map(|r| (false, r)))
            .and_then(|(peak, r)| {
                let c = match r.strip_prefix("_error") {
                    Some(rest) => component(rest)?,
                    None if r == "_out_of_plane" => Component::OutOfPlane,
                    None => return None,
                };
                // `_error_out_of_plane` is spelt `_out_of_plane`.
                (r != "_error_out_of_plane").then_some((peak, c))
            });
        let m = match (name, error) {
            (_, Some((true, c))) => Metric::PeakError(c),
            (_, Some((false, c))) => Metric::ResidualError(c),
            ("peak_end_point_error", _) => Metric::PeakError(Component::Norm),
            ("residual_end_point_error", _) => Metric::ResidualError(Component::Norm),
            ("peak_tip_v", _) => Metric::PeakTipV,
            ("settling_time", _) => {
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
                            "peak_error_h",
                            "peak_error_v",
                            "peak_error_x",
                            "peak_error_y",
                            "peak_error_z",
                            "residual_error",
                            "residual_error_h",
                            "residual_error_v",
                            "peak_out_of_plane",
                            "residual_out_of_plane",
                            "peak_tip_v",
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
            Metric::PeakError(Component::OutOfPlane) => f.write_str("peak_out_of_plane"),
            Metric::ResidualError(Component::OutOfPlane) => f.write_str("residual_out_of_plane"),
            Metric::PeakError(c) => write!(f, "peak_error{}", c.suffix()),
            Metric::ResidualError(c) => write!(f, "residual_error{}", c.suffix()),
            Metric::PeakTipV => f.write_str("peak_tip_v"),
            Metric::SettlingTime { band } => write!(f, "settling_time:{band}"),
            Metric::NaturalFrequency(k) => write!(f, "f{k}"),
        }
    }
}

/// The normal n of the plane of the motion: the smallest principal axis of the rigid end-point path
/// p_rigid(t) (the eigenvector of the smallest eigenvalue of its scatter matrix about the mean). A yaw
/// move's path is a horizontal arc, so n = ±e_z and the out-of-plane error is |d_z|, whatever the links'
/// roll. A path with no plane falls back on a definite one, so the metric is never undefined: a straight
/// path (second principal spread below 1e-6 of the first, where the eigenvalues' round-off, 1e-16 of
/// the largest, leaves four decades of margin; a 1 mrad arc is still 1e-4) lies in the vertical plane
/// through it, n = a × e_z normalised for its direction a (for a vertical line, n = e_x); a point path
/// (every spread below 1e-9 m: nothing moved the end point) takes the horizontal plane, n = e_z, where
/// gravity's sag is the out-of-plane part.
pub fn plane_normal(rigid: &[Vector3<f64>]) -> Vector3<f64> {
    let n = rigid.len().max(1) as f64;
    let mean = rigid.iter().fold(Vector3::zeros(), |a, p| a + p) / n;
    let scatter = rigid.iter().fold(Matrix3::zeros(), |a, p| {
        let d = p - mean;
        a + d * d.transpose()
    }) / n;
    let eig = SymmetricEigen::new(scatter);
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let spread = |k: usize| eig.eigenvalues[order[k]].max(0.0).sqrt();
    let axis = |k: usize| eig.eigenvectors.column(order[k]).into_owned();
    if spread(0) <= 1e-9 {
        return Vector3::z();
    }
    if spread(1) <= 1e-6 * spread(0) {
        let h = axis(0).cross(&Vector3::z());
        return if h.norm() <= 1e-9 {
            Vector3::x()
        } else {
            h.normalize()
        };
    }
    axis(2)
}

/// The end point of a run in world axes: its deviations d(t) and the normal of the plane of the motion.
pub(crate) struct EndPointRun {
    deviations: Vec<Vector3<f64>>,
    normal: Vector3<f64>,
}

impl EndPointRun {
    /// The run's end point (`Trajectory::end_point_positions`, `end_point_deviations`).
    pub(crate) fn new(run: &Trajectory) -> Self {
        let deviations: Vec<Vector3<f64>> = run
            .end_point_deviations
            .iter()
            .map(|d| Vector3::from(*d))
            .collect();
        let rigid: Vec<Vector3<f64>> = run
            .end_point_positions
            .iter()
            .zip(&deviations)
            .map(|(p, d)| Vector3::from(*p) - d)
            .collect();
        Self {
            normal: plane_normal(&rigid),
            deviations,
        }
    }

    fn component(&self, c: Component) -> impl Iterator<Item = f64> + '_ {
        self.deviations.iter().map(move |d| c.of(d, &self.normal))
    }
}

/// Evaluates a simulation metric on a run.
pub(crate) fn from_run(
    metric: Metric,
    run: &Trajectory,
    end: &EndPointRun,
    residual_from: f64,
) -> f64 {
    let t = &run.times;
    match metric {
        Metric::PeakError(c) => end.component(c).fold(0.0, f64::max),
        Metric::ResidualError(c) => end
            .component(c)
            .zip(t)
            .filter(|(_, t)| **t >= residual_from)
            .fold(0.0, |m: f64, (e, _)| m.max(e)),
        Metric::PeakTipV => run
            .tip_deflections
            .iter()
            .flat_map(|row| row.iter().map(|d| d[1].abs()))
            .fold(0.0, f64::max),
        Metric::SettlingTime { band } => {
            // The first sample after the last one outside the band; none if the last is outside.
            let errors: Vec<f64> = end.component(Component::Norm).collect();
            match errors.iter().rposition(|&e| e > band) {
                None => t.first().copied().unwrap_or(0.0),
                Some(k) if k + 1 < t.len() => t[k + 1],
                Some(_) => f64::INFINITY,
            }
        }
        Metric::NaturalFrequency(_) => f64::NAN,
    }
}
