//! Modal constants of one link: the paper's eqs. (22)-(24) as corrected in `docs/model.md` §3 and §4, per
//! bending plane.
//!
//! The equations of motion use the *dimensional* constants below (the Lagrangian form of `docs/model.md`
//! §4); the paper's normalised constants (rows divided by μ) are available as methods of each plane. Each
//! plane has its own shape set (`docs/model.md` §3.8), so its blocks are
//! n_w × n_w or n_v × n_v, and the one block that couples q and p, ∫m φ_w φ_vᵀ, is n_w × n_v. The mass
//! density per unit length is m(x) = ρA + m_p δ(x − L); J_p is the payload's transverse rotary inertia.

use crate::integrals::ModalIntegrals;
use crate::link::Plane;
use crate::params::LinkParams;
use nalgebra::{DMatrix, DVector};

/// The modal constants of one bending plane (n = its number of shapes); SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneConstants {
    /// μ = ρAL/4 (kg): the modal mass (eq. 22), by which the paper's rows are divided.
    pub mu: f64,
    /// ∫m φφᵀ = ρA∫φφᵀ + m_p φ(L)φ(L)ᵀ (kg) = μ(I + G): the translational modal mass, also the
    /// centrifugal softening matrix.
    pub mass_translational: DMatrix<f64>,
    /// M_qq = ∫m φφᵀ + J_p φ'(L)φ'(L)ᵀ (kg): the plane's modal mass matrix (`docs/model.md` §4, with the
    /// payload's rotary inertia added).
    pub modal_mass: DMatrix<f64>,
    /// c = ∫m(h + x)φ + J_p φ'(L) = −μα + J_p φ'(L) (kg·m): the hub coupling (α of eq. 22).
    pub hub_coupling: DVector<f64>,
    /// The translational part ∫m(h + x)φ = −μα of [`Self::hub_coupling`] (kg·m).
    pub hub_coupling_translational: DVector<f64>,
    /// e = ∫mφ = μ d1 (kg): the gravity (base acceleration) forcing, corrected eq. (22) β_i.
    pub gravity_coupling: DVector<f64>,
    /// K_c = ∫f φ'φ'ᵀ = −μK (kg·m), f(x) = ½ρA[(h+L)² − (h+x)²] + m_p(h+L) (eq. 10 corrected): the
    /// centrifugal stiffening per unit θ̇² (κ of eq. 22, with the payload tension m_p(h+L)S).
    pub centrifugal_stiffness: DMatrix<f64>,
    /// K_m = ∫n_m φ'φ'ᵀ = ρA P1 + m_p S (kg), n_m(x) = ρA(L − x) + m_p: the geometric stiffness per unit
    /// axial gravity g_x (`docs/model.md` §2).
    pub axial_gravity_stiffness: DMatrix<f64>,
    /// S = ∫φ'φ'ᵀ (1/m): the geometric stiffness per unit axial tip force F_x, and u_L = −½(qᵀS_w q + pᵀS_v p).
    pub slope: DMatrix<f64>,
    /// K = EI∫φ''φ''ᵀ (N/m): bending stiffness, EI_z for w and EI_y for v (= μ W, eqs. 23-24).
    pub stiffness: DMatrix<f64>,
    /// φ(L), the tip displacement per unit modal coordinate (μ d2 of eq. 23).
    pub tip_value: DVector<f64>,
    /// φ'(L) (1/m), the tip slope per unit modal coordinate (μ d3 of eq. 23).
    pub tip_slope: DVector<f64>,
}

/// The modal constants of a link; see the module docs. SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalConstants {
    /// μ = ρA∫φ_i² = ρAL/4 (kg): the paper's modal mass (eq. 22).
    pub mu: f64,
    /// The w plane (deflection along y₃, EI_z).
    pub w: PlaneConstants,
    /// The v plane (deflection along z₃, EI_y).
    pub v: PlaneConstants,
    /// ∫m φ_w φ_vᵀ = ρA∫φ_wφ_vᵀ + m_p φ_w(L)φ_v(L)ᵀ (kg, n_w × n_v): the translational mass coupling the
    /// planes (the M_t^wv of `base_motion` and of the beam's inertia I_yz).
    pub mass_translational_wv: DMatrix<f64>,
    /// J_0 = ∫m(h + x)² + J_p = ρA[(h+L)³ − h³]/3 + m_p(h+L)² + J_p (kg·m²): the undeformed link's inertia
    /// about the actuator axis (`docs/model.md` §4).
    pub j0: f64,
    /// ∫m(h + x) = ρA[(h+L)² − h²]/2 + m_p(h + L) (kg·m): first moment of mass about the axis.
    pub first_moment: f64,
    /// ∫m = ρAL + m_p (kg).
    pub mass: f64,
}

impl PlaneConstants {
    fn new(ints: &ModalIntegrals, params: &LinkParams, ei: f64) -> Self {
        let rho_a = params.density * params.section.area;
        let (l, h) = (params.length, params.hub_offset);
        let (m_p, j_p) = (params.payload.mass, params.payload.inertia);
        // Without foreshortening the three matrices of u = −½∫(w'² + v'²) vanish together.
        let fs = if params.foreshortening { 1.0 } else { 0.0 };
        let phi_l = &ints.tip_value;
        let dphi_l = &ints.tip_slope;
        let mass_translational = &ints.phi_phi * rho_a + phi_l * phi_l.transpose() * m_p;
        let modal_mass = &mass_translational + dphi_l * dphi_l.transpose() * j_p;
        let hub_coupling_translational =
            (&ints.phi * h + &ints.x_phi) * rho_a + phi_l * (m_p * (h + l));
        let hub_coupling = &hub_coupling_translational + dphi_l * j_p;
        Self {
            mu: 0.25 * rho_a * l,
            mass_translational,
            modal_mass,
            hub_coupling,
            hub_coupling_translational,
            gravity_coupling: &ints.phi * rho_a + phi_l * m_p,
            centrifugal_stiffness: ((&ints.p2 + &ints.p1 * (2.0 * h)) * (0.5 * rho_a)
                + &ints.slope * (m_p * (h + l)))
                * fs,
            axial_gravity_stiffness: (&ints.p1 * rho_a + &ints.slope * m_p) * fs,
            slope: &ints.slope * fs,
            stiffness: &ints.curvature * ei,
            tip_value: phi_l.clone(),
            tip_slope: dphi_l.clone(),
        }
    }

    /// Number of shapes n of the plane.
    pub fn len(&self) -> usize {
        self.tip_value.len()
    }

    /// `true` for a plane rigid in bending (no shapes).
    pub fn is_empty(&self) -> bool {
        self.tip_value.is_empty()
    }

    /// α = −(1/μ)∫m(h + x)φ (m), eq. (22): the paper's θ̈ forcing (agrees with the paper).
    pub fn alpha(&self) -> DVector<f64> {
        -&self.hub_coupling_translational / self.mu
    }

    /// d1 = (1/μ)∫mφ, eq. (22) corrected (the paper's β_i0 has lost its minus sign; β_i = −d1_i).
    pub fn d1(&self) -> DVector<f64> {
        &self.gravity_coupling / self.mu
    }

    /// d2 = φ(L)/μ (1/kg), eq. (23).
    pub fn d2(&self) -> DVector<f64> {
        &self.tip_value / self.mu
    }

    /// d3 = φ'(L)/μ (1/(kg·m)), eq. (23).
    pub fn d3(&self) -> DVector<f64> {
        &self.tip_slope / self.mu
    }

    /// G = M_qq/μ − I, so that the normalised mass matrix is (I + G) (eq. 23 corrected: the paper's
    /// "+G q̈" on the right-hand side must be −G q̈). Without rotary inertia, G_ij = (m_p/μ)φ_i(L)φ_j(L)
    /// for the clamped-free basis.
    pub fn g(&self) -> DMatrix<f64> {
        let n = self.len();
        &self.modal_mass / self.mu - DMatrix::identity(n, n)
    }

    /// H = (1/μ)∫mφφᵀ, the full centrifugal coupling matrix of eq. (23) (the paper's diag(1 + Σ_j β_ij) is
    /// wrong, `docs/model.md` §3).
    pub fn h(&self) -> DMatrix<f64> {
        &self.mass_translational / self.mu
    }

    /// K = [κ_ij] = −(1/μ)∫fφ'φ'ᵀ (dimensionless), eq. (22) corrected (payload lever arm h + L, and the
    /// uniform payload tension gives S rather than the product of tip slopes).
    pub fn k(&self) -> DMatrix<f64> {
        -&self.centrifugal_stiffness / self.mu
    }

    /// K_g = −(g_x K_m + F_x S)/μ (1/s²): the axial-gravity and axial-tip-force geometric stiffness,
    /// normalised like eq. (23).
    pub fn k_g(&self, g_x: f64, f_x: f64) -> DMatrix<f64> {
        -(&self.axial_gravity_stiffness * g_x + &self.slope * f_x) / self.mu
    }
}

impl ModalConstants {
    /// Builds the constants from each plane's modal integrals, the cross-plane ∫φ_wφ_vᵀ and the link's
    /// (validated) parameters.
    pub(crate) fn new(
        ints_w: &ModalIntegrals,
        ints_v: &ModalIntegrals,
        phi_phi_wv: &DMatrix<f64>,
        params: &LinkParams,
    ) -> Self {
        let rho_a = params.density * params.section.area;
        let (l, h) = (params.length, params.hub_offset);
        let (m_p, j_p) = (params.payload.mass, params.payload.inertia);
        let ei_z = params.youngs_modulus * params.section.i_z;
        let ei_y = params.youngs_modulus * params.section.i_y;
        Self {
            mu: 0.25 * rho_a * l,
            w: PlaneConstants::new(ints_w, params, ei_z),
            v: PlaneConstants::new(ints_v, params, ei_y),
            mass_translational_wv: phi_phi_wv * rho_a
                + &ints_w.tip_value * ints_v.tip_value.transpose() * m_p,
            j0: rho_a * ((h + l).powi(3) - h.powi(3)) / 3.0 + m_p * (h + l).powi(2) + j_p,
            first_moment: rho_a * ((h + l).powi(2) - h * h) / 2.0 + m_p * (h + l),
            mass: rho_a * l + m_p,
        }
    }

    /// The constants of one plane.
    pub fn plane(&self, plane: Plane) -> &PlaneConstants {
        match plane {
            Plane::W => &self.w,
            Plane::V => &self.v,
        }
    }

    /// `true` for a link rigid in both planes.
    pub fn is_empty(&self) -> bool {
        self.w.is_empty() && self.v.is_empty()
    }
}

/// The modal constants of the twist (n_t shapes; `docs/model.md` §9) and the slope integrals through which
/// the sections' polar inertia couples it with bending; SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct TwistConstants {
    /// μ_t = ρI_pL/2 (kg·m²): the twist shapes' generalised mass.
    pub mu: f64,
    /// ρI_p (kg·m): the sections' polar inertia per length.
    pub polar_inertia: f64,
    /// ρI_p∫χχᵀ + J_t χ(L)χ(L)ᵀ (kg·m²), J_t the tip body's inertia about the beam axis through the tip
    /// point: the twist block of the modal mass matrix.
    pub modal_mass: DMatrix<f64>,
    /// GJ∫χ'χ'ᵀ (N·m): the twist's stiffness.
    pub stiffness: DMatrix<f64>,
    /// χ(L): the tip twist per unit coordinate.
    pub tip_value: DVector<f64>,
    /// ∫χ dx (m).
    pub integral: DVector<f64>,
    /// C_w = ∫φ'_w χᵀ dx (n_w × n_t).
    pub slope_w: DMatrix<f64>,
    /// C_v = ∫φ'_v χᵀ dx (n_v × n_t).
    pub slope_v: DMatrix<f64>,
    /// S_wv = ∫φ'_w φ'_vᵀ dx (n_w × n_v, 1/m).
    pub slope_wv: DMatrix<f64>,
}

impl TwistConstants {
    /// The constants from the twist integrals and the link's (validated, twisting) parameters.
    pub(crate) fn new(ints: &crate::TwistIntegrals, params: &LinkParams) -> Self {
        let polar = params.density * params.polar_moment_of_area();
        let gj = params.torsional_stiffness().unwrap_or(0.0);
        let jt = params.payload.axial_inertia_about_tip();
        let tip = &ints.tip_value;
        Self {
            mu: 0.5 * polar * params.length,
            polar_inertia: polar,
            modal_mass: &ints.chi_chi * polar + tip * tip.transpose() * jt,
            stiffness: &ints.dchi_dchi * gj,
            tip_value: tip.clone(),
            integral: ints.chi.clone(),
            slope_w: ints.slope_w.clone(),
            slope_v: ints.slope_v.clone(),
            slope_wv: ints.slope_wv.clone(),
        }
    }

    /// Number of twist shapes n_t.
    pub fn len(&self) -> usize {
        self.tip_value.len()
    }

    /// `true` without twist shapes.
    pub fn is_empty(&self) -> bool {
        self.tip_value.is_empty()
    }
}
