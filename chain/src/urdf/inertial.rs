//! A link's `<inertial>`: its mass and inertia tensor checked for physics, and the rule for a rigid link's
//! non-physical tensor (`docs/urdf-extension.md`, "Loading existing URDF files").
//!
//! A rigid body's rotational inertia about its centre of mass is I = tr(Σ)·1 − Σ, with Σ = ∫ r rᵀ dm the
//! second moment of its mass, which is positive semidefinite. So a physical tensor has principal moments
//! that are non-negative and meet the triangle inequality (each principal second moment of mass
//! Σᵢ = (e_j + e_k − e_i)/2 ≥ 0). A rigid link's tensor that is not is accepted with a warning: kept as written when positive semidefinite (the spatial inertia then is
//! too, so the mass matrix stays positive semidefinite, and standard URDF tools use the same numbers),
//! otherwise replaced by [`nearest_physical`]. A flexible link's `<inertial>` is its rigid limit, read by
//! `flexible_inertial` instead: what it leaves beside the beam must be a rigid body, or the load fails.

use super::positions::{child_element, line, non_physical};
use crate::model::description::{Inertial, Origin};
use crate::model::error::{LoadError, Owner};
use crate::model::warning::{InertiaRepair, LoadWarning};
use nalgebra::{Matrix3, Vector3};
use roxmltree::{Document, Node};

/// The inertial data of a link (none without `<inertial>`): a non-negative, finite mass and, for a massive
/// body, a positive-definite inertia tensor whose principal moments meet the triangle inequality. A rigid
/// link that breaks this gets a warning pushed on `warnings` and the repair of the module's rule.
pub(super) fn inertial_of(
    doc: &Document,
    node: Node,
    l: &urdf_rs::Link,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Option<Inertial>, LoadError> {
    let Some(Written {
        mut inertial,
        mass_line,
        inertia_line,
    }) = written(doc, node, l)
    else {
        return Ok(None);
    };
    let m = inertial.mass;
    if !(m.is_finite() && m >= 0.0) {
        return Err(non_physical(
            "mass",
            &Owner(Some(("link", l.name.clone()))),
            "value",
            m,
            "the mass must be non-negative and finite",
            mass_line,
        ));
    }
    let t = &mut inertial.inertia;
    if m == 0.0 {
        if t.iter().any(|v| *v != 0.0) {
            let repair = repair(t, m);
            warnings.push(LoadWarning::MasslessRotaryInertia {
                link: l.name.clone(),
                repair,
                line: inertia_line,
            });
        }
    } else if let Some(reason) = non_physical_reason(t) {
        let repair = repair(t, m);
        warnings.push(LoadWarning::NonPhysicalInertia {
            link: l.name.clone(),
            reason,
            repair,
            line: inertia_line,
        });
    }
    Ok(Some(inertial))
}

/// A link's `<inertial>` as written (checked only as numbers, `check_standard_values`), with the lines of
/// its `<mass>` and `<inertia>` (the `<inertial>`'s own line where one is missing).
pub(super) struct Written {
    pub(super) inertial: Inertial,
    pub(super) mass_line: u32,
    pub(super) inertia_line: u32,
}

/// Link `l`'s `<inertial>` as written; `None` without one.
pub(super) fn written(doc: &Document, node: Node, l: &urdf_rs::Link) -> Option<Written> {
    let el = child_element(node, "inertial")?;
    let ln = line(doc, el);
    let i = &l.inertial;
    Some(Written {
        inertial: Inertial {
            origin: Origin {
                xyz: *i.origin.xyz,
                rpy: *i.origin.rpy,
            },
            mass: i.mass.value,
            inertia: [
                i.inertia.ixx,
                i.inertia.ixy,
                i.inertia.ixz,
                i.inertia.iyy,
                i.inertia.iyz,
                i.inertia.izz,
            ],
        },
        mass_line: child_element(el, "mass").map_or(ln, |n| line(doc, n)),
        inertia_line: child_element(el, "inertia").map_or(ln, |n| line(doc, n)),
    })
}

fn matrix(t: &[f64; 6]) -> Matrix3<f64> {
    Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5])
}

/// Why no rigid body of positive mass has the tensor `t`, or `None` when one has: its principal moments
/// must be positive and meet the triangle inequality (to 1e-9 of their sum).
fn non_physical_reason(t: &[f64; 6]) -> Option<String> {
    let eig = matrix(t).symmetric_eigenvalues();
    let (e0, e1, e2) = (eig[0], eig[1], eig[2]);
    let tol = 1e-9 * (e0.abs() + e1.abs() + e2.abs());
    let pd = e0 > 0.0 && e1 > 0.0 && e2 > 0.0;
    let triangle = e0 + e1 >= e2 - tol && e1 + e2 >= e0 - tol && e0 + e2 >= e1 - tol;
    if pd && triangle {
        None
    } else if pd {
        Some(
            "the principal moments violate the triangle inequality (no rigid body has them)".into(),
        )
    } else {
        Some(format!(
            "the inertia tensor is not positive definite (principal moments {e0:.3e}, {e1:.3e}, {e2:.3e})"
        ))
    }
}

/// The rule for a rigid link's non-physical tensor of a body of mass `m`: kept when positive semidefinite
/// to rounding, else replaced in place by [`nearest_physical`]. To rounding: no principal moment below
/// −1e-12 times the largest magnitude, or below −m·(1 µm)² (an exported tensor that is zero but for
/// rounding noise, a moment no measurement resolves).
fn repair(t: &mut [f64; 6], m: f64) -> InertiaRepair {
    let eig = matrix(t).symmetric_eigenvalues();
    let scale = eig.iter().fold(0.0_f64, |a, e| a.max(e.abs()));
    let tol = (1e-12 * scale).max(m * 1e-12);
    if eig.iter().all(|e| *e >= -tol) {
        InertiaRepair::Kept
    } else {
        *t = nearest_physical(t);
        InertiaRepair::Projected(*t)
    }
}

/// The physical tensor nearest to `t`: the projection of the second moment of mass Σ = tr(I)/2·1 − I onto
/// the positive-semidefinite matrices (its negative principal values set to zero, its principal axes
/// kept), mapped back by I = tr(Σ)·1 − Σ. This is the Frobenius-nearest physical mass distribution; its
/// principal moments are non-negative and meet the triangle inequality.
pub(crate) fn nearest_physical(t: &[f64; 6]) -> [f64; 6] {
    let eigen = matrix(t).symmetric_eigen();
    let e = eigen.eigenvalues;
    let half_trace = 0.5 * e.sum();
    let sigma = Vector3::from_fn(|i, _| (half_trace - e[i]).max(0.0));
    let moments = Vector3::from_fn(|i, _| sigma.sum() - sigma[i]);
    let v = eigen.eigenvectors;
    let m = v * Matrix3::from_diagonal(&moments) * v.transpose();
    [
        m[(0, 0)],
        m[(0, 1)],
        m[(0, 2)],
        m[(1, 1)],
        m[(1, 2)],
        m[(2, 2)],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A physical tensor is its own projection (Σ is already positive semidefinite).
    #[test]
    fn physical_tensor_is_unchanged() {
        let t = [2.0, 0.1, -0.2, 3.0, 0.05, 4.0];
        let p = nearest_physical(&t);
        for (a, b) in t.iter().zip(&p) {
            assert!((a - b).abs() < 1e-14, "{t:?} -> {p:?}");
        }
    }

    /// diag(−1, 2, 2): Σ = diag(2.5, −0.5, −0.5) clips to diag(2.5, 0, 0), so I = diag(0, 2.5, 2.5), a thin
    /// rod along x (hand computation from I = tr(Σ)·1 − Σ).
    #[test]
    fn indefinite_tensor_becomes_a_rod() {
        let p = nearest_physical(&[-1.0, 0.0, 0.0, 2.0, 0.0, 2.0]);
        let want = [0.0, 0.0, 0.0, 2.5, 0.0, 2.5];
        for (a, b) in p.iter().zip(&want) {
            assert!((a - b).abs() < 1e-14, "{p:?}");
        }
        assert!(
            non_physical_reason(&p).is_some(),
            "a rod is at the boundary"
        );
    }
}
