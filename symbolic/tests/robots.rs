//! The symbolic equations of every shipped robot against the generic f64 path.
//!
//! References: `chain`'s f64 forward dynamics, mass matrix and bias (themselves checked against Pinocchio,
//! an independent Lagrangian model and flexlink's hub link), at random states: M and h to 1e-12 of their
//! scale; q̈ by its backward error (1e-12) and within cond(M)·10³ε of the f64 solve. num-dual's exact
//! derivatives of the same f64 code for the symbolic derivatives.

mod common;

use chain::lump_fixed_bodies;
use common::*;
use num_dual::{Derivative, DualDVec64};
use symbolic::{SymbolicRobot, Tape, derivatives, robot_sizes};

#[test]
fn symbolic_equations_equal_the_f64_path_on_every_robot() {
    let mut rng = SplitMix(7);
    for path in robot_files() {
        let model = model(&path);
        let sym = SymbolicRobot::new(&model);
        let _scope = sym.context().enter();
        let nq = sym.nq();
        let mut inputs = sym.q.clone();
        inputs.extend(&sym.qd);
        inputs.extend(&sym.tau);
        let roots: Vec<_> = sym
            .mass
            .iter()
            .chain(&sym.bias)
            .chain(&sym.acceleration)
            .copied()
            .collect();
        let tape = Tape::new(&roots, &inputs).unwrap();
        for _ in 0..3 {
            let (q, qd) = random_state(&mut rng, &sym.is_joint);
            let tau: Vec<f64> = (0..nq).map(|_| rng.symmetric(1.0)).collect();
            let (m, h, a) = reference(&model, &q, &qd, &tau);
            let mut x = q.clone();
            x.extend(&qd);
            x.extend(&tau);
            let v = tape.eval(&x);
            let (vm, rest) = v.split_at(nq * nq);
            let (vh, va) = rest.split_at(nq);
            let name = path.file_name().unwrap().to_string_lossy();
            assert!(rel_err(vm, &m) < 1e-12, "{name}: M {:e}", rel_err(vm, &m));
            assert!(rel_err(vh, &h) < 1e-12, "{name}: h {:e}", rel_err(vh, &h));
            check_accelerations(&name, &m, &h, &tau, va, &a);
        }
        let [sm, sh, sa] = robot_sizes(&sym);
        println!(
            "{:<24} nq = {nq:2}: operations before/after CSE: M {:.3e}/{}, h {:.3e}/{}, forward dynamics {:.3e}/{}",
            path.file_stem().unwrap().to_string_lossy(),
            sm.tree_operations,
            sm.dag_operations,
            sh.tree_operations,
            sh.dag_operations,
            sa.tree_operations,
            sa.dag_operations
        );
    }
}

/// Reference: num-dual's derivatives of chain's f64 code (exact derivatives of the same arithmetic). M and h
/// agree to 1e-11 of each column's scale (different operation order only). For q̈ = M⁻¹(τ − h) the two
/// results solve with M in different orders, so they may differ by the linear-system bound cond(M)·δ with
/// δ the relative round-off of the data; δ = 10³ε allows for the ~10² operations behind each entry.
#[test]
fn symbolic_derivatives_equal_dual_number_derivatives() {
    let mut rng = SplitMix(11);
    for stem in ["paper_rig_roll15", "elbow_roll_arm"] {
        let model = model(&robot(stem));
        let sym = SymbolicRobot::new(&model);
        let _scope = sym.context().enter();
        let nq = sym.nq();
        let (q, qd) = random_state(&mut rng, &sym.is_joint);
        let tau: Vec<f64> = (0..nq).map(|_| rng.symmetric(1.0)).collect();
        // Dual numbers: all 2·nq directions (q, then q̇) in one pass of the generic code.
        let seed = |x: &[f64], offset: usize| -> Vec<DualDVec64> {
            x.iter()
                .enumerate()
                .map(|(i, v)| {
                    let mut e = nalgebra::DVector::zeros(2 * nq);
                    e[offset + i] = 1.0;
                    DualDVec64::new(*v, Derivative::some(e))
                })
                .collect()
        };
        let (qs, qds) = (seed(&q, 0), seed(&qd, nq));
        let taus: Vec<DualDVec64> = tau.iter().map(|t| DualDVec64::from(*t)).collect();
        // The same generic code as the symbolic path: body-frame composite inertias, bias, Cholesky solve.
        let mut ws = chain::ChainWorkspace::<DualDVec64>::new(&model);
        let m_cols = symbolic::mass_matrix_rows(&model, &qs);
        let h_dual = chain::bias_forces(&model, &mut ws, &qs, &qds).clone();
        let rhs: Vec<DualDVec64> = (0..nq).map(|i| taus[i].clone() - &h_dual[i]).collect();
        let acc = chain::ldlt_solve(nq, &m_cols, &rhs);
        let m_dual = nalgebra::DMatrix::from_fn(nq, nq, |i, j| m_cols[i * nq + j].clone());
        let m_f64 = m_dual.map(|d| d.re);
        let ev = m_f64.symmetric_eigenvalues();
        let cond = ev.max() / ev.min();
        let tol_acc = cond * 1e3 * f64::EPSILON;
        let mut inputs = sym.q.clone();
        inputs.extend(&sym.qd);
        inputs.extend(&sym.tau);
        let mut x = q.clone();
        x.extend(&qd);
        x.extend(&tau);
        let eps = |d: &DualDVec64, k: usize| {
            d.eps
                .clone()
                .unwrap_generic(nalgebra::Dyn(2 * nq), nalgebra::U1)[k]
        };
        let (mut worst_mh, mut worst_acc) = (0.0f64, 0.0f64);
        for (k, var) in sym.q.iter().chain(&sym.qd).enumerate() {
            let roots: Vec<_> = sym
                .mass
                .iter()
                .chain(&sym.bias)
                .chain(&sym.acceleration)
                .copied()
                .collect();
            let d = derivatives(&roots, *var);
            let got = Tape::new(&d, &inputs).unwrap().eval(&x);
            let want_m: Vec<f64> = (0..nq * nq)
                .map(|i| eps(&m_dual[(i / nq, i % nq)], k))
                .collect();
            let want_h: Vec<f64> = h_dual.iter().map(|h| eps(h, k)).collect();
            let want_a: Vec<f64> = acc.iter().map(|a| eps(a, k)).collect();
            let (gm, rest) = got.split_at(nq * nq);
            let (gh, ga) = rest.split_at(nq);
            if want_m.iter().any(|v| *v != 0.0) {
                worst_mh = worst_mh.max(rel_err(gm, &want_m));
            }
            worst_mh = worst_mh.max(rel_err(gh, &want_h));
            worst_acc = worst_acc.max(rel_err(ga, &want_a));
        }
        println!(
            "{stem}: cond(M) = {cond:.2e}; worst dM, dh {worst_mh:.1e}; worst dqdd {worst_acc:.1e} (bound {tol_acc:.1e})"
        );
        assert!(worst_mh < 1e-11, "{stem}: dM, dh {worst_mh:e}");
        assert!(
            worst_acc < tol_acc,
            "{stem}: dqdd {worst_acc:e} > {tol_acc:e}"
        );
    }
}

/// Reference: the f64 path of the robot as loaded. Merging a rigid body fixed to a rigid parent leaves the
/// chain's kinetic and potential energy, so M and h, unchanged; at random states they agree to 1e-12 of
/// their scale on every robot, and the elbow-roll arm's payload (fixed to the wrist housing) is merged.
#[test]
fn lumping_fixed_rigid_bodies_keeps_the_dynamics() {
    let mut rng = SplitMix(23);
    for path in robot_files() {
        let model = model(&path);
        let lumped = lump_fixed_bodies(&model);
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let is_joint: Vec<bool> = (0..model.nq())
            .map(|i| model.bodies().iter().any(|b| b.coordinate == Some(i)))
            .collect();
        let mut ws = chain::ChainWorkspace::<f64>::new(&model);
        let mut wl = chain::ChainWorkspace::<f64>::new(&lumped);
        for _ in 0..3 {
            let (q, qd) = random_state(&mut rng, &is_joint);
            let m = chain::mass_matrix(&model, &mut ws, &q).clone();
            let ml = chain::mass_matrix(&lumped, &mut wl, &q).clone();
            let h = chain::bias_forces(&model, &mut ws, &q, &qd).clone();
            let hl = chain::bias_forces(&lumped, &mut wl, &q, &qd).clone();
            assert!(rel_err(ml.as_slice(), m.as_slice()) < 1e-12, "{name}: M");
            assert!(rel_err(hl.as_slice(), h.as_slice()) < 1e-12, "{name}: h");
        }
        if name == "elbow_roll_arm" {
            assert_eq!(lumped.bodies().len(), model.bodies().len() - 1);
            assert!(lumped.bodies().iter().all(|b| b.name != "payload"));
        }
    }
}

/// Reference: chain's f64 path, as above, on a hub with a flat twisting strip under
/// `curvature="nonlinear"`, whose bending energy holds the twist's turn of the principal axes V_tb
/// (docs/model.md §2.8): its cubic and quartic forms reach M's and h's expressions through the same generic
/// code. At these states (twist ~5e-3 rad) V_tb's gradient is of the order θ_t|EI_z − EI_y|/EI of the
/// bending rows' elastic part, 5e-3 and more, far above the tolerance.
#[test]
fn symbolic_equations_equal_the_f64_path_with_the_twists_turn_of_the_principal_axes() {
    let text = r#"<robot name="flat_twist" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub"><inertial><mass value="0.8"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/></inertial></link>
  <link name="beam">
    <flex:beam length="0.9" modes="2" modes_t="2" basis="clamped-free" curvature="nonlinear">
      <flex:material youngs_modulus="70e9" density="2700" shear_modulus="26e9"/>
      <flex:rectangle along_y="0.004" along_z="0.030"/>
    </flex:beam>
  </link>
  <joint name="motor" type="continuous"><parent link="base"/><child link="hub"/><axis xyz="0 0 1"/></joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/><origin xyz="0.05 0 0" rpy="0.3 0 0"/></joint>
</robot>"#;
    let robot = chain::from_str(text).unwrap();
    let model = chain::ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
    let sym = SymbolicRobot::new(&model);
    let _scope = sym.context().enter();
    let nq = sym.nq();
    let mut inputs = sym.q.clone();
    inputs.extend(&sym.qd);
    let roots: Vec<_> = sym.mass.iter().chain(&sym.bias).copied().collect();
    let tape = Tape::new(&roots, &inputs).unwrap();
    let mut rng = SplitMix(17);
    for _ in 0..3 {
        let (q, qd) = random_state(&mut rng, &sym.is_joint);
        let (m, h, _) = reference(&model, &q, &qd, &vec![0.0; nq]);
        let mut x = q.clone();
        x.extend(&qd);
        let v = tape.eval(&x);
        let (vm, vh) = v.split_at(nq * nq);
        assert!(rel_err(vm, &m) < 1e-12, "M {:e}", rel_err(vm, &m));
        assert!(rel_err(vh, &h) < 1e-12, "h {:e}", rel_err(vh, &h));
    }
}
