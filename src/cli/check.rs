//! `flexrobot check`: load and validate a robot file.

use super::common::{Failure, emit, load};
use std::path::PathBuf;

/// Load and validate a robot file (URDF with the flexrobot extension).
///
/// Exits 0 when the file is valid, 2 with the error (naming the element, link or joint, attribute and
/// line) when it is not.
///
/// Example: flexrobot check robots/paper_rig_roll15.urdf
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The robot file.
    robot: PathBuf,
}

/// Runs the command.
pub fn run(a: &CheckArgs) -> Result<(), Failure> {
    let path = &a.robot;
    let r = load(path)?;
    emit(&format!(
        "{}: ok: robot `{}`, {} links, {} joints, {} coordinates\n",
        path.display(),
        r.name,
        r.links.len(),
        r.joints.len(),
        r.graph.coordinates().len()
    ));
    Ok(())
}
