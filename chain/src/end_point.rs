//! The end point: one frame of the robot whose pose every command reports (`docs/model.md`, "The end point
//! and its orientation error").
//!
//! [`EndPoint`] names it (by default the tip of the last link, the deflected beam tip x = L of a flexible
//! link); [`EndPoint::resolve`] turns the name into an [`EndFrame`] on a model, a frame on one body placed
//! by the same mount map as a joint on a beam; [`end_point_pose`] is its pose in world axes, generic over
//! the scalar so that a linearization differentiates it; [`EndPointProbe`] samples the pose with its
//! deviation from the rigid pose (the same joint coordinates with every modal coordinate zero) and the
//! orientation error, the rotation vector of R R_rigidᵀ.

use crate::algorithm::kinematics::{position_kinematics, section_frame};
use crate::model::{ChainModel, CoordinateRole, Mount, station};
use crate::spatial::kernels::{lift, mul_mm, mul_mv};
use crate::suggest::{Suggestion, nearest};
use crate::workspace::ChainWorkspace;
use flexlink::Scalar;
use nalgebra::{Matrix3, Vector3};
use std::fmt;

/// The frame whose pose is reported as the end point.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub enum EndPoint {
    /// The end of the last body in the model's depth-first order ([`EndPoint::Link`] of it).
    #[default]
    Last,
    /// A link's end: the deformed beam tip (x = L) of a flexible link, the origin of a rigid one; or, if
    /// the name is a `<flex:frame>`'s, that frame (`NAME`).
    Link(String),
    /// The deformed beam tip x = L of a flexible link (`tip:LINK`), with its deflection, foreshortening,
    /// slope and twist.
    Tip(String),
    /// The origin of a link's frame (`origin:LINK`).
    Origin(String),
    /// The deformed section of a flexible link's beam at station `s` (m, 0 ≤ s ≤ L) (`LINK@S`).
    Station {
        /// The flexible link.
        link: String,
        /// The station along the beam (m).
        s: f64,
    },
}

/// A bad end-point name: what is wrong, with the nearest valid name.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EndPointError {
    /// The text is not one of the forms `LINK`, `FRAME`, `tip:LINK`, `origin:LINK`, `LINK@S`.
    #[error(
        "end point `{spec}`: {reason} (the forms are LINK, FRAME, tip:LINK, origin:LINK, LINK@S)"
    )]
    Syntax {
        /// The text given.
        spec: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// No link (or, for a bare name, no link or frame) of that name.
    #[error("end point `{spec}`: no {what} `{name}`{suggestion}")]
    UnknownName {
        /// The text given.
        spec: String,
        /// `link`, or `link or frame`.
        what: &'static str,
        /// The name.
        name: String,
        /// The nearest link or frame name.
        suggestion: Suggestion,
    },
    /// A tip or a station on a rigid link.
    #[error(
        "end point `{spec}`: link `{link}` is rigid, it has no beam (use origin:{link} or a frame)"
    )]
    RigidLink {
        /// The text given.
        spec: String,
        /// The link.
        link: String,
    },
    /// A station off the beam.
    #[error(
        "end point `{spec}`: the station {station} m is not on the beam of `{link}`, 0 ≤ s ≤ {length} m"
    )]
    StationOffBeam {
        /// The text given.
        spec: String,
        /// The link.
        link: String,
        /// The station (m).
        station: f64,
        /// The beam's length (m).
        length: f64,
    },
}

// A station is finite by construction (`parse`, and `resolve` refuses any other), so equality is total.
impl Eq for EndPoint {}

impl EndPoint {
    /// Parses `LINK` or `FRAME`, `tip:LINK`, `origin:LINK` or `LINK@S` (S in metres along the beam).
    ///
    /// # Errors
    /// [`EndPointError::Syntax`].
    pub fn parse(spec: &str) -> Result<Self, EndPointError> {
        let s = spec.trim();
        let syntax = |reason| EndPointError::Syntax {
            spec: spec.to_string(),
            reason,
        };
        if s.is_empty() {
            return Err(syntax("the name is empty"));
        }
        if let Some((kind, link)) = s.split_once(':') {
            let link = link.trim();
            if link.is_empty() {
                return Err(syntax("a link name follows the colon"));
            }
            return match kind.trim() {
                "tip" => Ok(EndPoint::Tip(link.to_string())),
                "origin" => Ok(EndPoint::Origin(link.to_string())),
                _ => Err(syntax("the prefix is `tip:` or `origin:`")),
            };
        }
        if let Some((link, station)) = s.rsplit_once('@') {
            let link = link.trim();
            let station = station
                .trim()
                .parse::<f64>()
                .map_err(|_| syntax("the station after `@` is a number (m)"))?;
            if link.is_empty() {
                return Err(syntax("a link name comes before `@`"));
            }
            if !station.is_finite() {
                return Err(syntax("the station after `@` is a finite number (m)"));
            }
            return Ok(EndPoint::Station {
                link: link.to_string(),
                s: station,
            });
        }
        Ok(EndPoint::Link(s.to_string()))
    }

    /// The frame this names on `model`.
    ///
    /// # Errors
    /// [`EndPointError`] naming the link or frame, with the nearest valid name.
    pub fn resolve(&self, model: &ChainModel) -> Result<EndFrame, EndPointError> {
        let spec = self.to_string();
        let names = || {
            model
                .bodies()
                .iter()
                .map(|b| b.name.as_str())
                .chain(model.frames().iter().map(|f| f.name.as_str()))
        };
        let link = |name: &str| {
            model
                .bodies()
                .iter()
                .position(|b| b.name == name)
                .ok_or_else(|| EndPointError::UnknownName {
                    spec: spec.clone(),
                    what: "link",
                    name: name.to_string(),
                    suggestion: nearest(name, names()),
                })
        };
        let at_station = |body: usize, x: f64| -> Result<EndFrame, EndPointError> {
            let b = &model.bodies()[body];
            let f = b
                .flexible
                .as_ref()
                .ok_or_else(|| EndPointError::RigidLink {
                    spec: spec.clone(),
                    link: b.name.clone(),
                })?;
            let length = f.params().length;
            if !(0.0..=length).contains(&x) {
                return Err(EndPointError::StationOffBeam {
                    spec: spec.clone(),
                    link: b.name.clone(),
                    station: x,
                    length,
                });
            }
            let sta = station(f, x, Vector3::zeros(), b.modal_offset);
            Ok(EndFrame::new(
                &spec,
                body,
                Some((Mount::Beam(sta), Matrix3::identity())),
            ))
        };
        let end_of = |body: usize| -> EndFrame {
            let b = &model.bodies()[body];
            match &b.flexible {
                Some(f) => {
                    let length = f.params().length;
                    let sta = station(f, length, Vector3::zeros(), b.modal_offset);
                    EndFrame::new(
                        &format!("tip:{}", b.name),
                        body,
                        Some((Mount::Beam(sta), Matrix3::identity())),
                    )
                }
                None => EndFrame::new(&format!("origin:{}", b.name), body, None),
            }
        };
        match self {
            EndPoint::Last => Ok(end_of(model.bodies().len().saturating_sub(1))),
            EndPoint::Link(name) => {
                if let Some(f) = model.frames().iter().find(|f| &f.name == name) {
                    return Ok(EndFrame::new(
                        name,
                        f.body,
                        Some((f.mount.clone(), f.rotation)),
                    ));
                }
                match model.bodies().iter().position(|b| &b.name == name) {
                    Some(body) => Ok(end_of(body)),
                    None => Err(EndPointError::UnknownName {
                        spec: spec.clone(),
                        what: "link or frame",
                        name: name.clone(),
                        suggestion: nearest(name, names()),
                    }),
                }
            }
            EndPoint::Tip(name) => {
                let body = link(name)?;
                let length = model.bodies()[body]
                    .flexible
                    .as_ref()
                    .map_or(0.0, |f| f.params().length);
                at_station(body, length)
            }
            EndPoint::Origin(name) => Ok(EndFrame::new(&spec, link(name)?, None)),
            EndPoint::Station { link: name, s } => at_station(link(name)?, *s),
        }
    }
}

impl fmt::Display for EndPoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EndPoint::Last => f.write_str("the last link's end"),
            EndPoint::Link(n) => f.write_str(n),
            EndPoint::Tip(n) => write!(f, "tip:{n}"),
            EndPoint::Origin(n) => write!(f, "origin:{n}"),
            EndPoint::Station { link, s } => write!(f, "{link}@{s}"),
        }
    }
}

/// An end point resolved on a model: a frame on one body, fixed in its frame or on its deformed beam.
#[derive(Debug, Clone)]
pub struct EndFrame {
    label: String,
    body: usize,
    /// `None` for the body's origin; else the mount and the rotation relative to the mount frame.
    placement: Option<(Mount, Matrix3<f64>)>,
}

impl EndFrame {
    fn new(label: &str, body: usize, placement: Option<(Mount, Matrix3<f64>)>) -> Self {
        Self {
            label: label.to_string(),
            body,
            placement,
        }
    }
    /// What the frame is, as a user would name it (`tip:beam`, `origin:hub`, `beam@0.3`, a frame's name).
    pub fn label(&self) -> &str {
        &self.label
    }
    /// The body it is on.
    pub fn body(&self) -> usize {
        self.body
    }
}

/// The end point's pose in world axes, (position (m), rotation), for coordinates `q`, with the poses of
/// `q` already in `ws` ([`position_kinematics`] or [`crate::forward_kinematics`]): the body's pose
/// composed with the frame's mount, on a beam the deformed section at its station (the mount map of
/// [`crate::Mount`], `docs/model.md` §6). Generic over the scalar; allocation-free.
pub fn end_point_pose<S: Scalar>(
    ws: &ChainWorkspace<S>,
    end: &EndFrame,
    q: &[S],
) -> (Vector3<S>, Matrix3<S>) {
    let st = &ws.bodies[end.body];
    match &end.placement {
        None => (st.position_world.clone(), st.rotation_world.clone()),
        Some((Mount::Rigid { translation }, rot)) => (
            &st.position_world + mul_mv(&st.rotation_world, &translation.map(S::from)),
            mul_mm(&st.rotation_world, &lift::<S>(rot)),
        ),
        Some((Mount::Beam(sta), rot)) => {
            let o = sta.modal_offset;
            let g = section_frame(sta, sta.phi_w.len(), &q[o..o + sta.modal_len()]);
            (
                &st.position_world + mul_mv(&st.rotation_world, &g.position),
                mul_mm(&st.rotation_world, &mul_mm(&g.rotation, &lift::<S>(rot))),
            )
        }
    }
}

/// The rotation vector φ (rad) of a rotation matrix R, R = exp([φ]×): its axis times its angle in
/// [0, π]. Exactly zero for an exactly symmetric R (R R_rigidᵀ with R = R_rigid is one); near π the
/// axis comes from the symmetric part, where the skew part vanishes.
pub fn rotation_vector(r: &Matrix3<f64>) -> Vector3<f64> {
    // ½ vee(R − Rᵀ) = sin θ a, ½(tr R − 1) = cos θ.
    let s = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let c = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let sn = s.norm();
    let theta = sn.atan2(c);
    if theta < 1e-4 {
        // θ/sin θ = 1 + θ²/6 + O(θ⁴): exact to round-off here.
        return s * (1.0 + theta * theta / 6.0);
    }
    if c > -0.9 {
        return s * (theta / sn);
    }
    // a aᵀ = (½(R + Rᵀ) − cos θ 𝟙)/(1 − cos θ); the largest diagonal gives a well-conditioned column.
    let m = ((r + r.transpose()) * 0.5 - Matrix3::identity() * c) / (1.0 - c);
    let i = (0..3)
        .max_by(|&a, &b| m[(a, a)].total_cmp(&m[(b, b)]))
        .unwrap_or(0);
    let ai = m[(i, i)].max(0.0).sqrt();
    let mut a = Vector3::new(m[(0, i)], m[(1, i)], m[(2, i)]) / ai;
    if a.dot(&s) < 0.0 {
        a = -a;
    }
    a * theta
}

/// One sample of the end point (world axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndPointSample {
    /// Position p (m).
    pub position: Vector3<f64>,
    /// Deviation p − p_rigid from the rigid pose (m).
    pub deviation: Vector3<f64>,
    /// Orientation error: the rotation vector of R R_rigidᵀ (rad), twist included.
    pub rotation_error: Vector3<f64>,
}

/// Samples an end point and its rigid pose: the scratch (a workspace and the rigid coordinates) is built
/// once, so a sample does not allocate.
#[derive(Debug, Clone)]
pub struct EndPointProbe {
    frame: EndFrame,
    rigid: ChainWorkspace<f64>,
    q_rigid: Vec<f64>,
    modal: Vec<bool>,
    poses: ChainWorkspace<f64>,
}

impl EndPointProbe {
    /// A probe of `frame` on `model`.
    pub fn new(model: &ChainModel, frame: EndFrame) -> Self {
        let nq = model.nq();
        Self {
            frame,
            rigid: ChainWorkspace::new(model),
            q_rigid: vec![0.0; nq],
            modal: (0..nq)
                .map(|c| !matches!(model.role(c), CoordinateRole::Joint { .. }))
                .collect(),
            poses: ChainWorkspace::new(model),
        }
    }

    /// The frame.
    pub fn frame(&self) -> &EndFrame {
        &self.frame
    }

    /// The sample at `q`, with the poses of `q` already in `ws` (read only; the rigid pose is computed
    /// in the probe's own workspace).
    pub fn sample_with(
        &mut self,
        model: &ChainModel,
        ws: &ChainWorkspace<f64>,
        q: &[f64],
    ) -> EndPointSample {
        let (p, r) = end_point_pose(ws, &self.frame, q);
        self.against_rigid(model, q, p, r)
    }

    /// The sample at `q` (the probe computes the poses of `q` itself).
    pub fn sample(&mut self, model: &ChainModel, q: &[f64]) -> EndPointSample {
        position_kinematics(model, &mut self.poses, q);
        let (p, r) = end_point_pose(&self.poses, &self.frame, q);
        self.against_rigid(model, q, p, r)
    }

    /// The position at `q` alone, with the poses of `q` already in `ws` (no rigid pose): the
    /// [`EndPointSample::position`] of [`EndPointProbe::sample_with`], bit for bit.
    pub fn position_with(&self, ws: &ChainWorkspace<f64>, q: &[f64]) -> Vector3<f64> {
        end_point_pose(ws, &self.frame, q).0
    }

    /// The position at `q` alone (the probe computes the poses of `q` itself; no rigid pose): the
    /// [`EndPointSample::position`] of [`EndPointProbe::sample`], bit for bit.
    pub fn position(&mut self, model: &ChainModel, q: &[f64]) -> Vector3<f64> {
        position_kinematics(model, &mut self.poses, q);
        end_point_pose(&self.poses, &self.frame, q).0
    }

    fn against_rigid(
        &mut self,
        model: &ChainModel,
        q: &[f64],
        p: Vector3<f64>,
        r: Matrix3<f64>,
    ) -> EndPointSample {
        for (c, (qr, &m)) in self.q_rigid.iter_mut().zip(&self.modal).enumerate() {
            *qr = if m { 0.0 } else { q[c] };
        }
        position_kinematics(model, &mut self.rigid, &self.q_rigid);
        let (p0, r0) = end_point_pose(&self.rigid, &self.frame, &self.q_rigid);
        EndPointSample {
            position: p,
            deviation: p - p0,
            rotation_error: rotation_vector(&(r * r0.transpose())),
        }
    }
}
