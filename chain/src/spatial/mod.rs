//! Spatial algebra shared by the algorithms: the spatial inertia of a body or subtree, the transport of a
//! wrench to an outer frame, and hand-written 3×3 kernels on a generic scalar ([`kernels`]).

pub(crate) mod kernels;

use flexlink::Scalar;
use nalgebra::{Matrix3, Vector3};

/// A spatial inertia in (mass, first moment, inertia about the origin) form, body frame.
#[derive(Debug, Clone)]
pub(crate) struct SpatialInertia<S> {
    /// Mass (kg).
    pub mass: S,
    /// First moment h = ∫ρ dm (kg·m).
    pub first_moment: Vector3<S>,
    /// Inertia about the origin (kg·m²).
    pub inertia: Matrix3<S>,
}

impl<S: Scalar> SpatialInertia<S> {
    pub(crate) fn zero() -> Self {
        Self {
            mass: S::zero(),
            first_moment: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// The wrench I·[v; ω] = [m v + ω×h; h×v + I ω].
    pub(crate) fn apply(&self, v: &Vector3<S>, w: &Vector3<S>) -> (Vector3<S>, Vector3<S>) {
        (
            v * self.mass.clone() + w.cross(&self.first_moment),
            self.first_moment.cross(v) + &self.inertia * w,
        )
    }

    /// Xᵀ I X: this inertia expressed at the parent's origin in the parent's frame, for a body at position
    /// `r` with rotation `rot` (body → parent).
    pub(crate) fn to_outer_frame(&self, rot: &Matrix3<S>, r: &Vector3<S>) -> Self {
        let h = rot * &self.first_moment;
        // R I Rᵀ, symmetric: A = R I, then the upper triangle of A Rᵀ.
        let a = rot * &self.inertia;
        let rh2 = r.dot(&h) * 2.0;
        let mr = r * self.mass.clone();
        let mrr = r.dot(&mr);
        let mut inertia = Matrix3::zeros();
        for i in 0..3 {
            for j in i..3 {
                let mut x = a[(i, 0)].clone() * &rot[(j, 0)]
                    + a[(i, 1)].clone() * &rot[(j, 1)]
                    + a[(i, 2)].clone() * &rot[(j, 2)]
                    - h[i].clone() * &r[j]
                    - r[i].clone() * &h[j]
                    - mr[i].clone() * &r[j];
                if i == j {
                    x += rh2.clone() + &mrr;
                } else {
                    inertia[(j, i)] = x.clone();
                }
                inertia[(i, j)] = x;
            }
        }
        Self {
            mass: self.mass.clone(),
            first_moment: h + mr,
            inertia,
        }
    }

    pub(crate) fn add(&mut self, other: &Self) {
        self.mass += other.mass.clone();
        self.first_moment += &other.first_moment;
        self.inertia += &other.inertia;
    }
}

/// A wrench (f, n) at a body's origin in its frame, expressed at an outer frame's origin in that frame
/// (root coordinates here, the parent's frame in [`crate::mass_matrix_body_frames`]): (R f, R n + p × R f)
/// for the body's pose (R, p) in the outer frame.
pub(crate) fn wrench_to_outer<S: Scalar>(
    rot: &Matrix3<S>,
    pos: &Vector3<S>,
    f: &Vector3<S>,
    n: &Vector3<S>,
) -> (Vector3<S>, Vector3<S>) {
    let fr = rot * f;
    let nr = rot * n + pos.cross(&fr);
    (fr, nr)
}
