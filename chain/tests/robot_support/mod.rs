//! Helpers shared by the robot-file tests (`robot_files.rs`, `robot_values.rs`).
#![allow(dead_code)] // each test file uses a part of the helpers

use chain::RobotDescription;

/// A shipped robot file, loaded.
pub fn load(name: &str) -> RobotDescription {
    testkit::robots::load(name, chain::from_file)
}

/// The coordinate names in the graph's order.
pub fn coordinate_names(r: &RobotDescription) -> Vec<&str> {
    r.graph()
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect()
}
