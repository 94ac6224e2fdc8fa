//! The rig's printed equations carry the corrected eqs. (23)-(24) and hub equation of docs/model.md §3.7, §4.
//!
//! Reference: flexlink's own modal constants for the same link (an independent code path from chain's
//! recursion), and the closed form J_0 = ρA[(h+L)³ − h³]/3 of the robot file's comment: in
//! M(x)ẍ + h = Q with M = [[J, b cᵀ, −a cᵀ], [b c, M_qq, 0], [−a c, 0, M_qq]], a = sin ζ_L, b = cos ζ_L,
//! the w₁ row has M_qq,11 q̈₁ + b c₁ θ̈ + K_w,11 q₁ + D_w,1 q̇₁, the v₁ row −a c₁ θ̈, the hub row J θ̈.

mod common;

use common::*;
use flexlink::{FlexibleLink, LinkParams, ModalDamping};
use symbolic::{Expr, Polynomial, Style, SymbolicRobot, equations};

fn row(sym: &SymbolicRobot, i: usize) -> Polynomial {
    let _scope = sym.context().enter();
    let nq = sym.nq();
    let mut lhs = sym.bias[i];
    for j in 0..nq {
        lhs += sym.mass[i * nq + j] * sym.qdd[j];
    }
    Polynomial::expand(lhs, 10_000).expect("the rig's rows expand")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
}

#[test]
fn rig_rows_have_the_corrected_coefficients() {
    let sym = SymbolicRobot::new(&model(&robot("paper_rig_roll15")));
    let (h, roll) = (0.05, 0.2617993877991494f64);
    let (a, b) = roll.sin_cos();
    let link = FlexibleLink::new(
        LinkParams::paper_rig()
            .with_hub_offset(h)
            .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.005)),
    )
    .unwrap();
    let k = link.constants();
    let c1 = k.w.hub_coupling_translational[0];
    let one = |x: Expr| [(x, 1)];
    let [th, q1, _, p1, _] = [0, 1, 2, 3, 4].map(|i| sym.q[i]);
    let [thdd, q1dd, _, p1dd, _] = [0, 1, 2, 3, 4].map(|i| sym.qdd[i]);
    let _scope = sym.context().enter();
    let w1 = row(&sym, 1);
    assert!(close(w1.coefficient(&one(q1dd)), k.w.modal_mass[(0, 0)]));
    assert!(close(w1.coefficient(&one(thdd)), b * c1));
    assert!(close(w1.coefficient(&one(q1)), k.w.stiffness[(0, 0)]));
    assert!(close(w1.coefficient(&one(sym.qd[1])), link.damping_w()[0]));
    assert_eq!(w1.coefficient(&one(p1dd)), 0.0);
    let v1 = row(&sym, 3);
    assert!(close(v1.coefficient(&one(thdd)), -a * c1));
    assert!(close(v1.coefficient(&one(p1)), k.v.stiffness[(0, 0)]));
    // Hub row: J(0) = J_hub + N²J_r + J_0, with J_0 in closed form (L = 1.2 m, ρA = 0.216 kg/m).
    let j0 = 0.216 * ((h + 1.2f64).powi(3) - h.powi(3)) / 3.0;
    let j = 1.44e-3 + 50.0 * 50.0 * 1.42e-5 + j0;
    let hub = row(&sym, 0);
    assert!((hub.coefficient(&one(thdd)) - j).abs() < 1e-12 * j);
    assert_eq!(hub.coefficient(&one(th)), 0.0, "no hub stiffness");
    assert!(
        close(hub.coefficient(&one(sym.qd[0])), 0.01),
        "viscous friction"
    );
    // And the printed LaTeX row shows those terms.
    let latex = equations(&sym, Style::Latex { digits: 5 });
    assert!(latex.temporaries.is_empty());
    assert!(
        latex.rows[1].contains(r"0.0648 \ddot{q}_{1}"),
        "{}",
        latex.rows[1]
    );
    assert!(latex.rows[1].ends_with("= 0"));
    assert!(latex.rows[0].ends_with(r"= \tau"));
}
