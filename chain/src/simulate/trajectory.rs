//! The result of a run ([`Trajectory`]) with its CSV form, and the integrator statistics ([`RunStats`]).

use super::decimal::push_decimal;
use std::io::Write;

/// Integrator statistics of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RunStats {
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Right-hand-side evaluations f(t, y), including the one inside each state Jacobian (and, with
    /// integrands, the Jacobian's central differences of the integral rows).
    pub evaluations: usize,
    /// State Jacobians ∂f/∂y ([`Method::Rodas`](super::Method::Rodas), [`Method::Exponential`](super::Method::Exponential): one per step, kept after a
    /// rejection), exact ([`StateFunction::jacobian`](super::StateFunction::jacobian)). Beyond its evaluation each costs a jet pass of the
    /// inverse dynamics over 2·n_F directions: on the rig about 2.7 evaluations with the hub prescribed
    /// (8 states) and 4.9 with it free (10 states), against n = 8 and 10 for forward differences
    /// (`benches/simulate.rs`, group `rig_state_jacobian`).
    pub jacobians: usize,
}

/// The result of a run, sampled at the output times. Per-time rows are indexed `[k][…]` with k the output
/// index.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Robot name.
    pub robot: String,
    /// The generalised coordinates' names (the columns of `q`, `qd`, `qdd`).
    pub coordinate_names: Vec<String>,
    /// The moving joints, in coordinate order (the columns of `joint_torques`).
    pub joints: Vec<String>,
    /// Each joint's coordinate index.
    pub joint_coordinates: Vec<usize>,
    /// Whether each joint's motion is prescribed.
    pub prescribed: Vec<bool>,
    /// The voltage-driven joints (the columns of `motor_currents`).
    pub motors: Vec<String>,
    /// The flexible links (the columns of `tip_deflections`).
    pub flexible_links: Vec<String>,
    /// The twisting flexible links, a subset of `flexible_links` (the columns of `tip_twists`).
    pub twisting_links: Vec<String>,
    /// The end point reported in `end_point_positions` ([`EndFrame::label`](crate::EndFrame::label)).
    pub end_point: String,
    /// Output times (s).
    pub times: Vec<f64>,
    /// Coordinates.
    pub q: Vec<Vec<f64>>,
    /// Rates.
    pub qd: Vec<Vec<f64>>,
    /// Accelerations. At a controller's sample instant t_k > 0 this and `joint_torques` are the values just
    /// before the held output is updated (the end of the previous sample interval).
    pub qdd: Vec<Vec<f64>>,
    /// Drive torque of each joint (N·m or N): for a prescribed joint the driving torque its actuator
    /// supplies, for a torque drive its signal plus any controller output, for a motor N k_t i, for a free
    /// joint the controller output or 0.
    pub joint_torques: Vec<Vec<f64>>,
    /// Current of each voltage-driven motor (A).
    pub motor_currents: Vec<Vec<f64>>,
    /// Tip deflection [w(L), v(L)] = [φ(L)ᵀq, φ(L)ᵀp] of each flexible link (m, link frame).
    pub tip_deflections: Vec<Vec<[f64; 2]>>,
    /// Tip twist θ_t(L) = χ(L)ᵀr of each twisting link (rad, about its deformed axis).
    pub tip_twists: Vec<Vec<f64>>,
    /// Position of the end point in world axes (m).
    pub end_point_positions: Vec<[f64; 3]>,
    /// The end point's deviation p − p_rigid from its rigid pose (the same joint coordinates, every modal
    /// coordinate zero), world axes (m).
    pub end_point_deviations: Vec<[f64; 3]>,
    /// The end point's orientation error, the rotation vector of R R_rigidᵀ, world axes (rad).
    pub end_point_rotation_errors: Vec<[f64; 3]>,
    /// Values of the integrals added with [`Simulation::integrand`](super::Simulation::integrand), in the order added.
    pub integrals: Vec<Vec<f64>>,
    /// Integrator statistics.
    pub stats: RunStats,
}

impl Trajectory {
    /// Number of output times.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// `true` if there are no output times.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The index of the coordinate called `name`.
    pub fn coordinate(&self, name: &str) -> Option<usize> {
        self.coordinate_names.iter().position(|n| n == name)
    }

    /// The driving torque of the prescribed joint `joint` at every output time (`None` if it is not a
    /// prescribed joint).
    pub fn driving_torque(&self, joint: &str) -> Option<Vec<f64>> {
        let j = self.joints.iter().position(|n| n == joint)?;
        self.prescribed[j].then(|| self.joint_torques.iter().map(|r| r[j]).collect())
    }

    /// What every CSV row repeats, worked out once per write: the modal columns and which flexible links
    /// twist.
    fn csv_layout(&self) -> CsvLayout {
        CsvLayout {
            modal: self.modal_coordinates(),
            twisting: self
                .flexible_links
                .iter()
                .map(|l| self.twisting_links.contains(l))
                .collect(),
        }
    }

    fn modal_coordinates(&self) -> Vec<usize> {
        (0..self.coordinate_names.len())
            .filter(|c| !self.joint_coordinates.contains(c))
            .collect()
    }

    /// The CSV header: `t`; `q:<joint>` for each joint; `qd:<joint>` for each joint; `tip_w:<link>`,
    /// `tip_v:<link>` for each flexible link, and `tip_t:<link>` for a twisting one; each modal coordinate
    /// by name (`beam.w1` …); `ee_x`, `ee_y`, `ee_z`; then `tau:<joint>` (the drive torque) for each joint
    /// and `i:<joint>` for each voltage-driven motor.
    pub fn csv_header(&self) -> Vec<String> {
        let mut h = vec!["t".to_string()];
        h.extend(self.joints.iter().map(|j| format!("q:{j}")));
        h.extend(self.joints.iter().map(|j| format!("qd:{j}")));
        for l in &self.flexible_links {
            h.push(format!("tip_w:{l}"));
            h.push(format!("tip_v:{l}"));
            if self.twisting_links.contains(l) {
                h.push(format!("tip_t:{l}"));
            }
        }
        h.extend(
            self.modal_coordinates()
                .into_iter()
                .map(|c| self.coordinate_names[c].clone()),
        );
        h.extend(
            [
                "ee_x", "ee_y", "ee_z", "ee_dx", "ee_dy", "ee_dz", "ee_rx", "ee_ry", "ee_rz",
            ]
            .map(String::from),
        );
        h.extend(self.joints.iter().map(|j| format!("tau:{j}")));
        h.extend(self.motors.iter().map(|j| format!("i:{j}")));
        h
    }

    /// The CSV row of output `k`, in the order of [`Trajectory::csv_header`].
    pub fn csv_row(&self, k: usize) -> Vec<f64> {
        let mut r = Vec::new();
        self.extend_csv_row(k, &self.csv_layout(), &mut r);
        r
    }

    /// Appends the CSV row of output `k` to `r`, in the columns of `layout` ([`Self::csv_layout`]).
    fn extend_csv_row(&self, k: usize, layout: &CsvLayout, r: &mut Vec<f64>) {
        r.push(self.times[k]);
        r.extend(self.joint_coordinates.iter().map(|&c| self.q[k][c]));
        r.extend(self.joint_coordinates.iter().map(|&c| self.qd[k][c]));
        let mut twists = self.tip_twists[k].iter();
        for (&twisting, d) in layout.twisting.iter().zip(&self.tip_deflections[k]) {
            r.extend(d);
            if twisting {
                r.extend(twists.next());
            }
        }
        r.extend(layout.modal.iter().map(|&c| self.q[k][c]));
        r.extend(self.end_point_positions[k]);
        r.extend(self.end_point_deviations[k]);
        r.extend(self.end_point_rotation_errors[k]);
        r.extend(&self.joint_torques[k]);
        r.extend(&self.motor_currents[k]);
    }

    /// The time series of the CSV column `name` (see [`Trajectory::csv_header`]).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.csv_header().iter().position(|h| h == name)?;
        let layout = self.csv_layout();
        let mut row = Vec::new();
        Some(
            (0..self.len())
                .map(|k| {
                    row.clear();
                    self.extend_csv_row(k, &layout, &mut row);
                    row[i]
                })
                .collect(),
        )
    }

    /// Writes the trajectory as CSV ([`Trajectory::csv_header`], then one row per output time; numbers in
    /// Rust's shortest round-trip form, as `Display` writes them). One line is formatted at a time into a
    /// reused buffer; give a buffered writer.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn write_csv_to(&self, mut w: impl Write) -> std::io::Result<()> {
        writeln!(w, "{}", self.csv_header().join(","))?;
        let layout = self.csv_layout();
        let mut row = Vec::new();
        let mut line = Vec::new();
        let mut digits = zmij::Buffer::new();
        for k in 0..self.len() {
            row.clear();
            self.extend_csv_row(k, &layout, &mut row);
            line.clear();
            for (i, &v) in row.iter().enumerate() {
                if i > 0 {
                    line.push(b',');
                }
                push_decimal(&mut line, &mut digits, v);
            }
            line.push(b'\n');
            w.write_all(&line)?;
        }
        w.flush()
    }
}

/// The CSV columns every row repeats ([`Trajectory::csv_layout`]).
struct CsvLayout {
    /// The modal coordinates' indices, in column order.
    modal: Vec<usize>,
    /// Per flexible link, whether it has a `tip_t` column.
    twisting: Vec<bool>,
}
