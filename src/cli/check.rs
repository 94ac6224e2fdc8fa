//! `flexrobot check`: load and validate a robot file.

use super::common::{Failure, emit, load};
use std::path::PathBuf;

/// Load and validate a robot file (URDF with the flexrobot extension).
///
/// Lists the load warnings (stderr: non-physical rigid inertias with their repair, elements outside URDF,
/// a <robot> without a name; errors under --strict). Warns (stderr) for each flexible link whose tip carries a joint and each plane whose shapes leave more
/// than 5 % of the beam's static tip compliance out (the tip's force and moment then converge slowly). Exits 0 when the file is valid, 2 with the error (naming the element, link or joint, attribute and
/// line) when it is not.
///
/// Example: flexrobot check robots/paper_rig_roll15.urdf
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
}

/// The fraction of a plane's static tip compliance the shapes may leave out before `check` warns.
const TRUNCATION_WARNING: f64 = 0.05;

/// Runs the command.
pub fn run(a: &CheckArgs) -> Result<(), Failure> {
    let path = &a.robot;
    let r = load(path, a.load)?;
    let info = flexrobot::info::RobotInfo::new(&r);
    for l in &info.links {
        let Some(b) = l.beam.as_ref().filter(|b| !b.tip_joints.is_empty()) else {
            continue;
        };
        for (tag, t) in [("w", &b.truncation_w), ("v", &b.truncation_v)] {
            if t.left_out() > TRUNCATION_WARNING {
                eprintln!(
                    "{}: warning: link `{}`, plane {tag}: the {} shapes capture {:.1} % of the static \
                     tip-force and {:.1} % of the tip-moment compliance (more than {:.0} % left out); \
                     add modes, basis=\"clamped-tip-mass\" or corrections=\"tip\" on its <flex:beam>",
                    path.display(),
                    l.name,
                    t.shapes,
                    100.0 * t.tip_force_captured,
                    100.0 * t.tip_moment_captured,
                    100.0 * TRUNCATION_WARNING
                );
            }
        }
    }
    let warned = match r.warnings().len() {
        0 => String::new(),
        1 => ", 1 load warning (above)".into(),
        n => format!(", {n} load warnings (above)"),
    };
    emit(&format!(
        "{}: ok: robot `{}`, {} links, {} joints, {} coordinates{warned}\n",
        path.display(),
        r.name(),
        r.links().len(),
        r.joints().len(),
        r.graph().coordinates().len()
    ));
    Ok(())
}
