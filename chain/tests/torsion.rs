//! The twist composed in a chain (docs/model.md §9.6): twisting links through robot files, checked against
//! the definition of M, the energy and closed forms (the one-link chain against flexlink's twisting hub link
//! is in `chain_vs_hub.rs`).

use chain::{
    ChainModel, ChainWorkspace, CoordinateRole, RobotDescription, from_str, inverse_dynamics,
    kinetic_energy, mass_matrix, potential_energy,
};
use nalgebra::DMatrix;
use testkit::SplitMix;

/// A spatial arm whose links twist: base yaw, a shoulder pitch, an upper beam carrying a sensor box off its
/// axis at mid-span, an elbow roll about the upper beam's axis at its tip, a forearm beam, and a wrist body
/// whose centre of mass is off the forearm's axis. Every mount on a beam is turned by that beam's twist.
pub fn twisting_arm(modes_t: usize, basis: &str, corrections: &str) -> String {
    format!(
        r#"<robot name="twisting_arm" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="world"/>
  <link name="turret"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper">
    <flex:beam length="0.6" modes="2" modes_t="{modes_t}" basis="{basis}" corrections="{corrections}">
      <flex:material youngs_modulus="70e9" density="2700" poisson="0.33"/>
      <flex:rectangle along_y="0.012" along_z="0.02"/>
      <flex:damping w="0.01" v="0.01" t="0.02"/>
    </flex:beam>
  </link>
  <link name="sensor"><inertial><origin xyz="0.01 0.02 -0.015"/><mass value="0.15"/><inertia ixx="2e-5" ixy="1e-6" ixz="0" iyy="3e-5" iyz="0" izz="4e-5"/></inertial></link>
  <link name="elbow"><inertial><origin xyz="0.02 0 0"/><mass value="0.4"/><inertia ixx="2e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="3e-4"/></inertial></link>
  <link name="forearm">
    <flex:beam length="0.5" modes="2" modes_t="{modes_t}" basis="{basis}" corrections="{corrections}">
      <flex:material youngs_modulus="70e9" density="2700" shear_modulus="26e9"/>
      <flex:section area="1.6e-4" i_y="1.2e-9" i_z="2.0e-9" torsion="1.5e-9"/>
    </flex:beam>
  </link>
  <link name="wrist"><inertial><origin xyz="0.03 0.025 0.02" rpy="0.2 0 0.1"/><mass value="0.3"/><inertia ixx="3e-4" ixy="0" ixz="0" iyy="4e-4" iyz="0" izz="5e-4"/></inertial></link>
  <joint name="yaw" type="continuous"><parent link="world"/><child link="turret"/><axis xyz="0 0 1"/></joint>
  <joint name="pitch" type="continuous"><parent link="turret"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="box" type="fixed"><parent link="upper"/><child link="sensor"/><origin xyz="0.3 0.01 0.012" rpy="0 0 0.3"/></joint>
  <joint name="roll" type="continuous"><parent link="upper"/><child link="elbow"/><origin xyz="0.6 0 0"/><axis xyz="1 0 0"/></joint>
  <joint name="elbow_mount" type="fixed"><parent link="elbow"/><child link="forearm"/><origin xyz="0.04 0 0" rpy="0 0.3 0"/></joint>
  <joint name="tool" type="fixed"><parent link="forearm"/><child link="wrist"/><origin xyz="0.5 0 0"/></joint>
</robot>"#
    )
}

fn model_of(text: &str, gravity: [f64; 3]) -> (RobotDescription, ChainModel) {
    let robot = from_str(text).unwrap();
    let model = ChainModel::new(&robot, gravity).unwrap();
    (robot, model)
}

fn is_joint(model: &ChainModel) -> Vec<bool> {
    (0..model.nq())
        .map(|c| matches!(model.role(c), CoordinateRole::Joint { .. }))
        .collect()
}

/// A state with joint angles O(1) rad, modal coordinates O(`eps`) (m, and rad for the twist).
fn state(model: &ChainModel, rng: &mut SplitMix, eps: f64) -> [Vec<f64>; 3] {
    let joint = is_joint(model);
    let draw = |rng: &mut SplitMix, j: f64, m: f64| -> Vec<f64> {
        joint
            .iter()
            .map(|&is_j| rng.symmetric(if is_j { j } else { m }))
            .collect()
    };
    [
        draw(rng, 1.5, eps),
        draw(rng, 2.0, 10.0 * eps),
        draw(rng, 3.0, 100.0 * eps),
    ]
}

#[test]
fn twist_coordinates_are_named_after_the_link_and_field() {
    let (_, model) = model_of(&twisting_arm(2, "clamped-free", "none"), [0.0; 3]);
    let names = model.coordinate_names();
    assert_eq!(
        names,
        [
            "yaw",
            "pitch",
            "upper.w1",
            "upper.w2",
            "upper.v1",
            "upper.v2",
            "upper.t1",
            "upper.t2",
            "roll",
            "forearm.w1",
            "forearm.w2",
            "forearm.v1",
            "forearm.v2",
            "forearm.t1",
            "forearm.t2",
        ]
    );
    assert_eq!(
        model.role(6),
        &CoordinateRole::Twist {
            link: "upper".into(),
            mode: 1
        }
    );
}

/// The columns τ(q, 0, e_i) − τ(q, 0, 0) of inverse dynamics: M by its definition.
fn newton_euler_columns(
    model: &ChainModel,
    ws: &mut ChainWorkspace<f64>,
    q: &[f64],
) -> DMatrix<f64> {
    let n = model.nq();
    let zero = vec![0.0; n];
    let tau0 = inverse_dynamics(model, ws, q, &zero, &zero).clone();
    DMatrix::from_fn(n, n, |r, c| {
        let mut e = zero.clone();
        e[c] = 1.0;
        inverse_dynamics(model, ws, q, &zero, &e)[r] - tau0[r]
    })
}

#[test]
fn the_twisting_arms_mass_matrix_is_the_hessian_of_one_kinetic_energy() {
    // Reference: M e_i = τ(q, 0, e_i) − τ(q, 0, 0) (the Lagrange equations' inertial part), and the
    // symmetry of those Newton-Euler columns, which holds only if every mount's partial velocities are
    // the exact derivatives of the map that turns it with the twist and the beam bodies' wrenches are the
    // Euler-Poincaré wrenches of the same kinetic energy (docs/model.md §6.7, §9.6). Both mass-matrix
    // recursions (root frame, body frames) must equal the columns; all to 1e-12 of max |M|. (A loaded
    // basis with interior-station corrections is left out: its station shapes agree with its quadrature
    // integrals to about 1e-10 of max |M|, with or without twist.)
    for (basis, corrections) in [
        ("clamped-free", "none"),
        ("clamped-tip-mass", "none"),
        ("clamped-free", "joints"),
    ] {
        let (_, model) = model_of(&twisting_arm(2, basis, corrections), [0.0, 0.0, -9.81]);
        let mut ws = ChainWorkspace::<f64>::new(&model);
        let mut rng = SplitMix(77);
        let (mut asym, mut crba, mut body): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for _ in 0..10 {
            let [q, _, _] = state(&model, &mut rng, 0.01);
            let cols = newton_euler_columns(&model, &mut ws, &q);
            let scale = cols.amax();
            asym = asym.max((&cols - cols.transpose()).amax() / scale);
            let m = mass_matrix(&model, &mut ws, &q).clone();
            crba = crba.max((&m - &cols).amax() / scale);
            let mb = chain::mass_matrix_body_frames(&model, &mut ws, &q).clone();
            body = body.max((&mb - &cols).amax() / scale);
        }
        eprintln!(
            "{basis}/{corrections}: Newton-Euler asymmetry {asym:e}, root-frame M {crba:e}, body-frame M {body:e}"
        );
        assert!(asym < 1e-12, "asymmetry {asym:e}");
        assert!(crba < 1e-12, "root-frame M {crba:e}");
        assert!(body < 1e-12, "body-frame M {body:e}");
    }
}

#[test]
fn energy_of_the_free_twisting_arm_is_conserved() {
    // Reference: the conservation law of the undamped Lagrangian system (docs/model.md §9.5): with gravity,
    // no damping, no friction and no input, T + V is constant. A free motion that spins the elbow roll and
    // swings the arm drives the twist through ρI_p ω̇₁∫χ and the offset bodies; DOP853 at rtol 1e-10
    // keeps the total to 1e-10 of the energy exchanged. With `curvature="nonlinear"` the flat beams'
    // strain energy also holds V₄ and the twist's turn of their principal axes (§2.8), and the mounts the
    // third-order angles and the sections' turn.
    for curvature in ["linear", "nonlinear"] {
        let text = twisting_arm(2, "clamped-tip-mass", "none")
            .replace(r#"<flex:damping w="0.01" v="0.01" t="0.02"/>"#, "")
            .replace(
                "<flex:beam ",
                &format!(r#"<flex:beam curvature="{curvature}" "#),
            );
        free_arm_conserves_energy(&text, curvature);
    }
}

fn free_arm_conserves_energy(text: &str, curvature: &str) {
    let (_, model) = model_of(text, [0.0, 0.0, -9.81]);
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let n = model.nq();
    let names = model.coordinate_names().to_vec();
    let mut q0 = vec![0.0; n];
    let mut qd0 = vec![0.0; n];
    for (i, name) in names.iter().enumerate() {
        match name.as_str() {
            "pitch" => q0[i] = 0.4,
            "roll" => qd0[i] = 6.0,
            "yaw" => qd0[i] = 1.5,
            _ => {}
        }
    }
    let energy = |ws: &mut ChainWorkspace<f64>, q: &[f64], qd: &[f64]| {
        kinetic_energy(&model, ws, q, qd) + potential_energy(&model, ws, q)
    };
    let e0 = energy(&mut ws, &q0, &qd0);
    let options = chain::SimulationOptions::new(0.3)
        .method(chain::Method::dop853(1e-10, 1e-12))
        .output(chain::OutputTimes::Even(0.01))
        .initial_state(q0.clone(), qd0.clone());
    let tr = chain::Simulation::new(&model).run(&options).unwrap();
    let (mut drift, mut swing, mut twist): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let t1 = names.iter().position(|s| s == "forearm.t1").unwrap();
    for (q, qd) in tr.q.iter().zip(&tr.qd) {
        let e = energy(&mut ws, q, qd);
        drift = drift.max((e - e0).abs());
        swing = swing.max(potential_energy(&model, &mut ws, q).abs());
        twist = twist.max(q[t1].abs());
    }
    eprintln!(
        "{curvature}: energy {e0:e} J, drift {drift:e} J, potential swing {swing:e} J, \
         |forearm.t1| ≤ {twist:e}"
    );
    assert!(
        twist > 1e-6,
        "{curvature}: the motion must excite the twist: {twist:e}"
    );
    assert!(
        drift < 1e-10 * swing.max(e0.abs()),
        "{curvature}: drift {drift:e}"
    );
}

/// A beam clamped to the ground along x, rigid in bending, twisting with `modes_t` shapes of `basis`, with
/// a rigid tip body of `mass` (kg) whose centre of mass is `offset_y` (m) off the axis and whose inertia
/// about its centre of mass is `ixx` (kg·m²) about the beam axis.
fn twisting_cantilever(
    modes_t: usize,
    basis: &str,
    corrections: &str,
    mass: f64,
    offset_y: f64,
    ixx: f64,
) -> String {
    format!(
        r#"<robot name="twisting_cantilever" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="ground"/>
  <link name="beam">
    <flex:beam length="0.8" modes="0" modes_t="{modes_t}" basis="{basis}" corrections="{corrections}">
      <flex:material youngs_modulus="70e9" density="2700" shear_modulus="26e9"/>
      <flex:section area="3e-4" i_y="4e-9" i_z="2.5e-8" torsion="1.2e-8"/>
    </flex:beam>
  </link>
  <link name="disk"><inertial><origin xyz="0 {offset_y} 0"/><mass value="{mass}"/><inertia ixx="{ixx}" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <joint name="clamp" type="fixed"><parent link="ground"/><child link="beam"/></joint>
  <joint name="tip" type="fixed"><parent link="beam"/><child link="disk"/><origin xyz="0.8 0 0"/></joint>
</robot>"#
    )
}

/// The first root of λ tan λ = a in (0, π/2), by bisection on cos λ − λ sin λ / a.
fn first_twist_root(a: f64) -> f64 {
    let f = |l: f64| a * l.cos() - l * l.sin();
    let (mut lo, mut hi) = (0.0, std::f64::consts::FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_tip_disk_lowers_the_twist_frequency_by_the_loaded_frequency_equation() {
    // Reference: a clamped shaft carrying a rigid disk of rotary inertia J_t at its free end vibrates at
    // ω = (λ/L)√(GJ/ρI_p) with λ tan λ = ρI_pL/J_t (docs/model.md §9.3). The loader takes J_t from the tip
    // body (its inertia about the beam axis through the tip point), so the loaded shape set with one mode
    // is exact (to 1e-10); clamped-free sines converge to it from above.
    let (mass, ixx) = (1.5, 4e-4);
    let (l, g, j, rho) = (0.8, 26e9, 1.2e-8, 2700.0);
    let polar = rho * (4e-9 + 2.5e-8);
    let lambda = first_twist_root(polar * l / ixx);
    let exact = lambda / l * (g * j / polar).sqrt() / (2.0 * std::f64::consts::PI);
    let first = |modes_t: usize, basis: &str| {
        let (_, model) = model_of(
            &twisting_cantilever(modes_t, basis, "none", mass, 0.0, ixx),
            [0.0; 3],
        );
        let a = chain::modal_analysis(&model, &chain::ModeOptions::default()).unwrap();
        let m = &a.modes[0];
        assert_eq!(
            m.dominant().0,
            &chain::ModeGroup::Twist {
                link: "beam".into()
            }
        );
        m.frequency_hz
    };
    let loaded = first(1, "clamped-tip-mass");
    eprintln!("exact {exact} Hz, loaded basis (1 mode) {loaded} Hz");
    assert!(
        (loaded - exact).abs() < 1e-10 * exact,
        "loaded {loaded} vs {exact}"
    );
    // The sines cannot meet the disk's tip condition, so the error falls like 1/n_t (docs/model.md §9.7):
    // doubling the shapes halves it.
    let mut last = f64::INFINITY;
    for n in [1, 2, 4, 8] {
        let f = first(n, "clamped-free");
        let err = f / exact - 1.0;
        eprintln!("clamped-free, {n} modes: {f} Hz ({err:+.3e})");
        assert!(err > 0.0, "{n} modes: {f} below {exact}");
        if n > 2 {
            assert!(
                (1.8..2.2).contains(&(last / err)),
                "{n} modes: ratio {}",
                last / err
            );
        }
        last = err;
    }
}

#[test]
fn an_offset_tip_weight_twists_the_beam_by_its_torque_over_gj() {
    // Reference: St-Venant's static twist of a cantilever under a tip torque T, θ(L) = TL/GJ. A tip mass m
    // whose centre is c off the axis hangs under gravity with the torque T = −mgc cos θ about the axis,
    // the mount turning with the twist (docs/model.md §9.6); with the tip torque's correction shape the
    // static twist is exact (§9.3), so the equilibrium meets θ = −(mgcL/GJ) cos θ, solved here by Newton,
    // to 1e-9 (the beam is rigid in bending, so nothing else moves).
    let (mass, c, l, gj) = (2.0, 0.05, 0.8, 26e9 * 1.2e-8);
    let (_, model) = model_of(
        &twisting_cantilever(2, "clamped-free", "tip", mass, c, 1e-4),
        [0.0, 0.0, -9.81],
    );
    let eq =
        chain::static_equilibrium(&model, &vec![0.0; model.nq()], &Default::default()).unwrap();
    let beam = model.bodies().iter().find(|b| b.name == "beam").unwrap();
    let f = beam.flexible.as_ref().unwrap();
    let o = beam.modal_offset;
    let theta = flexlink::tip_twist(f, &eq.q[o..o + f.modal_coordinates()]);
    let k = mass * 9.81 * c * l / gj;
    let mut exact = -k;
    for _ in 0..50 {
        exact -= (exact + k * exact.cos()) / (1.0 - k * exact.sin());
    }
    eprintln!("tip twist {theta:e} rad, closed form {exact:e} rad");
    assert!(
        (theta - exact).abs() < 1e-9 * exact.abs(),
        "{theta} vs {exact}"
    );
}
