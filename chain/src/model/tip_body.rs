//! What a flexible link's tip carries, for its shape set (`docs/urdf-extension.md`, `basis` and
//! `corrections`; `docs/model.md` §3.8): the tip body of a clamped-tip-mass eigenproblem and the interior
//! stations of the `joints` correction shapes.
//!
//! The **tip body** is everything outboard of the joints mounted at the beam's tip station, at the
//! reference pose: every joint coordinate zero, every flexible link undeformed and counted as a rigid
//! slender bar (mass ρAL, centre of mass at L/2, transverse inertia ρAL³/3 about its clamp; the
//! Euler-Bernoulli beam has no section rotary inertia, a twisting one its polar inertia ρI_pL). Its mass m,
//! first moment s = m·c_x along the beam axis and inertias J_zz (w plane) and J_yy (v plane) about the tip
//! point enter the bending eigenproblem, J_xx about the beam axis the twist's (`docs/model.md` §9.3). The
//! off-axis parts (c_y, c_z, products of inertia) do not: flexlink's tip condition has none. The basis
//! only shapes the coordinates; the dynamics use the actual bodies and stay exact for any basis.

use crate::model::attachment::Moments;
use crate::model::chain_model::{rigid_inertia, rpy_matrix};
use crate::model::description::{BeamDescription, JointDescription, LinkDescription};
use crate::model::graph::KinematicGraph;
use flexlink::TipBody;
use nalgebra::{Matrix3, Vector3};

/// Mass (kg), first moment (kg·m) and inertia about the frame origin (kg·m²) of a set of rigid bodies, in
/// one frame.
#[derive(Debug, Clone, Copy)]
struct MassProperties {
    mass: f64,
    first_moment: Vector3<f64>,
    inertia: Matrix3<f64>,
}

impl MassProperties {
    fn zero() -> Self {
        Self {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    fn add(&mut self, other: &Self) {
        self.mass += other.mass;
        self.first_moment += other.first_moment;
        self.inertia += other.inertia;
    }

    /// The same bodies seen from a frame in which this one sits at `p` with rotation `r`: with s' = R s,
    /// J_O = R J Rᵀ + m(|p|²𝟙 − ppᵀ) + 2(p·s')𝟙 − ps'ᵀ − s'pᵀ (parallel axes with a first moment).
    fn moved(&self, r: &Matrix3<f64>, p: &Vector3<f64>) -> Self {
        let s = r * self.first_moment;
        let eye = Matrix3::identity();
        let inertia = r * self.inertia * r.transpose()
            + (eye * p.norm_squared() - p * p.transpose()) * self.mass
            + eye * (2.0 * p.dot(&s))
            - p * s.transpose()
            - s * p.transpose();
        Self {
            mass: self.mass,
            first_moment: s + p * self.mass,
            inertia,
        }
    }
}

/// A link's own mass properties in its frame: its `<inertial>` plus its beam as a rigid slender bar.
fn own(link: &LinkDescription, beam: Option<&BeamDescription>) -> MassProperties {
    let (mass, first_moment, inertia) = rigid_inertia(link.inertial.as_ref());
    let mut m = MassProperties {
        mass,
        first_moment,
        inertia,
    };
    if let Some(b) = beam {
        let bar = Moments::of_beam(b);
        m.add(&MassProperties {
            mass: bar.mass,
            first_moment: bar.first,
            inertia: bar.inertia,
        });
    }
    m
}

/// The mass properties of link `link` and everything outboard of it, in its frame, at the reference pose.
fn subtree(
    links: &[LinkDescription],
    beams: &[Option<BeamDescription>],
    joints: &[JointDescription],
    graph: &KinematicGraph,
    index: &dyn Fn(&str) -> Option<usize>,
    link: usize,
) -> MassProperties {
    let mut m = own(&links[link], beams[link].as_ref());
    for ji in graph.child_joints(link) {
        let j = &joints[ji];
        if let Some(child) = index(&j.child) {
            let c = subtree(links, beams, joints, graph, index, child);
            m.add(&c.moved(&rpy_matrix(j.origin.rpy), &Vector3::from(j.origin.xyz)));
        }
    }
    m
}

/// `true` if station `x` (m) is the clamp of the beam, to the loader's tolerance.
fn at_clamp(x: f64, length: f64) -> bool {
    x.abs() <= 1e-9 * length.max(1.0)
}

/// What a beam's tip carries, for its loaded shape sets: the bending eigenproblem's [`TipBody`] and the
/// inertia about the beam axis through the tip point (kg·m²) of the twist's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct TipLoad {
    pub(crate) body: TipBody,
    pub(crate) axial_inertia: f64,
}

/// The tip body of flexible link `link` (an index into `links`, whose beam has length L): everything
/// outboard of the joints mounted at its tip station, at the reference pose, about the tip point in the
/// beam's frame; see the module docs. Zero when the tip carries nothing.
pub(crate) fn tip_body(
    links: &[LinkDescription],
    beams: &[Option<BeamDescription>],
    joints: &[JointDescription],
    graph: &KinematicGraph,
    link: usize,
) -> TipLoad {
    let Some(beam) = &beams[link] else {
        return TipLoad::default();
    };
    let index = |name: &str| links.iter().position(|l| l.name == name);
    let mut total = MassProperties::zero();
    for ji in graph.child_joints(link) {
        let j = &joints[ji];
        if !beam.is_tip_station(j.origin.xyz[0]) {
            continue;
        }
        if let Some(child) = index(&j.child) {
            let c = subtree(links, beams, joints, graph, &index, child);
            let p = Vector3::from(j.origin.xyz) - Vector3::new(beam.length, 0.0, 0.0);
            total.add(&c.moved(&rpy_matrix(j.origin.rpy), &p));
        }
    }
    TipLoad {
        body: TipBody {
            mass: total.mass,
            first_moment: total.first_moment.x,
            inertia_w: total.inertia[(2, 2)],
            inertia_v: total.inertia[(1, 1)],
        },
        axial_inertia: total.inertia[(0, 0)],
    }
}

/// The distinct stations (m, ascending) strictly inside the beam `beam` of link `link_name`
/// at which its child joints are mounted: the interior stations of the `joints` corrections.
pub(crate) fn joint_stations(
    joints: &[JointDescription],
    link_name: &str,
    beam: &BeamDescription,
) -> Vec<f64> {
    let mut v: Vec<f64> = joints
        .iter()
        .filter(|j| j.parent == link_name)
        .map(|j| j.origin.xyz[0])
        .filter(|&x| !beam.is_tip_station(x) && !at_clamp(x, beam.length))
        .collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}
