//! The values of the shipped robots: the paper rig (both experiments), whose beam has the frequencies of
//! docs/model.md §5 and of flexlink's own `LinkParams::paper_rig()`, the rotating beam, the elbow-roll arm
//! and the UR5.

mod robot_support;

use chain::flexlink::{FlexibleLink, LinkParams, Plane};
use chain::{Actuator, Face, JointKind, SectionSpec, Sensor};
use robot_support::{coordinate_names, load};
use std::f64::consts::{PI, TAU};
use testkit::assert_rel;

// ---------------------------------------------------------------------------------------------------------
// The paper rig (both experiments).
// ---------------------------------------------------------------------------------------------------------

fn check_rig(file: &str, roll: f64) {
    let r = load(file);
    assert_eq!(
        coordinate_names(&r),
        ["motor", "beam.w1", "beam.w2", "beam.v1", "beam.v2"],
        "{file}"
    );

    let beam = r.link("beam").expect("link `beam`");
    assert!(beam.inertial.is_none(), "{file}: a bare beam");
    let b = beam.beam().expect("`beam` is flexible");
    assert_eq!(b.length, 1.2);
    assert_eq!((b.modes_w, b.modes_v), (2, 2));
    assert_eq!(b.basis, chain::flexlink::BasisKind::ClampedFree);
    assert_eq!(b.youngs_modulus, 70e9);
    assert_eq!(b.density, 2700.0);
    assert_eq!(
        b.section,
        SectionSpec::Rectangle {
            along_y: 0.002,
            along_z: 0.040
        }
    );
    assert_eq!(b.damping_w, [0.01, 0.01]);
    assert_eq!(b.damping_v, [0.005, 0.005]);
    assert_rel(beam.mass(), 0.2592, 1e-12, "beam mass ρAL");

    // Gauges at the zeros of φ₃'' (0.159, 0.596 m), one pair per plane, offset = half the side.
    let gauges: Vec<(&str, f64, Face, f64, f64)> = r
        .sensors()
        .iter()
        .filter_map(|s| match s {
            Sensor::StrainGauge {
                name,
                link,
                station,
                face,
                offset,
                gauge_factor,
            } => {
                assert_eq!(link, "beam");
                Some((name.as_str(), *station, *face, *offset, *gauge_factor))
            }
            _ => None,
        })
        .collect();
    assert_eq!(
        gauges,
        [
            ("sg_w1", 0.159, Face::PlusY, 0.001, 2.1),
            ("sg_w2", 0.596, Face::PlusY, 0.001, 2.1),
            ("sg_v1", 0.159, Face::PlusZ, 0.020, 2.1),
            ("sg_v2", 0.596, Face::PlusZ, 0.020, 2.1),
        ],
        "{file}: gauges"
    );
    for (_, _, face, offset, _) in &gauges {
        let side = if matches!(face, Face::PlusY | Face::MinusY) {
            0.002
        } else {
            0.040
        };
        assert_eq!(*offset, side / 2.0);
    }

    // The motor joint: vertical axis, no tilt, a DC motor with a 50:1 gear, a pot and a tacho.
    let motor = r.joint("motor").expect("joint `motor`");
    assert_eq!(motor.kind, JointKind::Continuous);
    assert_eq!(
        (motor.parent.as_str(), motor.child.as_str()),
        ("base", "hub")
    );
    assert_eq!(motor.axis, [0.0, 0.0, 1.0]);
    assert_eq!(motor.origin.rpy, [0.0; 3], "ζ_A = 0");
    assert_eq!(
        motor.actuator,
        Some(Actuator::DcMotor {
            torque_constant: 0.0302,
            resistance: 0.299,
            inductance: 8.2e-5,
            rotor_inertia: 1.42e-5,
            gear_ratio: 50.0,
        })
    );
    assert_eq!(
        (motor.viscous_friction, motor.coulomb_friction),
        (0.01, 0.05)
    );
    assert!(r.sensors().contains(&Sensor::Angle {
        name: "pot".into(),
        joint: "motor".into(),
        gain: 1.0
    }));
    assert!(r.sensors().contains(&Sensor::Tachometer {
        name: "tacho".into(),
        joint: "motor".into(),
        gain: 1.5
    }));

    // The clamp: hub offset h = 0.05 m along the hub's x, roll ζ_L in radians.
    let clamp = r.joint("clamp").expect("joint `clamp`");
    assert_eq!(clamp.kind, JointKind::Fixed);
    assert_eq!(
        (clamp.parent.as_str(), clamp.child.as_str()),
        ("hub", "beam")
    );
    assert_eq!(clamp.origin.xyz, [0.05, 0.0, 0.0], "hub offset");
    assert_eq!(clamp.origin.rpy[1..], [0.0, 0.0]);
    assert!(
        (clamp.origin.rpy[0] - roll).abs() < 1e-15,
        "{file}: roll {} vs {roll}",
        clamp.origin.rpy[0]
    );

    // The hub: a rigid body, no beam.
    let hub = r.link("hub").unwrap();
    assert!(hub.beam().is_none());
    assert_eq!(hub.inertial.unwrap().mass, 0.8);
}

#[test]
fn paper_rig_roll0_values() {
    check_rig("paper_rig_roll0.urdf", 0.0);
}

#[test]
fn paper_rig_roll15_values() {
    check_rig("paper_rig_roll15.urdf", 15.0_f64.to_radians());
    assert!((15.0_f64.to_radians() - PI / 12.0).abs() < 1e-16);
}

#[test]
fn the_two_rig_files_differ_only_in_name_and_roll() {
    let a = load("paper_rig_roll0.urdf");
    let b = load("paper_rig_roll15.urdf");
    assert_eq!(
        (a.name(), b.name()),
        ("paper_rig_roll0", "paper_rig_roll15")
    );
    assert_eq!(a.sensors(), b.sensors());
    for (ja, jb) in a.joints().iter().zip(b.joints()) {
        if ja.name == "clamp" {
            assert_eq!(ja.origin.xyz, jb.origin.xyz);
        } else {
            assert_eq!(ja, jb);
        }
    }
    for (la, lb) in a.links().iter().zip(b.links()) {
        assert_eq!(
            (&la.name, &la.inertial, la.beam()),
            (&lb.name, &lb.inertial, lb.beam())
        );
    }
}

#[test]
fn rig_beam_frequencies_match_the_model_document_and_flexlink() {
    let reference = FlexibleLink::new(LinkParams::paper_rig()).unwrap();
    let hz = |f: &FlexibleLink, p: Plane| -> Vec<f64> {
        f.basis_frequencies(p)
            .into_iter()
            .map(|w| w / TAU)
            .collect()
    };
    for file in ["paper_rig_roll0.urdf", "paper_rig_roll15.urdf"] {
        let r = load(file);
        let flex = r.link("beam").unwrap().flexible().unwrap();
        let (fw, fv) = (hz(flex, Plane::W), hz(flex, Plane::V));
        // docs/model.md §5, to the digits printed there.
        for (f, want) in fw
            .iter()
            .zip([1.142, 7.159])
            .chain(fv.iter().zip([22.85, 143.2]))
        {
            assert_rel(*f, want, 5e-4, &format!("{file}: frequency (Hz)"));
        }
        // flexlink's own rig, to 1e-12.
        for (plane, got) in [(Plane::W, &fw), (Plane::V, &fv)] {
            let want = hz(&reference, plane);
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert_rel(
                    *g,
                    *w,
                    1e-12,
                    &format!("{file}: {plane:?} frequency vs LinkParams::paper_rig()"),
                );
            }
        }
        assert_rel(flex.bending_stiffness_w(), 1.8667, 1e-4, "EI_z");
        assert_rel(flex.bending_stiffness_v(), 746.67, 1e-4, "EI_y");
        assert_rel(flex.mass_per_length(), 0.216, 1e-12, "ρA");
        // The loader's link parameters are the rig's, apart from the (assumed) damping.
        let p = flex.params();
        let q = reference.params();
        assert_eq!(
            (p.length, p.youngs_modulus, p.density),
            (q.length, q.youngs_modulus, q.density)
        );
        assert_eq!(p.section, q.section);
        assert_eq!((p.modes_w, p.modes_v), (q.modes_w, q.modes_v));
    }
}

// ---------------------------------------------------------------------------------------------------------
// The other robots.
// ---------------------------------------------------------------------------------------------------------

#[test]
fn rotating_beam_values() {
    let r = load("rotating_beam.urdf");
    assert_eq!(
        coordinate_names(&r),
        [
            "hub_joint",
            "beam.w1",
            "beam.w2",
            "beam.w3",
            "beam.w4",
            "beam.v1",
            "beam.v2",
            "beam.v3",
            "beam.v4"
        ]
    );
    let link = r.link("beam").unwrap();
    let b = link.beam().unwrap();
    assert_eq!(b.length, 10.0);
    assert_eq!(
        b.section,
        SectionSpec::General {
            area: 4e-4,
            i_y: 2e-7,
            i_z: 2e-7,
            torsion: None
        }
    );
    assert_eq!((b.youngs_modulus, b.density), (7e10, 3000.0));
    assert_eq!(
        (b.damping_w.as_slice(), b.damping_v.as_slice()),
        (&[0.0; 4][..], &[0.0; 4][..])
    );
    let flex = link.flexible().unwrap();
    assert_rel(flex.mass_per_length(), 1.2, 1e-12, "ρA");
    assert_rel(link.mass(), 12.0, 1e-12, "beam mass");
    // Both planes alike: f₁ = 0.604 Hz, f₂ = 3.79 Hz (the file's header).
    for plane in [Plane::W, Plane::V] {
        let f: Vec<f64> = flex
            .basis_frequencies(plane)
            .iter()
            .map(|w| w / TAU)
            .collect();
        assert_rel(f[0], 0.604, 1e-3, "f1");
        assert_rel(f[1], 3.79, 1e-3, "f2");
    }
    assert_eq!(
        r.joint("hub_joint").unwrap().actuator,
        Some(Actuator::Torque)
    );
    assert_eq!(r.joint("clamp").unwrap().origin.xyz, [0.0; 3]);
}

#[test]
fn elbow_roll_arm_values() {
    let r = load("elbow_roll_arm.urdf");
    assert_eq!(
        coordinate_names(&r),
        [
            "base_yaw",
            "shoulder_pitch",
            "upper_arm.w1",
            "upper_arm.w2",
            "upper_arm.v1",
            "upper_arm.v2",
            "elbow_pitch",
            "elbow_roll",
            "forearm.w1",
            "forearm.w2",
            "forearm.v1",
            "forearm.v2",
            "wrist_pitch",
        ]
    );
    // Joints mounted on the flexible links sit at their tips.
    assert_eq!(
        r.joint("elbow_pitch").unwrap().origin.xyz[0],
        r.link("upper_arm").unwrap().beam().unwrap().length
    );
    assert_eq!(
        r.joint("wrist_pitch").unwrap().origin.xyz[0],
        r.link("forearm").unwrap().beam().unwrap().length
    );
    assert_eq!(r.joint("elbow_roll").unwrap().axis, [1.0, 0.0, 0.0]);
    // The default basis (clamped-tip-mass): the first frequency of each plane is the first root of the
    // frequency equation of a cantilever carrying the tip body the loader resolves (docs/model.md §3.8, both
    // tip terms and the first moment), to 1e-8; the file's header gives them rounded (8.2 Hz; 14.8 / 26.1 Hz).
    let loaded = |link: &str, p: Plane| {
        let l = r.link(link).unwrap();
        let b = l.beam().unwrap();
        let tb = b
            .tip_body
            .expect("each beam's tip carries the outboard arm");
        let (ll, rho_a) = (b.length, b.density * b.section().area);
        let ei = b.youngs_modulus
            * match p {
                Plane::W => b.section().i_z,
                Plane::V => b.section().i_y,
            };
        let jt = match p {
            Plane::W => tb.inertia_w,
            Plane::V => tb.inertia_v,
        };
        let (m, c, j) = (
            tb.mass / (rho_a * ll),
            tb.first_moment / (rho_a * ll * ll),
            jt / (rho_a * ll.powi(3)),
        );
        let f = |x: f64| {
            let (sn, cs, sh, ch) = (x.sin(), x.cos(), x.sinh(), x.cosh());
            1.0 + cs * ch + m * x * (cs * sh - sn * ch) - j * x.powi(3) * (sn * ch + cs * sh)
                + (m * j - c * c) * x.powi(4) * (1.0 - cs * ch)
                - 2.0 * c * x * x * sn * sh
        };
        let (mut lo, mut hi) = (1e-3, 1e-3);
        while f(hi).signum() == f(lo).signum() {
            lo = hi;
            hi += 1e-3;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid).signum() == f(lo).signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let want = lo * lo / (ll * ll) * (ei / rho_a).sqrt() / TAU;
        let got = l.flexible().unwrap().basis_frequencies(p)[0] / TAU;
        assert_rel(got, want, 1e-8, &format!("{link} loaded f1 {p:?}"));
        got
    };
    println!(
        "loaded first frequencies: upper arm {:.2} / {:.2} Hz, forearm {:.2} / {:.2} Hz",
        loaded("upper_arm", Plane::W),
        loaded("upper_arm", Plane::V),
        loaded("forearm", Plane::W),
        loaded("forearm", Plane::V)
    );
    // The bare clamped-free first modes of the header, 1.8751²/(2πL²)·√(EI/ρA): upper arm 115 Hz; forearm
    // 85 Hz (w), 149 Hz (v).
    let bare = |link: &str, i: f64| {
        let b = r.link(link).unwrap().beam().unwrap();
        let rho_a = b.density * b.section().area;
        1.875_104_068_711_961_f64.powi(2) / (TAU * b.length.powi(2))
            * (b.youngs_modulus * i / rho_a).sqrt()
    };
    let upper = r.link("upper_arm").unwrap().beam().unwrap().section();
    let fore = r.link("forearm").unwrap().beam().unwrap().section();
    assert_rel(bare("upper_arm", upper.i_z), 115.0, 0.01, "upper arm f1 w");
    assert_rel(bare("upper_arm", upper.i_y), 115.0, 0.01, "upper arm f1 v");
    assert_rel(bare("forearm", fore.i_z), 85.0, 0.01, "forearm f1 w");
    assert_rel(bare("forearm", fore.i_y), 149.0, 0.01, "forearm f1 v");
    // Total moving mass 3.13 kg (the base has none).
    assert_rel(r.mass(), 3.13, 0.005, "total mass");
}

#[test]
fn ur5_is_rigid_with_six_joint_coordinates() {
    let r = load("ur5.urdf");
    assert!(r.links().iter().all(|l| l.beam().is_none()));
    assert_eq!(
        coordinate_names(&r),
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    assert!(
        r.joints()
            .iter()
            .filter(|j| j.kind.is_actuated())
            .all(|j| j.actuator == Some(Actuator::Torque))
    );
}
