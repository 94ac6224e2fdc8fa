//! Comparing designs: the same maneuver on several robots, summarised in one table.
//!
//! The question the elbow-roll wrist raises is comparative: does moving the roll joint from the wrist to
//! the elbow make the arm more accurate for the same motion? [`compare`] runs one [`Maneuver`] on each
//! [`Candidate`] and reports, per design, what a designer weighs: the total and the moving mass, the
//! first natural frequencies, the peak and residual end-point error per axis and in orientation, and the
//! peak joint torques
//! ([`DesignSummary`]). The end-point deviation histories are kept for overlaid plots.

use crate::info::RobotInfo;
use crate::study::design::{Design, Maneuver, ManeuverDrive};
use crate::study::error::StudyError;
use crate::study::metric::{Component, Metric};
use chain::EndPoint;
use chain::{Profile, RobotDescription, Suggestion};
use nalgebra::Vector3;
use rayon::prelude::*;

/// One design to compare: a robot file's text and the name it is shown under (its path, say).
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The name in the table and the plots.
    pub name: String,
    /// The extended-URDF text.
    pub source: String,
}

/// What [`compare`] reports besides the maneuver.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareOptions {
    /// The point whose accuracy counts, resolved on each design (the default: each design's last link).
    pub end_point: EndPoint,
    /// How many first natural frequencies to list (as [`Metric::NaturalFrequency`] defines them).
    pub frequencies: usize,
    /// Moving joints left free. Every other moving joint the maneuver does not drive is held at zero
    /// (prescribed), as a servo holds it, so that the designs differ only in their structure.
    pub free: Vec<String>,
    /// How the designs' files are read.
    pub loading: chain::LoadOptions,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            end_point: EndPoint::Last,
            frequencies: 2,
            free: Vec::new(),
            loading: chain::LoadOptions::default(),
        }
    }
}

/// The largest end-point deviation over a time window (m), as a whole and per axis of the root frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisErrors {
    /// max |d|.
    pub norm: f64,
    /// max |d_x|.
    pub x: f64,
    /// max |d_y|.
    pub y: f64,
    /// max |d_z|: along the vertical (gravity acts along −z).
    pub z: f64,
    /// max √(d_x² + d_y²): in the root's horizontal plane.
    pub horizontal: f64,
}

impl AxisErrors {
    /// The maxima over `deviations`.
    pub fn of<'a>(deviations: impl IntoIterator<Item = &'a Vector3<f64>>) -> Self {
        deviations.into_iter().fold(Self::default(), |m, d| Self {
            norm: m.norm.max(d.norm()),
            x: m.x.max(d.x.abs()),
            y: m.y.max(d.y.abs()),
            z: m.z.max(d.z.abs()),
            horizontal: m.horizontal.max(d.x.hypot(d.y)),
        })
    }

    fn to_json(self) -> serde_json::Value {
        serde_json::json!({
            "norm": self.norm, "x": self.x, "y": self.y, "z": self.z,
            "horizontal": self.horizontal,
        })
    }
}

/// One design's row of the comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSummary {
    /// The candidate's name.
    pub name: String,
    /// The robot's own name (`<robot name>`).
    pub robot: String,
    /// Every link's mass, rigid bodies and beams (kg).
    pub total_mass: f64,
    /// The mass that some moving joint carries (kg): the total less the bodies welded to the root.
    pub moving_mass: f64,
    /// The first natural frequencies (Hz), [`CompareOptions::frequencies`] of them.
    pub frequencies_hz: Vec<f64>,
    /// The largest end-point deviation over the whole run (m).
    pub peak_error: AxisErrors,
    /// The largest end-point deviation over t ≥ the maneuver's residual start (m).
    pub residual_error: AxisErrors,
    /// The largest orientation error |r| over the whole run (rad): r is the rotation vector of R R_rigidᵀ,
    /// the end frame against its rigid pose (it includes the links' twist).
    pub peak_rotation_error: f64,
    /// The largest |r| over t ≥ the maneuver's residual start (rad).
    pub residual_rotation_error: f64,
    /// The largest |τ| of each moving joint over the run (N·m or N), in coordinate order.
    pub peak_torques: Vec<(String, f64)>,
    /// The joints the maneuver drives on this design (the others of [`CompareOptions::free`] are free,
    /// the rest held).
    pub driven: Vec<String>,
    /// The output times (s).
    pub times: Vec<f64>,
    /// The end-point deviation p − p_rigid at each output time, in the root frame (m).
    pub deviations: Vec<Vector3<f64>>,
}

/// The result of [`compare`]: one summary per candidate, in the order given.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The residual metrics' start (s).
    pub residual_from: f64,
    /// The designs.
    pub designs: Vec<DesignSummary>,
}

/// Runs `maneuver` on every candidate (in parallel) and summarises each.
///
/// Each candidate is checked as a study is ([`Design::new`]): it loads, the maneuver's joints exist on
/// it and the end point resolves. The frequencies are those of [`Metric::NaturalFrequency`].
///
/// # Errors
/// [`StudyError::InvalidOption`] for no candidate or no frequency asked; a candidate's
/// [`StudyError::Load`], [`StudyError::Maneuver`], [`StudyError::Target`], [`StudyError::Simulation`],
/// [`StudyError::Modes`] (each names the candidate); [`StudyError::Interrupted`].
pub fn compare(
    candidates: &[Candidate],
    maneuver: &Maneuver,
    options: &CompareOptions,
) -> Result<Comparison, StudyError> {
    if candidates.is_empty() {
        return Err(StudyError::InvalidOption {
            option: "candidates",
            value: 0.0,
            reason: "at least one design is needed",
        });
    }
    if options.frequencies == 0 {
        return Err(StudyError::InvalidOption {
            option: "frequencies",
            value: 0.0,
            reason: "at least one frequency is listed",
        });
    }
    let metrics = [
        Metric::PeakError(Component::Norm),
        Metric::NaturalFrequency(options.frequencies),
    ];
    let robots = candidates
        .iter()
        .map(|c| {
            chain::from_str_with(&c.source, &options.loading).map_err(|e| StudyError::Load {
                sample: c.name.clone(),
                source: Box::new(e),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let named = maneuver
        .drives
        .iter()
        .map(|(j, _)| ("maneuver", j))
        .chain(options.free.iter().map(|j| ("free", j)));
    for (option, joint) in named {
        if robots.iter().all(|r| r.joint(joint).is_none()) {
            return Err(StudyError::NoDesignHas {
                option,
                joint: joint.clone(),
                suggestion: Suggestion::nearest(
                    joint,
                    robots
                        .iter()
                        .flat_map(|r| r.joints().iter().map(|j| j.name.as_str())),
                ),
            });
        }
    }
    let designs = candidates
        .iter()
        .zip(&robots)
        .map(|(c, robot)| {
            Design::new_with_loading(
                &c.source,
                &c.name,
                &[],
                design_maneuver(maneuver, robot, &options.free)?,
                &metrics,
                options.end_point.clone(),
                options.loading,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    let designs = designs
        .par_iter()
        .zip(candidates)
        .map(|(design, c)| summarise(design, &c.name, options.frequencies, maneuver))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Comparison {
        residual_from: maneuver.residual_start(),
        designs,
    })
}

/// The maneuver as `robot` performs it: the drives of the joints it has, and every other moving joint held
/// at zero unless it is in `free`.
fn design_maneuver(
    maneuver: &Maneuver,
    robot: &RobotDescription,
    free: &[String],
) -> Result<Maneuver, StudyError> {
    let mut m = maneuver.clone();
    m.drives.retain(|(j, _)| robot.joint(j).is_some());
    let hold = Profile::constant(0.0).map_err(|e| StudyError::Syntax {
        spec: "const:0".into(),
        reason: e.to_string(),
    })?;
    for j in robot.joints().iter().filter(|j| j.kind.is_actuated()) {
        if !free.contains(&j.name) && !m.drives.iter().any(|(d, _)| *d == j.name) {
            m.drives
                .push((j.name.clone(), ManeuverDrive::Prescribed(hold.clone())));
        }
    }
    Ok(m)
}

fn summarise(
    design: &Design,
    name: &str,
    count: usize,
    maneuver: &Maneuver,
) -> Result<DesignSummary, StudyError> {
    let robot = design.nominal();
    let (_, run) = design.run(robot, &[], name)?;
    let frequencies_hz = design.frequencies(robot, &[], name, count)?;
    let deviations: Vec<Vector3<f64>> = run
        .end_point_deviations
        .iter()
        .map(|d| Vector3::from(*d))
        .collect();
    let residual_from = design.maneuver().residual_start();
    let residual = deviations
        .iter()
        .zip(&run.times)
        .filter(|(_, t)| **t >= residual_from)
        .map(|(d, _)| d);
    let peak_torques = run
        .header
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let peak = run
                .joint_torques
                .iter()
                .fold(0.0_f64, |m, row| m.max(row[j].abs()));
            (joint.clone(), peak)
        })
        .collect();
    let rotation: Vec<f64> = run
        .end_point_rotation_errors
        .iter()
        .map(|r| Vector3::from(*r).norm())
        .collect();
    let peak_rotation_error = rotation.iter().fold(0.0, |m: f64, &r| m.max(r));
    let residual_rotation_error = rotation
        .iter()
        .zip(&run.times)
        .filter(|(_, t)| **t >= residual_from)
        .fold(0.0, |m: f64, (&r, _)| m.max(r));
    let (total_mass, moving_mass) = masses(robot);
    Ok(DesignSummary {
        name: name.to_string(),
        robot: robot.name().to_string(),
        total_mass,
        moving_mass,
        frequencies_hz,
        peak_error: AxisErrors::of(&deviations),
        residual_error: AxisErrors::of(residual),
        peak_rotation_error,
        residual_rotation_error,
        peak_torques,
        driven: maneuver
            .drives
            .iter()
            .filter(|(j, _)| robot.joint(j).is_some())
            .map(|(j, _)| j.clone())
            .collect(),
        times: run.times,
        deviations,
    })
}

/// The total mass and the moving mass (kg): a link is moving when a moving joint lies on its path to the
/// root.
fn masses(robot: &RobotDescription) -> (f64, f64) {
    let info = RobotInfo::new(robot);
    let g = robot.graph();
    let mut moving = vec![false; robot.links().len()];
    for &l in g.order() {
        if let Some(j) = g.parent_joint(l) {
            let jd = &robot.joints()[j];
            let parent = robot.links().iter().position(|x| x.name == jd.parent);
            moving[l] = jd.kind.is_actuated() || parent.is_some_and(|p| moving[p]);
        }
    }
    let moving_mass = robot
        .links()
        .iter()
        .zip(&moving)
        .filter(|(_, m)| **m)
        .filter_map(|(l, _)| info.links.iter().find(|i| i.name == l.name))
        .map(|i| i.mass)
        .sum();
    (info.total_mass, moving_mass)
}

impl Comparison {
    /// Every joint that moves in at least one design, in first-seen order.
    fn joints(&self) -> Vec<&str> {
        let mut joints: Vec<&str> = Vec::new();
        for d in &self.designs {
            for (j, _) in &d.peak_torques {
                if !joints.contains(&j.as_str()) {
                    joints.push(j);
                }
            }
        }
        joints
    }

    /// The table: one column per design, one row per figure (mm for the end-point errors).
    pub fn to_text(&self) -> String {
        let mut rows: Vec<(String, Vec<String>)> = Vec::new();
        let cells = |f: &dyn Fn(&DesignSummary) -> String| self.designs.iter().map(f).collect();
        rows.push(("robot".into(), cells(&|d| d.robot.clone())));
        rows.push(("driven joints".into(), cells(&|d| d.driven.join(" "))));
        rows.push((
            "total mass (kg)".into(),
            cells(&|d| format!("{:.4}", d.total_mass)),
        ));
        rows.push((
            "moving mass (kg)".into(),
            cells(&|d| format!("{:.4}", d.moving_mass)),
        ));
        let count = self.designs[0].frequencies_hz.len();
        for k in 0..count {
            rows.push((
                format!("f{} (Hz)", k + 1),
                cells(&|d| format!("{:.3}", d.frequencies_hz[k])),
            ));
        }
        let mm = |v: f64| format!("{:.3}", v * 1e3);
        for (label, pick) in [
            (
                "peak",
                (|d: &DesignSummary| d.peak_error) as fn(&DesignSummary) -> AxisErrors,
            ),
            ("residual", |d: &DesignSummary| d.residual_error),
        ] {
            for (axis, get) in [
                ("|d|", (|e: AxisErrors| e.norm) as fn(AxisErrors) -> f64),
                ("x", |e: AxisErrors| e.x),
                ("y", |e: AxisErrors| e.y),
                ("z (vertical)", |e: AxisErrors| e.z),
                ("horizontal", |e: AxisErrors| e.horizontal),
            ] {
                rows.push((
                    format!("{label} error {axis} (mm)"),
                    cells(&|d| mm(get(pick(d)))),
                ));
            }
        }
        let mrad = |v: f64| format!("{:.3}", v * 1e3);
        rows.push((
            "peak orientation error (mrad)".into(),
            cells(&|d| mrad(d.peak_rotation_error)),
        ));
        rows.push((
            "residual orientation error (mrad)".into(),
            cells(&|d| mrad(d.residual_rotation_error)),
        ));
        for joint in self.joints() {
            rows.push((
                format!("peak |tau| {joint} (N m)"),
                cells(&|d| {
                    d.peak_torques
                        .iter()
                        .find(|(j, _)| j == joint)
                        .map_or("-".into(), |(_, t)| format!("{t:.4}"))
                }),
            ));
        }
        let label_width = rows
            .iter()
            .map(|(l, _)| l.chars().count())
            .max()
            .unwrap_or(0);
        let widths: Vec<usize> = (0..self.designs.len())
            .map(|c| {
                rows.iter()
                    .map(|(_, v)| v[c].chars().count())
                    .chain([self.designs[c].name.chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let mut s = String::new();
        let line = |s: &mut String, label: &str, values: &[String]| {
            s.push_str(&format!("{label:<label_width$}"));
            for (v, w) in values.iter().zip(&widths) {
                s.push_str(&format!("  {v:>w$}"));
            }
            s.push('\n');
        };
        let names: Vec<String> = self.designs.iter().map(|d| d.name.clone()).collect();
        line(&mut s, "", &names);
        for (label, values) in &rows {
            line(&mut s, label, values);
        }
        s.push_str(&format!(
            "end-point error d = p - p_rigid in the root frame; residual over t >= {} s; moving joints \
             not driven are held at 0 unless left free\n",
            self.residual_from
        ));
        s
    }

    /// JSON: `{residual_from, designs: [{name, robot, total_mass, moving_mass, frequencies_hz,
    /// peak_error: {norm, x, y, z, horizontal}, residual_error: {…}, peak_rotation_error,
    /// residual_rotation_error, peak_torques: {JOINT: τ}}]}`
    /// (SI units).
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        let designs: Vec<_> = self
            .designs
            .iter()
            .map(|d| {
                let torques: serde_json::Map<String, serde_json::Value> = d
                    .peak_torques
                    .iter()
                    .map(|(j, t)| (j.clone(), json!(t)))
                    .collect();
                json!({
                    "name": d.name,
                    "robot": d.robot,
                    "total_mass": d.total_mass,
                    "moving_mass": d.moving_mass,
                    "driven": d.driven,
                    "frequencies_hz": d.frequencies_hz,
                    "peak_error": d.peak_error.to_json(),
                    "residual_error": d.residual_error.to_json(),
                    "peak_rotation_error": d.peak_rotation_error,
                    "residual_rotation_error": d.residual_rotation_error,
                    "peak_torques": torques,
                })
            })
            .collect();
        json!({"residual_from": self.residual_from, "designs": designs})
    }

    /// The overlaid end-point error histories: one panel for the horizontal deviation √(d_x² + d_y²) and
    /// one for the vertical d_z, a curve per design.
    ///
    /// # Errors
    /// [`PlotError`](crate::plot::PlotError) if the figure cannot be written; the designs share the
    /// maneuver's output times, so their curves share one time axis.
    pub fn plot(&self, path: &std::path::Path) -> Result<(), crate::plot::PlotError> {
        use crate::plot::{Panel, plot_panels};
        let series = |f: fn(&Vector3<f64>) -> f64| {
            self.designs
                .iter()
                .map(|d| (d.name.clone(), d.deviations.iter().map(f).collect()))
                .collect()
        };
        let panels = [
            Panel {
                y_label: "horizontal end-point error (m)".into(),
                series: series(|d| d.x.hypot(d.y)),
                references: Vec::new(),
            },
            Panel {
                y_label: "vertical end-point error d_z (m)".into(),
                series: series(|d| d.z),
                references: Vec::new(),
            },
        ];
        plot_panels(
            path,
            "End-point error against the rigid pose",
            &self.designs[0].times,
            &panels,
        )
    }
}
