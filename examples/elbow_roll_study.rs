//! The elbow-roll wrist study (docs/elbow-roll-study.md): the same 1 rad base-yaw move in 1 s on the
//! conventional wrist and on the elbow-roll wrist, first at several roll angles, then with several
//! payloads. Each line is one `flexrobot compare` run.
//!
//! Run with `cargo run --release --example elbow_roll_study`.

use flexrobot::chain::Profile;
use flexrobot::study::{
    Candidate, CompareOptions, Comparison, Component, Design, EndPoint, Maneuver, ManeuverDrive,
    Metric, Parameter, compare,
};

const DESIGNS: [(&str, &str); 2] = [
    ("conventional", "conventional_wrist_arm.urdf"),
    ("elbow roll", "elbow_roll_arm.urdf"),
];

fn source(file: &str) -> std::io::Result<String> {
    std::fs::read_to_string(format!("{}/robots/{file}", env!("CARGO_MANIFEST_DIR")))
}

/// The yaw move alone; gravity off, so that the figures are the move's alone (`compare` holds the other
/// joints at zero).
fn yaw() -> Result<Maneuver, Box<dyn std::error::Error>> {
    let mut m = Maneuver::new(
        2.0,
        vec![(
            "base_yaw".into(),
            ManeuverDrive::Prescribed(Profile::cycloidal(1.0, 1.0)?),
        )],
    );
    m.gravity = [0.0; 3];
    Ok(m)
}

/// The yaw move with each design's roll joint held at `roll` (rad): `wrist_roll` on the conventional
/// arm, `elbow_roll` on the other (a drive applies to the designs that have its joint).
fn maneuver(roll: f64) -> Result<Maneuver, Box<dyn std::error::Error>> {
    let mut m = yaw()?;
    for joint in ["wrist_roll", "elbow_roll"] {
        m.drives.push((
            joint.into(),
            ManeuverDrive::Prescribed(Profile::constant(roll)?),
        ));
    }
    Ok(m)
}

fn row(label: &str, r: &Comparison) {
    let cells: Vec<String> = r
        .designs
        .iter()
        .map(|d| {
            format!(
                "{:>7.3} Hz {:>7.3} mm {:>7.3} mm {:>7.3} N m",
                d.frequencies_hz[0],
                d.peak_error.horizontal * 1e3,
                d.residual_error.horizontal * 1e3,
                d.peak_torques
                    .iter()
                    .find(|(j, _)| j == "base_yaw")
                    .map_or(f64::NAN, |(_, t)| *t),
            )
        })
        .collect();
    println!("{label:<16} {}", cells.join("   |"));
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let candidates = DESIGNS
        .iter()
        .map(|(name, file)| {
            Ok(Candidate {
                name: (*name).into(),
                source: source(file)?,
            })
        })
        .collect::<Result<Vec<_>, std::io::Error>>()?;
    let options = CompareOptions::default();
    println!(
        "{:<16} {:^46}   | {:^46}",
        "", "conventional wrist", "elbow-roll wrist"
    );
    println!(
        "{:<16} {}",
        "",
        ["      f1      peak h    resid. h    peak tau_yaw"; 2].join("   |")
    );
    for (label, roll) in [
        ("roll 0", 0.0),
        ("roll 45 deg", std::f64::consts::FRAC_PI_4),
        ("roll 90 deg", std::f64::consts::FRAC_PI_2),
    ] {
        row(label, &compare(&candidates, &maneuver(roll)?, &options)?);
    }
    // The payload: the mass of the payload the forearm carries, edited in each file as a study edits it.
    for mass in [0.25, 0.5, 1.0] {
        let edited = candidates
            .iter()
            .map(|c| {
                let design = Design::new(
                    &c.source,
                    &c.name,
                    &[Parameter::parse("payload@forearm=0:2")?],
                    yaw()?,
                    &[Metric::PeakError(Component::Norm)],
                    EndPoint::Last,
                )?;
                Ok(Candidate {
                    name: c.name.clone(),
                    source: design.source_with(&[mass])?,
                })
            })
            .collect::<Result<Vec<_>, Box<dyn std::error::Error>>>()?;
        row(
            &format!("payload {mass} kg"),
            &compare(&edited, &yaw()?, &options)?,
        );
    }
    Ok(())
}
