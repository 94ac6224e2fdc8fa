//! A CSV writer with a column selection (`CsvWriter::select`): its rows are the full CSV's kept columns,
//! byte for byte; a selection without `tau:*` or `i:*` columns lets the run skip each row's evaluation of
//! the dynamics, counted in `RunStats::output_evaluations`, and the integration is the same run; one without
//! `ee_d*` or `ee_r*` columns skips the end point's rigid pose, one without `ee_*` columns its pose too, and
//! the other columns keep their bytes.

use chain::{
    ChainModel, ColumnError, ColumnSelection, CsvWriter, Drive, Method, OutputTimes, Profile, Row,
    RowSink, Simulation, SimulationOptions, Trajectory, TrajectoryHeader, from_file,
};
use std::io;

fn two_link() -> ChainModel {
    let robot = from_file(format!(
        "{}/../robots/two_link_arm.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    ChainModel::new(&robot, [0.0, 0.0, 0.0]).unwrap()
}

/// The runs' options: 0.3 s, rows every 5 ms, RODAS4 at rtol 1e-4.
fn options() -> SimulationOptions {
    SimulationOptions::new(0.3)
        .output(OutputTimes::Even(0.005))
        .method(Method::Rodas {
            rtol: 1e-4,
            atol: 1e-6,
            max_steps: 100_000,
        })
}

fn set_up(model: &ChainModel) -> Simulation<'_> {
    let mut sim = Simulation::new(model);
    sim.drive(
        "shoulder",
        Drive::Prescribed(Profile::cycloidal(1.2, 0.3).unwrap()),
    )
    .unwrap();
    sim.drive(
        "elbow",
        Drive::Prescribed(Profile::cycloidal(0.8, 0.2).unwrap()),
    )
    .unwrap();
    sim
}

/// The CSV's lines split at commas.
fn cells(bytes: &[u8]) -> Vec<Vec<String>> {
    String::from_utf8(bytes.to_vec())
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

#[test]
fn a_selection_without_the_dynamics_skips_its_evaluations_and_keeps_the_bytes() {
    let model = two_link();
    let mut sim = set_up(&model);
    let options = options();
    let header = sim.header(&options).unwrap();

    let mut full = CsvWriter::new(Vec::new());
    let full_stats = sim.run_into(&options, &mut full).unwrap().stats;
    let rows = full.rows();
    assert_eq!(rows, 61);
    // One evaluation per row, at the dense output's state.
    assert_eq!(full_stats.output_evaluations, rows);
    let full = cells(&full.finish().unwrap());

    for (list, dynamics) in [
        (&["tip_w:*", "ee_x", "ee_y"][..], false),
        (&["q:*", "link1.*", "ee_?"][..], false),
        (&["tau:elbow", "tip_w:link2"][..], true),
    ] {
        let selection = ColumnSelection::resolve(&header, list).unwrap();
        assert_eq!(selection.needs_dynamics(), dynamics, "{list:?}");
        let mut kept = CsvWriter::new(Vec::new()).select(selection.clone());
        let stats = sim.run_into(&options, &mut kept).unwrap().stats;
        assert_eq!(kept.columns(), selection.names().len());
        let kept = cells(&kept.finish().unwrap());
        // The integrator's run is the same; only the rows' own evaluations go.
        assert_eq!(stats.evaluations, full_stats.evaluations);
        assert_eq!(stats.accepted_steps, full_stats.accepted_steps);
        assert_eq!(
            stats.output_evaluations,
            if dynamics { rows } else { 0 },
            "{list:?}"
        );
        assert_eq!(kept[0], selection.names());
        let index: Vec<usize> = kept[0]
            .iter()
            .map(|c| full[0].iter().position(|f| f == c).unwrap())
            .collect();
        assert_eq!(kept.len(), full.len());
        for (k, (f, s)) in full.iter().zip(&kept).enumerate() {
            let picked: Vec<&String> = index.iter().map(|&i| &f[i]).collect();
            assert_eq!(picked, s.iter().collect::<Vec<_>>(), "{list:?}: row {k}");
        }
    }

    // A held trajectory beside the selection needs every row's dynamics: the rows evaluate them.
    let selection = ColumnSelection::resolve(&header, &["tip_w:*"]).unwrap();
    let mut kept = CsvWriter::new(Vec::new()).select(selection);
    let mut held = Trajectory::with_header(TrajectoryHeader::default());
    let stats = sim
        .run_into(&options, &mut (&mut kept, &mut held))
        .unwrap()
        .stats;
    assert_eq!(stats.output_evaluations, rows);
    assert_eq!(held.joint_torques[rows - 1].len(), 2);
}

#[test]
fn a_selection_names_what_it_cannot_match_and_fits_its_own_run_only() {
    let model = two_link();
    let sim = set_up(&model);
    let options = SimulationOptions::new(0.1);
    let header = sim.header(&options).unwrap();
    match ColumnSelection::resolve(&header, &["tau:elbw"]) {
        Err(ColumnError::NoMatch { pattern, nearest }) => {
            assert_eq!(pattern, "tau:elbw");
            assert_eq!(nearest.0[0], "tau:elbow");
        }
        other => panic!("{other:?}"),
    }
    // The rig's header has other columns: a writer given the two-link arm's selection refuses it.
    let rig = from_file(format!(
        "{}/../robots/paper_rig_roll15.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let rig = ChainModel::new(&rig, [0.0, 0.0, -9.81]).unwrap();
    let selection = ColumnSelection::resolve(&header, &["tip_w:link2"]).unwrap();
    let mut csv = CsvWriter::new(Vec::new()).select(selection);
    let e = Simulation::new(&rig)
        .run_into(&options, &mut csv)
        .unwrap_err();
    assert!(e.to_string().contains("another run's columns"), "{e}");
}

/// A CSV writer that also counts the rows that came with the end point's position and with its
/// deviation (the values a run skips when no sink needs them).
struct Counted<W: io::Write> {
    csv: CsvWriter<W>,
    positions: usize,
    deviations: usize,
}

impl<W: io::Write> RowSink for Counted<W> {
    fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
        self.csv.begin(header)
    }
    fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
        self.positions += usize::from(row.end_point_position.is_some());
        self.deviations += usize::from(row.end_point_deviation.is_some());
        assert_eq!(
            row.end_point_deviation.is_some(),
            row.end_point_rotation_error.is_some()
        );
        self.csv.row(row)
    }
    fn needs_dynamics(&self) -> bool {
        self.csv.needs_dynamics()
    }
    fn needs_end_point_position(&self) -> bool {
        self.csv.needs_end_point_position()
    }
    fn needs_end_point_deviation(&self) -> bool {
        self.csv.needs_end_point_deviation()
    }
}

#[test]
fn a_selection_without_the_end_point_deviation_skips_the_rigid_pose_and_keeps_the_bytes() {
    let model = two_link();
    let mut sim = set_up(&model);
    let options = options();
    let header = sim.header(&options).unwrap();
    let mut run = |list: &[&str]| {
        let selection = ColumnSelection::resolve(&header, list).unwrap();
        let mut sink = Counted {
            csv: CsvWriter::new(Vec::new()).select(selection),
            positions: 0,
            deviations: 0,
        };
        sim.run_into(&options, &mut sink).unwrap();
        let rows = sink.csv.rows();
        let counts = (sink.positions, sink.deviations);
        (cells(&sink.csv.finish().unwrap()), rows, counts)
    };
    // Without and with the deviation's columns, on the path without the rows' dynamics and on the one
    // with them (a `tau:*` column: the end point's pose then comes from the evaluation's workspace).
    for common in [&["tip_w:*", "ee_x", "ee_y"][..], &["tau:elbow", "ee_?"][..]] {
        let (without, rows, counts) = run(common);
        assert_eq!(rows, 61);
        // Each row has the position alone: the rigid pose was skipped.
        assert_eq!(counts, (rows, 0), "{common:?}");
        let mut list = common.to_vec();
        list.extend(["ee_d?", "ee_r?"]);
        let (with, _, counts) = run(&list);
        assert_eq!(counts, (rows, rows), "{list:?}");
        assert_eq!(with.len(), without.len());
        let index: Vec<usize> = without[0]
            .iter()
            .map(|c| with[0].iter().position(|f| f == c).unwrap())
            .collect();
        assert_eq!(with[0].len(), without[0].len() + 6);
        for (k, (w, s)) in with.iter().zip(&without).enumerate() {
            let picked: Vec<&String> = index.iter().map(|&i| &w[i]).collect();
            assert_eq!(picked, s.iter().collect::<Vec<_>>(), "{common:?}: row {k}");
        }
    }
    // No `ee_*` column: no end point at all, and the tip deflections keep their bytes.
    let (none, rows, counts) = run(&["tip_w:*"]);
    assert_eq!(counts, (0, 0));
    let (some, _, _) = run(&["tip_w:*", "ee_dx"]);
    assert_eq!(none.len(), rows + 1);
    for (n, s) in none.iter().zip(&some) {
        assert_eq!(n[..], s[..3]);
    }
    // A full writer beside a selection needs the whole end point: the rows carry it.
    let selection = ColumnSelection::resolve(&header, &["tip_w:*"]).unwrap();
    let mut kept = Counted {
        csv: CsvWriter::new(Vec::new()).select(selection),
        positions: 0,
        deviations: 0,
    };
    let mut full = CsvWriter::new(Vec::new());
    sim.run_into(&options, &mut (&mut kept, &mut full)).unwrap();
    assert_eq!((kept.positions, kept.deviations), (rows, rows));
}

#[test]
fn a_writer_refuses_a_row_without_the_end_point_its_columns_need() {
    let model = two_link();
    let mut sim = set_up(&model);
    let options = SimulationOptions::new(0.02).output(OutputTimes::Even(0.01));
    let header = sim.header(&options).unwrap();
    // A sink that says it needs no end point, around a writer whose columns do.
    struct Careless(CsvWriter<Vec<u8>>);
    impl RowSink for Careless {
        fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
            self.0.begin(header)
        }
        fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
            self.0.row(row)
        }
        fn needs_end_point_deviation(&self) -> bool {
            false
        }
    }
    let selection = ColumnSelection::resolve(&header, &["ee_ry"]).unwrap();
    let mut sink = Careless(CsvWriter::new(Vec::new()).select(selection));
    let e = sim.run_into(&options, &mut sink).unwrap_err();
    assert!(
        e.to_string().contains("without the end point's values"),
        "{e}"
    );
    // The held trajectory refuses it too.
    struct Held(Trajectory);
    impl RowSink for Held {
        fn begin(&mut self, header: &TrajectoryHeader) -> io::Result<()> {
            self.0.begin(header)
        }
        fn row(&mut self, row: &Row<'_>) -> io::Result<()> {
            RowSink::row(&mut self.0, row)
        }
        fn needs_end_point_position(&self) -> bool {
            false
        }
        fn needs_end_point_deviation(&self) -> bool {
            false
        }
    }
    let mut held = Held(Trajectory::with_header(TrajectoryHeader::default()));
    let e = sim.run_into(&options, &mut held).unwrap_err();
    assert!(
        e.to_string().contains("without the end point's values"),
        "{e}"
    );
}
