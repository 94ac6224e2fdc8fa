//! The twist's turn of the sections' principal axes in the bending energy (`docs/model.md` §2.8, §9.1).
//!
//! Under `curvature="nonlinear"` the twist θ_t is measured from the frame carried without spin, whose
//! normals give the curvatures κ_w, κ_v of [`crate::curvature`]. A twisting section's principal axes are
//! turned from that frame by θ_t about the tangent, so in the section's own axes the curvatures are
//!
//! ```text
//! κ₁ = κ_w cos θ_t + κ_v sin θ_t,   κ₂ = −κ_w sin θ_t + κ_v cos θ_t,
//! ```
//!
//! (the sign of the γ term: κ_w += θ_t v'', κ_v −= θ_t w'' to first order), and ½∫(EI_z κ₁² + EI_y κ₂²)
//! exceeds ½∫(EI_z κ_w² + EI_y κ_v²) by, to fourth order with θ_t of first order like the slopes,
//!
//! ```text
//! V_tb = (EI_z − EI_y) ∫ [ θ_t w''v'' + ½ θ_t² (v''² − w''²) ] dx.
//! ```
//!
//! With θ_t = χᵀr, w'' = φ_w''ᵀq, v'' = φ_v''ᵀp it is a cubic and a quartic form with constant tensors,
//! integrated once by the twist integrals' rule:
//!
//! ```text
//! V_tb = Σ T_kij r_k q_i p_j + ½ Σ r_k r_l (A_klij p_i p_j − B_klij q_i q_j),
//! T_kij = Δ∫χ_k φ_w,i''φ_v,j'',  A_klij = Δ∫χ_kχ_l φ_v,i''φ_v,j'',  B_klij = Δ∫χ_kχ_l φ_w,i''φ_w,j'',
//! ```
//!
//! Δ = EI_z − EI_y. The term is zero, with zero Hessian, at the undeformed state, and vanishes for equal
//! stiffnesses; it is the lateral-torsional coupling of a flat bar.

use crate::basis::{ModeBasis, TwistBasis};
use crate::quadrature::CompositeRule;
use crate::scalar::Scalar;

/// V_tb of one link (module docs): the tensors T, A and B with Δ = EI_z − EI_y folded in.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TwistBendingEnergy {
    nw: usize,
    nv: usize,
    nt: usize,
    /// T_kij at k·n_w·n_v + i·n_v + j (J per unit r_k q_i p_j).
    cubic: Vec<f64>,
    /// A_klij at (k·n_t + l)·n_v² + i·n_v + j (J per unit r_k r_l p_i p_j).
    quartic_v: Vec<f64>,
    /// B_klij at (k·n_t + l)·n_w² + i·n_w + j (J per unit r_k r_l q_i q_j).
    quartic_w: Vec<f64>,
}

/// φ'' of every shape of `b` at every node of `rule`, node-major.
fn curvatures(b: &ModeBasis, rule: &CompositeRule) -> Vec<f64> {
    rule.nodes
        .iter()
        .flat_map(|&x| (0..b.len()).map(move |j| b.eval(j, x, 2)))
        .collect()
}

/// Σ_g w_g χ_kχ_l φ_i''φ_j'' at (k·n_t + l)·n² + i·n + j, for the shapes' curvatures `d2` (node-major, n
/// per node) and the twist values `chi` (node-major, n_t per node), times `scale`.
fn quartic(chi: &[f64], d2: &[f64], n: usize, nt: usize, wts: &[f64], scale: f64) -> Vec<f64> {
    let mut out = vec![0.0; nt * nt * n * n];
    if out.is_empty() {
        return out;
    }
    for (g, &wt) in wts.iter().enumerate() {
        let (c, f) = (&chi[g * nt..(g + 1) * nt], &d2[g * n..(g + 1) * n]);
        for (kl, o) in out.chunks_exact_mut(n * n).enumerate() {
            let tt = wt * scale * c[kl / nt] * c[kl % nt];
            for (ij, e) in o.iter_mut().enumerate() {
                *e += tt * f[ij / n] * f[ij % n];
            }
        }
    }
    out
}

impl TwistBendingEnergy {
    /// The tensors by the rule `rule` on [0, L] (the twist integrals' rule, split at the kinks of every
    /// field); `ei_z`, `ei_y` the bending stiffnesses of w and v (N·m²).
    pub(crate) fn new(
        basis_w: &ModeBasis,
        basis_v: &ModeBasis,
        basis_t: &TwistBasis,
        ei_z: f64,
        ei_y: f64,
        rule: &CompositeRule,
    ) -> Self {
        let (nw, nv, nt) = (basis_w.len(), basis_v.len(), basis_t.len());
        let delta = ei_z - ei_y;
        let (w2, v2) = (curvatures(basis_w, rule), curvatures(basis_v, rule));
        let chi: Vec<f64> = rule
            .nodes
            .iter()
            .flat_map(|&x| (0..nt).map(move |k| basis_t.eval(k, x, 0)))
            .collect();
        let wts = &rule.weights;
        let mut cubic = vec![0.0; nt * nw * nv];
        for (g, &wt) in wts.iter().enumerate() {
            let (c, fw, fv) = (
                &chi[g * nt..(g + 1) * nt],
                &w2[g * nw..(g + 1) * nw],
                &v2[g * nv..(g + 1) * nv],
            );
            for (kij, e) in cubic.iter_mut().enumerate() {
                let (k, ij) = (kij / (nw * nv), kij % (nw * nv));
                *e += wt * delta * c[k] * fw[ij / nv] * fv[ij % nv];
            }
        }
        Self {
            nw,
            nv,
            nt,
            cubic,
            quartic_v: quartic(&chi, &v2, nv, nt, wts, delta),
            quartic_w: quartic(&chi, &w2, nw, nt, wts, delta),
        }
    }

    /// The scratch length of [`Self::add_gradient`].
    pub(crate) fn scratch_len(&self) -> usize {
        let (nw, nv, nt) = (self.nw, self.nv, self.nt);
        nt * nt + 2 * nw * nv + 2 * nv * nv + 2 * nw * nw
    }

    /// V_tb(η) (J) at η = [q; p; r] (at least n_w + n_v + n_t values). Performs no heap allocation.
    pub(crate) fn energy<S: Scalar>(&self, eta: &[S]) -> S {
        let (nw, nv, nt) = (self.nw, self.nv, self.nt);
        let (q, p, r) = (&eta[..nw], &eta[nw..nw + nv], &eta[nw + nv..nw + nv + nt]);
        let mut v = S::zero();
        // Σ_ij q_i p_j (Σ_k T_kij r_k).
        for (i, qi) in q.iter().enumerate() {
            for (j, pj) in p.iter().enumerate() {
                let mut s = S::zero();
                for (k, rk) in r.iter().enumerate() {
                    s.add_scaled(rk, self.cubic[(k * nw + i) * nv + j]);
                }
                v += s * &(qi.clone() * pj);
            }
        }
        // ½ Σ_ij x_i x_j (Σ_kl C_klij r_k r_l) for x = p (C = A) and x = q (C = −B).
        let mut quart = S::zero();
        for (x, c, n, sign) in [
            (p, &self.quartic_v, nv, 1.0),
            (q, &self.quartic_w, nw, -1.0),
        ] {
            for (i, xi) in x.iter().enumerate() {
                for (j, xj) in x.iter().enumerate() {
                    let mut rr = S::zero();
                    for (k, rk) in r.iter().enumerate() {
                        let mut u = S::zero();
                        for (l, rl) in r.iter().enumerate() {
                            u.add_scaled(rl, c[((k * nt + l) * n + i) * n + j]);
                        }
                        rr += u * rk;
                    }
                    quart += rr * &(xi.clone() * xj) * sign;
                }
            }
        }
        v + quart * 0.5
    }

    /// g += ∂V_tb/∂η for η = [q; p; r] (`eta` and `g` of at least n_w + n_v + n_t values); `scratch` of
    /// length [`Self::scratch_len`]. Performs no heap allocation.
    pub(crate) fn add_gradient<S: Scalar>(&self, eta: &[S], scratch: &mut [S], g: &mut [S]) {
        let (nw, nv, nt) = (self.nw, self.nv, self.nt);
        let (q, p, r) = (&eta[..nw], &eta[nw..nw + nv], &eta[nw + nv..nw + nv + nt]);
        let (rr, rest) = scratch.split_at_mut(nt * nt);
        let (mix, rest) = rest.split_at_mut(nw * nv);
        let (qp, rest) = rest.split_at_mut(nw * nv);
        let (abar, rest) = rest.split_at_mut(nv * nv);
        let (pp, rest) = rest.split_at_mut(nv * nv);
        let (bbar, rest) = rest.split_at_mut(nw * nw);
        let qq = &mut rest[..nw * nw];
        let outer = |a: &[S], b: &[S], out: &mut [S]| {
            for (o, (ia, ib)) in out
                .iter_mut()
                .zip((0..a.len()).flat_map(|i| (0..b.len()).map(move |j| (i, j))))
            {
                *o = a[ia].clone() * &b[ib];
            }
        };
        outer(r, r, rr);
        outer(q, p, qp);
        outer(p, p, pp);
        outer(q, q, qq);
        // mix = Σ_k r_k T_k (n_w × n_v); Ā = Σ_kl r_k r_l A_kl; B̄ = Σ_kl r_k r_l B_kl.
        for (ij, m) in mix.iter_mut().enumerate() {
            *m = S::zero();
            for (k, rk) in r.iter().enumerate() {
                m.add_scaled(rk, self.cubic[k * nw * nv + ij]);
            }
        }
        for (bar, c, n) in [
            (&mut *abar, &self.quartic_v, nv),
            (&mut *bbar, &self.quartic_w, nw),
        ] {
            for (ij, e) in bar.iter_mut().enumerate() {
                *e = S::zero();
                for (kl, z) in rr.iter().enumerate() {
                    e.add_scaled(z, c[kl * n * n + ij]);
                }
            }
        }
        let (gq, rest) = g.split_at_mut(nw);
        let (gp, rest) = rest.split_at_mut(nv);
        let gr = &mut rest[..nt];
        // ∂/∂q_i = Σ_j mix_ij p_j − Σ_j B̄_ij q_j;  ∂/∂p_j = Σ_i mix_ij q_i + Σ_i Ā_ji p_i.
        for (i, gi) in gq.iter_mut().enumerate() {
            for (j, pj) in p.iter().enumerate() {
                gi.add_product(&mix[i * nv + j], pj);
            }
            for (j, qj) in q.iter().enumerate() {
                *gi -= bbar[i * nw + j].clone() * qj;
            }
        }
        for (j, gj) in gp.iter_mut().enumerate() {
            for (i, qi) in q.iter().enumerate() {
                gj.add_product(&mix[i * nv + j], qi);
            }
            for (i, pi) in p.iter().enumerate() {
                gj.add_product(&abar[j * nv + i], pi);
            }
        }
        // ∂/∂r_k = Σ_ij T_kij q_i p_j + Σ_l r_l Σ_ij (A_klij p_i p_j − B_klij q_i q_j).
        for (k, gk) in gr.iter_mut().enumerate() {
            let mut s = S::zero();
            for (ij, z) in qp.iter().enumerate() {
                s.add_scaled(z, self.cubic[k * nw * nv + ij]);
            }
            for (l, rl) in r.iter().enumerate() {
                let kl = k * nt + l;
                let mut u = S::zero();
                for (ij, z) in pp.iter().enumerate() {
                    u.add_scaled(z, self.quartic_v[kl * nv * nv + ij]);
                }
                for (ij, z) in qq.iter().enumerate() {
                    u.add_scaled(z, -self.quartic_w[kl * nw * nw + ij]);
                }
                s += u * rl;
            }
            *gk += s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{LinkParams, Section};
    use crate::{BasisKind, Corrections, FlexibleLink, Plane};
    use testkit::SplitMix;

    fn link(section: Section, modes: (usize, usize, usize), basis: BasisKind) -> FlexibleLink {
        FlexibleLink::new(
            LinkParams::new(0.9, 70e9, 2700.0, section)
                .with_modes(modes.0, modes.1)
                .with_torsion(modes.2, 26e9)
                .with_basis(basis)
                .with_corrections(Corrections::tip())
                .with_nonlinear_curvature(),
        )
        .expect("valid link")
    }

    /// V_tb straight from the curvatures in the section's axes (module docs) on a finer rule: the exact
    /// ½∫(EI_z κ₁² + EI_y κ₂²) − ½∫(EI_z w''² + EI_y v''²) with κ_w = w'', κ_v = v'' and the full cos θ_t,
    /// sin θ_t, whose expansion V_tb is to fourth order.
    fn direct(l: &FlexibleLink, eta: &[f64]) -> f64 {
        let (bw, bv, bt) = (l.basis(Plane::W), l.basis(Plane::V), l.basis_t());
        let (nw, nv) = (bw.len(), bv.len());
        let (z, y) = (l.bending_stiffness_w(), l.bending_stiffness_v());
        let rule = CompositeRule::new(0.0, l.params().length, 16, 24);
        let (q, p, r) = (&eta[..nw], &eta[nw..nw + nv], &eta[nw + nv..]);
        rule.integrate(|x| {
            let w2: f64 = (0..nw).map(|j| bw.eval(j, x, 2) * q[j]).sum();
            let v2: f64 = (0..nv).map(|j| bv.eval(j, x, 2) * p[j]).sum();
            let th: f64 = (0..r.len()).map(|k| bt.eval(k, x, 0) * r[k]).sum();
            let (s, c) = th.sin_cos();
            let (k1, k2) = (w2 * c + v2 * s, -w2 * s + v2 * c);
            0.5 * (z * (k1 * k1 - w2 * w2) + y * (k2 * k2 - v2 * v2))
        })
    }

    #[test]
    fn tensor_form_equals_the_rotated_curvatures_to_fourth_order() {
        // Reference: the exact energy in the section's axes (`direct`) at amplitude s and s/2: V_tb
        // matches it to its expansion's fifth-order remainder (θ_t³w''v''), so the gap falls as s⁵ while
        // V_tb falls as s³ (its cubic term): the relative gap by 4(1 + O(s)) from s to s/2, the O(s) from
        // the quartic term and the sixth-order remainder beside the leading ones.
        let mut rng = SplitMix(5);
        let l = link(
            Section::rectangle(0.008, 0.0134),
            (3, 2, 2),
            BasisKind::ClampedFree,
        );
        let c = l.twist_bending().unwrap();
        let (n, nb) = (l.modal_coordinates(), l.modes_w() + l.modes_v());
        let eta: Vec<f64> = (0..n).map(|_| rng.symmetric(1.0)).collect();
        let scaled = |s: f64| -> Vec<f64> {
            // Bending coordinates in metres (slopes ~ s), twist in radians.
            eta.iter()
                .enumerate()
                .map(|(a, e)| e * s * if a < nb { 0.1 } else { 1.0 })
                .collect()
        };
        let gap = |s: f64| {
            let e = scaled(s);
            let (v, r) = (c.energy(&e), direct(&l, &e));
            ((v - r) / r).abs()
        };
        let (g1, g2) = (gap(0.02), gap(0.01));
        assert!(g1 < 1e-3, "relative gap {g1:e} at 0.02");
        assert!((g1 / g2 - 4.0).abs() < 0.3, "gap ratio {}", g1 / g2);
    }

    #[test]
    fn gradient_is_the_derivative_of_the_energy() {
        // Reference: forward-mode dual numbers on V_tb itself, one direction at a time.
        for modes in [(3, 2, 2), (2, 3, 1), (2, 0, 2), (0, 2, 3)] {
            let l = link(
                Section::rectangle(0.008, 0.0134),
                modes,
                BasisKind::ClampedTipMass,
            );
            let c = l.twist_bending().unwrap();
            let n = l.modal_coordinates();
            let mut rng = SplitMix(11);
            let eta: Vec<f64> = (0..n).map(|_| rng.symmetric(0.08)).collect();
            let g = crate::test_support::added_gradient(&eta, c.scratch_len(), |e, s, g| {
                c.add_gradient(e, s, g)
            });
            assert!(g.iter().any(|x| *x != 0.0), "{modes:?}: zero gradient");
            crate::test_support::assert_gradient_is_the_derivative(
                &eta,
                &g,
                |d| c.energy(d),
                1e-12,
                &format!("{modes:?}"),
            );
        }
    }

    #[test]
    fn the_term_is_built_only_for_a_twisting_flat_nonlinear_beam() {
        // Reference: V_tb ∝ EI_z − EI_y, and it needs the twist and the no-spin frame of §2.8.
        let flat = Section::rectangle(0.008, 0.0134);
        assert!(
            link(flat, (2, 2, 1), BasisKind::ClampedFree)
                .twist_bending()
                .is_some()
        );
        let square = link(
            Section::rectangle(0.01, 0.01),
            (2, 2, 1),
            BasisKind::ClampedFree,
        );
        assert!(square.twist_bending().is_none());
        let untwisted = FlexibleLink::new(
            LinkParams::new(0.9, 70e9, 2700.0, flat)
                .with_modes(2, 2)
                .with_nonlinear_curvature(),
        )
        .unwrap();
        assert!(untwisted.twist_bending().is_none());
        let linear = FlexibleLink::new(
            LinkParams::new(0.9, 70e9, 2700.0, flat)
                .with_modes(2, 2)
                .with_torsion(1, 26e9),
        )
        .unwrap();
        assert!(linear.twist_bending().is_none());
    }

    #[test]
    fn the_twist_integrals_rule_is_converged_for_the_tensors() {
        // Reference: the same tensors on a rule with twice the panels (quadrature convergence).
        let l = link(
            Section::rectangle(0.008, 0.0134),
            (4, 3, 3),
            BasisKind::ClampedTipMass,
        );
        let (bw, bv, bt) = (l.basis(Plane::W), l.basis(Plane::V), l.basis_t());
        let coarse = l.twist_bending().unwrap();
        let fine_rule = CompositeRule::new(0.0, l.params().length, 40, 24);
        let fine = TwistBendingEnergy::new(
            bw,
            bv,
            bt,
            l.bending_stiffness_w(),
            l.bending_stiffness_v(),
            &fine_rule,
        );
        for (a, b) in [
            (&coarse.cubic, &fine.cubic),
            (&coarse.quartic_v, &fine.quartic_v),
            (&coarse.quartic_w, &fine.quartic_w),
        ] {
            let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let err = a
                .iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(err <= 1e-11 * scale, "{err:e} of {scale:e}");
        }
    }
}
