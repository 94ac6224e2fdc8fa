//! [`FlexibleLink`]: one validated, immutable flexible link (a shape set per plane, integrals, modal
//! constants).

use crate::basis::{BasisKind, ModeBasis, TwistBasis};
use crate::constants::{ModalConstants, TwistConstants};
use crate::coupling::{CouplingForm, SectionMatrices, add_sections, add_tip_body};
use crate::curvature::CurvatureEnergy;
use crate::error::ParamError;
use crate::integrals::{ModalIntegrals, beam_rule, cross_phi_phi};
use crate::params::LinkParams;
use crate::scalar::Scalar;
use crate::twist_bending::TwistBendingEnergy;
use crate::twist_integrals::TwistIntegrals;
use nalgebra::{DMatrix, DVector};

/// One homogeneous flexible link, built once from [`LinkParams`] and immutable afterwards.
///
/// Each bending plane has its own shape set ([`ModeBasis`]: its normal modes, then its correction shapes),
/// its modal integrals and its block of the [`ModalConstants`]. [`Self::modes_w`] and [`Self::modes_v`]
/// count a plane's shapes: its generalised coordinates. A twisting link adds the twist's shape set
/// ([`TwistBasis`], [`Self::modes_t`] shapes) and its [`TwistConstants`]; the modal coordinates are then
/// η = [q; p; r].
#[derive(Debug, Clone)]
pub struct FlexibleLink {
    params: LinkParams,
    basis_w: ModeBasis,
    basis_v: ModeBasis,
    integrals_w: ModalIntegrals,
    integrals_v: ModalIntegrals,
    constants: ModalConstants,
    damping_w: DVector<f64>,
    damping_v: DVector<f64>,
    inv_mass_w: DMatrix<f64>,
    inv_mass_v: DMatrix<f64>,
    /// The largest normal-mode λ of either plane (1 without modes) and the shapes' kinks: the quadrature
    /// rule of the integrals and of [`Self::slope_integral`].
    lambda_max: f64,
    kinks: Vec<f64>,
    basis_t: TwistBasis,
    twist: Option<Twist>,
    coupling: Option<Coupling>,
    /// The curvature's fourth-order strain energy, when [`LinkParams::nonlinear_curvature`].
    curvature: Option<CurvatureEnergy>,
}

/// The twist's integrals, constants and damping, and its turn of the principal axes in the bending
/// energy (with the nonlinear curvature and unequal stiffnesses).
#[derive(Debug, Clone)]
struct Twist {
    integrals: TwistIntegrals,
    constants: TwistConstants,
    damping: DVector<f64>,
    bending: Option<TwistBendingEnergy>,
    sections: SectionMatrices,
}

/// The second-order coupling terms of the twist and of an offset tip body, and the full modal mass matrix
/// they make (not block-diagonal by plane) with its inverse.
#[derive(Debug, Clone)]
struct Coupling {
    form: CouplingForm,
    mass: DMatrix<f64>,
    /// The nonzero entries (i, j, M_ij) of `mass`, row after row.
    mass_entries: Vec<(usize, usize, f64)>,
    inv_mass: DMatrix<f64>,
}

/// The exact Euler-Bernoulli static compliance of the clamped beam's tip in one plane, and the fraction of
/// it that the plane's shapes capture (fᵀK⁻¹f in shape space over the exact value, K = EI∫φ''φ''ᵀ): a
/// Rayleigh-Ritz bound, ≤ 1, and = 1 when the tip correction shapes are in the basis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipCompliance {
    /// Deflection per unit tip force, L³/3EI (m/N).
    pub force: f64,
    /// Slope per unit tip force = deflection per unit tip moment, L²/2EI (1/N).
    pub coupling: f64,
    /// Slope per unit tip moment, L/EI (1/(N·m)).
    pub moment: f64,
    /// φ(L)ᵀK⁻¹φ(L) / (L³/3EI).
    pub force_captured: f64,
    /// φ(L)ᵀK⁻¹φ'(L) / (L²/2EI).
    pub coupling_captured: f64,
    /// φ'(L)ᵀK⁻¹φ'(L) / (L/EI).
    pub moment_captured: f64,
}

impl FlexibleLink {
    /// Validates the parameters and computes the shape sets and the modal constants.
    ///
    /// # Errors
    /// [`ParamError`] naming the field for a non-positive, negative, NaN or infinite value, a damping list
    /// of the wrong length, a non-physical tip body, or a basis that cannot be computed.
    pub fn new(params: LinkParams) -> Result<Self, ParamError> {
        params.validate()?;
        let rho_a = params.density * params.section.area;
        let l = params.length;
        let tip = params.eigen_tip_body();
        // The tip body in beam units, [m/(ρAL), s/(ρAL²), J/(ρAL³)] with the plane's J.
        let ratios = |j: f64| match &tip {
            None => [0.0; 3],
            Some(t) => [
                t.mass / (rho_a * l),
                t.first_moment / (rho_a * l * l),
                j / (rho_a * l.powi(3)),
            ],
        };
        let (jw, jv) = tip.map_or((0.0, 0.0), |t| (t.inertia_w, t.inertia_v));
        let corr = &params.corrections;
        let basis_w = ModeBasis::new(params.basis, l, params.modes_w, ratios(jw), corr)?;
        let basis_v = ModeBasis::new(params.basis, l, params.modes_v, ratios(jv), corr)?;
        let zw = params
            .damping_w
            .ratios("damping_w", params.modes_w, basis_w.len())?;
        let zv = params
            .damping_v
            .ratios("damping_v", params.modes_v, basis_v.len())?;
        let lambda_max = [&basis_w, &basis_v]
            .iter()
            .filter(|b| b.normal_modes() > 0)
            .map(|b| b.lambda_max())
            .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
            .unwrap_or(1.0);
        let mut kinks = basis_w.kinks();
        kinks.extend(basis_v.kinks());
        let rule = beam_rule(l, lambda_max, &kinks);
        let integrals_w = ModalIntegrals::on(&basis_w, &rule);
        let integrals_v = ModalIntegrals::on(&basis_v, &rule);
        let phi_phi_wv = cross_phi_phi(&basis_w, &basis_v, &rule);
        let ei_z = params.youngs_modulus * params.section.i_z;
        let ei_y = params.youngs_modulus * params.section.i_y;
        let constants = ModalConstants::new(&integrals_w, &integrals_v, &phi_phi_wv, &params);
        // Viscous modal damping D = μ diag(2ζ_iω_i) (the paper's R = diag(2ζ_iω_i), eq. 23), ω_i = γ_i²√(EI/ρA)
        // (the Ritz frequency for a correction shape).
        let mu = constants.mu;
        let damping = |z: &[f64], ei: f64, basis: &ModeBasis| {
            DVector::from_fn(z.len(), |i, _| {
                2.0 * z[i] * basis.gamma(i).powi(2) * (ei / rho_a).sqrt() * mu
            })
        };
        let damping_w = damping(&zw, ei_z, &basis_w);
        let damping_v = damping(&zv, ei_y, &basis_v);
        // M_qq is symmetric positive definite (a Gram matrix of independent shapes plus PSD payload terms),
        // so its inverse exists; it is a parameter and is inverted once, here, in f64.
        let invert = |m: &DMatrix<f64>| {
            let k = m.nrows();
            m.clone()
                .cholesky()
                .map(|c| c.inverse())
                .unwrap_or_else(|| DMatrix::zeros(k, k))
        };
        let inv_mass_w = invert(&constants.w.modal_mass);
        let inv_mass_v = invert(&constants.v.modal_mass);
        let basis_t = twist_basis(&params)?;
        let twist = if basis_t.is_empty() {
            None
        } else {
            let lam = lambda_max.max(basis_t.lambda_max());
            let mut all_kinks = kinks.clone();
            all_kinks.extend(basis_t.kinks());
            let rule_t = beam_rule(l, lam, &all_kinks);
            let integrals = TwistIntegrals::new(&basis_t, &basis_w, &basis_v, &rule_t);
            let constants = TwistConstants::new(&integrals, &params);
            let zt = params
                .damping_t
                .ratios("damping_t", params.modes_t, basis_t.len())?;
            let speed =
                (params.torsional_stiffness().unwrap_or(0.0) / constants.polar_inertia).sqrt();
            let damping = DVector::from_fn(zt.len(), |k, _| {
                2.0 * zt[k] * basis_t.wavenumber(k) * speed * constants.mu
            });
            let bending =
                (params.nonlinear_curvature && ei_z != ei_y && basis_w.len() + basis_v.len() > 0)
                    .then(|| {
                        TwistBendingEnergy::new(&basis_w, &basis_v, &basis_t, ei_z, ei_y, &rule_t)
                    });
            let sections = SectionMatrices::new(&integrals_w.slope, &integrals_v.slope, &constants);
            Some(Twist {
                integrals,
                constants,
                damping,
                bending,
                sections,
            })
        };
        let coupling = (twist.is_some() || params.payload.has_offset()).then(|| {
            let form = coupling_form(
                &params,
                &constants,
                &integrals_w,
                &integrals_v,
                twist.as_ref(),
            );
            let (nw, nv) = (basis_w.len(), basis_v.len());
            let mut mass = form.mass.clone();
            {
                let mut b = mass.view_mut((0, 0), (nw, nw));
                b += &constants.w.modal_mass;
            }
            {
                let mut b = mass.view_mut((nw, nw), (nv, nv));
                b += &constants.v.modal_mass;
            }
            let mass = (&mass + mass.transpose()) * 0.5;
            let inv_mass = invert(&mass);
            let n = mass.nrows();
            let mass_entries = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .filter(|&(i, j)| mass[(i, j)] != 0.0)
                .map(|(i, j)| (i, j, mass[(i, j)]))
                .collect();
            Coupling {
                form,
                mass,
                mass_entries,
                inv_mass,
            }
        });
        let curvature = params
            .nonlinear_curvature
            .then(|| CurvatureEnergy::new(&basis_w, &basis_v, ei_z, ei_y, &rule));
        Ok(Self {
            params,
            curvature,
            basis_w,
            basis_v,
            integrals_w,
            integrals_v,
            constants,
            damping_w,
            damping_v,
            inv_mass_w,
            inv_mass_v,
            lambda_max,
            kinks,
            basis_t,
            twist,
            coupling,
        })
    }

    /// The parameters the link was built from.
    pub fn params(&self) -> &LinkParams {
        &self.params
    }
    /// The shape set of one plane.
    pub fn basis(&self, plane: Plane) -> &ModeBasis {
        match plane {
            Plane::W => &self.basis_w,
            Plane::V => &self.basis_v,
        }
    }
    /// The modal integrals of one plane.
    pub fn integrals(&self, plane: Plane) -> &ModalIntegrals {
        match plane {
            Plane::W => &self.integrals_w,
            Plane::V => &self.integrals_v,
        }
    }
    /// The modal constants.
    pub fn constants(&self) -> &ModalConstants {
        &self.constants
    }
    /// n_w, the number of w (y₃) shapes: normal modes plus correction shapes, the w coordinates q.
    pub fn modes_w(&self) -> usize {
        self.basis_w.len()
    }
    /// n_v, the number of v (z₃) shapes: normal modes plus correction shapes, the v coordinates p.
    pub fn modes_v(&self) -> usize {
        self.basis_v.len()
    }
    /// The number of shapes (coordinates) of one plane.
    pub fn shapes(&self, plane: Plane) -> usize {
        self.basis(plane).len()
    }
    /// The number of normal modes of one plane (the leading shapes).
    pub fn normal_modes(&self, plane: Plane) -> usize {
        self.basis(plane).normal_modes()
    }
    /// ρA (kg/m).
    pub fn mass_per_length(&self) -> f64 {
        self.params.density * self.params.section.area
    }
    /// EI_z (N·m²), the w-plane bending stiffness.
    pub fn bending_stiffness_w(&self) -> f64 {
        self.params.youngs_modulus * self.params.section.i_z
    }
    /// EI_y (N·m²), the v-plane bending stiffness.
    pub fn bending_stiffness_v(&self) -> f64 {
        self.params.youngs_modulus * self.params.section.i_y
    }
    /// The bending stiffness of one plane (N·m²).
    pub fn bending_stiffness(&self, plane: Plane) -> f64 {
        match plane {
            Plane::W => self.bending_stiffness_w(),
            Plane::V => self.bending_stiffness_v(),
        }
    }
    /// Viscous modal damping coefficients of the w plane, diag(D_w) (kg/s).
    pub fn damping_w(&self) -> &DVector<f64> {
        &self.damping_w
    }
    /// Viscous modal damping coefficients of the v plane, diag(D_v) (kg/s).
    pub fn damping_v(&self) -> &DVector<f64> {
        &self.damping_v
    }
    /// n_t, the number of twist shapes (the twist coordinates r); 0 for a torsion-free link.
    pub fn modes_t(&self) -> usize {
        self.basis_t.len()
    }
    /// n_w + n_v + n_t, the number of modal coordinates η = [q; p; r].
    pub fn modal_coordinates(&self) -> usize {
        self.modes_w() + self.modes_v() + self.modes_t()
    }
    /// The twist's shape set (empty for a torsion-free link).
    pub fn basis_t(&self) -> &TwistBasis {
        &self.basis_t
    }
    /// The twist's integrals, if the link twists.
    pub fn twist_integrals(&self) -> Option<&TwistIntegrals> {
        self.twist.as_ref().map(|t| &t.integrals)
    }
    /// The twist's modal constants, if the link twists.
    pub fn twist_constants(&self) -> Option<&TwistConstants> {
        self.twist.as_ref().map(|t| &t.constants)
    }
    /// Viscous modal damping coefficients of the twist, diag(D_t) (kg·m²/s); empty without twist.
    pub fn damping_t(&self) -> &[f64] {
        self.twist.as_ref().map_or(&[], |t| t.damping.as_slice())
    }
    /// GJ (N·m²), if the link twists.
    pub fn torsional_stiffness(&self) -> Option<f64> {
        self.twist.as_ref().and(self.params.torsional_stiffness())
    }
    /// The twist's basis frequencies ω_k = β_k√(GJ/ρI_p) (rad/s): the clamped-free or loaded natural
    /// frequencies of the normal modes, then the Ritz frequencies of the correction shapes.
    pub fn twist_frequencies(&self) -> Vec<f64> {
        let Some(t) = &self.twist else {
            return Vec::new();
        };
        let speed =
            (self.params.torsional_stiffness().unwrap_or(0.0) / t.constants.polar_inertia).sqrt();
        (0..self.basis_t.len())
            .map(|k| self.basis_t.wavenumber(k) * speed)
            .collect()
    }
    /// The full modal mass matrix of η = [q; p; r] (kg, kg·m, kg·m²) when the twist or an offset tip body
    /// couples the fields; `None` when it is blockdiag(M_qq^w, M_qq^v).
    pub fn coupled_modal_mass(&self) -> Option<&DMatrix<f64>> {
        self.coupling.as_ref().map(|c| &c.mass)
    }
    /// The nonzero entries (i, j, M_ij) of [`Self::coupled_modal_mass`], row after row (j ascending within
    /// a row): the blocks between fields that neither the sections nor a tip body couple are zero, and a
    /// product with the matrix need not visit them.
    pub fn coupled_modal_mass_entries(&self) -> Option<&[(usize, usize, f64)]> {
        self.coupling.as_ref().map(|c| c.mass_entries.as_slice())
    }
    /// The curvature's fourth-order strain energy, if kept.
    pub(crate) fn curvature(&self) -> Option<&CurvatureEnergy> {
        self.curvature.as_ref()
    }

    /// The curvature's fourth-order strain energy V₄ (J) at the bending coordinates η = [q; p]
    /// (`docs/model.md` §2.8); zero unless [`LinkParams::nonlinear_curvature`]. Performs no heap
    /// allocation.
    pub fn curvature_energy<S: Scalar>(&self, eta: &[S]) -> S {
        self.curvature
            .as_ref()
            .map_or_else(S::zero, |c| c.energy(eta))
    }

    /// The twist's turn of the principal axes in the bending energy, if kept.
    pub(crate) fn twist_bending(&self) -> Option<&TwistBendingEnergy> {
        self.twist.as_ref().and_then(|t| t.bending.as_ref())
    }

    /// The twist's turn of the sections' principal axes in the bending energy, V_tb (J), at the modal
    /// coordinates η = [q; p; r] (`docs/model.md` §2.8); `None` unless the link twists, keeps the
    /// nonlinear curvature and has EI_z ≠ EI_y. Performs no heap allocation.
    pub fn twist_bending_energy<S: Scalar>(&self, eta: &[S]) -> Option<S> {
        self.twist_bending().map(|t| t.energy(eta))
    }

    /// The twist constants and the sections' slope integrals as their products take them, if the link
    /// twists.
    pub(crate) fn sections(&self) -> Option<(&TwistConstants, &SectionMatrices)> {
        self.twist.as_ref().map(|t| (&t.constants, &t.sections))
    }

    /// The coupling terms' canonical form, if any.
    pub(crate) fn coupling(&self) -> Option<&CouplingForm> {
        self.coupling.as_ref().map(|c| &c.form)
    }
    /// The inverse of [`Self::coupled_modal_mass`].
    pub(crate) fn inv_coupled_mass(&self) -> Option<&DMatrix<f64>> {
        self.coupling.as_ref().map(|c| &c.inv_mass)
    }
    /// Inverse of the w-plane modal mass block (1/kg).
    pub(crate) fn inv_mass_w(&self) -> &DMatrix<f64> {
        &self.inv_mass_w
    }
    /// Inverse of the v-plane modal mass block (1/kg).
    pub(crate) fn inv_mass_v(&self) -> &DMatrix<f64> {
        &self.inv_mass_v
    }

    /// The basis frequencies ω_i = γ_i²√(EI/ρA) (rad/s) of one plane's shapes: the natural frequencies of the
    /// non-rotating clamped-free beam (clamped-free basis) or of the beam with its tip body (tip-mass
    /// basis) for the normal modes, then the Ritz frequencies of the correction shapes.
    pub fn basis_frequencies(&self, plane: Plane) -> Vec<f64> {
        let basis = self.basis(plane);
        let ei = self.bending_stiffness(plane);
        (0..basis.len())
            .map(|i| basis.gamma(i).powi(2) * (ei / self.mass_per_length()).sqrt())
            .collect()
    }

    /// The modal integrals' rule on [0, L], split at the correction stations.
    #[cfg(test)]
    pub(crate) fn modal_rule(&self) -> crate::quadrature::CompositeRule {
        beam_rule(self.params.length, self.lambda_max, &self.kinks)
    }

    /// The foreshortening matrix S(s) = ∫₀ˢ φ'φ'ᵀ dx (1/m) of one plane at station `s` (m, clamped to
    /// [0, L]): u(s) = −½(qᵀS_w(s)q + pᵀS_v(s)p). By the quadrature rule of the modal integrals on [0, s]
    /// (split at the correction stations); zero at s = 0.
    pub fn slope_integral(&self, plane: Plane, s: f64) -> DMatrix<f64> {
        let basis = self.basis(plane);
        let n = basis.len();
        let x = s.clamp(0.0, self.params.length);
        if n == 0 || x == 0.0 {
            return DMatrix::zeros(n, n);
        }
        let rule = beam_rule(x, self.lambda_max, &self.kinks);
        // φ'_j at the nodes, once per shape (not once per entry of S): the same products and sum as
        // `rule.integrate(|t| φ'_i(t) φ'_j(t))`.
        let slopes: Vec<Vec<f64>> = (0..n)
            .map(|j| rule.nodes.iter().map(|&t| basis.eval(j, t, 1)).collect())
            .collect();
        DMatrix::from_fn(n, n, |i, j| {
            rule.weights
                .iter()
                .zip(slopes[i].iter().zip(&slopes[j]))
                .map(|(w, (a, b))| w * (a * b))
                .sum()
        })
    }

    /// The frame-turn matrix Γ(s) = ∫₀ˢ φ_w''φ_v'ᵀ dx (1/m; n_w × n_v) at station `s` (m, clamped to
    /// [0, L]). A section of a beam without twist strain has turned about its tangent by
    /// γ(s) = −qᵀΓ(s)p beyond the angles' frame R_z(α)R_y(β) (docs/model.md §2.8): second order in the
    /// slopes, and zero when a plane has no shapes. By the modal integrals' rule on [0, s]; zero at s = 0.
    pub fn frame_turn_integral(&self, s: f64) -> DMatrix<f64> {
        let (bw, bv) = (self.basis(Plane::W), self.basis(Plane::V));
        let (nw, nv) = (bw.len(), bv.len());
        let x = s.clamp(0.0, self.params.length);
        if nw == 0 || nv == 0 || x == 0.0 {
            return DMatrix::zeros(nw, nv);
        }
        let rule = beam_rule(x, self.lambda_max, &self.kinks);
        let samples = |b: &ModeBasis, order: usize| -> Vec<Vec<f64>> {
            (0..b.len())
                .map(|j| rule.nodes.iter().map(|&t| b.eval(j, t, order)).collect())
                .collect()
        };
        let (curv_w, slope_v) = (samples(bw, 2), samples(bv, 1));
        DMatrix::from_fn(nw, nv, |i, j| {
            rule.weights
                .iter()
                .zip(curv_w[i].iter().zip(&slope_v[j]))
                .map(|(w, (a, b))| w * (a * b))
                .sum()
        })
    }

    /// The exact static tip compliance of one plane and the fraction of it the shapes capture.
    pub fn tip_compliance(&self, plane: Plane) -> TipCompliance {
        let l = self.params.length;
        let ei = self.bending_stiffness(plane);
        let c = self.constants.plane(plane);
        let (force, coupling, moment) = (l.powi(3) / (3.0 * ei), l * l / (2.0 * ei), l / ei);
        let (ff, fm, mm) = match c.stiffness.clone().cholesky() {
            Some(ch) if !c.is_empty() => {
                let x = ch.solve(&c.tip_value);
                let y = ch.solve(&c.tip_slope);
                (
                    c.tip_value.dot(&x),
                    c.tip_value.dot(&y),
                    c.tip_slope.dot(&y),
                )
            }
            _ => (0.0, 0.0, 0.0),
        };
        TipCompliance {
            force,
            coupling,
            moment,
            force_captured: ff / force,
            coupling_captured: fm / coupling,
            moment_captured: mm / moment,
        }
    }
}

/// The twist's shape set of `params`: the loaded basis takes the tip body's inertia about the axis.
fn twist_basis(params: &LinkParams) -> Result<TwistBasis, ParamError> {
    let l = params.length;
    let polar = params.density * params.polar_moment_of_area();
    let ratio = params
        .eigen_tip_inertia_t()
        .map_or(0.0, |jt| jt / (polar * l));
    let kind = match params.basis {
        BasisKind::ClampedFree => BasisKind::ClampedFree,
        _ => BasisKind::ClampedTipMass,
    };
    Ok(TwistBasis::new(
        kind,
        l,
        params.modes_t,
        ratio,
        &params.corrections,
    )?)
}

/// The canonical form of the coupling terms: the sections' polar inertia (twisting link) and the tip body
/// (`docs/model.md` §9).
fn coupling_form(
    params: &LinkParams,
    k: &ModalConstants,
    ints_w: &ModalIntegrals,
    ints_v: &ModalIntegrals,
    twist: Option<&Twist>,
) -> CouplingForm {
    // The whole form, and the tip body's part alone, whose rows the link's form multiplies (the
    // sections' rows are formed with their polar momentum, `coupling::add_section_rows`).
    let whole = coupling_form_of(params, k, ints_w, ints_v, twist, true);
    let tip = coupling_form_of(params, k, ints_w, ints_v, twist, false);
    whole.with_rows_of(&tip)
}

/// The canonical form of the tip body, and of the sections' polar inertia with `sections`.
fn coupling_form_of(
    params: &LinkParams,
    k: &ModalConstants,
    ints_w: &ModalIntegrals,
    ints_v: &ModalIntegrals,
    twist: Option<&Twist>,
    sections: bool,
) -> CouplingForm {
    let (nw, nv) = (k.w.len(), k.v.len());
    let nt = twist.map_or(0, |t| t.constants.len());
    let n = nw + nv + nt;
    let mut form = CouplingForm::zeros(n);
    if let Some(t) = twist.filter(|_| sections) {
        let c = &t.constants;
        add_sections(
            &mut form,
            (nw, nv),
            c.polar_inertia,
            params.length,
            [&ints_w.slope, &ints_v.slope, &c.slope_wv],
            [&c.slope_w, &c.slope_v],
            &c.integral,
            &t.integrals.chi_chi,
            [&k.w.tip_value, &k.v.tip_value],
        );
    }
    // z = [w_L, v_L, W, V, Θ] = Zη.
    let mut z = DMatrix::zeros(5, n);
    for i in 0..nw {
        z[(0, i)] = k.w.tip_value[i];
        z[(2, i)] = k.w.tip_slope[i];
    }
    for i in 0..nv {
        z[(1, nw + i)] = k.v.tip_value[i];
        z[(3, nw + i)] = k.v.tip_slope[i];
    }
    if let Some(t) = twist {
        for j in 0..nt {
            z[(4, nw + nv + j)] = t.constants.tip_value[j];
        }
    }
    let mut axial = DMatrix::zeros(n, n);
    axial.view_mut((0, 0), (nw, nw)).copy_from(&k.w.slope);
    axial.view_mut((nw, nw), (nv, nv)).copy_from(&k.v.slope);
    let pl = &params.payload;
    let body = crate::coupling::TipSpace::new(
        pl.mass,
        pl.offset,
        pl.axial_inertia,
        params.hub_offset + params.length,
        twist.is_some(),
    );
    add_tip_body(&mut form, &body, &z, &axial);
    form.finish()
}

/// One of the two bending planes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plane {
    /// Deflection w along y₃ (stiffness EI_z); the plane of rotation when ζ_L = 0.
    W,
    /// Deflection v along z₃ (stiffness EI_y); out of the plane of rotation when ζ_L = 0.
    V,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{ModalDamping, Section};
    use approx::assert_relative_eq;

    #[test]
    fn rig_frequencies_and_constants() {
        // Reference: docs/model.md §5 (clamped-free rig): f_w = 1.142, 7.159 Hz; f_v = 22.85, 143.2 Hz;
        // α = [−1.3652, −0.2178] m and d1 = [1.566, 0.868] at h = 0.
        let link = FlexibleLink::new(LinkParams::paper_rig()).unwrap();
        let fw: Vec<f64> = link
            .basis_frequencies(Plane::W)
            .iter()
            .map(|w| w / std::f64::consts::TAU)
            .collect();
        let fv: Vec<f64> = link
            .basis_frequencies(Plane::V)
            .iter()
            .map(|w| w / std::f64::consts::TAU)
            .collect();
        assert_relative_eq!(fw[0], 1.142, epsilon = 5e-4);
        assert_relative_eq!(fw[1], 7.159, epsilon = 5e-4);
        assert_relative_eq!(fv[0], 22.85, epsilon = 5e-3);
        assert_relative_eq!(fv[1], 143.2, epsilon = 5e-2);
        let c = &link.constants().w;
        assert_relative_eq!(c.alpha()[0], -1.3652, epsilon = 5e-5);
        assert_relative_eq!(c.alpha()[1], -0.2178, epsilon = 5e-5);
        assert_relative_eq!(c.d1()[0], 1.566, epsilon = 5e-4);
        assert_relative_eq!(c.d1()[1], 0.868, epsilon = 5e-4);
    }

    #[test]
    fn invalid_parameters_name_the_field() {
        let bad = |p: LinkParams| FlexibleLink::new(p).unwrap_err();
        let rig = LinkParams::paper_rig;
        assert_eq!(
            bad(LinkParams {
                length: 0.0,
                ..rig()
            }),
            ParamError::NotPositive {
                field: "length",
                value: 0.0
            }
        );
        assert!(matches!(
            bad(LinkParams {
                youngs_modulus: f64::NAN,
                ..rig()
            }),
            ParamError::NotPositive {
                field: "youngs_modulus",
                ..
            }
        ));
        assert!(matches!(
            bad(LinkParams {
                density: f64::INFINITY,
                ..rig()
            }),
            ParamError::NotPositive {
                field: "density",
                ..
            }
        ));
        assert!(matches!(
            bad(LinkParams {
                section: Section::general(1e-4, -1.0, 1e-9),
                ..rig()
            }),
            ParamError::NotPositive {
                field: "section.i_y",
                ..
            }
        ));
        assert!(matches!(
            bad(rig().with_payload(-0.1, 0.0)),
            ParamError::Negative {
                field: "payload.mass",
                ..
            }
        ));
        assert!(matches!(
            bad(rig().with_hub_offset(f64::NAN)),
            ParamError::Negative {
                field: "hub_offset",
                ..
            }
        ));
        assert_eq!(
            bad(rig().with_damping(
                ModalDamping::PerMode(vec![0.01]),
                ModalDamping::Uniform(0.0)
            )),
            ParamError::WrongLength {
                field: "damping_w",
                given: 1,
                modes: 2
            }
        );
        assert!(matches!(
            bad(rig().with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(-0.01))),
            ParamError::Negative {
                field: "damping_v",
                ..
            }
        ));
        // The message names the field too.
        assert_eq!(
            bad(LinkParams {
                length: -1.0,
                ..rig()
            })
            .to_string(),
            "`length` must be positive and finite, got -1"
        );
    }

    #[test]
    fn zero_modes_is_a_rigid_link() {
        let link = FlexibleLink::new(LinkParams::paper_rig().with_modes(0, 0)).unwrap();
        assert!(link.constants().is_empty());
        // J_0 of a uniform rod about its end: ρA L³/3.
        assert_relative_eq!(
            link.constants().j0,
            0.216 * 1.2f64.powi(3) / 3.0,
            max_relative = 1e-14
        );
    }
}

#[cfg(test)]
mod foreshortening_tests {
    use super::*;

    #[test]
    fn without_foreshortening_the_geometric_stiffness_matrices_vanish() {
        // Reference: u = −½∫(w'² + v'²) is the only source of K_c, K_m and S (docs/model.md §2, §3).
        let with = FlexibleLink::new(LinkParams::paper_rig().with_payload(0.1, 1e-4)).unwrap();
        let without = FlexibleLink::new(
            LinkParams::paper_rig()
                .with_payload(0.1, 1e-4)
                .without_foreshortening(),
        )
        .unwrap();
        assert!(
            with.constants().w.centrifugal_stiffness.amax() > 0.0
                && with.constants().w.slope.amax() > 0.0
        );
        assert_eq!(without.constants().w.centrifugal_stiffness.amax(), 0.0);
        assert_eq!(without.constants().w.axial_gravity_stiffness.amax(), 0.0);
        assert_eq!(without.constants().w.slope.amax(), 0.0);
        // Everything else is unchanged.
        assert_eq!(
            with.constants().w.modal_mass,
            without.constants().w.modal_mass
        );
        assert_eq!(
            with.constants().w.stiffness,
            without.constants().w.stiffness
        );
    }
}
