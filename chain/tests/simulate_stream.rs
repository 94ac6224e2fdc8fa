//! Rows streamed to a sink as a run computes them (`Simulation::run_into`): the streamed CSV is the held
//! trajectory's, byte for byte, and a run written through the CSV writer holds no row, so its memory does
//! not grow with the number of output times. The heap is read with testkit's counting allocator, which
//! keeps this thread's live bytes; a run is single-threaded.

use chain::{
    ChainModel, CsvWriter, Drive, OutputTimes, Profile, Row, RowSink, Signal, Simulation,
    SimulationError, SimulationOptions, Trajectory, TrajectoryHeader, from_file,
};
use std::io;

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;

fn robot(name: &str) -> chain::RobotDescription {
    from_file(format!("{}/../robots/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// The rig under a prescribed cycloid, and the twisting elbow-roll arm under torques: every kind of
/// column (tip twists, modal coordinates, driving torques).
fn set_ups() -> Vec<(ChainModel, Vec<(&'static str, Drive)>)> {
    let rig = ChainModel::new(&robot("paper_rig_roll15.urdf"), [0.0, 0.0, -9.81]).unwrap();
    let arm = ChainModel::new(&robot("elbow_roll_arm_twist.urdf"), [0.0, 0.0, 0.0]).unwrap();
    let joints: Vec<String> = Simulation::new(&arm)
        .joint_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert!(joints.len() >= 2, "{joints:?}");
    let first: &'static str = Box::leak(joints[0].clone().into_boxed_str());
    vec![
        (
            rig,
            vec![(
                "motor",
                Drive::Prescribed(Profile::cycloidal(1.0, 0.4).unwrap()),
            )],
        ),
        (
            arm,
            vec![(
                first,
                Drive::Torque(Signal::from(Profile::constant(0.5).unwrap())),
            )],
        ),
    ]
}

#[test]
fn the_streamed_csv_is_the_held_trajectorys_byte_for_byte() {
    for (model, drives) in set_ups() {
        let options = SimulationOptions::new(0.5).output(OutputTimes::Even(1e-3));
        let mut sim = Simulation::new(&model);
        for (joint, drive) in &drives {
            sim.drive(joint, drive.clone()).unwrap();
        }
        let held = sim.run(&options).unwrap();
        let mut held_csv = Vec::new();
        held.write_csv_to(&mut held_csv).unwrap();
        let mut csv = CsvWriter::new(Vec::new());
        let report = sim.run_into(&options, &mut csv).unwrap();
        assert_eq!(csv.rows(), held.len());
        assert_eq!(csv.columns(), held.csv_header().len());
        let streamed = csv.finish().unwrap();
        assert_eq!(report.stats, held.stats);
        assert_eq!(report.warnings, held.warnings);
        assert_eq!(held.len(), 501);
        assert!(
            streamed == held_csv,
            "{}: the streamed CSV differs from the held one",
            model.name()
        );
    }
}

/// A sink that reads this thread's live heap bytes at every row, from row `from` on.
struct Heap<S> {
    inner: S,
    rows: usize,
    from: usize,
    at_from: isize,
    growth: isize,
}

impl<S> Heap<S> {
    fn new(inner: S, from: usize) -> Self {
        Self {
            inner,
            rows: 0,
            from,
            at_from: 0,
            growth: 0,
        }
    }
}

impl<S: RowSink> RowSink for Heap<S> {
    fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
        self.inner.begin(header)
    }
    fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
        self.inner.row(row)?;
        self.rows += 1;
        let live = testkit::live_bytes();
        if self.rows == self.from {
            self.at_from = live;
        } else if self.rows > self.from {
            self.growth = self.growth.max(live - self.at_from);
        }
        Ok(())
    }
}

/// 20 001 rows of the rig (output step 25 µs over 0.5 s, far below the integrator's steps, so each row is
/// an interpolated state): written through the CSV writer onto a discarding writer, the heap after the
/// first 1 000 rows never grows by more than 4 kB (the integrator's own step buffers come and go; the
/// writer reuses its line). Held whole, the same rows grow it by their size, at least 19 000 × 5 × 3
/// f64 (q, q̇, q̈), which a run that held the rows while streaming would show too.
#[test]
fn a_run_written_through_the_csv_writer_holds_no_row() {
    let model = ChainModel::new(&robot("paper_rig_roll15.urdf"), [0.0, 0.0, -9.81]).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive(
        "motor",
        Drive::Prescribed(Profile::cycloidal(1.0, 0.4).unwrap()),
    )
    .unwrap();
    let options = SimulationOptions::new(0.5).output(OutputTimes::Even(2.5e-5));

    let mut streamed = Heap::new(CsvWriter::new(io::sink()), 1000);
    sim.run_into(&options, &mut streamed).unwrap();
    assert_eq!(streamed.rows, 20_001);
    assert!(
        streamed.growth <= 4096,
        "the streamed run's heap grew by {} bytes",
        streamed.growth
    );

    let mut held = Heap::new(Trajectory::with_header(TrajectoryHeader::default()), 1000);
    sim.run_into(&options, &mut held).unwrap();
    let rows_after = (held.rows - held.from) as isize;
    assert!(
        held.growth >= rows_after * 5 * 3 * 8,
        "the held run's heap grew by only {} bytes",
        held.growth
    );
}

/// A sink's failure ends the run at that row's time with `SimulationError::Output`, its kind and message
/// kept.
#[test]
fn a_failing_sink_stops_the_run_naming_the_time() {
    struct FullAfter(usize);
    impl RowSink for FullAfter {
        fn begin(&mut self, _: &TrajectoryHeader) -> io::Result<()> {
            Ok(())
        }
        fn row(&mut self, _: &Row<'_>) -> io::Result<()> {
            if self.0 == 0 {
                return Err(io::Error::new(io::ErrorKind::StorageFull, "disk full"));
            }
            self.0 -= 1;
            Ok(())
        }
    }
    let model = ChainModel::new(&robot("paper_rig_roll15.urdf"), [0.0, 0.0, -9.81]).unwrap();
    let mut sim = Simulation::new(&model);
    let options = SimulationOptions::new(1.0).output(OutputTimes::Even(0.1));
    let e = sim.run_into(&options, &mut FullAfter(3)).unwrap_err();
    match e {
        SimulationError::Output {
            time,
            kind,
            ref message,
            ..
        } => {
            // Rows 0, 0.1, 0.2 were taken; the fourth, at t = 0.3 s (3 × 0.1 in f64), failed.
            assert_eq!(time, 3.0 * 0.1);
            assert_eq!(kind, io::ErrorKind::StorageFull);
            assert_eq!(message, "disk full");
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("t = 0.30000000000000004 s"), "{e}");
}
