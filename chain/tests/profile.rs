//! Motion profiles ([`chain::Profile`]): exact derivatives, boundary values, the spin-up's closed form, the
//! spline, and the CLI and CSV syntax with their errors.

use chain::{Profile, ProfileError, ProfileSample, Suggestion};
use std::f64::consts::TAU;

/// Central differences of θ and θ̇ against θ̇ and θ̈ (reference: the derivative's definition; the
/// central-difference error is O(h²)·θ''' ≈ 1e-10 relative for h = 1e-5).
fn check_derivatives(p: &Profile, times: &[f64], tol: f64) {
    let h = 1e-5;
    for &t in times {
        let s = p.sample(t);
        let (a, b) = (p.sample(t - h), p.sample(t + h));
        let dv = (b.position - a.position) / (2.0 * h);
        let da = (b.velocity - a.velocity) / (2.0 * h);
        let scale = 1.0 + s.velocity.abs() + s.acceleration.abs();
        assert!(
            (dv - s.velocity).abs() <= tol * scale,
            "{p}: θ̇({t}) = {} vs FD {dv}",
            s.velocity
        );
        assert!(
            (da - s.acceleration).abs() <= tol * scale,
            "{p}: θ̈({t}) = {} vs FD {da}",
            s.acceleration
        );
    }
}

fn times(t_end: f64) -> Vec<f64> {
    (0..=60)
        .map(|i| -0.3 + i as f64 * (t_end + 0.6) / 60.0)
        .collect()
}

#[test]
fn derivatives_match_finite_differences() {
    for p in [
        Profile::cycloidal(1.5, 2.0).unwrap(),
        Profile::quintic(-0.7, 1.3).unwrap(),
        Profile::spin_up(6.0, 15.0).unwrap(),
        Profile::constant(0.3).unwrap(),
        Profile::tabulated(&[0.0, 0.5, 1.2, 2.0, 2.5], &[0.0, 0.4, -0.2, 1.0, 1.1]).unwrap(),
    ] {
        // Avoid straddling the switch times (where θ̈ may have a kink) by the FD stencil.
        let ts: Vec<f64> = times(16.0)
            .into_iter()
            .filter(|t| {
                [0.0, 0.5, 1.2, 1.3, 2.0, 2.5, 15.0]
                    .iter()
                    .all(|s| (t - s).abs() > 1e-3)
            })
            .collect();
        check_derivatives(&p, &ts, 1e-7);
    }
}

#[test]
fn boundary_values_and_continuity_at_the_switch_times() {
    // Rest-to-rest (reference: the closed forms): θ(0) = 0, θ(T) = A, θ̇ = 0 at both ends; the quintic's
    // θ̈ vanishes at both ends too; the cycloid's θ̈ = (2πA/T²) sin(2πτ) vanishes there as well.
    let eps = 1e-12;
    for p in [
        Profile::cycloidal(1.5, 2.0).unwrap(),
        Profile::quintic(1.5, 2.0).unwrap(),
    ] {
        for (t, want) in [(0.0, 0.0), (2.0, 1.5)] {
            for side in [-eps, 0.0, eps] {
                let s = p.sample(t + side);
                assert!((s.position - want).abs() < 1e-11, "{p} θ({t}{side:+})");
                assert!(s.velocity.abs() < 1e-10, "{p} θ̇({t}{side:+})");
                assert!(s.acceleration.abs() < 1e-9, "{p} θ̈({t}{side:+})");
            }
        }
        // Midpoint: θ(T/2) = A/2 by symmetry.
        assert!((p.position(1.0) - 0.75).abs() < 1e-15, "{p}");
    }
    // Peak rates: cycloid 2A/T at T/2, quintic 15A/(8T).
    assert!((Profile::cycloidal(1.5, 2.0).unwrap().velocity(1.0) - 1.5).abs() < 1e-15);
    assert!((Profile::quintic(1.5, 2.0).unwrap().velocity(1.0) - 15.0 * 1.5 / 16.0).abs() < 1e-14);
    // Spin-up at the switch time T: θ = ω_sT/2, θ̇ = ω_s, θ̈ = 0 from both sides.
    let p = Profile::spin_up(6.0, 15.0).unwrap();
    for side in [-1e-9, 0.0, 1e-9] {
        let s = p.sample(15.0 + side);
        assert!((s.position - 45.0).abs() < 1e-7, "θ(T{side:+})");
        assert!((s.velocity - 6.0).abs() < 1e-8, "θ̇(T{side:+})");
        assert!(s.acceleration.abs() < 1e-8, "θ̈(T{side:+})");
    }
    assert_eq!(p.sample(0.0), ProfileSample::default());
    // Step: 0 before t = 0, the value from t = 0.
    let p = Profile::step(2.0).unwrap();
    assert_eq!(p.position(-1e-12), 0.0);
    assert_eq!(p.position(0.0), 2.0);
    assert_eq!(p.velocity(3.0), 0.0);
}

#[test]
fn spin_up_closed_form() {
    // Reference: Kane, Ryan & Banerjee (1987), eq. (57): θ̇(t) = (ω_s/T)[t − (T/2π) sin(2πt/T)], and its
    // integral. Checked at T/2 (θ̇ = ω_s/2, θ̈ = 2ω_s/T, the peak) and against the printed formula.
    let (w, d) = (6.0, 15.0);
    let p = Profile::spin_up(w, d).unwrap();
    let s = p.sample(d / 2.0);
    assert!((s.velocity - w / 2.0).abs() < 1e-14);
    assert!((s.acceleration - 2.0 * w / d).abs() < 1e-14);
    for t in [0.1, 1.0, 3.7, 7.5, 11.0, 14.9] {
        let k = d / TAU;
        let theta = w / d * (t * t / 2.0 + k * k * ((t / k).cos() - 1.0));
        assert!(
            (p.position(t) - theta).abs() < 1e-12 * (1.0 + theta),
            "θ({t})"
        );
        let rate = w / d * (t - k * (t / k).sin());
        assert!((p.velocity(t) - rate).abs() < 1e-13, "θ̇({t})");
    }
    assert!((p.position(20.0) - w * (20.0 - d / 2.0)).abs() < 1e-12);
    // Small t: θ ≈ (ω_s/T)·(2π/T)²t⁴/24 without cancellation.
    let t: f64 = 1e-4;
    let approx = w / d * (TAU / d).powi(2) * t.powi(4) / 24.0;
    assert!((p.position(t) - approx).abs() < 1e-6 * approx);
}

#[test]
fn spline_interpolates_and_is_c2() {
    let (t, y) = ([0.0, 0.5, 1.2, 2.0], [0.0, 0.4, -0.2, 1.0]);
    let p = Profile::tabulated(&t, &y).unwrap();
    for (ti, yi) in t.iter().zip(y) {
        assert!((p.position(*ti) - yi).abs() < 1e-15);
    }
    // Natural ends: θ̈ = 0 at the first and last knot; C² across every interior knot.
    assert!(p.acceleration(0.0).abs() < 1e-14 && p.acceleration(2.0).abs() < 1e-14);
    for ti in &t[1..t.len() - 1] {
        let ti = *ti;
        let (a, b) = (p.sample(ti - 1e-10), p.sample(ti + 1e-10));
        assert!((a.position - b.position).abs() < 1e-9);
        assert!((a.velocity - b.velocity).abs() < 1e-8);
        assert!((a.acceleration - b.acceleration).abs() < 1e-7);
    }
    // A cubic spline through samples of a straight line is that line.
    let line = Profile::tabulated(&[0.0, 1.0, 3.0, 4.0], &[1.0, 3.0, 7.0, 9.0]).unwrap();
    let s = line.sample(2.2);
    assert!((s.position - 5.4).abs() < 1e-14 && (s.velocity - 2.0).abs() < 1e-14);
}

/// A table holds its last row's value at rest beyond it (it does not extrapolate) and its first row's
/// before it; from the first row to the last, both included, the rate is the spline's. Reference: a
/// cubic spline through samples of a straight line is that line, so on θ = 1 + 2t the rate is exactly 2
/// at t = 0 (the first row) and at t = 4 (the last), and the held values are 1 and 9.
#[test]
fn a_table_holds_its_end_values_and_its_rate_at_t0_follows_it() {
    let line = Profile::tabulated(&[0.0, 1.0, 3.0, 4.0], &[1.0, 3.0, 7.0, 9.0]).unwrap();
    let at = |t: f64| line.sample(t);
    assert!((at(0.0).position - 1.0).abs() < 1e-15);
    assert!((at(0.0).velocity - 2.0).abs() < 1e-14, "{:?}", at(0.0));
    assert!((at(4.0).position - 9.0).abs() < 1e-14);
    assert!((at(4.0).velocity - 2.0).abs() < 1e-14, "{:?}", at(4.0));
    for t in [4.0 + 1e-12, 5.0, 1e6] {
        assert_eq!(
            at(t),
            ProfileSample {
                position: 9.0,
                velocity: 0.0,
                acceleration: 0.0
            },
            "t = {t}"
        );
    }
    for t in [-1e-12, -3.0] {
        assert_eq!(
            at(t),
            ProfileSample {
                position: 1.0,
                velocity: 0.0,
                acceleration: 0.0
            },
            "t = {t}"
        );
    }
    // A table that starts later holds its first value until then: at rest at t = 0.
    let late = Profile::tabulated(&[0.5, 1.0, 2.0], &[0.2, 0.7, 0.4]).unwrap();
    assert_eq!(
        late.sample(0.0),
        ProfileSample {
            position: 0.2,
            velocity: 0.0,
            acceleration: 0.0
        }
    );
    // Read from CSV text, the same.
    let csv = Profile::from_csv_str("t,theta\n0,1\n1,3\n3,7\n4,9\n", "line.csv").unwrap();
    assert_eq!(csv.sample(10.0).position, 9.0);
    assert!((csv.sample(0.0).velocity - 2.0).abs() < 1e-14);
}

/// `step:V,T0` is 0 before T0 and V from T0 on, at rest (the closed form); `step:V` steps at 0 and is
/// `const:V` from t = 0 on; a negative or non-finite T0 is refused naming the parameter; the CLI text
/// round-trips.
#[test]
fn a_step_at_a_given_time() {
    let p = Profile::parse("step:2.5,0.3").unwrap();
    assert_eq!(p, Profile::step_at(2.5, 0.3).unwrap());
    assert_eq!(p.to_string(), "step:2.5,0.3");
    assert_eq!(p.position(0.0), 0.0);
    assert_eq!(p.position(0.3 - 1e-12), 0.0);
    assert_eq!(p.position(0.3), 2.5);
    assert_eq!(
        p.sample(7.0),
        ProfileSample {
            position: 2.5,
            velocity: 0.0,
            acceleration: 0.0
        }
    );
    let at_zero = Profile::parse("step:2.5").unwrap();
    assert_eq!(at_zero, Profile::step(2.5).unwrap());
    assert_eq!(at_zero, Profile::step_at(2.5, 0.0).unwrap());
    assert_eq!(at_zero.to_string(), "step:2.5");
    let constant = Profile::constant(2.5).unwrap();
    for t in [0.0, 0.1, 10.0] {
        assert_eq!(at_zero.sample(t), constant.sample(t));
    }
    assert_eq!(at_zero.position(-1e-9), 0.0);
    for bad in ["step:1,-0.5", "step:1,inf"] {
        let e = Profile::parse(bad).unwrap_err();
        assert!(
            matches!(
                e,
                ProfileError::NonPhysical {
                    kind: "step",
                    parameter: "time",
                    ..
                }
            ),
            "{bad}: {e:?}"
        );
    }
    assert!(matches!(
        Profile::parse("step:1,2,3"),
        Err(ProfileError::ArgumentCount {
            kind: "step",
            expected: 2,
            given: 3,
            ..
        })
    ));
}

#[test]
fn parses_the_cli_syntax() {
    let ok = |s: &str| Profile::parse(s).unwrap();
    assert_eq!(ok("spinup:6,15"), Profile::spin_up(6.0, 15.0).unwrap());
    assert_eq!(
        ok("Cycloidal: 1.5 , 2"),
        Profile::cycloidal(1.5, 2.0).unwrap()
    );
    assert_eq!(ok("quintic:-1,0.5"), Profile::quintic(-1.0, 0.5).unwrap());
    assert_eq!(ok("step:2"), Profile::step(2.0).unwrap());
    assert_eq!(ok("const:0.1"), Profile::constant(0.1).unwrap());
    assert_eq!(ok("spin-up:4,15").to_string(), "spinup:4,15");
    assert_eq!(Profile::parse(""), Err(ProfileError::Empty));
    assert!(matches!(
        Profile::parse("cycloid:1,2"),
        Err(ProfileError::UnknownKind { suggestion: Suggestion(Some(s)), .. }) if s == "cycloidal"
    ));
    assert!(matches!(
        Profile::parse("cycloidal"),
        Err(ProfileError::MissingArguments { .. })
    ));
    assert_eq!(
        Profile::parse("cycloidal:1"),
        Err(ProfileError::ArgumentCount {
            kind: "cycloidal",
            expected: 2,
            given: 1,
            usage: "cycloidal:ANGLE,DURATION"
        })
    );
    assert!(matches!(
        Profile::parse("spinup:6,abc"),
        Err(ProfileError::NotANumber { parameter: "duration", ref text, .. }) if text == "abc"
    ));
    assert!(matches!(
        Profile::parse("quintic:1,0"),
        Err(ProfileError::NonPhysical {
            parameter: "duration",
            ..
        })
    ));
    assert!(matches!(
        Profile::parse("step:inf"),
        Err(ProfileError::NonPhysical {
            parameter: "value",
            ..
        })
    ));
    let e = Profile::parse("cycloidal:1").unwrap_err().to_string();
    assert!(e.contains("cycloidal:ANGLE,DURATION"), "{e}");
    assert!(matches!(
        Profile::parse("csv:/nonexistent/flexrobot-profile.csv"),
        Err(ProfileError::Io { .. })
    ));
}

#[test]
fn csv_errors_name_line_and_column() {
    let p = Profile::from_csv_str("# motion\nt,theta\n0,0\n1, 0.5\n\n2 ,1\n", "m.csv").unwrap();
    assert_eq!(p.spline().unwrap().times(), [0.0, 1.0, 2.0]);
    let p = Profile::from_csv_str("0 0\n1 2\n", "ws.csv").unwrap();
    assert_eq!(p.position(1.0), 2.0);
    let err = |text: &str| Profile::from_csv_str(text, "m.csv").unwrap_err();
    let csv = |line, column| {
        move |e: ProfileError| match e {
            ProfileError::Csv {
                line: l, column: c, ..
            } => l == line && c == column,
            _ => false,
        }
    };
    assert!(csv(3, 2)(err("t,theta\n0,0\n1,abc\n")));
    assert!(csv(2, 3)(err("0,0\n1,2,3\n")));
    assert!(csv(2, 2)(err("0,0\n1\n")));
    assert!(csv(3, 1)(err("0,0\n1,1\n1,2\n")));
    assert!(csv(2, 1)(err("0,0\n,1\n")));
    assert!(csv(1, 2)(err("0,NaN\n1,1\n")));
    // A header is only allowed on the first row.
    assert!(csv(2, 1)(err("0,0\nt,theta\n1,1\n")));
    assert_eq!(
        err("t,theta\n0,1\n"),
        ProfileError::CsvTooShort {
            source_name: "m.csv".into(),
            rows: 1
        }
    );
    assert_eq!(
        err("0,0\n1,x\n").to_string(),
        "m.csv: line 2, column 2: `x` is not a number"
    );
}

/// A shifted profile is the base moved by its offset: θ = c + θ_base(t) exactly, the rates untouched
/// (so the derivatives still match finite differences), shifts add up, a zero shift is the base itself,
/// and a non-finite offset is refused.
#[test]
fn shifted_profiles_move_the_position_only() {
    let base: Profile = "cycloidal:1.5,2".parse().unwrap();
    let p = base.shifted(0.3).unwrap();
    for &t in &times(3.0) {
        let (s, b) = (p.sample(t), base.sample(t));
        assert_eq!(s.position, 0.3 + b.position, "t = {t}");
        assert_eq!((s.velocity, s.acceleration), (b.velocity, b.acceleration));
    }
    // Away from the switch times 0 and 2 s, where θ̈ has a kink.
    let smooth: Vec<f64> = times(3.0)
        .into_iter()
        .filter(|t| t.abs() > 1e-3 && (t - 2.0).abs() > 1e-3)
        .collect();
    check_derivatives(&p, &smooth, 1e-7);
    assert_eq!(p.to_string(), "cycloidal:1.5,2 from 0.3");
    let twice = p.shifted(-0.1).unwrap();
    assert_eq!(twice, base.shifted(0.3 + -0.1).unwrap());
    assert_eq!(base.shifted(0.0).unwrap(), base);
    assert!(matches!(
        base.shifted(f64::NAN),
        Err(ProfileError::NonPhysical {
            parameter: "offset",
            ..
        })
    ));
}
