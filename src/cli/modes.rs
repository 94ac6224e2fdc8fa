//! `flexrobot modes`: natural frequencies (Hz), damping ratios and where each mode lives.

use super::modes_failure;
use crate::{Failure, OnOff, bad, emit, failed, load};
use chain::flexlink::Plane;
use chain::{ChainModel, ModeGroup, ModeMethod, ModeOptions, modal_analysis};
use std::path::PathBuf;

/// The `modes` command's arguments.
pub struct Args {
    /// The robot file.
    pub robot: PathBuf,
    /// JOINT=RAD_PER_S.
    pub spin: Vec<String>,
    /// Free joints.
    pub free: Vec<String>,
    /// `auto`, `symmetric` or `general`.
    pub method: String,
    /// Gravity.
    pub gravity: OnOff,
    /// JSON output.
    pub json: bool,
}

fn group_json(g: &ModeGroup, fraction: f64) -> serde_json::Value {
    match g {
        ModeGroup::Joint { joint } => {
            serde_json::json!({"group": g.to_string(), "joint": joint, "fraction": fraction})
        }
        ModeGroup::Link { link, plane } => serde_json::json!({
            "group": g.to_string(),
            "link": link,
            "plane": match plane { Plane::W => "w", Plane::V => "v" },
            "fraction": fraction,
        }),
        ModeGroup::Electrical => serde_json::json!({"group": g.to_string(), "fraction": fraction}),
    }
}

/// Runs the command.
pub fn run(a: &Args) -> Result<(), Failure> {
    let robot = load(&a.robot)?;
    let model = ChainModel::new(&robot, a.gravity.vector())
        .map_err(|e| bad(format!("{}: {e}", a.robot.display())))?;
    let mut spin = Vec::new();
    for s in &a.spin {
        let (j, w) = s
            .split_once('=')
            .ok_or_else(|| bad(format!("--spin `{s}`: expected JOINT=RAD_PER_S")))?;
        let w: f64 = w
            .trim()
            .parse()
            .ok()
            .filter(|w: &f64| w.is_finite())
            .ok_or_else(|| bad(format!("--spin `{s}`: `{w}` is not a finite number")))?;
        spin.push((j.trim().to_string(), w));
    }
    let method = match a.method.as_str() {
        "auto" => ModeMethod::Auto,
        "symmetric" => ModeMethod::Symmetric,
        "general" => ModeMethod::General,
        m => {
            return Err(bad(format!(
                "--method `{m}`: expected auto, symmetric or general"
            )));
        }
    };
    let options = ModeOptions {
        spin,
        free: a.free.clone(),
        method,
    };
    let modes = modal_analysis(&robot, &model, &options).map_err(modes_failure)?;
    if a.json {
        let list: Vec<serde_json::Value> = modes
            .modes
            .iter()
            .map(|m| {
                let (g, f) = m.dominant();
                serde_json::json!({
                    "frequency_hz": m.frequency_hz,
                    "damped_frequency_hz": m.damped_frequency_hz,
                    "damping_ratio": m.damping_ratio,
                    "rigid_body": m.rigid_body,
                    "eigenvalue": [m.eigenvalue.re, m.eigenvalue.im],
                    "dominant": group_json(g, f),
                    "energy": m.energy.iter().map(|(g, f)| group_json(g, *f)).collect::<Vec<_>>(),
                    "shape": {
                        "re": m.shape.iter().map(|z| z.re).collect::<Vec<_>>(),
                        "im": m.shape.iter().map(|z| z.im).collect::<Vec<_>>(),
                    },
                })
            })
            .collect();
        let v = serde_json::json!({
            "robot": modes.robot,
            "method": format!("{:?}", modes.method).to_lowercase(),
            "coordinates": modes.coordinates,
            "modes": list,
        });
        let s = serde_json::to_string_pretty(&v)
            .map_err(|e| failed(format!("cannot write JSON: {e}")))?;
        emit(&format!("{s}\n"));
    } else {
        let mut s = format!(
            "{}: {} modes ({:?} eigenproblem; coordinates {})\n",
            modes.robot,
            modes.modes.len(),
            modes.method,
            modes.coordinates.join(", ")
        );
        s.push_str("   #       f (Hz)        ζ  lives in\n");
        for (k, m) in modes.modes.iter().enumerate() {
            let (g, f) = m.dominant();
            let second = m
                .energy
                .get(1)
                .filter(|(_, f)| *f > 0.01)
                .map(|(g, f)| format!(", {g} {:.0} %", 100.0 * f))
                .unwrap_or_default();
            let tag = if m.rigid_body { " (rigid body)" } else { "" };
            s.push_str(&format!(
                "{:>4} {:>12.5} {:>8.4}  {g} {:.0} %{second}{tag}\n",
                k + 1,
                m.frequency_hz,
                m.damping_ratio,
                100.0 * f
            ));
        }
        emit(&s);
    }
    Ok(())
}

/// `flexrobot modes --help` examples.
pub const EXAMPLES: &str = "\
Examples:
  flexrobot modes robots/paper_rig_roll15.urdf                 # hub held: the beam's clamped modes
  flexrobot modes robots/paper_rig_roll15.urdf --free motor    # hub free (with its motor's inertia)
  flexrobot modes robots/rotating_beam.urdf --spin hub_joint=4 --gravity off --json";
