//! Design studies: parameters written into the file, sampling, metrics with their physical
//! references, worst cases found again by a finer search, and dimension selection.

use flexrobot::chain::{self, ParameterKind, Profile, SectionSpec};
use flexrobot::study::{
    Component, Design, EndPoint, Maneuver, ManeuverDrive, Metric, Parameter, Quantity, Sampling,
    SectionScale, StudyError, smallest_section,
};

fn robot(file: &str) -> String {
    testkit::robots::robot_text(file)
}

/// The paper's maneuver scale: a cycloidal 0.3 rad move of the motor in 1 s, gravity off (so the
/// out-of-plane plane sees only what the roll misalignment couples in, docs/model.md §5.6).
fn cycloidal(t_end: f64) -> Maneuver {
    let mut m = Maneuver::new(
        t_end,
        vec![(
            "motor".into(),
            ManeuverDrive::Prescribed(Profile::cycloidal(0.3, 1.0).unwrap()),
        )],
    );
    m.gravity = [0.0; 3];
    m.samples = 400;
    m
}

fn param(spec: &str) -> Parameter {
    Parameter::parse(spec).unwrap()
}

#[test]
fn parameters_parse_with_targets_and_reject_bad_input() {
    let p = param("thickness@beam=0.0015:0.003");
    assert_eq!(p.kind, Quantity::File(ParameterKind::Thickness));
    assert_eq!(p.target.as_deref(), Some("beam"));
    assert_eq!(p.range, 0.0015..0.003);
    assert_eq!(param("payload=0.1").range, 0.1..0.1);
    match Parameter::parse("zeta_l=0:0.1") {
        Ok(p) => assert_eq!(p.kind, Quantity::File(ParameterKind::Roll)),
        Err(e) => panic!("names are case-insensitive: {e}"),
    }
    // `m_p` could be an added payload or a rigid link's mass: refused, naming both.
    match Parameter::parse("m_p=0:0.1") {
        Err(e @ StudyError::ParameterName(_)) => {
            let msg = e.to_string();
            assert!(msg.contains("`payload`") && msg.contains("`mass`"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
    // A parameter the symbolic equations keep but a study does not sweep.
    assert!(matches!(
        Parameter::parse("EI_z=1:2"),
        Err(StudyError::UnknownParameter { .. })
    ));
    match Parameter::parse("thicknes=0.001:0.002") {
        Err(StudyError::UnknownParameter { suggestion, .. }) => {
            assert_eq!(suggestion.0.as_deref(), Some("thickness"))
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Parameter::parse("width=0.04:0.02"),
        Err(StudyError::Range { .. })
    ));
    assert!(matches!(
        Parameter::parse("length=-1:2"),
        Err(StudyError::Range { .. })
    ));
    assert!(matches!(
        Parameter::parse("zeta_L=0:7"),
        Err(StudyError::Range { .. })
    ));
    assert!(matches!(
        Parameter::parse("zeta_L"),
        Err(StudyError::Syntax { .. })
    ));
}

/// Every parameter lands in the attribute it names, checked on the description the loader builds from
/// the edited file.
#[test]
fn values_are_written_into_the_file_and_validated_by_the_loader() {
    let src = robot("paper_rig_roll0.urdf");
    let params = [
        param("zeta_L=0:0.2"),
        param("zeta_A=0:0.1"),
        param("thickness=0.001:0.003"),
        param("width=0.03:0.05"),
        param("E=6e10:8e10"),
        param("density=2600:2800"),
        param("payload=0:0.5"),
    ];
    let d = Design::new(
        &src,
        "rig",
        &params,
        cycloidal(0.5),
        &[Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    )
    .unwrap();
    let values = [0.1, 0.05, 0.0025, 0.045, 7.1e10, 2650.0, 0.3];
    let r = chain::from_str(&d.source_with(&values).unwrap()).unwrap();
    assert_eq!(r.joint("clamp").unwrap().origin.rpy, [0.1, 0.0, 0.0]);
    assert_eq!(r.joint("motor").unwrap().origin.rpy, [0.0, 0.05, 0.0]);
    let beam = r.link("beam").unwrap().beam().unwrap();
    assert_eq!(
        beam.section,
        SectionSpec::Rectangle {
            along_y: 0.0025,
            along_z: 0.045
        }
    );
    assert_eq!(beam.youngs_modulus, 7.1e10);
    assert_eq!(beam.density, 2650.0);
    // The payload is a 0.3 kg body at the tip: the robot's mass grows by exactly that, beam mass updated.
    let nominal = chain::from_str(&src).unwrap();
    let beam_mass = |r: &chain::RobotDescription| {
        let b = r.link("beam").unwrap().beam().unwrap();
        b.density * b.section().area * b.length
    };
    let grown = r.mass() - nominal.mass() - (beam_mass(&r) - beam_mass(&nominal));
    assert!((grown - 0.3).abs() < 1e-12, "{grown}");
    let mount = r.joint("beam_study_payload_mount").unwrap();
    assert_eq!(mount.origin.xyz, [1.2, 0.0, 0.0]);
}

/// A length change moves the joints mounted at the old tip with it (the elbow rides on the upper arm's
/// tip), and leaves interior stations alone.
#[test]
fn length_moves_tip_mounted_children() {
    let src = robot("elbow_roll_arm.urdf");
    let mut m = Maneuver::new(
        0.2,
        vec![(
            "shoulder_pitch".into(),
            ManeuverDrive::Prescribed(Profile::cycloidal(0.1, 0.2).unwrap()),
        )],
    );
    m.samples = 10;
    let d = Design::new(
        &src,
        "elbow",
        &[param("length@upper_arm=0.4:0.6")],
        m,
        &[Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    )
    .unwrap();
    let r = chain::from_str(&d.source_with(&[0.55]).unwrap()).unwrap();
    assert_eq!(r.link("upper_arm").unwrap().beam().unwrap().length, 0.55);
    assert_eq!(r.joint("elbow_pitch").unwrap().origin.xyz[0], 0.55);
    assert_eq!(r.joint("upper_clamp").unwrap().origin.xyz[0], 0.04);
    // Ambiguous targets are named.
    match Design::new(
        &src,
        "elbow",
        &[param("thickness=0.001:0.002")],
        cycloidal(0.1),
        &[Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    ) {
        Err(StudyError::Target { reason, .. }) => {
            assert!(
                reason.contains("upper_arm") && reason.contains("forearm"),
                "{reason}"
            )
        }
        other => panic!("{other:?}"),
    }
}

/// docs/model.md §5.6: at ζ_L = 0 the out-of-plane deflection is identically zero; it is odd in ζ_L (the
/// roll mirrors p) so its peak is even; and the coupling is through sin ζ_L, so the peak at 2ζ over
/// the peak at ζ is sin 2ζ / sin ζ to the size of the neglected θ̇²-terms. The in-plane error is even
/// in ζ_L. The 15° value is close to the §5.6 illustration (max|p1| = 3.4e-5 m for this maneuver).
#[test]
fn roll_sweep_reproduces_the_out_of_plane_coupling() {
    let d = Design::new(
        &robot("paper_rig_roll0.urdf"),
        "rig",
        &[param("zeta_L=-0.26:0.26")],
        cycloidal(2.0),
        &[Metric::PeakTipV, Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    )
    .unwrap();
    let r = d
        .sweep(&Sampling::Grid { per_axis: 5 }, &|_, _| {})
        .unwrap();
    assert_eq!(r.failures(), 0);
    let v: Vec<[f64; 2]> = r
        .samples
        .iter()
        .map(|s| {
            let m = s.outcome.as_ref().unwrap();
            [m[0], m[1]]
        })
        .collect();
    assert!(v[2][0] <= 1e-12, "p at zeta_L = 0: {}", v[2][0]);
    for k in 0..2 {
        let (a, b) = (v[k], v[4 - k]);
        assert!((a[0] - b[0]).abs() <= 1e-9 * a[0], "{a:?} {b:?}");
        assert!((a[1] - b[1]).abs() <= 1e-9 * a[1], "{a:?} {b:?}");
    }
    let ratio = v[4][0] / v[3][0];
    let expected = 0.26f64.sin() / 0.13f64.sin();
    assert!(
        (ratio / expected - 1.0).abs() < 1e-2,
        "{ratio} vs {expected}"
    );
    assert!((v[4][0] - 3.4e-5).abs() < 0.1 * 3.4e-5, "{}", v[4][0]);
    // The worst out-of-plane case is at the largest |ζ_L|.
    let w = r.worst(0).unwrap();
    assert_eq!(w.values[0].abs(), 0.26);
}

/// The residual vibration after a cycloidal move of duration T vanishes where f1·T is an integer ≥ 2 and
/// peaks between (the spectrum of the one-cosine acceleration pulse; f1 ∝ thickness, 1.142 Hz at the
/// nominal 2 mm, so f1·T = 2 and 3 at t = 3.501 and 5.252 mm). Over 3.6–5.2 mm the worst residual is
/// therefore interior; a 7-point grid's worst case must be found again, within one coarse step, by a
/// 25-point search over the whole interval.
#[test]
fn worst_case_is_found_again_by_a_finer_search() {
    let mut m = cycloidal(2.0);
    m.residual_from = Some(1.0);
    let (lo, hi) = (0.0036, 0.0052);
    let d = Design::new(
        &robot("paper_rig_roll0.urdf"),
        "rig",
        &[param(&format!("thickness={lo}:{hi}"))],
        m,
        &[
            Metric::ResidualError(Component::Norm),
            Metric::NaturalFrequency(1),
        ],
        EndPoint::Last,
    )
    .unwrap();
    let coarse = d
        .sweep(&Sampling::Grid { per_axis: 7 }, &|_, _| {})
        .unwrap();
    let fine = d
        .sweep(&Sampling::Grid { per_axis: 25 }, &|_, _| {})
        .unwrap();
    let (wc, wf) = (coarse.worst(0).unwrap(), fine.worst(0).unwrap());
    let step = (hi - lo) / 6.0;
    assert!(
        (wc.values[0] - wf.values[0]).abs() <= step,
        "coarse worst at {} m, fine worst at {} m",
        wc.values[0],
        wf.values[0]
    );
    let vc = wc.outcome.as_ref().unwrap()[0];
    let vf = wf.outcome.as_ref().unwrap()[0];
    assert!(
        vf >= vc,
        "the finer grid contains the coarse points: {vf} < {vc}"
    );
    assert!(
        wf.values[0] > lo + step && wf.values[0] < hi - step,
        "{}",
        wf.values[0]
    );
    // f1 ∝ thickness (EI ∝ t³, ρA ∝ t), and the clamped-free 1.142 Hz at 2 mm (docs/model.md §5.2).
    for s in &fine.samples {
        let (t, f1) = (s.values[0], s.outcome.as_ref().unwrap()[1]);
        assert!((f1 * 0.002 / t - 1.142391).abs() < 1e-5, "{t} {f1}");
    }
    // Near the zeros f1·T = 2 and 3 the residual is a small fraction of the interior peak.
    for t in [0.002 * 2.0 / 1.142391, 0.002 * 3.0 / 1.142391] {
        let r = d.evaluate(&[t]).unwrap()[0];
        assert!(r < 0.2 * vf, "residual {r} at {t} m vs peak {vf}");
    }
}

/// Dimension selection returns a feasible section, and one 1 % thinner is not feasible.
#[test]
fn smallest_section_is_feasible_and_tight() {
    let src = robot("paper_rig_roll0.urdf");
    let required = 0.05;
    let r = smallest_section(
        &src,
        "rig",
        None,
        SectionScale::Thickness,
        (0.5, 4.0),
        required,
        Metric::PeakError(Component::Norm),
        cycloidal(1.5),
        EndPoint::Last,
        1e-3,
        chain::LoadOptions::default(),
    )
    .unwrap();
    assert!(r.monotone);
    assert!(r.value <= required, "{}", r.value);
    assert_eq!(r.section[1], 0.04);
    assert!((r.section[0] - 0.002 * r.scale).abs() < 1e-15);
    let d = Design::new(
        &src,
        "rig",
        &[param("thickness=0.001:0.01")],
        cycloidal(1.5),
        &[Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    )
    .unwrap();
    let thinner = d.evaluate(&[r.section[0] * 0.99]).unwrap()[0];
    assert!(thinner > required, "{thinner}");
    // A requirement no section in the bounds meets is an error, not a guess.
    let e = smallest_section(
        &src,
        "rig",
        None,
        SectionScale::Thickness,
        (0.5, 1.0),
        1e-6,
        Metric::PeakError(Component::Norm),
        cycloidal(1.5),
        EndPoint::Last,
        1e-3,
        chain::LoadOptions::default(),
    );
    assert!(matches!(e, Err(StudyError::Infeasible { .. })), "{e:?}");
}

/// A sample whose file does not load (a beam shorter than its strain-gauge stations) is reported with
/// the loader's error naming the sample; the other samples still run.
#[test]
fn failing_samples_are_kept_with_their_error() {
    let d = Design::new(
        &robot("paper_rig_roll0.urdf"),
        "rig",
        &[param("length=0.5:1.2")],
        cycloidal(0.3),
        &[Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    )
    .unwrap();
    let r = d
        .sweep(&Sampling::Grid { per_axis: 2 }, &|_, _| {})
        .unwrap();
    assert_eq!(r.failures(), 1);
    let e = r.samples[0].outcome.as_ref().unwrap_err();
    assert!(e.contains("length = 5e-1") && e.contains("station"), "{e}");
    assert!(r.samples[1].outcome.is_ok());
    let csv = r.to_csv();
    assert_eq!(csv.lines().count(), 3);
    let json = r.to_json();
    assert_eq!(json["samples"].as_array().unwrap().len(), 2);
    assert!(json["samples"][0]["error"].is_string());
}

#[test]
fn set_up_errors_name_the_place() {
    let src = robot("paper_rig_roll0.urdf");
    let mut m = cycloidal(1.0);
    m.drives[0].0 = "motr".into();
    match Design::new(
        &src,
        "rig",
        &[],
        m,
        &[Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    ) {
        Err(StudyError::Maneuver { source }) => {
            assert!(source.to_string().contains("motor"), "{source}")
        }
        other => panic!("{other:?}"),
    }
    match Design::new(
        &src,
        "rig",
        &[param("zeta_L@clmp=0:0.1")],
        cycloidal(1.0),
        &[Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    ) {
        Err(StudyError::Target { reason, .. }) => assert!(reason.contains("clamp"), "{reason}"),
        other => panic!("{other:?}"),
    }
    match Design::new(
        &src,
        "rig",
        &[param("zeta_L=0:0.1"), param("zeta_L@clamp=0:0.2")],
        cycloidal(1.0),
        &[Metric::PeakError(Component::Norm)],
        EndPoint::Last,
    ) {
        Ok(d) => assert!(matches!(
            d.source_with(&[0.0, 0.1]),
            Err(StudyError::Conflict { .. })
        )),
        Err(e) => panic!("{e}"),
    }
    assert!(matches!(
        Design::new(
            &src,
            "rig",
            &[],
            cycloidal(1.0),
            &[Metric::PeakError(Component::Norm)],
            EndPoint::Tip("hub".into())
        ),
        Err(StudyError::EndPoint(chain::EndPointError::RigidLink { .. }))
    ));
    assert!(matches!(
        Metric::parse("peak_eror"),
        Err(StudyError::UnknownMetric { .. })
    ));
    assert_eq!(Metric::parse("f2").unwrap(), Metric::NaturalFrequency(2));
    assert_eq!(
        Metric::parse("settling_time:0.002").unwrap(),
        Metric::SettlingTime { band: 0.002 }
    );
}

/// The world-axis metrics on a yaw move of the rolled rig (ζ_L = 15°, gravity off): the rigid end point
/// sweeps a horizontal arc, so the normal of the plane of the motion is ±e_z and the out-of-plane error
/// is |d_z|, the vertical one (the rolled beam's in-plane vibration w shows there as w sin ζ_L, which
/// `peak_tip_v`, in the link's own rolled frame, does not see). The components are bounded by the norm,
/// |d|² = |d_xy|² + d_z², and |d_xy| ≥ |d_x|, |d_y|.
#[test]
fn world_axis_metrics_on_a_yaw_move() {
    use Component::*;
    let metrics = [
        Metric::PeakError(OutOfPlane),
        Metric::PeakError(Vertical),
        Metric::PeakError(Z),
        Metric::PeakError(Horizontal),
        Metric::PeakError(X),
        Metric::PeakError(Y),
        Metric::PeakError(Norm),
        Metric::PeakTipV,
        Metric::ResidualError(OutOfPlane),
        Metric::ResidualError(Vertical),
    ];
    let mut m = cycloidal(1.5);
    m.residual_from = Some(1.0);
    let d = Design::new(
        &robot("paper_rig_roll15.urdf"),
        "rig",
        &[],
        m,
        &metrics,
        EndPoint::Last,
    )
    .unwrap();
    let v = d.evaluate(&[]).unwrap();
    // The plane's normal is e_z to round-off (an eigenvector of the path's scatter matrix).
    assert!((v[0] - v[1]).abs() <= 1e-12 * v[1], "{v:?}");
    assert!((v[8] - v[9]).abs() <= 1e-12 * v[9], "{v:?}");
    assert_eq!(v[1], v[2]);
    assert!(
        v[6] <= v[3].hypot(v[1]) * (1.0 + 1e-12) && v[6] >= v[3].max(v[1]),
        "{v:?}"
    );
    assert!(v[3] >= v[4].max(v[5]), "{v:?}");
    // w sin ζ_L dominates the vertical error: far above the link frame's own v(L).
    assert!(v[1] > 10.0 * v[7], "{v:?}");
}

/// The plane of the motion (`plane_normal`): a tilted circle's normal; a straight path's vertical plane
/// (normal horizontal, perpendicular to the path), a vertical line's e_x; a point's e_z.
#[test]
fn plane_normal_and_its_degenerate_cases() {
    use flexrobot::study::plane_normal;
    use nalgebra::Vector3;
    let tilt = 0.3f64;
    let circle: Vec<Vector3<f64>> = (0..50)
        .map(|k| {
            let a = 0.05 * k as f64;
            Vector3::new(a.cos(), a.sin() * tilt.cos(), a.sin() * tilt.sin())
        })
        .collect();
    let n = plane_normal(&circle);
    let expected = Vector3::new(0.0, -tilt.sin(), tilt.cos());
    assert!((n.dot(&expected).abs() - 1.0).abs() < 1e-12, "{n}");
    let line: Vec<Vector3<f64>> = (0..10)
        .map(|k| Vector3::new(1.0, 2.0, 0.5) * (0.1 * k as f64) + Vector3::new(0.3, 0.0, 1.0))
        .collect();
    let n = plane_normal(&line);
    let a = Vector3::new(1.0, 2.0, 0.5).normalize();
    assert!(
        n.dot(&a).abs() < 1e-12 && n[2].abs() < 1e-12 && (n.norm() - 1.0).abs() < 1e-12,
        "{n}"
    );
    let vertical: Vec<Vector3<f64>> = (0..10)
        .map(|k| Vector3::new(0.2, 0.1, 0.1 * k as f64))
        .collect();
    assert_eq!(plane_normal(&vertical), Vector3::x());
    let point = vec![Vector3::new(0.4, 0.5, 0.6); 7];
    assert_eq!(plane_normal(&point), Vector3::z());
    assert_eq!(plane_normal(&[]), Vector3::z());
}

#[test]
fn world_axis_metric_names_parse_and_print_back() {
    for name in [
        "peak_error",
        "peak_error_h",
        "peak_error_v",
        "peak_error_x",
        "peak_error_y",
        "peak_error_z",
        "peak_out_of_plane",
        "residual_error",
        "residual_error_h",
        "residual_error_v",
        "residual_out_of_plane",
        "peak_tip_v",
    ] {
        assert_eq!(Metric::parse(name).unwrap().to_string(), name);
    }
    for bad in ["peak_error_out_of_plane", "peak", "peak_error_w"] {
        assert!(Metric::parse(bad).is_err(), "{bad}");
    }
}

/// `payload@LINK` is the payload the chain beyond LINK carries. On the two-link arm it is the 0.2 kg
/// cube on link 2's tip: the swept value replaces its mass and scales its inertia with it (the cube's
/// radius of gyration kept), and no second mass is added. Link 1's chain reaches the flexible link 2,
/// whose payload that is: ambiguous, refused naming payload@link2.
#[test]
fn payload_scales_the_payload_the_chain_carries() {
    let src = robot("two_link_arm.urdf");
    let mut m = cycloidal(0.5);
    m.drives[0].0 = "shoulder".into();
    let d = Design::new(
        &src,
        "arm",
        &[param("payload@link2=0:0.5")],
        m,
        &[Metric::NaturalFrequency(1)],
        EndPoint::Last,
    )
    .unwrap();
    let nominal = chain::from_str(&src).unwrap();
    let r = chain::from_str(&d.source_with(&[0.4]).unwrap()).unwrap();
    assert_eq!(r.links().len(), nominal.links().len());
    assert!((r.mass() - nominal.mass() - 0.2).abs() < 1e-12);
    let payload = r.link("payload").unwrap().inertial.as_ref().unwrap();
    assert_eq!(payload.mass, 0.4);
    // 5.3333e-5 kg·m² at 0.2 kg in the file: twice that at 0.4 kg.
    assert!((payload.inertia[0] - 2.0 * 5.3333e-5).abs() < 1e-18);
    assert_eq!(payload.inertia[1], 0.0);
    // No payload: the cube is massless.
    let r = chain::from_str(&d.source_with(&[0.0]).unwrap()).unwrap();
    assert_eq!(
        r.link("payload").unwrap().inertial.as_ref().unwrap().mass,
        0.0
    );

    let mut m = cycloidal(0.5);
    m.drives[0].0 = "shoulder".into();
    let d = Design::new(
        &src,
        "arm",
        &[param("payload@link1=0:0.5")],
        m,
        &[Metric::NaturalFrequency(1)],
        EndPoint::Last,
    )
    .unwrap();
    match d.source_with(&[0.3]) {
        Err(StudyError::Target { reason, .. }) => {
            assert!(reason.contains("payload@link2"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

/// A settling time the run never reaches is "not settled" (+∞), not the run's end time: 0.3 s into
/// a 1 s move the end point is still far outside a 1 µm band. It is the worst case, an empty CSV cell,
/// null with a flag in JSON, and survives the journal.
#[test]
fn an_unsettled_run_is_reported_as_not_settled() {
    let metrics = [
        Metric::SettlingTime { band: 1e-6 },
        Metric::SettlingTime { band: 10.0 },
    ];
    let d = Design::new(
        &robot("paper_rig_roll0.urdf"),
        "rig",
        &[param("zeta_L=0:0.1")],
        cycloidal(0.3),
        &metrics,
        EndPoint::Last,
    )
    .unwrap();
    let v = d.evaluate(&[0.0]).unwrap();
    assert_eq!(v[0], f64::INFINITY);
    assert!(metrics[0].is_not_settled(v[0]));
    assert_eq!(metrics[0].format_value(v[0]), "not settled");
    // A band wider than any deflection is met from the first sample.
    assert_eq!(v[1], 0.0);
    assert!(!metrics[1].is_not_settled(v[1]));

    let sampling = Sampling::Grid { per_axis: 2 };
    let r = d.sweep(&sampling, &|_, _| {}).unwrap();
    let csv = r.to_csv();
    let row = csv.lines().nth(1).unwrap();
    assert_eq!(row, "0e0,,0e0,", "{csv}");
    let json = r.to_json();
    assert!(json["samples"][0]["metrics"][0].is_null());
    assert_eq!(
        json["samples"][0]["not_settled"][0],
        "settling_time:0.000001"
    );
    assert!(json["worst"][0]["value"].is_null());
    assert_eq!(json["worst"][0]["not_settled"], true);
    assert!(json["worst"][1].get("not_settled").is_none());
    // The journal round-trips it.
    let mut text = d.journal_header(&sampling).unwrap();
    text.push_str(&d.journal_line(0, &r.samples[0]));
    let back = d.read_journal(&sampling, &text).unwrap();
    assert_eq!(back[0].1, r.samples[0]);
}

/// `size` names the option that picks the link when the robot has several flexible links.
#[test]
fn size_asks_for_the_link_by_its_option() {
    let mut m = cycloidal(0.5);
    m.drives[0].0 = "shoulder".into();
    let e = smallest_section(
        &robot("two_link_arm.urdf"),
        "arm",
        None,
        SectionScale::Thickness,
        (0.5, 2.0),
        1e-3,
        Metric::PeakError(Component::Norm),
        m,
        EndPoint::Last,
        1e-3,
        chain::LoadOptions::default(),
    );
    match e {
        Err(StudyError::Target { reason, .. }) => {
            assert!(
                reason.contains("--link LINK") && reason.contains("link1, link2"),
                "{reason}"
            )
        }
        other => panic!("{other:?}"),
    }
}

/// A sweep plot with several parameters puts each on its interval, 0 = FROM and 1 = TO: a Latin
/// hypercube of 4 samples has one point in each quarter of every interval, so none lies on a bound
/// (normalising to the samples' own range would put one at 0 and one at 1 exactly).
#[test]
fn sweep_abscissae_are_fractions_of_the_parameter_interval() {
    let d = Design::new(
        &robot("paper_rig_roll0.urdf"),
        "rig",
        &[param("zeta_L=-0.2:0.2"), param("thickness=0.0015:0.0025")],
        cycloidal(0.5),
        &[Metric::NaturalFrequency(1)],
        EndPoint::Last,
    )
    .unwrap();
    let r = d
        .sweep(
            &Sampling::LatinHypercube {
                samples: 4,
                seed: 3,
            },
            &|_, _| {},
        )
        .unwrap();
    assert_eq!(r.parameter_ranges, [-0.2..0.2, 0.0015..0.0025]);
    assert_eq!(r.interval_fraction(0, 0.0), 0.5);
    assert_eq!(r.interval_fraction(1, 0.0025), 1.0);
    for i in 0..2 {
        let mut quarters: Vec<usize> = r
            .samples
            .iter()
            .map(|s| {
                let u = r.interval_fraction(i, s.values[i]);
                assert!(u > 0.0 && u < 1.0, "parameter {i}: {u}");
                (u * 4.0) as usize
            })
            .collect();
        quarters.sort_unstable();
        assert_eq!(quarters, [0, 1, 2, 3]);
    }
}
