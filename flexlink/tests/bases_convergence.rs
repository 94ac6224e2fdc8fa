//! Convergence of the tip deflection with the number of normal modes, for the four bases of
//! `docs/model.md` §3 (bases for what a link carries): clamped-free, clamped-free + tip corrections,
//! clamped-tip-mass, clamped-tip-mass + tip corrections.
//!
//! Case: one link on a prescribed hub, cycloidal 0.6 rad in 1.5 s then held, 3 s of motion, gravity off.
//! Beam: L = 1 m, EI_z = 40 N·m², an aluminium strip (E = 70 GPa, ρ = 2700 kg/m³) 5 mm thick in the plane
//! of rotation and 54.86 mm wide (ρA = 0.7406 kg/m); it carries a 1.34 kg, 0.3 kg·m² payload at the tip
//! (centre of mass at the tip, so 0.3 kg·m² also about the tip). For clamped-free the payload enters
//! through the modal constants; for tip-mass it is also the eigenproblem's tip body.
//!
//! Reference: the converged run, tip-mass with 16 normal modes (checked against tip-mass with 12 modes and
//! clamped-free + tip corrections with 12 modes, which agree with it to the integrator's error). The error is max_t |w_L(t) − w_L,ref(t)| / max_t |w_L,ref(t)|. Integration: DOP853
//! of `differential-equations` 0.7, rtol = 1e-12, atol = 1e-14, outputs every 5 ms (dense output), in two
//! pieces split at the kink of θ̈.

use std::cell::RefCell;

use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};
use flexlink::{
    BasisKind, Corrections, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams,
    Section, prescribed_hub_dynamics, tip_deflection,
};

const AMP: f64 = 0.6;
const TM: f64 = 1.5;
const T_END: f64 = 3.0;

fn cycloidal(t: f64) -> (f64, f64, f64) {
    let w = std::f64::consts::TAU / TM;
    if t < TM {
        (
            AMP * (t / TM - (w * t).sin() / std::f64::consts::TAU),
            AMP / TM * (1.0 - (w * t).cos()),
            AMP * w / TM * (w * t).sin(),
        )
    } else {
        (AMP, 0.0, 0.0)
    }
}

struct Prescribed<'a> {
    model: &'a HubLink,
    ws: RefCell<HubWorkspace<f64>>,
}

impl ODE<f64, Vec<f64>> for Prescribed<'_> {
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let m = y.len() / 2;
        let (th, thd, thdd) = cycloidal(t);
        let x: Vec<f64> = std::iter::once(th).chain(y[..m].iter().copied()).collect();
        let xd: Vec<f64> = std::iter::once(thd).chain(y[m..].iter().copied()).collect();
        let mut ws = self.ws.borrow_mut();
        let (xdd, _) =
            prescribed_hub_dynamics(self.model, &mut ws, &x, &xd, &thdd, &HubInput::zero());
        dydt[..m].copy_from_slice(&y[m..]);
        dydt[m..].copy_from_slice(&xdd.as_slice()[1..]);
    }
}

fn link(modes: usize, basis: BasisKind, tip_corrections: bool) -> FlexibleLink {
    let thickness: f64 = 0.005;
    let width = 12.0 * 40.0 / (70e9 * thickness.powi(3));
    let corrections = if tip_corrections {
        Corrections::tip()
    } else {
        Corrections::none()
    };
    FlexibleLink::new(
        LinkParams::new(1.0, 70e9, 2700.0, Section::rectangle(thickness, width))
            .with_payload(1.34, 0.3)
            .with_modes(modes, 0)
            .with_basis(basis)
            .with_corrections(corrections),
    )
    .unwrap()
}

/// The tip deflection w(L) every 5 ms over [0, 3] s.
fn tip_history(link: FlexibleLink) -> Vec<f64> {
    let model = HubLink::new(
        link,
        HubParams {
            gravity: [0.0; 3],
            ..HubParams::default()
        },
    )
    .unwrap();
    let ode = Prescribed {
        model: &model,
        ws: RefCell::new(HubWorkspace::new(&model)),
    };
    let m = 2 * (model.nq() - 1);
    let mut y = vec![0.0; m];
    let mut out = vec![];
    for (t0, t1) in [(0.0, TM), (TM, T_END)] {
        let method = ExplicitRungeKutta::dop853()
            .rtol(1e-12)
            .atol(1e-14)
            .max_steps(10_000_000);
        let sol = IVP::ode(&ode, t0, t1, y.clone())
            .method(method)
            .even(0.005)
            .solve()
            .expect("DOP853 integration failed");
        let skip = usize::from(t0 > 0.0); // t0 of the second piece is the first piece's last output
        for yi in sol.y.iter().skip(skip) {
            out.push(tip_deflection(model.link(), &yi[..m / 2])[0]);
        }
        y = sol.y.last().expect("a solution").clone();
    }
    out
}

fn error(run: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(run.len(), reference.len());
    let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    run.iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn tip_body_bases_converge_faster_than_clamped_free() {
    let reference = tip_history(link(16, BasisKind::ClampedTipMass, false));
    let check_tm = error(
        &tip_history(link(12, BasisKind::ClampedTipMass, false)),
        &reference,
    );
    let check_cf = error(
        &tip_history(link(12, BasisKind::ClampedFree, true)),
        &reference,
    );
    println!(
        "reference checks (12 modes): tip-mass {check_tm:.1e}, clamped-free + corrections {check_cf:.1e}"
    );
    assert!(check_tm < 1e-6 && check_cf < 1e-5);
    let counts = [1, 2, 4, 8];
    let cases = [
        ("clamped-free", BasisKind::ClampedFree, false),
        (
            "clamped-free + tip corrections",
            BasisKind::ClampedFree,
            true,
        ),
        ("tip-mass", BasisKind::ClampedTipMass, false),
        (
            "tip-mass + tip corrections",
            BasisKind::ClampedTipMass,
            true,
        ),
    ];
    let mut table = vec![];
    for (name, basis, corr) in cases {
        let errs: Vec<f64> = counts
            .iter()
            .map(|&n| error(&tip_history(link(n, basis, corr)), &reference))
            .collect();
        println!(
            "{name:32} {}",
            errs.iter()
                .map(|e| format!("{:>9.2e}", e))
                .collect::<Vec<_>>()
                .join(" ")
        );
        table.push(errs);
    }
    let [cf, cf_c, tm, tm_c] = [&table[0], &table[1], &table[2], &table[3]];
    // Clamped-free converges slowly and algebraically: each doubling of the mode count gains only a factor
    // of about two, and 8 modes are still off by more than 1 %.
    for k in 1..counts.len() {
        let gain = cf[k - 1] / cf[k];
        assert!(
            gain > 1.5 && gain < 4.0,
            "clamped-free gain {gain:.2} at {} modes",
            counts[k]
        );
    }
    assert!(cf[3] > 1e-2);
    // With the tip body in the eigenproblem, one mode is already better than eight clamped-free ones, and
    // two modes gain more than two orders of magnitude.
    assert!(tm[0] < cf[3] && tm[0] < 1e-2);
    assert!(tm[1] < 1e-2 * tm[0]);
    // Tip corrections remove the tip-load truncation: clamped-free + corrections is better than
    // clamped-free at every count by at least an order of magnitude.
    for k in 0..counts.len() {
        assert!(
            cf_c[k] < 0.1 * cf[k],
            "clamped-free + corrections at {} modes",
            counts[k]
        );
        assert!(
            tm_c[k] <= 2.0 * tm[k] + 1e-6,
            "tip-mass + corrections at {} modes",
            counts[k]
        );
    }
}
