//! A run's warnings (`SimulationWarning`): a flexible link whose tip deflection |[w(L), v(L)]| / L goes
//! beyond the range the second-order model was measured over (`MEASURED_DEFLECTION_RANGE`,
//! docs/model.md §6.9) is named once, at its peak; the rows are the same with or without it.

use chain::{
    ChainModel, CsvWriter, Drive, MEASURED_DEFLECTION_RANGE, MEASURED_DEFLECTION_RANGE_NONLINEAR,
    OutputTimes, Profile, Simulation, SimulationOptions, SimulationWarning, Trajectory, from_file,
    from_str,
};

/// The rig's beam length (m), `robots/paper_rig_roll15.urdf`.
fn beam_length() -> f64 {
    let robot = from_file(testkit::robots::robot_path("paper_rig_roll15.urdf")).unwrap();
    let beam = robot.link("beam").and_then(|l| l.beam());
    beam.expect("the rig's beam").length
}

/// The rig without gravity with the motor's cycloidal move of `angle` rad in 1 s, run for `t_end` s with
/// rows every `dt` s (the README's manoeuvre: 0.3 rad, 10 s, 0.01 s).
fn rig_move(angle: f64, t_end: f64, dt: f64) -> (Trajectory, Vec<u8>) {
    let robot = from_file(testkit::robots::robot_path("paper_rig_roll15.urdf")).unwrap();
    let model = ChainModel::new(&robot, [0.0; 3]).unwrap();
    let mut sim = Simulation::new(&model);
    sim.drive(
        "motor",
        Drive::Prescribed(Profile::cycloidal(angle, 1.0).unwrap()),
    )
    .unwrap();
    let options = SimulationOptions::new(t_end).output(OutputTimes::Even(dt));
    let held = sim.run(&options).unwrap();
    let mut csv = CsvWriter::new(Vec::new());
    let report = sim.run_into(&options, &mut csv).unwrap();
    assert_eq!(
        report.warnings, held.warnings,
        "the streamed run warns alike"
    );
    (held, csv.finish().unwrap())
}

/// The largest |[w(L), v(L)]| / L of the beam over the rows, and its time.
fn rows_peak(run: &Trajectory, length: f64) -> (f64, f64) {
    let k = run.header.flexible_links.iter().position(|l| l == "beam");
    let k = k.expect("the rig's flexible link is `beam`");
    (0..run.len())
        .map(|r| {
            let [w, v] = run.tip_deflections[r][k];
            (w.hypot(v) / length, run.times[r])
        })
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

#[test]
fn a_small_move_stays_in_the_measured_range_and_warns_nothing() {
    // Reference: the tip of a 0.03 rad move stays far below 5 % of the length (a tenth of the README's
    // 0.3 rad move, whose tip reaches about 14 %; the response is nearly linear in the angle).
    let (run, _) = rig_move(0.03, 3.0, 0.01);
    let (peak, _) = rows_peak(&run, beam_length());
    eprintln!("the rows' peak {peak}");
    assert!(peak < 0.5 * MEASURED_DEFLECTION_RANGE, "peak {peak}");
    assert!(peak > 0.0, "the move deflects the beam");
    assert_eq!(run.warnings, []);
}

#[test]
fn the_readme_manoeuvre_warns_once_at_its_peak() {
    // Reference: the rows' own tip deflections. The peak is taken over the accepted steps' ends and the
    // rows, so it is at least the rows' largest |[w, v]| / L (equal when a row holds it) and, with rows
    // every 0.01 s against a first beam period of about 0.3 s, within a small fraction of it.
    let length = beam_length();
    let (run, csv) = rig_move(0.3, 10.0, 0.01);
    let (rows, t_rows) = rows_peak(&run, length);
    assert!(rows > 2.0 * MEASURED_DEFLECTION_RANGE, "rows' peak {rows}");
    let [w] = &run.warnings[..] else {
        panic!("one warning, for the one flexible link: {:?}", run.warnings);
    };
    let SimulationWarning::DeflectionBeyondRange {
        link,
        peak,
        time,
        limit,
        ..
    } = w
    else {
        panic!("a deflection warning: {w:?}");
    };
    eprintln!("peak {peak} at {time} s; the rows' {rows} at {t_rows} s");
    assert_eq!(link, "beam");
    assert_eq!(*limit, MEASURED_DEFLECTION_RANGE);
    assert!(*peak >= rows, "peak {peak} below the rows' {rows}");
    assert!(
        *peak <= rows * (1.0 + 1e-3),
        "peak {peak} against the rows' {rows}"
    );
    assert!(
        (time - t_rows).abs() <= 0.01,
        "peak at {time} s, rows' at {t_rows} s"
    );
    let text = w.to_string();
    assert!(
        text.contains("`beam`") && text.contains("§6.9") && text.contains(" 5 %"),
        "{text}"
    );
    // The warning is no part of the rows: the streamed CSV is the held trajectory's, byte for byte.
    let mut held = Vec::new();
    run.write_csv_to(&mut held).unwrap();
    assert!(csv == held, "the streamed CSV differs from the held one");
    assert!(!String::from_utf8(csv).unwrap().contains("warning"));
}

#[test]
fn the_nonlinear_curvature_has_its_own_measured_range() {
    // Reference: the ranges of docs/model.md §6.9: 5 % for the second-order beam, 15 % with
    // curvature="nonlinear" (§2.8). A 0.2 rad move of the rig bends its tip by about 9 %: the linear beam
    // warns, the nonlinear one does not.
    let text = testkit::robots::robot_text("paper_rig_roll15.urdf");
    let warnings = |text: &str| {
        let model = ChainModel::new(&from_str(text).unwrap(), [0.0; 3]).unwrap();
        let mut sim = Simulation::new(&model);
        sim.drive(
            "motor",
            Drive::Prescribed(Profile::cycloidal(0.2, 1.0).unwrap()),
        )
        .unwrap();
        sim.run(&SimulationOptions::new(2.0).output(OutputTimes::Even(0.01)))
            .unwrap()
            .warnings
    };
    let linear = warnings(&text);
    let nonlinear = warnings(&text.replace("<flex:beam ", r#"<flex:beam curvature="nonlinear" "#));
    let [SimulationWarning::DeflectionBeyondRange { peak, limit, .. }] = linear.as_slice() else {
        panic!("the linear beam warns once: {linear:?}");
    };
    assert_eq!(*limit, MEASURED_DEFLECTION_RANGE);
    assert!(
        (MEASURED_DEFLECTION_RANGE..MEASURED_DEFLECTION_RANGE_NONLINEAR).contains(peak),
        "peak {peak}"
    );
    assert_eq!(nonlinear, [], "the nonlinear beam is within its range");
}
