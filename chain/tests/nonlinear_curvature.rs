//! The curvature's fourth-order strain energy (`curvature="nonlinear"`, docs/model.md §2.8) through a robot
//! file: a cantilever's static deflection under a dead tip load against the elastica, the order of the
//! remaining error with and without it, and the energy it adds. Each test names its reference.

use chain::{ChainModel, EquilibriumOptions, from_str, potential_energy, static_equilibrium};

/// A horizontal cantilever along x (L = 1 m, square 10 × 10 mm aluminium section, E = 70 GPa, a beam
/// so light, 1e-6 kg/m³, that its own weight is 1e-10 of the load; no `<inertial>`, so the beam alone)
/// carrying a point mass `m` (kg) at its tip; 4 clamped-free modes and the tip correction shapes, which
/// make the linear static response to a tip force exact,
/// under gravity along −z: a dead transverse tip load P = m g in the v plane.
fn cantilever(m: f64, curvature: &str) -> ChainModel {
    let t = format!(
        r#"<robot name="cantilever" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <joint name="clamp" type="fixed"><parent link="base"/><child link="beam"/></joint>
  <link name="beam">
    <flex:beam length="1.0" modes="4" basis="clamped-free" corrections="tip" curvature="{curvature}">
      <flex:material youngs_modulus="70e9" density="1e-6"/>
      <flex:rectangle along_y="0.01" along_z="0.01"/>
    </flex:beam>
  </link>
  <joint name="tip" type="fixed"><parent link="beam"/><child link="load"/><origin xyz="1.0 0 0"/></joint>
  <link name="load"><inertial><mass value="{m}"/>
    <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/></inertial></link>
</robot>"#
    );
    ChainModel::new(&from_str(&t).unwrap(), [0.0, 0.0, -G]).unwrap()
}

const G: f64 = 9.81;
const EI: f64 = 70e9 * 0.01 * 0.01 * 0.01 * 0.01 / 12.0;

/// The elastica of a cantilever under a dead transverse tip load: θ'' = −α cos θ on s ∈ [0, 1] (θ the
/// section's angle, s the arc length over L, α = PL²/EI), θ(0) = 0, θ'(1) = 0; the tip's transverse
/// deflection over L is ∫₀¹ sin θ ds. By shooting on θ'(0) with a classical RK4 of 4000 steps (error
/// about 1e-14) and the secant method.
fn elastica_tip(alpha: f64) -> f64 {
    let shoot = |c: f64| {
        let n = 4000;
        let h = 1.0 / n as f64;
        // y = [θ, θ', ∫ sin θ]
        let f = |y: [f64; 3]| [y[1], -alpha * y[0].cos(), y[0].sin()];
        let mut y = [0.0, c, 0.0];
        for _ in 0..n {
            let k1 = f(y);
            let k2 = f(std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
            let k3 = f(std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
            let k4 = f(std::array::from_fn(|i| y[i] + h * k3[i]));
            y = std::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
        }
        y
    };
    let (mut c0, mut c1) = (alpha, alpha * 0.9);
    let (mut r0, mut r1) = (shoot(c0)[1], shoot(c1)[1]);
    for _ in 0..60 {
        if r1 == 0.0 || (c1 - c0).abs() < 1e-16 {
            break;
        }
        let c2 = c1 - r1 * (c1 - c0) / (r1 - r0);
        (c0, r0) = (c1, r1);
        c1 = c2;
        r1 = shoot(c1)[1];
    }
    shoot(c1)[2]
}

/// The model's static tip deflection over L (positive down) under the load α = PL²/EI.
fn model_tip(alpha: f64, curvature: &str) -> f64 {
    let model = cantilever(alpha * EI / G, curvature);
    let eq = static_equilibrium(
        &model,
        &vec![0.0; model.nq()],
        &EquilibriumOptions::default(),
    )
    .unwrap();
    let b = model.bodies().iter().find(|b| b.name == "beam").unwrap();
    let f = b.flexible.as_ref().unwrap();
    let o = b.modal_offset;
    -flexlink::tip_deflection(f, &eq.q[o..o + f.modes_w() + f.modes_v()])[1]
}

#[test]
fn small_loads_give_the_linear_cantilever() {
    // Reference: Euler-Bernoulli, δ = PL³/3EI, which both energies share to first order in the load.
    for c in ["linear", "nonlinear"] {
        let d = model_tip(1e-4, c);
        assert!((d / (1e-4 / 3.0) - 1.0).abs() < 1e-7, "{c}: {d:e}");
    }
}

#[test]
fn the_fourth_order_energy_follows_the_elastica_to_fourth_order() {
    // Reference: the elastica (above). The second-order energy misses the curvature's hardening, so its
    // relative error grows as α² (ratio 4 per halving of the load); with V₄ only the sixth-order terms
    // remain, and the error falls as α⁴ (ratio 16).
    let err = |alpha: f64, c: &str| {
        let e = elastica_tip(alpha);
        (model_tip(alpha, c) - e).abs() / e
    };
    let (lin_big, lin_small) = (err(0.4, "linear"), err(0.2, "linear"));
    let (non_big, non_small) = (err(0.4, "nonlinear"), err(0.2, "nonlinear"));
    let (lin_ratio, non_ratio) = (lin_big / lin_small, non_big / non_small);
    assert!(
        (3.6..4.4).contains(&lin_ratio),
        "linear: {lin_big:e} / {lin_small:e} = {lin_ratio}"
    );
    assert!(
        (13.0..19.0).contains(&non_ratio),
        "nonlinear: {non_big:e} / {non_small:e} = {non_ratio}"
    );
    assert!(
        non_big < 0.05 * lin_big,
        "at α = 0.4: {non_big:e} against {lin_big:e}"
    );
}

#[test]
fn the_potential_energy_holds_the_fourth_order_part() {
    // Reference: V₄ = ½∫EI(v'v'')² for a deflection in one plane of a square section (docs/model.md §2.8),
    // the difference between the two models' potential energies at the same state, integrated here by
    // a composite Gauss rule on the modal shapes' own derivatives.
    let (lin, non) = (cantilever(1.0, "linear"), cantilever(1.0, "nonlinear"));
    let mut q = vec![0.0; lin.nq()];
    let b = lin.bodies().iter().find(|b| b.name == "beam").unwrap();
    let f = b.flexible.as_ref().unwrap();
    let o = b.modal_offset + f.modes_w();
    q[o] = 0.05;
    q[o + 1] = -0.01;
    let mut wl = chain::ChainWorkspace::<f64>::new(&lin);
    let mut wn = chain::ChainWorkspace::<f64>::new(&non);
    let dv = potential_energy(&non, &mut wn, &q) - potential_energy(&lin, &mut wl, &q);
    let basis = f.basis(flexlink::Plane::V);
    let integrand = |x: f64| {
        let v1: f64 = (0..basis.len())
            .map(|j| basis.eval(j, x, 1) * q[b.modal_offset + f.modes_w() + j])
            .sum();
        let v2: f64 = (0..basis.len())
            .map(|j| basis.eval(j, x, 2) * q[b.modal_offset + f.modes_w() + j])
            .sum();
        0.5 * EI * (v1 * v2).powi(2)
    };
    let reference = flexlink::quadrature::CompositeRule::new(0.0, 1.0, 16, 24).integrate(integrand);
    assert!(dv > 0.0);
    assert!(
        (dv / reference - 1.0).abs() < 1e-10,
        "{dv:e} against {reference:e}"
    );
}
