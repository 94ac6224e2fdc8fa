//! Where a run's rows go: the [`RowSink`] the integration loop hands each output row to, as it is
//! computed, with the [`TrajectoryHeader`] that names the row's columns first.
//!
//! A sink that writes each row away (the [`CsvWriter`](super::CsvWriter)) keeps a run's memory flat
//! whatever its number of rows; the held [`Trajectory`](super::Trajectory) is the sink that keeps them all.
//! Sinks combine: `&mut S`, a pair `(A, B)` (both get every row, `A` first) and `Option<S>` (`None`
//! takes nothing) are sinks too.

use std::io;

/// What names the columns of a run's rows, given to a sink before the first row.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct TrajectoryHeader {
    /// Robot name.
    pub robot: String,
    /// The generalised coordinates' names (the entries of [`Row::q`], [`Row::qd`], [`Row::qdd`]).
    pub coordinate_names: Vec<String>,
    /// The moving joints, in coordinate order (the entries of [`Row::joint_torques`]).
    pub joints: Vec<String>,
    /// Each joint's coordinate index.
    pub joint_coordinates: Vec<usize>,
    /// Whether each joint's motion is prescribed.
    pub prescribed: Vec<bool>,
    /// The voltage-driven joints (the entries of [`Row::motor_currents`]).
    pub motors: Vec<String>,
    /// The flexible links (the entries of [`Row::tip_deflections`]).
    pub flexible_links: Vec<String>,
    /// The twisting flexible links, a subset of `flexible_links` (the entries of [`Row::tip_twists`]).
    pub twisting_links: Vec<String>,
    /// The end point of [`Row::end_point_position`] ([`EndFrame::label`](crate::EndFrame::label)).
    pub end_point: String,
}

impl TrajectoryHeader {
    /// The CSV header: `t`; `q:<joint>` for each joint; `qd:<joint>` for each joint; `tip_w:<link>`,
    /// `tip_v:<link>` for each flexible link, and `tip_t:<link>` for a twisting one; each modal coordinate
    /// by name (`beam.w1` …); `ee_x`, `ee_y`, `ee_z`, `ee_dx`, `ee_dy`, `ee_dz`, `ee_rx`, `ee_ry`, `ee_rz`;
    /// then `tau:<joint>` (the drive torque) for each joint and `i:<joint>` for each voltage-driven motor.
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

    /// The index in [`TrajectoryHeader::csv_header`] of `ee_x`, the first of the end point's nine
    /// columns (`ee_x`, `ee_y`, `ee_z`, then the six of its deviation and orientation error): they
    /// come before the `tau:*` and `i:*` columns alone.
    pub(super) fn end_point_column(&self) -> usize {
        self.csv_header().len() - self.joints.len() - self.motors.len() - 9
    }

    /// The modal coordinates' indices (those of no joint), in column order.
    pub(super) fn modal_coordinates(&self) -> Vec<usize> {
        (0..self.coordinate_names.len())
            .filter(|c| !self.joint_coordinates.contains(c))
            .collect()
    }

    /// What every CSV row repeats, worked out once: the modal columns and which flexible links twist.
    pub(super) fn csv_layout(&self) -> CsvLayout {
        CsvLayout {
            modal: self.modal_coordinates(),
            twisting: self
                .flexible_links
                .iter()
                .map(|l| self.twisting_links.contains(l))
                .collect(),
        }
    }
}

/// The CSV columns every row repeats ([`TrajectoryHeader::csv_layout`]).
#[derive(Debug, Clone)]
pub(super) struct CsvLayout {
    /// The modal coordinates' indices, in column order.
    modal: Vec<usize>,
    /// Per flexible link, whether it has a `tip_t` column.
    twisting: Vec<bool>,
}

/// One output row of a run, borrowed from the simulator's workspace (or from a held trajectory) for the
/// time of a [`RowSink::row`] call.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Row<'a> {
    /// Time (s).
    pub t: f64,
    /// Coordinates.
    pub q: &'a [f64],
    /// Rates.
    pub qd: &'a [f64],
    /// Accelerations (see [`Trajectory::qdd`](super::Trajectory::qdd) for a controller's sample instants).
    /// Empty when no sink of the run needs the dynamics ([`RowSink::needs_dynamics`]).
    pub qdd: &'a [f64],
    /// Drive torque of each joint (N·m or N), as [`Trajectory::joint_torques`](super::Trajectory::joint_torques).
    /// Empty when no sink of the run needs the dynamics.
    pub joint_torques: &'a [f64],
    /// Current of each voltage-driven motor (A). Empty when no sink of the run needs the dynamics.
    pub motor_currents: &'a [f64],
    /// Tip deflection [w(L), v(L)] of each flexible link (m, link frame).
    pub tip_deflections: &'a [[f64; 2]],
    /// Tip twist of each twisting link (rad).
    pub tip_twists: &'a [f64],
    /// Position of the end point in world axes (m). `None` when no sink of the run needs the end point
    /// ([`RowSink::needs_end_point_position`], [`RowSink::needs_end_point_deviation`]).
    pub end_point_position: Option<[f64; 3]>,
    /// The end point's deviation from its rigid pose, world axes (m). `None` when no sink of the run
    /// needs it ([`RowSink::needs_end_point_deviation`]).
    pub end_point_deviation: Option<[f64; 3]>,
    /// The end point's orientation error (rotation vector of R R_rigidᵀ), world axes (rad). `None`
    /// exactly when [`Row::end_point_deviation`] is.
    pub end_point_rotation_error: Option<[f64; 3]>,
    /// Values of the run's integrals, in the order added.
    pub integrals: &'a [f64],
}

impl Row<'_> {
    /// Appends the row's CSV values to `r`, in the columns of `layout` ([`TrajectoryHeader::csv_header`]).
    pub(super) fn extend_csv(
        &self,
        header: &TrajectoryHeader,
        layout: &CsvLayout,
        r: &mut Vec<f64>,
    ) {
        r.push(self.t);
        r.extend(header.joint_coordinates.iter().map(|&c| self.q[c]));
        r.extend(header.joint_coordinates.iter().map(|&c| self.qd[c]));
        let mut twists = self.tip_twists.iter();
        for (&twisting, d) in layout.twisting.iter().zip(self.tip_deflections) {
            r.extend(d);
            if twisting {
                r.extend(twists.next());
            }
        }
        r.extend(layout.modal.iter().map(|&c| self.q[c]));
        // An end-point value the run skipped keeps its columns' places; a writer refuses to write it
        // (`CsvWriter`'s check of its needs), so the placeholder never reaches a file.
        for v in [
            self.end_point_position,
            self.end_point_deviation,
            self.end_point_rotation_error,
        ] {
            r.extend(v.unwrap_or([f64::NAN; 3]));
        }
        r.extend(self.joint_torques);
        r.extend(self.motor_currents);
    }
}

/// Takes a run's rows as they are computed ([`Simulation::run_into`](super::Simulation::run_into)).
///
/// A sink's error (a write that failed) ends the run with
/// [`SimulationError::Output`](super::SimulationError::Output) at the row's time.
pub trait RowSink {
    /// Called once, before the first row, with the names of the rows' columns.
    ///
    /// # Errors
    /// The sink's I/O error.
    fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()>;

    /// Called at each output time, in time order.
    ///
    /// # Errors
    /// The sink's I/O error.
    fn row(&mut self, row: &Row<'_>) -> io::Result<()>;

    /// Whether this sink reads the values of each row's evaluation of the dynamics: [`Row::qdd`],
    /// [`Row::joint_torques`] and [`Row::motor_currents`]. Asked once, after [`RowSink::begin`]; when no
    /// sink of a run needs them, the rows skip that evaluation (one per row, at the dense output's state)
    /// and hand those fields empty. Every other field is the same either way, bit for bit.
    fn needs_dynamics(&self) -> bool {
        true
    }

    /// Whether this sink reads [`Row::end_point_position`]. Asked once, after [`RowSink::begin`]; when
    /// no sink of a run needs the end point (this nor [`RowSink::needs_end_point_deviation`]), the rows
    /// skip its pose and hand `None`. Every other field is the same either way, bit for bit.
    fn needs_end_point_position(&self) -> bool {
        true
    }

    /// Whether this sink reads [`Row::end_point_deviation`] and [`Row::end_point_rotation_error`]. Asked
    /// once, after [`RowSink::begin`]; when no sink of a run needs them, the rows skip the end point's
    /// rigid pose (the same joint coordinates with every modal coordinate zero) and hand both `None`.
    /// Every other field is the same either way, bit for bit.
    fn needs_end_point_deviation(&self) -> bool {
        true
    }
}

impl<S: RowSink + ?Sized> RowSink for &mut S {
    fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
        (**self).begin(header)
    }
    fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
        (**self).row(row)
    }
    fn needs_dynamics(&self) -> bool {
        (**self).needs_dynamics()
    }
    fn needs_end_point_position(&self) -> bool {
        (**self).needs_end_point_position()
    }
    fn needs_end_point_deviation(&self) -> bool {
        (**self).needs_end_point_deviation()
    }
}

impl<A: RowSink, B: RowSink> RowSink for (A, B) {
    fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
        self.0.begin(header)?;
        self.1.begin(header)
    }
    fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
        self.0.row(row)?;
        self.1.row(row)
    }
    fn needs_dynamics(&self) -> bool {
        self.0.needs_dynamics() || self.1.needs_dynamics()
    }
    fn needs_end_point_position(&self) -> bool {
        self.0.needs_end_point_position() || self.1.needs_end_point_position()
    }
    fn needs_end_point_deviation(&self) -> bool {
        self.0.needs_end_point_deviation() || self.1.needs_end_point_deviation()
    }
}

impl<S: RowSink> RowSink for Option<S> {
    fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
        self.as_mut().map_or(Ok(()), |s| s.begin(header))
    }
    fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
        self.as_mut().map_or(Ok(()), |s| s.row(row))
    }
    fn needs_dynamics(&self) -> bool {
        self.as_ref().is_some_and(|s| s.needs_dynamics())
    }
    fn needs_end_point_position(&self) -> bool {
        self.as_ref().is_some_and(|s| s.needs_end_point_position())
    }
    fn needs_end_point_deviation(&self) -> bool {
        self.as_ref().is_some_and(|s| s.needs_end_point_deviation())
    }
}
