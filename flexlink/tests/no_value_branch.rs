//! The model path never branches on a scalar's value.
//!
//! Reference: the design rule that makes the model code runnable on a symbolic expression type (which has no
//! honest ordering and no numeric value). [`Opaque`] is a scalar whose value cannot be inspected: comparing
//! (`==`), asking `is_zero`/`is_one`, or reading `value()` panics or yields `None`. Every model function is
//! evaluated on it; any comparison or value test inside the model path would panic here. The arithmetic is
//! carried out on an f64 inside, so the result is also checked against the f64 path.

use flexlink::*;
use nalgebra::Vector3;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

#[derive(Clone, Debug)]
struct Opaque(f64);

impl PartialEq for Opaque {
    fn eq(&self, _: &Self) -> bool {
        panic!("the model compared two scalars")
    }
}
impl From<f64> for Opaque {
    fn from(v: f64) -> Self {
        Opaque(v)
    }
}
impl num_traits::Zero for Opaque {
    fn zero() -> Self {
        Opaque(0.0)
    }
    fn is_zero(&self) -> bool {
        panic!("the model asked whether a scalar is zero")
    }
}
impl num_traits::One for Opaque {
    fn one() -> Self {
        Opaque(1.0)
    }
    fn is_one(&self) -> bool {
        panic!("the model asked whether a scalar is one")
    }
}
macro_rules! binop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Opaque {
            type Output = Opaque;
            fn $f(self, o: Opaque) -> Opaque {
                Opaque(self.0 $op o.0)
            }
        }
        impl<'a> $tr<&'a Opaque> for Opaque {
            type Output = Opaque;
            fn $f(self, o: &'a Opaque) -> Opaque {
                Opaque(self.0 $op o.0)
            }
        }
        impl $tr<f64> for Opaque {
            type Output = Opaque;
            fn $f(self, o: f64) -> Opaque {
                Opaque(self.0 $op o)
            }
        }
    };
}
binop!(Add, add, +);
binop!(Sub, sub, -);
binop!(Mul, mul, *);
binop!(Div, div, /);
impl Neg for Opaque {
    type Output = Opaque;
    fn neg(self) -> Opaque {
        Opaque(-self.0)
    }
}
impl AddAssign for Opaque {
    fn add_assign(&mut self, o: Opaque) {
        self.0 += o.0
    }
}
impl SubAssign for Opaque {
    fn sub_assign(&mut self, o: Opaque) {
        self.0 -= o.0
    }
}
impl MulAssign for Opaque {
    fn mul_assign(&mut self, o: Opaque) {
        self.0 *= o.0
    }
}
impl AddAssign<f64> for Opaque {
    fn add_assign(&mut self, o: f64) {
        self.0 += o
    }
}
impl MulAssign<f64> for Opaque {
    fn mul_assign(&mut self, o: f64) {
        self.0 *= o
    }
}
impl Scalar for Opaque {
    fn sin(&self) -> Self {
        Opaque(self.0.sin())
    }
    fn cos(&self) -> Self {
        Opaque(self.0.cos())
    }
    fn sqrt(&self) -> Self {
        Opaque(self.0.sqrt())
    }
    fn exp(&self) -> Self {
        Opaque(self.0.exp())
    }
    fn tanh(&self) -> Self {
        Opaque(self.0.tanh())
    }
    fn powi(&self, n: i32) -> Self {
        Opaque(self.0.powi(n))
    }
    fn recip(&self) -> Self {
        Opaque(self.0.recip())
    }
    fn value(&self) -> Option<f64> {
        None
    }
}

fn o(v: &[f64]) -> Vec<Opaque> {
    v.iter().map(|x| Opaque(*x)).collect()
}

#[test]
fn every_model_function_runs_on_a_scalar_without_value() {
    let link = FlexibleLink::new(
        LinkParams::paper_rig()
            .with_hub_offset(0.05)
            .with_axisymmetric_payload(0.1, 2e-4, 1e-4)
            .with_modes(3, 2)
            .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.02)),
    )
    .unwrap();
    let hub = HubParams {
        inertia: 0.05,
        viscous_friction: 0.01,
        coulomb_friction: 0.02,
        roll: 0.26,
        tilt: 0.1,
        ..HubParams::default()
    };
    let model = HubLink::new(link.clone(), hub).unwrap();
    let x = [0.3, 0.01, -0.002, 0.001, 0.003, -0.001];
    let xd = [0.7, 0.05, 0.02, -0.01, 0.03, 0.01];
    let input_f = HubInput {
        torque: 0.4,
        base_acceleration: Vector3::new(0.1, -0.2, 0.3),
        tip_force: Vector3::new(0.5, -0.3, 0.2),
        tip_moment: Vector3::new(0.01, 0.02, -0.03),
    };
    let input = HubInput {
        torque: Opaque(input_f.torque),
        base_acceleration: input_f.base_acceleration.map(Opaque),
        tip_force: input_f.tip_force.map(Opaque),
        tip_moment: input_f.tip_moment.map(Opaque),
    };
    let mut ws = HubWorkspace::<Opaque>::new(&model);
    let mut wf = HubWorkspace::<f64>::new(&model);
    let (xo, xdo) = (o(&x), o(&xd));

    let acc: Vec<f64> = forward_dynamics(&model, &mut ws, &xo, &xdo, &input)
        .iter()
        .map(|v| v.0)
        .collect();
    let acc_f = forward_dynamics(&model, &mut wf, &x, &xd, &input_f).clone();
    for (a, b) in acc.iter().zip(acc_f.iter()) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    let _ = mass_matrix(&model, &mut ws, &xo);
    let _ = bias_forces(&model, &mut ws, &xo, &xdo, &input);
    let _ = generalized_forces(&model, &mut ws, &xo, &xdo, &input);
    let _ = inverse_dynamics(&model, &mut ws, &xo, &xdo, &o(acc_f.as_slice()), &input);
    let _ = prescribed_hub_dynamics(&model, &mut ws, &xo, &xdo, &Opaque(0.2), &input);
    let _ = kinetic_energy(&model, &mut ws, &xo, &xdo);
    let _ = potential_energy(&model, &mut ws, &xo, &input.base_acceleration);
    let _ = hub_angular_momentum(&model, &mut ws, &xo, &xdo);
    let _ = dissipated_power(&model, &xdo);
    let _ = end_point_angle(&model, &xo);
    let _ = tip_deflection(&link, &xo[1..]);
    let _ = tip_slope(&link, &xo[1..]);
    let _ = tip_foreshortening(&link, &xo[1..]);
    let _ = strain(&link, &xo[1..], 0.159, 0.001, 0.0);

    let mut mw = ModalWorkspace::<Opaque>::new(&link);
    let base = BaseMotion {
        angular_velocity: Vector3::new(0.3, -0.2, 0.5).map(Opaque),
        angular_acceleration: Vector3::new(0.1, 0.4, -0.2).map(Opaque),
        gravity: Vector3::new(0.0, 1.0, -9.81).map(Opaque),
    };
    let tip = TipLoad {
        force: input.tip_force.clone(),
        moment: input.tip_moment.clone(),
    };
    let _ = modal_forward_dynamics(&link, &mut mw, &base, &xo[1..], &xdo[1..], &tip);

    let paper_link = FlexibleLink::new(LinkParams::paper_rig().with_modes(2, 2)).unwrap();
    let paper = PaperModalForm::new(&paper_link, 0.26).unwrap();
    let qp = o(&[0.01, -0.002, 0.001, 0.003]);
    let qpd = o(&[0.05, 0.02, -0.01, 0.03]);
    let mut scratch = o(&[0.0; 4]);
    let mut out = o(&[0.0; 4]);
    paper.accelerations(
        &Opaque(0.7),
        &Opaque(0.2),
        &qp,
        &qpd,
        &base.gravity,
        &tip.force,
        &tip.moment,
        &mut scratch,
        &mut out,
    );
}

#[test]
fn the_twisting_link_runs_on_a_scalar_without_value() {
    // The same rule for the terms of docs/model.md §9: a twisting link with an offset payload (the coupling
    // form, the state-dependent hub row, the coupled Schur solve), bit for bit against f64.
    let link = FlexibleLink::new(
        LinkParams::new(0.9, 7e10, 2700.0, Section::rectangle(0.01, 0.02))
            .with_hub_offset(0.05)
            .with_axisymmetric_payload(0.3, 2e-4, 1.5e-4)
            .with_payload_offset([0.02, -0.03, 0.04])
            .with_modes(2, 2)
            .with_torsion(2, 2.6e10)
            .with_corrections(Corrections::tip())
            .with_torsion_damping(ModalDamping::Uniform(0.02)),
    )
    .unwrap();
    let hub = HubParams {
        inertia: 0.05,
        coulomb_friction: 0.02,
        roll: 0.26,
        tilt: 0.1,
        ..HubParams::default()
    };
    let model = HubLink::new(link.clone(), hub).unwrap();
    let nq = model.nq();
    let mut x: Vec<f64> = (0..nq).map(|i| 0.002 * (1.3 * i as f64).sin()).collect();
    x[0] = 0.3;
    let xd: Vec<f64> = (0..nq)
        .map(|i| 0.05 * (0.7 * i as f64 + 0.4).cos())
        .collect();
    let input_f = HubInput {
        torque: 0.4,
        base_acceleration: Vector3::new(0.1, -0.2, 0.3),
        tip_force: Vector3::new(0.5, -0.3, 0.2),
        tip_moment: Vector3::new(0.03, 0.02, -0.03),
    };
    let input = HubInput {
        torque: Opaque(input_f.torque),
        base_acceleration: input_f.base_acceleration.map(Opaque),
        tip_force: input_f.tip_force.map(Opaque),
        tip_moment: input_f.tip_moment.map(Opaque),
    };
    let mut ws = HubWorkspace::<Opaque>::new(&model);
    let mut wf = HubWorkspace::<f64>::new(&model);
    let (xo, xdo) = (o(&x), o(&xd));
    let acc: Vec<f64> = forward_dynamics(&model, &mut ws, &xo, &xdo, &input)
        .iter()
        .map(|v| v.0)
        .collect();
    let acc_f = forward_dynamics(&model, &mut wf, &x, &xd, &input_f).clone();
    for (a, b) in acc.iter().zip(acc_f.iter()) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    let _ = mass_matrix(&model, &mut ws, &xo);
    let _ = inverse_dynamics(&model, &mut ws, &xo, &xdo, &o(acc_f.as_slice()), &input);
    let _ = prescribed_hub_dynamics(&model, &mut ws, &xo, &xdo, &Opaque(0.2), &input);
    let _ = kinetic_energy(&model, &mut ws, &xo, &xdo);
    let _ = potential_energy(&model, &mut ws, &xo, &input.base_acceleration);
    let _ = hub_angular_momentum(&model, &mut ws, &xo, &xdo);
    let _ = dissipated_power(&model, &xdo);
    let _ = tip_twist(&link, &xo[1..]);
    let _ = twist(&link, &xo[1..], 0.4);
    let mut mw = ModalWorkspace::<Opaque>::new(&link);
    let base = BaseMotion {
        angular_velocity: Vector3::new(0.3, -0.2, 0.5).map(Opaque),
        angular_acceleration: Vector3::new(0.1, 0.4, -0.2).map(Opaque),
        gravity: Vector3::new(0.0, 1.0, -9.81).map(Opaque),
    };
    let tip = TipLoad {
        force: input.tip_force.clone(),
        moment: input.tip_moment.clone(),
    };
    let _ = modal_forward_dynamics(&link, &mut mw, &base, &xo[1..], &xdo[1..], &tip);
    let _ = polar_momentum(&link, &mw, &xo[1..], &xdo[1..], &xdo[1..]);
}
