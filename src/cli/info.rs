//! `flexrobot info`: the robot's tree, coordinates, masses and beam frequencies ([`flexrobot::info`]).

use super::common::{Failure, emit, emit_json, load};
use flexrobot::info::RobotInfo;
use std::path::PathBuf;

/// Show a robot's tree, coordinates, masses and each flexible link's natural frequencies.
///
/// Example: flexrobot info robots/elbow_roll_arm.urdf --json
#[derive(clap::Args, Debug)]
pub struct InfoArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(a: &InfoArgs) -> Result<(), Failure> {
    let r = load(&a.robot, a.load)?;
    let info = RobotInfo::new(&r);
    if a.json {
        emit_json(&info)?;
    } else {
        emit(&info.to_text());
    }
    Ok(())
}
