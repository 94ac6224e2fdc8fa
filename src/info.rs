//! The `flexrobot info` report: tree, coordinates, masses and natural frequencies of a loaded robot.

use chain::{CoordinateKind, RobotDescription};
use serde::Serialize;
use std::fmt::Write as _;

/// A robot summary, printable as text or serialisable as JSON.
#[derive(Debug, Clone, Serialize)]
pub struct RobotInfo {
    /// Robot name.
    pub name: String,
    /// Total mass (kg).
    pub total_mass: f64,
    /// Links in depth-first order.
    pub links: Vec<LinkInfo>,
    /// Generalised coordinates in the documented order.
    pub coordinates: Vec<CoordinateInfo>,
    /// Sensor names.
    pub sensors: Vec<String>,
}

/// One link of the summary.
#[derive(Debug, Clone, Serialize)]
pub struct LinkInfo {
    /// Link name.
    pub name: String,
    /// Depth in the tree (root = 0).
    pub depth: usize,
    /// The joint connecting it to its parent, with its type (`motor (continuous)`), if any.
    pub joint: Option<String>,
    /// Mass (kg): rigid body plus beam.
    pub mass: f64,
    /// For a flexible link: its beam.
    pub beam: Option<BeamInfo>,
}

/// The flexible part of a link.
#[derive(Debug, Clone, Serialize)]
pub struct BeamInfo {
    /// Length (m).
    pub length: f64,
    /// Clamped-free natural frequencies of w (Hz).
    pub frequencies_w_hz: Vec<f64>,
    /// Clamped-free natural frequencies of v (Hz).
    pub frequencies_v_hz: Vec<f64>,
    /// Clamped-free natural frequencies of the twist, (2k − 1)π/(2L)·√(GJ/ρI_p) (Hz); absent for a beam
    /// rigid in torsion.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub frequencies_t_hz: Vec<f64>,
    /// The basis of the normal modes (`clamped-free`, `clamped-tip-mass`).
    pub basis: &'static str,
    /// The correction shapes (`none`, `tip`, `joints`).
    pub corrections: &'static str,
    /// The bending model's geometric order (`linear`, `nonlinear`: docs/model.md §2.8).
    pub curvature: &'static str,
    /// The joints mounted at the beam's tip station (what the tip carries).
    pub tip_joints: Vec<String>,
    /// What the retained shapes of w capture.
    pub truncation_w: Truncation,
    /// What the retained shapes of v capture.
    pub truncation_v: Truncation,
}

/// The clamped-free twist frequencies (2k − 1)π/(2L)·√(GJ/ρI_p) (Hz) of the beam's normal twist modes
/// (`docs/model.md` §9.3); empty for a beam rigid in torsion.
fn twist_hz(b: &chain::BeamDescription, f: &flexlink::FlexibleLink) -> Vec<f64> {
    let (Some(gj), Some(t)) = (f.torsional_stiffness(), f.twist_constants()) else {
        return Vec::new();
    };
    let speed = (gj / t.polar_inertia).sqrt();
    (1..=b.modes_t)
        .map(|k| {
            (2 * k - 1) as f64 * std::f64::consts::FRAC_PI_2 / b.length * speed
                / std::f64::consts::TAU
        })
        .collect()
}

/// What one plane's retained shapes capture of the exact clamped Euler-Bernoulli beam
/// (`docs/model.md` §3.8): the Rayleigh-Ritz fractions of the static tip compliance (1 with the tip
/// correction shapes) and the highest basis frequency.
#[derive(Debug, Clone, Serialize)]
pub struct Truncation {
    /// Shapes (coordinates) of the plane.
    pub shapes: usize,
    /// Fraction of the tip-force compliance L³/3EI captured, φ(L)ᵀK⁻¹φ(L)/(L³/3EI).
    pub tip_force_captured: f64,
    /// Fraction of the tip-moment compliance L/EI captured, φ'(L)ᵀK⁻¹φ'(L)/(L/EI).
    pub tip_moment_captured: f64,
    /// Highest basis frequency (Hz): the top normal mode's, or a correction shape's Ritz frequency; 0
    /// without shapes.
    pub highest_frequency_hz: f64,
}

impl Truncation {
    fn of(link: &flexlink::FlexibleLink, plane: flexlink::Plane) -> Self {
        let c = link.tip_compliance(plane);
        Self {
            shapes: link.shapes(plane),
            tip_force_captured: c.force_captured,
            tip_moment_captured: c.moment_captured,
            highest_frequency_hz: link
                .basis_frequencies(plane)
                .iter()
                .fold(0.0, |m: f64, w| m.max(*w))
                / std::f64::consts::TAU,
        }
    }

    /// The larger fraction of the tip compliance (force or moment) the plane leaves out; 0 for a plane
    /// without shapes (rigid by choice).
    pub fn left_out(&self) -> f64 {
        if self.shapes == 0 {
            0.0
        } else {
            (1.0 - self.tip_force_captured).max(1.0 - self.tip_moment_captured)
        }
    }
}

/// One generalised coordinate.
#[derive(Debug, Clone, Serialize)]
pub struct CoordinateInfo {
    /// Stable name.
    pub name: String,
    /// `joint` or `modal`.
    pub kind: &'static str,
    /// Unit (`rad`, `m`).
    pub unit: &'static str,
}

impl RobotInfo {
    /// Summarises a loaded robot. The beam frequencies are those of the bare clamped-free beam,
    /// ω_i = γ_i²√(EI/ρA), whatever basis the file selects.
    pub fn new(robot: &RobotDescription) -> Self {
        let g = &robot.graph();
        let mut depth = vec![0usize; robot.links().len()];
        let mut links = Vec::with_capacity(robot.links().len());
        for &l in g.order() {
            let joint = g.parent_joint(l).map(|j| {
                let jd = &robot.joints()[j];
                let pi = robot
                    .links()
                    .iter()
                    .position(|x| x.name == jd.parent)
                    .unwrap_or(0);
                depth[l] = depth[pi] + 1;
                format!("{} ({})", jd.name, jd.kind.as_str())
            });
            let ld = &robot.links()[l];
            let beam = ld.beam().zip(ld.flexible()).map(|(b, f)| {
                // The loader validated the mode counts (≤ MAX_MODES), so the basis exists.
                let hz = |n: usize, ei: f64| match flexlink::ModeBasis::clamped_free(b.length, n) {
                    Ok(basis) => {
                        let rho_a = b.density * b.section().area;
                        (0..n)
                            .map(|i| {
                                basis.gamma(i).powi(2) * (ei / rho_a).sqrt() / std::f64::consts::TAU
                            })
                            .collect()
                    }
                    Err(_) => Vec::new(),
                };
                let s = b.section();
                BeamInfo {
                    length: b.length,
                    frequencies_w_hz: hz(b.modes_w, b.youngs_modulus * s.i_z),
                    frequencies_v_hz: hz(b.modes_v, b.youngs_modulus * s.i_y),
                    frequencies_t_hz: twist_hz(b, f),
                    basis: match b.basis {
                        flexlink::BasisKind::ClampedTipMass => "clamped-tip-mass",
                        _ => "clamped-free",
                    },
                    corrections: b.corrections.name(),
                    curvature: if b.nonlinear_curvature {
                        "nonlinear"
                    } else {
                        "linear"
                    },
                    tip_joints: robot
                        .joints()
                        .iter()
                        .filter(|j| j.parent == ld.name && b.is_tip_station(j.origin.xyz[0]))
                        .map(|j| j.name.clone())
                        .collect(),
                    truncation_w: Truncation::of(f, flexlink::Plane::W),
                    truncation_v: Truncation::of(f, flexlink::Plane::V),
                }
            });
            links.push(LinkInfo {
                name: ld.name.clone(),
                depth: depth[l],
                joint,
                mass: ld.mass(),
                beam,
            });
        }
        let coordinates = g
            .coordinates()
            .iter()
            .map(|c| {
                let (kind, unit) = match c.kind {
                    CoordinateKind::Joint { joint } => (
                        "joint",
                        if robot.joints()[joint].kind == chain::JointKind::Prismatic {
                            "m"
                        } else {
                            "rad"
                        },
                    ),
                    CoordinateKind::Modal { .. } => ("modal", "m"),
                    CoordinateKind::Twist { .. } => ("twist", "rad"),
                };
                CoordinateInfo {
                    name: c.name.clone(),
                    kind,
                    unit,
                }
            })
            .collect();
        Self {
            name: robot.name().to_owned(),
            total_mass: robot.mass(),
            links,
            coordinates,
            sensors: robot
                .sensors()
                .iter()
                .map(|s| s.name().to_string())
                .collect(),
        }
    }

    /// A human-readable report.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "robot `{}`: {} links, {} coordinates, total mass {:.4} kg",
            self.name,
            self.links.len(),
            self.coordinates.len(),
            self.total_mass
        );
        let _ = writeln!(s, "\ntree:");
        for l in &self.links {
            let indent = "  ".repeat(l.depth + 1);
            let joint = l
                .joint
                .as_ref()
                .map(|j| format!(" via {j}"))
                .unwrap_or_default();
            let flex = if l.beam.is_some() { ", flexible" } else { "" };
            let _ = writeln!(s, "{indent}{}{joint}  [{:.4} kg{flex}]", l.name, l.mass);
        }
        let _ = writeln!(s, "\ncoordinates:");
        for (i, c) in self.coordinates.iter().enumerate() {
            let _ = writeln!(s, "  {i:>3}  {:<24} {} ({})", c.name, c.kind, c.unit);
        }
        for l in self.links.iter().filter(|l| l.beam.is_some()) {
            if let Some(b) = &l.beam {
                let fmt = |v: &[f64]| {
                    v.iter()
                        .map(|f| format!("{f:.4}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                let _ = writeln!(
                    s,
                    "\nflexible link `{}` (L = {} m), clamped-free natural frequencies:",
                    l.name, b.length
                );
                let _ = writeln!(s, "  w (along y, EI_z): [{}] Hz", fmt(&b.frequencies_w_hz));
                let _ = writeln!(s, "  v (along z, EI_y): [{}] Hz", fmt(&b.frequencies_v_hz));
                if !b.frequencies_t_hz.is_empty() {
                    let _ = writeln!(s, "  t (twist, GJ):     [{}] Hz", fmt(&b.frequencies_t_hz));
                }
                let _ = writeln!(
                    s,
                    "  basis {}, corrections {}, curvature {}; static tip compliance captured by the shapes:",
                    b.basis, b.corrections, b.curvature
                );
                for (tag, t) in [("w", &b.truncation_w), ("v", &b.truncation_v)] {
                    let _ = writeln!(
                        s,
                        "  {tag}: {} shapes, force {:.6}, moment {:.6}, highest frequency {:.4} Hz",
                        t.shapes,
                        t.tip_force_captured,
                        t.tip_moment_captured,
                        t.highest_frequency_hz
                    );
                }
            }
        }
        if !self.sensors.is_empty() {
            let _ = writeln!(s, "\nsensors: {}", self.sensors.join(", "));
        }
        s
    }
}
