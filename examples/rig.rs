//! The paper's rig under a prescribed rest-to-rest hub move.
//!
//! Builds the aluminium rig link of the paper (1200 × 40 × 2 mm, two assumed modes per plane, 1 % modal
//! damping) on a hub of inertia 0.05 kg·m², prints its basis (clamped-free) natural frequencies, then drives
//! the hub through a cycloidal move of 0.3 rad in 1 s, θ_b(t) = A(t/T − sin(2πt/T)/(2π)), and holds it for
//! another second. The hub motion is prescribed ([`prescribed_hub_dynamics`], the paper's cascade form), so
//! only the four modal coordinates are integrated. It is run at a roll misalignment ζ_L = 0 and 15°.
//! Gravity is off, so that the out-of-plane coordinate p starts at its equilibrium (docs/model.md §5.6: at
//! ζ_L = 0, p ≡ 0 exactly; at 15°, p₁ is driven by −sin ζ_L α₁θ̈_b near the first v frequency).
//!
//! Run with `cargo run --release --example rig`.

use differential_equations::prelude::*;
use flexrobot::flexlink::{
    FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping, Plane,
    end_point_angle, prescribed_hub_dynamics, tip_deflection,
};
use std::cell::RefCell;
use std::f64::consts::{PI, TAU};

/// Move amplitude A (rad) and duration T (s).
const AMPLITUDE: f64 = 0.3;
const DURATION: f64 = 1.0;
/// Simulated time (s): the move, then a hold.
const T_END: f64 = 2.0;

/// Cycloidal rest-to-rest profile: (θ_b, θ̇_b, θ̈_b) at time `t` (rad, rad/s, rad/s²).
fn cycloid(t: f64) -> (f64, f64, f64) {
    if t >= DURATION {
        return (AMPLITUDE, 0.0, 0.0);
    }
    let s = TAU * t / DURATION;
    (
        AMPLITUDE * (t / DURATION - s.sin() / TAU),
        AMPLITUDE / DURATION * (1.0 - s.cos()),
        AMPLITUDE * TAU / (DURATION * DURATION) * s.sin(),
    )
}

/// The modal ODE y = [q, p, q̇, ṗ] of the link under the prescribed hub motion.
struct PrescribedMove {
    model: HubLink,
    ws: RefCell<HubWorkspace<f64>>,
    input: HubInput<f64>,
}

impl PrescribedMove {
    fn new(model: HubLink) -> Self {
        let ws = RefCell::new(HubWorkspace::new(&model));
        Self {
            model,
            ws,
            input: HubInput::zero(),
        }
    }

    /// The full coordinates x = [θ_b, q, p], ẋ and θ̈_b at time `t` and modal state `y`.
    fn coordinates(&self, t: f64, y: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
        let nm = self.model.nq() - 1;
        let (theta, omega, alpha) = cycloid(t);
        let x = std::iter::once(theta)
            .chain(y[..nm].iter().copied())
            .collect();
        let xd = std::iter::once(omega)
            .chain(y[nm..].iter().copied())
            .collect();
        (x, xd, alpha)
    }

    /// Modal accelerations into `acc` and the driving torque (N·m).
    fn evaluate(&self, t: f64, y: &[f64], acc: &mut [f64]) -> f64 {
        let (x, xd, alpha) = self.coordinates(t, y);
        let mut ws = self.ws.borrow_mut();
        let (xdd, torque) =
            prescribed_hub_dynamics(&self.model, &mut ws, &x, &xd, &alpha, &self.input);
        acc.copy_from_slice(&xdd.as_slice()[1..]);
        torque
    }
}

impl ODE<f64, Vec<f64>> for PrescribedMove {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let nm = self.model.nq() - 1;
        let (rates, accelerations) = dydt.split_at_mut(nm);
        rates.copy_from_slice(&y[nm..]);
        self.evaluate(t, y, accelerations);
    }
}

/// Peak values of one run.
struct Summary {
    roll_deg: f64,
    max_q1: f64,
    max_p1: f64,
    max_w_tip: f64,
    max_v_tip: f64,
    max_torque: f64,
    theta_e_end: f64,
    steps: usize,
}

fn rig(roll: f64) -> Result<HubLink, Box<dyn std::error::Error>> {
    let params = LinkParams::paper_rig()
        .with_modes(2, 2)
        .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.01));
    let hub = HubParams {
        inertia: 0.05,
        roll,
        gravity: [0.0; 3],
        ..HubParams::default()
    };
    Ok(HubLink::new(FlexibleLink::new(params)?, hub)?)
}

fn simulate(roll_deg: f64) -> Result<Summary, Box<dyn std::error::Error>> {
    let ode = PrescribedMove::new(rig(roll_deg.to_radians())?);
    let nm = ode.model.nq() - 1;
    let nw = ode.model.link().modes_w();
    let solution = IVP::ode(&ode, 0.0, T_END, vec![0.0; 2 * nm])
        .even(1e-3)
        .method(ExplicitRungeKutta::dop853().rtol(1e-10).atol(1e-12))
        .solve()
        .map_err(|e| format!("integration failed: {e:?}"))?;

    let mut s = Summary {
        roll_deg,
        max_q1: 0.0,
        max_p1: 0.0,
        max_w_tip: 0.0,
        max_v_tip: 0.0,
        max_torque: 0.0,
        theta_e_end: 0.0,
        steps: solution.steps.total(),
    };
    let mut acc = vec![0.0; nm];
    for (t, y) in solution.iter() {
        let torque = ode.evaluate(*t, y, &mut acc);
        let (x, _, _) = ode.coordinates(*t, y);
        let [w_tip, v_tip] = tip_deflection(ode.model.link(), &x[1..]);
        s.max_q1 = s.max_q1.max(y[0].abs());
        s.max_p1 = s.max_p1.max(y[nw].abs());
        s.max_w_tip = s.max_w_tip.max(w_tip.abs());
        s.max_v_tip = s.max_v_tip.max(v_tip.abs());
        s.max_torque = s.max_torque.max(torque.abs());
        s.theta_e_end = end_point_angle(&ode.model, &x);
    }
    Ok(s)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let link = rig(0.0)?.link().clone();
    let hz = |plane| -> Vec<String> {
        link.basis_frequencies(plane)
            .iter()
            .map(|w| format!("{:.3}", w / TAU))
            .collect()
    };
    println!("Paper rig: 1200 × 40 × 2 mm aluminium, 2 + 2 modes, J_h = 0.05 kg·m², 1 % damping");
    println!(
        "  basis frequencies, w (in plane, EI_z):     {} Hz",
        hz(Plane::W).join(", ")
    );
    println!(
        "  basis frequencies, v (out of plane, EI_y): {} Hz",
        hz(Plane::V).join(", ")
    );
    println!();
    println!(
        "Cycloidal move of {AMPLITUDE} rad in {DURATION} s (peak θ̈_b = {:.3} rad/s²), simulated to {T_END} s:",
        AMPLITUDE * 2.0 * PI / (DURATION * DURATION)
    );
    println!();
    println!(
        "{:>6} | {:>10} | {:>10} | {:>11} | {:>11} | {:>12} | {:>13} | {:>5}",
        "ζ_L", "max|q1|", "max|p1|", "max|w(L)|", "max|v(L)|", "peak |T_ext|", "θ_e(2 s)", "steps"
    );
    println!(
        "{:>6} | {:>10} | {:>10} | {:>11} | {:>11} | {:>12} | {:>13} | {:>5}",
        "(deg)", "(mm)", "(mm)", "(mm)", "(mm)", "(N·m)", "(rad)", ""
    );
    println!("{}", "-".repeat(101));
    for roll_deg in [0.0, 15.0] {
        let s = simulate(roll_deg)?;
        println!(
            "{:>6.1} | {:>10.4} | {:>10.4} | {:>11.4} | {:>11.4} | {:>12.4} | {:>13.6} | {:>5}",
            s.roll_deg,
            s.max_q1 * 1e3,
            s.max_p1 * 1e3,
            s.max_w_tip * 1e3,
            s.max_v_tip * 1e3,
            s.max_torque,
            s.theta_e_end,
            s.steps
        );
    }
    Ok(())
}
