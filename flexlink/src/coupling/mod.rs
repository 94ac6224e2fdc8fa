//! The second-order terms that the twist and an offset tip body add to a link (`docs/model.md` §9): the
//! sections' polar inertia turning with the twisted, tilted sections (`sections`) and the tip body's first
//! moment, its inertia about the tip point and its turning with the twist (`tip_body`).
//!
//! Both are kinetic energies of bodies whose configuration is a function of the modal coordinates
//! η = [q; p; r], truncated at second order in η. Under a base frame turning with ω (frame (3)
//! components), such an energy and the gravity potential take one canonical form,
//!
//! ```text
//! T_c = ½η̇ᵀM_cη̇ + η̇ᵀ[B(ω)η + b(ω)] + ½ηᵀK(ω)η + k(ω)ᵀη + ½ωᵀT₀ω,
//! V_c = −g·σ(η),   σ(η) = σ₀ + G₁η + ½[ηᵀG₂,ᵢη]ᵢ,
//! ```
//!
//! with b, B linear in ω (b(ω) = Σᵢωᵢbᵢ, B(ω) = Σᵢωᵢ Bᵢ) and K, k quadratic (K(ω) = Σᵢⱼωᵢωⱼ Kᵢⱼ); σ is the
//! tip body's first moment about the tip point in frame (3). Its Lagrange terms on the left of the modal
//! rows are
//!
//! ```text
//! M_c η̈ + [B(ω) − B(ω)ᵀ]η̇ + [B(ω̇) − K(ω)]η + b(ω̇) − k(ω) − Σᵢ gᵢ(G₁,ᵢ + G₂,ᵢη),
//! ```
//!
//! and a hub joint turning the frame at ω = θ̇n adds θ̇c̃ᵀη̇ with c̃(η) = b(n) + B(n)η to its row of M and
//! nᵀT₀n + 2k(n)ᵀη + ηᵀK(n)η to its inertia J (`crate::HubLink`). The form is built once in f64; every
//! function here that takes a state performs no allocation and no branch on a value.

mod sections;
mod tip_body;

pub use sections::{PolarMomentum, polar_inertia, polar_momentum, polar_rate_column};
pub(crate) use sections::{
    SectionMatrices, SectionProducts, add_section_rows, form_section_products,
};

use crate::kernels::block_mul_into;
use crate::scalar::Scalar;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// The pairs (i, j), i ≤ j, of the quadratic ω-coefficients, in storage order; ωᵢωⱼ enters K(ω) and k(ω)
/// with the weight 1 on the diagonal and 2 off it.
pub(crate) const PAIRS: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// The canonical second-order form of the module docs, in the link's modal coordinates (n = n_w + n_v +
/// n_t).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CouplingForm {
    /// M_c (kg, kg·m, kg·m²).
    pub mass: DMatrix<f64>,
    /// bᵢ.
    pub rate: [DVector<f64>; 3],
    /// Bᵢ.
    pub gyro: [DMatrix<f64>; 3],
    /// Bᵢ − Bᵢᵀ.
    pub skew: [DMatrix<f64>; 3],
    /// Kᵢⱼ in the order of [`PAIRS`].
    pub stiff: [DMatrix<f64>; 6],
    /// kᵢⱼ in the order of [`PAIRS`].
    pub force: [DVector<f64>; 6],
    /// T₀ (kg·m²).
    pub rigid: Matrix3<f64>,
    /// σ₀, G₁ (rows i) and G₂,ᵢ of the tip body's first moment (kg·m).
    pub moment0: Vector3<f64>,
    pub moment1: [DVector<f64>; 3],
    pub moment2: [DMatrix<f64>; 3],
    /// `false` when σ vanishes identically (no tip-body first moment): its products are skipped.
    pub has_moment: bool,
    /// The nonzero entries of Bᵢ − Bᵢᵀ, Bᵢ, bᵢ, Kᵢⱼ, kᵢⱼ, G₁,ᵢ and G₂,ᵢ, which [`Self::add_rows`] multiplies (built by
    /// [`Self::finish`], or taken from the tip body's own form by [`Self::with_rows_of`]).
    sparse: SparseForm,
}

/// The products of [`CouplingForm::add_rows`] by the matrices' and vectors' nonzero entries: the
/// sections' form fills a few blocks of each n × n matrix (a pair of planes, or the twist against one
/// plane) and a few entries of each vector, so the dense products would spend most of their work on
/// zeros. Each product is a list of rows over one flat list of entries.
#[derive(Debug, Clone, PartialEq, Default)]
struct SparseForm {
    /// `false` when every product below is empty (a form of the sections alone, whose rows are formed
    /// apart): [`CouplingForm::add_rows`] then adds nothing.
    any: bool,
    skew: [SparseRows; 3],
    gyro: [SparseRows; 3],
    rate: [SparseVector; 3],
    stiff: [SparseRows; 6],
    force: [SparseVector; 6],
    moment1: [SparseVector; 3],
    moment2: [SparseRows; 3],
}

/// A constant matrix stored by its rows' nonzero entries, for out += c·(M x) with x and c of any
/// [`Scalar`]. Written here because nalgebra-sparse's products need the matrix and the vector in one
/// scalar type, and these multiply f64 entries into duals and expressions (one dual×f64 product per
/// entry, as `kernels.rs` does for dense blocks).
#[derive(Debug, Clone, PartialEq, Default)]
struct SparseRows {
    /// (row, end of its entries in `entries`) for every row with a nonzero entry; a row's entries start
    /// where the previous row's end.
    rows: Vec<(usize, usize)>,
    /// (column, value), row after row.
    entries: Vec<(usize, f64)>,
}

impl SparseRows {
    fn new(m: &DMatrix<f64>) -> Self {
        let mut out = Self::default();
        for i in 0..m.nrows() {
            let before = out.entries.len();
            out.entries.extend(
                (0..m.ncols())
                    .filter(|&j| m[(i, j)] != 0.0)
                    .map(|j| (j, m[(i, j)])),
            );
            if out.entries.len() > before {
                out.rows.push((i, out.entries.len()));
            }
        }
        out
    }

    /// out += c·(M x). Performs no heap allocation.
    #[inline]
    fn add_product<S: Scalar>(&self, x: &[S], c: &S, out: &mut [S]) {
        let mut start = 0;
        for &(i, end) in &self.rows {
            let mut acc = S::zero();
            for (j, v) in &self.entries[start..end] {
                acc.add_scaled(&x[*j], *v);
            }
            out[i].add_product(&acc, c);
            start = end;
        }
    }
}

/// A constant vector stored by its nonzero entries, for out += c·v.
#[derive(Debug, Clone, PartialEq, Default)]
struct SparseVector {
    /// (index, value).
    entries: Vec<(usize, f64)>,
}

impl SparseVector {
    fn new(v: &DVector<f64>) -> Self {
        let entries = v
            .iter()
            .enumerate()
            .filter(|(_, x)| **x != 0.0)
            .map(|(i, x)| (i, *x))
            .collect();
        Self { entries }
    }

    /// out += c·v. Performs no heap allocation.
    #[inline]
    fn add_scaled<S: Scalar>(&self, c: &S, out: &mut [S]) {
        for (i, v) in &self.entries {
            out[*i].add_scaled(c, *v);
        }
    }
}

impl CouplingForm {
    /// The zero form of n coordinates.
    pub(crate) fn zeros(n: usize) -> Self {
        let v = || DVector::zeros(n);
        let m = || DMatrix::zeros(n, n);
        Self {
            mass: m(),
            rate: [v(), v(), v()],
            gyro: [m(), m(), m()],
            skew: [m(), m(), m()],
            stiff: [m(), m(), m(), m(), m(), m()],
            force: [v(), v(), v(), v(), v(), v()],
            rigid: Matrix3::zeros(),
            moment0: Vector3::zeros(),
            moment1: [v(), v(), v()],
            moment2: [m(), m(), m()],
            has_moment: false,
            sparse: SparseForm::default(),
        }
    }

    /// Number of coordinates n.
    pub(crate) fn len(&self) -> usize {
        self.mass.nrows()
    }

    /// Completes the form after its parts were added: the skew parts Bᵢ − Bᵢᵀ.
    pub(crate) fn finish(mut self) -> Self {
        let sym = |m: &DMatrix<f64>| (m + m.transpose()) * 0.5;
        self.mass = sym(&self.mass);
        for m in self.stiff.iter_mut().chain(self.moment2.iter_mut()) {
            *m = sym(m);
        }
        for i in 0..3 {
            self.skew[i] = &self.gyro[i] - self.gyro[i].transpose();
        }
        self.has_moment = self.moment0.amax() > 0.0
            || self.moment1.iter().any(|g| g.amax() > 0.0)
            || self.moment2.iter().any(|g| g.amax() > 0.0);
        let mut sparse = SparseForm {
            any: false,
            skew: self.skew.each_ref().map(SparseRows::new),
            gyro: self.gyro.each_ref().map(SparseRows::new),
            rate: self.rate.each_ref().map(SparseVector::new),
            stiff: self.stiff.each_ref().map(SparseRows::new),
            force: self.force.each_ref().map(SparseVector::new),
            moment1: self.moment1.each_ref().map(SparseVector::new),
            moment2: self.moment2.each_ref().map(SparseRows::new),
        };
        let rows = |m: &[SparseRows]| m.iter().any(|r| !r.rows.is_empty());
        let entries = |v: &[SparseVector]| v.iter().any(|r| !r.entries.is_empty());
        sparse.any = rows(&sparse.skew)
            || rows(&sparse.gyro)
            || rows(&sparse.stiff)
            || rows(&sparse.moment2)
            || entries(&sparse.rate)
            || entries(&sparse.force)
            || entries(&sparse.moment1);
        self.sparse = sparse;
        self
    }

    /// The form whose [`Self::add_rows`] multiplies the entries of `part` alone: a link's whole form
    /// (the sections and the tip body) keeps its rows for the tip body's part, the sections' rows being
    /// formed with their polar momentum from shared products (`sections::add_section_rows`).
    pub(crate) fn with_rows_of(mut self, part: &CouplingForm) -> Self {
        self.sparse = part.sparse.clone();
        self
    }

    /// The form at a fixed axis n (ω = θ̇n): (b(n), B(n), K(n), k(n), nᵀT₀n).
    pub(crate) fn at_axis(&self, n: &Vector3<f64>) -> AxisForm {
        let len = self.len();
        let mut rate = DVector::zeros(len);
        let mut gyro = DMatrix::zeros(len, len);
        for i in 0..3 {
            rate += &self.rate[i] * n[i];
            gyro += &self.gyro[i] * n[i];
        }
        let mut stiff = DMatrix::zeros(len, len);
        let mut force = DVector::zeros(len);
        for (p, &(i, j)) in PAIRS.iter().enumerate() {
            let w = if i == j { 1.0 } else { 2.0 } * n[i] * n[j];
            stiff += &self.stiff[p] * w;
            force += &self.force[p] * w;
        }
        let skew = &gyro - gyro.transpose();
        AxisForm {
            rate,
            gyro,
            skew,
            stiff,
            force,
            rigid: n.dot(&(self.rigid * n)),
        }
    }

    /// out += [B(ω) − B(ω)ᵀ]η̇ + [B(ω̇) − K(ω)]η + b(ω̇) − k(ω) − Σᵢgᵢ(G₁,ᵢ + G₂,ᵢη): the form's Lagrange
    /// terms except M_c η̈ (module docs), each product over the matrix's nonzero entries; of a link's form,
    /// the tip body's part ([`Self::with_rows_of`]). Performs no heap allocation.
    pub(crate) fn add_rows<S: Scalar>(
        &self,
        omega: &Vector3<S>,
        omega_dot: &Vector3<S>,
        gravity: &Vector3<S>,
        eta: &[S],
        eta_dot: &[S],
        out: &mut [S],
    ) {
        let sp = &self.sparse;
        if !sp.any {
            return; // nothing but the sections, whose rows are formed apart (a structural zero)
        }
        for i in 0..3 {
            sp.skew[i].add_product(eta_dot, &omega[i], out);
            sp.gyro[i].add_product(eta, &omega_dot[i], out);
            sp.rate[i].add_scaled(&omega_dot[i], out);
        }
        for (p, &(i, j)) in PAIRS.iter().enumerate() {
            if sp.stiff[p].rows.is_empty() && sp.force[p].entries.is_empty() {
                continue; // a pair the form does not hold (a structural zero, not a value)
            }
            let w = omega[i].clone() * &omega[j] * if i == j { -1.0 } else { -2.0 };
            sp.stiff[p].add_product(eta, &w, out);
            sp.force[p].add_scaled(&w, out);
        }
        if self.has_moment {
            for i in 0..3 {
                let minus_g = -gravity[i].clone();
                sp.moment2[i].add_product(eta, &minus_g, out);
                sp.moment1[i].add_scaled(&minus_g, out);
            }
        }
    }

    /// The tip body's first moment σ(η) in frame (3) (kg·m). `tmp` has length n. No allocation.
    pub(crate) fn first_moment<S: Scalar>(&self, eta: &[S], tmp: &mut [S]) -> Vector3<S> {
        Vector3::from_fn(|i, _| {
            let mut s = S::from(self.moment0[i]);
            if self.has_moment {
                block_mul_into(&self.moment2[i], 0, 0, eta, tmp);
                for k in 0..eta.len() {
                    s += (tmp[k].clone() * 0.5 + self.moment1[i][k]) * &eta[k];
                }
            }
            s
        })
    }
}

/// The canonical form at a fixed axis n, for a hub joint turning the frame at ω = θ̇n.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AxisForm {
    /// b(n): the constant part of the hub row c̃.
    pub rate: DVector<f64>,
    /// B(n): c̃(η) = b(n) + B(n)η.
    pub gyro: DMatrix<f64>,
    /// B(n) − B(n)ᵀ.
    pub skew: DMatrix<f64>,
    /// K(n), so that J ∋ ηᵀK(n)η.
    pub stiff: DMatrix<f64>,
    /// k(n), so that J ∋ 2k(n)ᵀη.
    pub force: DVector<f64>,
    /// nᵀT₀n (kg·m²), the undeformed inertia it adds about the axis.
    pub rigid: f64,
}

pub(crate) use sections::add_sections;
pub(crate) use tip_body::{TipSpace, add_tip_body};

#[cfg(test)]
impl CouplingForm {
    /// T_c at (ω, η, η̇) (module docs), for the tests.
    pub(crate) fn energy(&self, w: &Vector3<f64>, eta: &DVector<f64>, eta_d: &DVector<f64>) -> f64 {
        let mut b = DMatrix::zeros(self.len(), self.len());
        let mut r = DVector::zeros(self.len());
        let mut k = DMatrix::zeros(self.len(), self.len());
        let mut f = DVector::zeros(self.len());
        for i in 0..3 {
            b += &self.gyro[i] * w[i];
            r += &self.rate[i] * w[i];
        }
        for (p, &(i, j)) in PAIRS.iter().enumerate() {
            let c = if i == j { 1.0 } else { 2.0 } * w[i] * w[j];
            k += &self.stiff[p] * c;
            f += &self.force[p] * c;
        }
        0.5 * eta_d.dot(&(&self.mass * eta_d))
            + eta_d.dot(&(&b * eta + r))
            + 0.5 * eta.dot(&(&k * eta))
            + f.dot(eta)
            + 0.5 * w.dot(&(self.rigid * w))
    }
}
