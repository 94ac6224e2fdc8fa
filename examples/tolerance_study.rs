//! A tolerance study as a user would write it: how much out-of-plane vibration and end-point error can a
//! mounting-roll misalignment ζ_L of up to ±15° cause on the paper's rig, for a 0.3 rad hub move in 1 s,
//! with a payload of up to 0.1 kg? Then the thinnest link meeting a 2 cm end-point accuracy.
//!
//! Run with `cargo run --release --example tolerance_study`.

use flexrobot::chain::Profile;
use flexrobot::study::{
    Component, Design, EndPoint, Maneuver, ManeuverDrive, Metric, Parameter, Sampling,
    SectionScale, smallest_section,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/paper_rig_roll0.urdf");
    let source = std::fs::read_to_string(path)?;
    let mut maneuver = Maneuver::new(
        2.0,
        vec![(
            "motor".into(),
            ManeuverDrive::Prescribed(Profile::cycloidal(0.3, 1.0)?),
        )],
    );
    maneuver.gravity = [0.0; 3];
    let metrics = [
        Metric::PeakTipV,
        Metric::PeakError(Component::Norm),
        Metric::NaturalFrequency(1),
    ];
    let design = Design::new(
        &source,
        path,
        &[
            Parameter::parse("zeta_L=-0.26:0.26")?,
            Parameter::parse("payload=0:0.1")?,
        ],
        maneuver.clone(),
        &metrics,
        EndPoint::Last,
    )?;
    let result = design.sweep(
        &Sampling::LatinHypercube {
            samples: 24,
            seed: 1,
        },
        &|_, _| {},
    )?;
    for (m, metric) in metrics.iter().enumerate() {
        if let Some(w) = result.worst(m) {
            let v = w.outcome.as_ref().map(|v| v[m]).unwrap_or(f64::NAN);
            println!(
                "worst {metric}: {v:.4e} {} at zeta_L = {:.4} rad, payload = {:.4} kg",
                metric.unit(),
                w.values[0],
                w.values[1]
            );
        }
    }
    let sized = smallest_section(
        &source,
        path,
        None,
        SectionScale::Thickness,
        (0.5, 4.0),
        0.02,
        Metric::PeakError(Component::Norm),
        maneuver,
        EndPoint::Last,
        1e-3,
        chain::LoadOptions::default(),
    )?;
    println!(
        "thinnest link for a 2 cm end-point accuracy: {:.3} mm x {:.1} mm ({:.3} kg of beam)",
        sized.section[0] * 1e3,
        sized.section[1] * 1e3,
        sized.beam_mass
    );
    Ok(())
}
