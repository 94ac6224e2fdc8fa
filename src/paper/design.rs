//! The ζ_L = 0 design model, the rig's sensors and the LQG servo designed on them.

use chain::{ChainModel, ChainWorkspace, Face, RobotDescription, Sensor, bias_forces, mass_matrix};
use control::{DiscreteController, LqgWeights, SampledPlant, lqg_servo, zoh};
use nalgebra::{DMatrix, DVector};
use num_dual::Dual64;

use super::{PaperError, StudyParameters};

/// The linear design model of docs/model.md §5.3: M0 ẍ + D0 ẋ + K0 x = B0 u on x = [θ_b, q1, q2] (rad, m, m),
/// u the motor voltage (V), and its state-space form on [θ_b, q1, q2, θ̇_b, q̇1, q̇2].
#[derive(Debug, Clone, PartialEq)]
pub struct DesignModel {
    /// The rig it was built from.
    pub robot: String,
    /// The chain model's coordinates of θ_b, q1, q2.
    pub coordinates: [usize; 3],
    /// M0 = M(0) restricted to (θ_b, q1, q2), with the reflected rotor inertia (kg·m², kg·m, kg).
    pub m0: DMatrix<f64>,
    /// D0 = ∂h/∂q̇ at rest (hub viscous friction, modal damping) plus the back-EMF damping (N k_t)²/R on
    /// θ_b.
    pub d0: DMatrix<f64>,
    /// K0 = ∂h/∂q at rest (modal stiffness).
    pub k0: DMatrix<f64>,
    /// B0 = [N k_t/R, 0, 0]ᵀ (N·m/V).
    pub b0: DMatrix<f64>,
    /// A = [[0, I], [−M0⁻¹K0, −M0⁻¹D0]], 6 × 6.
    pub a: DMatrix<f64>,
    /// B = [0; M0⁻¹B0], 6 × 1.
    pub b: DMatrix<f64>,
    /// The back-EMF damping (N k_t)²/R (N·m·s/rad).
    pub back_emf_damping: f64,
}

/// Builds the design model of a rig (`model` built from `robot` with gravity off) from the chain's public
/// API: M0 from [`mass_matrix`] at rest, K0 and D0 by differentiating [`bias_forces`] at rest with dual
/// numbers (exact), the motor from the joint's `dc_motor` data (module documentation: inductance and
/// Coulomb friction left out). The actuated joint is the one with a DC motor; q1, q2 are the first two
/// in-plane (w) modes of the flexible link.
///
/// # Errors
/// [`PaperError::Rig`] if the rig has no DC-motor joint or no flexible link with two w modes,
/// [`PaperError::SingularMass`].
pub fn design_model(
    robot: &RobotDescription,
    model: &ChainModel,
) -> Result<DesignModel, PaperError> {
    let rig_error = |what: &str| PaperError::Rig {
        rig: robot.name().to_owned(),
        what: what.to_string(),
    };
    let (theta, k_u, back_emf) =
        motor(model).ok_or_else(|| rig_error("no joint with a dc_motor actuator"))?;
    let beam = model
        .bodies()
        .iter()
        .find(|b| b.flexible.as_ref().is_some_and(|f| f.modes_w() >= 2))
        .ok_or_else(|| rig_error("no flexible link with two in-plane (w) modes"))?;
    let coordinates = [theta, beam.modal_offset, beam.modal_offset + 1];
    let nq = model.nq();
    // M(0).
    let mut ws = ChainWorkspace::<f64>::new(model);
    let zero = vec![0.0; nq];
    let m_full = mass_matrix(model, &mut ws, &zero).clone();
    // ∂h/∂q and ∂h/∂q̇ at rest, one dual direction at a time.
    let mut dws = ChainWorkspace::<Dual64>::new(model);
    let dzero = vec![Dual64::from(0.0); nq];
    let mut k_full = DMatrix::<f64>::zeros(nq, nq);
    let mut d_full = DMatrix::<f64>::zeros(nq, nq);
    for j in 0..nq {
        let mut dq = dzero.clone();
        dq[j] = Dual64::new(0.0, 1.0);
        let h = bias_forces(model, &mut dws, &dq, &dzero);
        for i in 0..nq {
            k_full[(i, j)] = h[i].eps;
        }
        let h = bias_forces(model, &mut dws, &dzero, &dq);
        for i in 0..nq {
            d_full[(i, j)] = h[i].eps;
        }
    }
    let restrict =
        |full: &DMatrix<f64>| DMatrix::from_fn(3, 3, |i, j| full[(coordinates[i], coordinates[j])]);
    let m0 = restrict(&m_full);
    let k0 = restrict(&k_full);
    let mut d0 = restrict(&d_full);
    d0[(0, 0)] += back_emf;
    let mut b0 = DMatrix::<f64>::zeros(3, 1);
    b0[(0, 0)] = k_u;
    let m_inv = m0.clone().try_inverse().ok_or(PaperError::SingularMass)?;
    let mut a = DMatrix::<f64>::zeros(6, 6);
    a.view_mut((0, 3), (3, 3))
        .copy_from(&DMatrix::identity(3, 3));
    a.view_mut((3, 0), (3, 3)).copy_from(&(-(&m_inv * &k0)));
    a.view_mut((3, 3), (3, 3)).copy_from(&(-(&m_inv * &d0)));
    let mut b = DMatrix::<f64>::zeros(6, 1);
    b.view_mut((3, 0), (3, 1)).copy_from(&(&m_inv * &b0));
    Ok(DesignModel {
        robot: robot.name().to_owned(),
        coordinates,
        m0,
        d0,
        k0,
        b0,
        a,
        b,
        back_emf_damping: back_emf,
    })
}

/// The DC-motor joint's coordinate, k_u = N k_t/R (N·m/V) and the back-EMF damping (N k_t)²/R.
pub(super) fn motor(model: &ChainModel) -> Option<(usize, f64, f64)> {
    model.moving_joints().iter().find_map(|j| {
        let m = j.motor()?;
        Some((j.coordinate(), m.voltage_gain(), m.back_emf_damping()))
    })
}

/// The rig's measurements y = [θ_b, ε_w1, ε_w2] as linear functions of the chain coordinates, and the
/// integrated output θ_e of eq. (26) as a combination of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensors {
    /// The coordinates of θ_b, q1, q2.
    pub coordinates: [usize; 3],
    /// The potentiometer's gain (signal per rad).
    pub angle_gain: f64,
    /// Strain per unit q_j of each in-plane gauge: G_kj = ∓(offset) φ_j''(x_k) (face +y: ε = −y w'').
    pub gauge_rows: [[f64; 2]; 2],
    /// The tip slopes φ_1'(L), φ_2'(L) (1/m).
    pub tip_slopes: [f64; 2],
    /// The gauges' names.
    pub gauges: [String; 2],
}

impl Sensors {
    /// The rig's potentiometer and its first two in-plane strain gauges (faces ±y, in file order) on the
    /// flexible link, for the design coordinates `coordinates` of [`DesignModel`].
    ///
    /// # Errors
    /// [`PaperError::Rig`] when an angle sensor on the motor joint or two w gauges are missing.
    pub fn new(
        robot: &RobotDescription,
        model: &ChainModel,
        coordinates: [usize; 3],
    ) -> Result<Self, PaperError> {
        let rig_error = |what: &str| PaperError::Rig {
            rig: robot.name().to_owned(),
            what: what.to_string(),
        };
        let motor_joint = &model
            .bodies()
            .iter()
            .find(|b| b.coordinate == Some(coordinates[0]))
            .ok_or_else(|| rig_error("no body on the hub coordinate"))?
            .joint;
        let angle_gain = robot
            .sensors()
            .iter()
            .find_map(|s| match s {
                Sensor::Angle { joint, gain, .. } if joint == motor_joint => Some(*gain),
                _ => None,
            })
            .ok_or_else(|| rig_error("no angle sensor on the motor joint"))?;
        let beam = model
            .bodies()
            .iter()
            .find(|b| b.flexible.is_some() && b.modal_offset == coordinates[1])
            .ok_or_else(|| rig_error("no flexible link on the modal coordinates"))?;
        let link = beam
            .flexible
            .as_ref()
            .ok_or_else(|| rig_error("no flexible link"))?;
        let basis = link.basis(flexlink::Plane::W);
        let gauges: Vec<(String, [f64; 2])> = robot
            .sensors()
            .iter()
            .filter_map(|s| match s {
                Sensor::StrainGauge {
                    name,
                    link: l,
                    station,
                    face,
                    offset,
                    ..
                } if *l == beam.name && matches!(face, Face::PlusY | Face::MinusY) => {
                    let y = if *face == Face::PlusY {
                        *offset
                    } else {
                        -*offset
                    };
                    Some((
                        name.clone(),
                        [0, 1].map(|j| -y * basis.eval(j, *station, 2)),
                    ))
                }
                _ => None,
            })
            .take(2)
            .collect();
        let [g1, g2] = <[(String, [f64; 2]); 2]>::try_from(gauges)
            .map_err(|_| rig_error("fewer than two in-plane strain gauges (faces ±y)"))?;
        let slopes = &link.constants().w.tip_slope;
        Ok(Self {
            coordinates,
            angle_gain,
            gauge_rows: [g1.1, g2.1],
            tip_slopes: [slopes[0], slopes[1]],
            gauges: [g1.0, g2.0],
        })
    }

    /// C, 3 × 6 on the design state [θ_b, q1, q2, θ̇_b, q̇1, q̇2].
    pub fn measurement_matrix(&self) -> DMatrix<f64> {
        let g = &self.gauge_rows;
        DMatrix::from_row_slice(
            3,
            6,
            &[
                self.angle_gain,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0, //
                0.0,
                g[0][0],
                g[0][1],
                0.0,
                0.0,
                0.0, //
                0.0,
                g[1][0],
                g[1][1],
                0.0,
                0.0,
                0.0,
            ],
        )
    }

    /// H, 1 × 3: θ_e = θ_b + φ'(L)ᵀq from the measurements, q = G⁻¹[ε_w1, ε_w2] (the decoupling matrix
    /// G⁻¹ of docs/model.md §5.3). `None` if G is singular.
    pub fn end_point_angle_row(&self) -> Option<DMatrix<f64>> {
        let g = &self.gauge_rows;
        let decoupling =
            nalgebra::Matrix2::new(g[0][0], g[0][1], g[1][0], g[1][1]).try_inverse()?;
        let s = nalgebra::RowVector2::new(self.tip_slopes[0], self.tip_slopes[1]) * decoupling;
        Some(DMatrix::from_row_slice(
            1,
            3,
            &[1.0 / self.angle_gain, s[0], s[1]],
        ))
    }

    /// The measurements at the chain coordinates `q`.
    pub fn measure(&self, q: &[f64]) -> [f64; 3] {
        let [t, q1, q2] = self.coordinates.map(|c| q[c]);
        let g = &self.gauge_rows;
        [
            self.angle_gain * t,
            g[0][0] * q1 + g[0][1] * q2,
            g[1][0] * q1 + g[1][1] * q2,
        ]
    }

    /// θ_e of eq. (26) at the chain coordinates `q` (rad).
    pub fn end_point_angle(&self, q: &[f64]) -> f64 {
        q[self.coordinates[0]]
            + self.tip_slopes[0] * q[self.coordinates[1]]
            + self.tip_slopes[1] * q[self.coordinates[2]]
    }
}

/// Designs the LQG servo for the design model and sensors (ZOH at T_s, Bryson weights, the noise model of
/// [`StudyParameters`]).
///
/// # Errors
/// [`PaperError::Sampling`], [`PaperError::Design`], [`PaperError::Rig`] for a singular gauge matrix.
pub fn design_controller(
    design: &DesignModel,
    sensors: &Sensors,
    p: &StudyParameters,
) -> Result<DiscreteController, PaperError> {
    let ts = p.sample_time;
    let (phi, gamma) = zoh(&design.a, &design.b, ts).map_err(PaperError::Sampling)?;
    let c = sensors.measurement_matrix();
    let h = sensors
        .end_point_angle_row()
        .ok_or_else(|| PaperError::Rig {
            rig: design.robot.clone(),
            what: "the in-plane strain gauges cannot separate q1 and q2 (singular gauge matrix)"
                .into(),
        })?;
    let q = DMatrix::from_diagonal(&DVector::from_iterator(
        7,
        p.state_scales.iter().map(|s| ts / (s * s)),
    ));
    let r = DMatrix::from_element(1, 1, ts / (p.voltage_scale * p.voltage_scale));
    let mut qn = &gamma * gamma.transpose() * (p.input_noise * p.input_noise);
    for i in 4..6 {
        qn[(i, i)] += p.modal_noise * p.modal_noise;
    }
    let rn = DMatrix::from_diagonal(&DVector::from_vec(vec![
        (sensors.angle_gain * p.angle_noise).powi(2),
        p.strain_noise.powi(2),
        p.strain_noise.powi(2),
    ]));
    lqg_servo(
        SampledPlant {
            phi: &phi,
            gamma: &gamma,
            c: &c,
            sample_time: ts,
        },
        &h,
        &LqgWeights { q, r, qn, rn },
        p.reference,
    )
    .map_err(PaperError::Design)
}
