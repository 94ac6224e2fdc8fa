//! A flexible link's standard `<inertial>` and its split (`docs/urdf-extension.md`, "The standard
//! `<inertial>` of a flexible link"; `docs/model.md` §6.6).
//!
//! The standard `<inertial>` of a flexible link is the link's **rigid limit**: the rigid-body inertia of the
//! whole link (beam and whatever is rigidly part of it) about the link frame, as every URDF tool reads it.
//! flexrobot splits it into the beam's own part, which the beam model carries as a slender bar (mass ρAL,
//! centre of mass at L/2 on the link's x, transverse inertia ρAL³/3 about the clamp, and the sections' polar
//! inertia ρI_pL about the axis when the beam twists), and the **attachment**: the remainder, a rigid body
//! in the link frame. Both sides are summed and subtracted as moments about the link origin in the link's
//! axes (mass m, first moment h = m c, inertia I_O = R I_c Rᵀ + m(|c|²𝟙 − c cᵀ)).

use crate::model::chain_model::rigid_inertia;
use crate::model::description::{BeamDescription, Inertial, Origin};
use nalgebra::{Matrix3, Vector3};

/// Relative tolerance of the split (`docs/urdf-extension.md`): a remainder whose mass, first moment and
/// inertia about the link origin are each within this fraction of the link's own magnitudes (the total's
/// and the beam's together) is no attachment; a remainder's principal moments may fall below zero, or
/// below the triangle inequality, by this fraction of the link's inertia scale.
pub const SPLIT_TOLERANCE: f64 = 1e-9;

/// Mass (kg), first moment (kg·m) and inertia about the link origin (kg·m²), in the link's axes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Moments {
    pub(crate) mass: f64,
    pub(crate) first: Vector3<f64>,
    pub(crate) inertia: Matrix3<f64>,
}

impl Moments {
    fn of(inertial: &Inertial) -> Self {
        let (mass, first, inertia) = rigid_inertia(Some(inertial));
        Self {
            mass,
            first,
            inertia,
        }
    }

    /// The beam as the model carries it in its rigid limit: a slender bar of mass ρAL along the link's x
    /// from 0 to L (first moment ρAL²/2, transverse inertia ρAL³/3 about the origin; the Euler-Bernoulli beam
    /// has no section rotary inertia), and the sections' polar inertia ρI_pL about the axis when the beam
    /// twists (a torsion-free beam's sections carry none, `docs/model.md` §9.2).
    pub(crate) fn of_beam(b: &BeamDescription) -> Self {
        let bar = b.density * b.section().area * b.length;
        let j = bar * b.length * b.length / 3.0;
        let polar = if b.modes_t > 0 {
            b.density
                * b.polar_moment
                    .unwrap_or_else(|| b.section().i_y + b.section().i_z)
                * b.length
        } else {
            0.0
        };
        Self {
            mass: bar,
            first: Vector3::new(bar * b.length / 2.0, 0.0, 0.0),
            inertia: Matrix3::from_diagonal(&Vector3::new(polar, j, j)),
        }
    }

    /// As an `<inertial>`: centre of mass c = h/m, inertia about it I_c = I_O − m(|c|²𝟙 − c cᵀ) in the link's
    /// axes (rpy 0). A massless set (the sections' polar inertia alone) keeps I_O at the origin.
    fn inertial(&self) -> Inertial {
        let (c, ic) = if self.mass > 0.0 {
            let c = self.first / self.mass;
            let ic = self.inertia
                - (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * self.mass;
            (c, ic)
        } else {
            (Vector3::zeros(), self.inertia)
        };
        // The symmetric part, entry by entry (the subtraction keeps symmetry up to rounding).
        let s = |i: usize, j: usize| 0.5 * (ic[(i, j)] + ic[(j, i)]);
        Inertial {
            origin: Origin {
                xyz: [c.x, c.y, c.z],
                rpy: [0.0; 3],
            },
            mass: self.mass,
            inertia: [s(0, 0), s(0, 1), s(0, 2), s(1, 1), s(1, 2), s(2, 2)],
        }
    }
}

/// The attachment of a twisting beam's link once the beam is made rigid in torsion too
/// ([`crate::RobotDescription::rigid_limit`]): a torsion-free beam's sections carry no polar inertia, so the
/// sections' ρI_pL about the beam axis joins the attachment, and the link keeps its rigid-body inertia.
/// A beam that does not twist keeps its attachment.
pub(crate) fn torsion_free_attachment(
    beam: &BeamDescription,
    attachment: Option<&Inertial>,
) -> Option<Inertial> {
    let polar = Moments::of_beam(beam).inertia[(0, 0)];
    if beam.modes_t == 0 || polar == 0.0 {
        return attachment.copied();
    }
    let mut m = attachment.map_or(
        Moments {
            mass: 0.0,
            first: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        },
        Moments::of,
    );
    m.inertia[(0, 0)] += polar;
    Some(m.inertial())
}

/// Why a flexible link's `<inertial>` minus its beam is not a rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum AttachmentProblem {
    /// The remainder's mass is negative: the `<inertial>` weighs less than the beam.
    NegativeMass {
        /// The remainder's mass (kg).
        mass: f64,
        /// The beam's own mass ρAL (kg).
        beam_mass: f64,
    },
    /// The remainder has no mass but a first moment or a rotary inertia.
    Massless,
    /// The remainder's inertia about its centre of mass is not positive semidefinite.
    NotPositive {
        /// Its principal moments (kg·m²), ascending.
        moments: [f64; 3],
    },
    /// The remainder's principal moments violate the triangle inequality (no rigid body has them).
    Triangle {
        /// Its principal moments (kg·m²), ascending.
        moments: [f64; 3],
    },
}

impl std::fmt::Display for AttachmentProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NegativeMass { mass, beam_mass } => write!(
                f,
                "a negative mass, {mass:.6e} kg (the beam alone has {beam_mass:.6e} kg)"
            ),
            Self::Massless => write!(f, "no mass but a first moment or rotary inertia"),
            Self::NotPositive { moments: [a, b, c] } => write!(
                f,
                "an inertia that is not positive semidefinite (principal moments {a:.3e}, {b:.3e}, {c:.3e} kg·m²)"
            ),
            Self::Triangle { moments: [a, b, c] } => write!(
                f,
                "principal moments {a:.3e}, {b:.3e}, {c:.3e} kg·m² that violate the triangle inequality"
            ),
        }
    }
}

/// The standard `<inertial>` of a flexible link: its beam's rigid limit plus the attachment, if any
/// (module docs). Centre of mass as origin, inertia in the link's axes.
pub fn link_rigid_limit(beam: &BeamDescription, attachment: Option<&Inertial>) -> Inertial {
    let mut m = Moments::of_beam(beam);
    if let Some(a) = attachment {
        let a = Moments::of(a);
        m.mass += a.mass;
        m.first += a.first;
        m.inertia += a.inertia;
    }
    m.inertial()
}

/// The attachment of a flexible link whose standard `<inertial>` is `total`: `total` minus the beam's rigid
/// limit (module docs), `None` when that is zero to [`SPLIT_TOLERANCE`].
///
/// # Errors
/// [`AttachmentProblem`] when the remainder is not a rigid body: a negative mass, no mass with a first
/// moment or rotary inertia, an inertia about its centre of mass that is not positive semidefinite, or
/// principal moments that violate the triangle inequality (each beyond the tolerance).
pub fn split_attachment(
    beam: &BeamDescription,
    total: &Inertial,
) -> Result<Option<Inertial>, AttachmentProblem> {
    let t = Moments::of(total);
    let b = Moments::of_beam(beam);
    let r = Moments {
        mass: t.mass - b.mass,
        first: t.first - b.first,
        inertia: t.inertia - b.inertia,
    };
    let eps = SPLIT_TOLERANCE;
    let trace = |m: &Matrix3<f64>| m[(0, 0)].abs() + m[(1, 1)].abs() + m[(2, 2)].abs();
    let mass_scale = t.mass.abs() + b.mass;
    let first_scale = t.first.norm() + b.first.norm();
    let inertia_scale = trace(&t.inertia) + trace(&b.inertia);
    let massless = r.mass.abs() <= eps * mass_scale;
    let no_first = r.first.norm() <= eps * first_scale;
    let no_inertia = r.inertia.abs().max() <= eps * inertia_scale;
    if massless && no_first && no_inertia {
        return Ok(None);
    }
    if r.mass < 0.0 && !massless {
        return Err(AttachmentProblem::NegativeMass {
            mass: r.mass,
            beam_mass: b.mass,
        });
    }
    if massless {
        return Err(AttachmentProblem::Massless);
    }
    let a = r.inertial();
    let t6 = a.inertia;
    let ic = Matrix3::new(
        t6[0], t6[1], t6[2], t6[1], t6[3], t6[4], t6[2], t6[4], t6[5],
    );
    let mut e: Vec<f64> = ic.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    let moments = [e[0], e[1], e[2]];
    let tol = eps * inertia_scale;
    if e[0] < -tol {
        return Err(AttachmentProblem::NotPositive { moments });
    }
    if e[0] + e[1] < e[2] - tol {
        return Err(AttachmentProblem::Triangle { moments });
    }
    Ok(Some(a))
}
