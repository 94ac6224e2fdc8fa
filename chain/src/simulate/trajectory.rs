//! The result of a run held whole ([`Trajectory`], a [`RowSink`] that keeps every row) with its CSV form,
//! and the integrator statistics ([`RunStats`]).

use super::csv::CsvWriter;
use super::sink::{Row, RowSink, TrajectoryHeader};
use super::warning::SimulationWarning;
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
    /// Evaluations of the dynamics made for output rows, at the dense output's states (apart from
    /// `evaluations`, the integrator's): one per row, none when no sink needs them
    /// ([`RowSink::needs_dynamics`]).
    pub output_evaluations: usize,
}

/// The result of a run, sampled at the output times. Per-time rows are indexed `[k][…]` with k the output
/// index; the columns of each are named by `header`.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// The names of the columns: the coordinates of `q`, `qd`, `qdd`; the joints of `joint_torques`;
    /// the motors of `motor_currents`; the links of `tip_deflections` and `tip_twists`; the end point of
    /// `end_point_positions`.
    pub header: TrajectoryHeader,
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
    /// What the run should tell its reader ([`SimulationWarning`]).
    pub warnings: Vec<SimulationWarning>,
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
        self.header.coordinate_names.iter().position(|n| n == name)
    }

    /// The driving torque of the prescribed joint `joint` at every output time (`None` if it is not a
    /// prescribed joint).
    pub fn driving_torque(&self, joint: &str) -> Option<Vec<f64>> {
        let j = self.header.joints.iter().position(|n| n == joint)?;
        self.header.prescribed[j].then(|| self.joint_torques.iter().map(|r| r[j]).collect())
    }

    /// An empty trajectory with the columns of `header`.
    pub fn with_header(header: TrajectoryHeader) -> Self {
        Self {
            header,
            times: Vec::new(),
            q: Vec::new(),
            qd: Vec::new(),
            qdd: Vec::new(),
            joint_torques: Vec::new(),
            motor_currents: Vec::new(),
            tip_deflections: Vec::new(),
            tip_twists: Vec::new(),
            end_point_positions: Vec::new(),
            end_point_deviations: Vec::new(),
            end_point_rotation_errors: Vec::new(),
            integrals: Vec::new(),
            stats: RunStats::default(),
            warnings: Vec::new(),
        }
    }

    /// Output `k` as a row, as a sink receives it.
    ///
    /// # Panics
    /// If `k` is not below [`Trajectory::len`].
    pub fn row(&self, k: usize) -> Row<'_> {
        Row {
            t: self.times[k],
            q: &self.q[k],
            qd: &self.qd[k],
            qdd: &self.qdd[k],
            joint_torques: &self.joint_torques[k],
            motor_currents: &self.motor_currents[k],
            tip_deflections: &self.tip_deflections[k],
            tip_twists: &self.tip_twists[k],
            end_point_position: Some(self.end_point_positions[k]),
            end_point_deviation: Some(self.end_point_deviations[k]),
            end_point_rotation_error: Some(self.end_point_rotation_errors[k]),
            integrals: &self.integrals[k],
        }
    }

    /// Hands the header and every row to `sink`, as a run would have.
    ///
    /// # Errors
    /// The sink's I/O error.
    pub fn replay(&self, sink: &mut impl RowSink) -> std::io::Result<()> {
        sink.begin(&self.header)?;
        (0..self.len()).try_for_each(|k| sink.row(&self.row(k)))
    }

    /// The CSV header ([`TrajectoryHeader::csv_header`]).
    pub fn csv_header(&self) -> Vec<String> {
        self.header.csv_header()
    }

    /// The CSV row of output `k`, in the order of [`Trajectory::csv_header`].
    pub fn csv_row(&self, k: usize) -> Vec<f64> {
        let header = &self.header;
        let mut r = Vec::new();
        self.row(k).extend_csv(header, &header.csv_layout(), &mut r);
        r
    }

    /// The time series of the CSV column `name` (see [`Trajectory::csv_header`]).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let header = &self.header;
        let i = header.csv_header().iter().position(|h| h == name)?;
        let layout = header.csv_layout();
        let mut row = Vec::new();
        Some(
            (0..self.len())
                .map(|k| {
                    row.clear();
                    self.row(k).extend_csv(header, &layout, &mut row);
                    row[i]
                })
                .collect(),
        )
    }

    /// Writes the trajectory as CSV through a [`CsvWriter`] (the header, then one row per output time;
    /// the bytes a run streamed through one would have written). Give a buffered writer.
    ///
    /// # Errors
    /// The writer's I/O error.
    pub fn write_csv_to(&self, w: impl Write) -> std::io::Result<()> {
        let mut csv = CsvWriter::new(w);
        self.replay(&mut csv)?;
        csv.finish().map(drop)
    }
}

/// The held trajectory as a sink: [`RowSink::begin`] empties its rows and takes the header's columns
/// (its statistics and warnings stay), and every row is appended.
impl RowSink for Trajectory {
    fn begin(&mut self, header: &TrajectoryHeader) -> std::io::Result<()> {
        let stats = self.stats;
        let warnings = std::mem::take(&mut self.warnings);
        *self = Trajectory::with_header(header.clone());
        self.stats = stats;
        self.warnings = warnings;
        Ok(())
    }

    fn row(&mut self, row: &Row<'_>) -> std::io::Result<()> {
        // It needs the whole row (the default needs), so a run never hands it one without the end point.
        let (Some(position), Some(deviation), Some(rotation_error)) = (
            row.end_point_position,
            row.end_point_deviation,
            row.end_point_rotation_error,
        ) else {
            return Err(std::io::Error::other(
                "a trajectory row without the end point's values",
            ));
        };
        self.times.push(row.t);
        self.q.push(row.q.to_vec());
        self.qd.push(row.qd.to_vec());
        self.qdd.push(row.qdd.to_vec());
        self.joint_torques.push(row.joint_torques.to_vec());
        self.motor_currents.push(row.motor_currents.to_vec());
        self.tip_deflections.push(row.tip_deflections.to_vec());
        self.tip_twists.push(row.tip_twists.to_vec());
        self.end_point_positions.push(position);
        self.end_point_deviations.push(deviation);
        self.end_point_rotation_errors.push(rotation_error);
        self.integrals.push(row.integrals.to_vec());
        Ok(())
    }
}
