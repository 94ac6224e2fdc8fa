//! The symbolic equations with loaded bases (docs/model.md §3.8) against the generic f64 path.
//!
//! Reference: `chain`'s f64 mass matrix, bias and forward dynamics (checked against flexlink's hub link in
//! `chain/tests/bases.rs`) at random states: M and h to 1e-12 of their scale, q̈ by its backward error.
//! The shapes enter both paths as f64 station data, so a loaded basis must give the same equations.

mod common;

use chain::ChainModel;
use common::*;
use symbolic::{SymbolicRobot, Tape};

/// A hub on a revolute joint, a beam with `basis` and `corrections` and 1 normal mode per plane, and on its
/// tip a payload whose centre of mass lies 0.05 m beyond the tip (a first moment in the tip body).
fn robot(basis: &str, corrections: &str) -> ChainModel {
    let text = format!(
        r#"<?xml version="1.0"?>
<robot name="loaded" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub">
    <inertial><mass value="1"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="hub_joint" type="continuous">
    <parent link="base"/><child link="hub"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/><origin xyz="0.05 0 0"/></joint>
  <link name="beam">
    <flex:beam length="0.8" modes="1" basis="{basis}" corrections="{corrections}">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.004" along_z="0.02"/>
    </flex:beam>
  </link>
  <joint name="tip" type="fixed"><parent link="beam"/><child link="payload"/><origin xyz="0.8 0 0"/></joint>
  <link name="payload">
    <inertial>
      <origin xyz="0.05 0 0"/><mass value="0.3"/>
      <inertia ixx="2e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="3e-4"/>
    </inertial>
  </link>
</robot>"#
    );
    let r = chain::from_str(&text).unwrap();
    ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap()
}

#[test]
fn symbolic_equations_equal_the_f64_path_with_loaded_bases() {
    let mut rng = SplitMix(23);
    for (basis, corrections) in [("clamped-tip-mass", "tip"), ("clamped-tip-mass", "none")] {
        let model = robot(basis, corrections);
        let sym = SymbolicRobot::new(&model);
        let _scope = sym.context().enter();
        let nq = sym.nq();
        assert_eq!(nq, if corrections == "tip" { 7 } else { 3 });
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
            let what = format!("{basis}/{corrections}");
            assert!(rel_err(vm, &m) < 1e-12, "{what}: M {:e}", rel_err(vm, &m));
            assert!(rel_err(vh, &h) < 1e-12, "{what}: h {:e}", rel_err(vh, &h));
            check_accelerations(&what, &m, &h, &tau, va, &a);
        }
    }
}
