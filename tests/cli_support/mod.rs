//! Helpers shared by the CLI tests (`cli_check.rs`, `cli_info.rs`, `cli_simulate.rs`): the binary, the rig,
//! temporary robots and directories, and the rig's reference frequencies.
#![allow(dead_code)] // each test file uses a part of the helpers

use assert_cmd::Command;
use flexrobot::flexlink::{FlexibleLink, LinkParams, Plane};
use std::f64::consts::TAU;
use std::path::PathBuf;
use std::process::Output;

pub const RIG_COORDINATES: [&str; 5] = ["motor", "beam.w1", "beam.w2", "beam.v1", "beam.v2"];

pub fn rig() -> PathBuf {
    testkit::robots::robot_path("paper_rig_roll15.urdf")
}

pub fn flexrobot() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
}

pub fn run(args: &[&std::ffi::OsStr]) -> Output {
    flexrobot().args(args).output().expect("the binary runs")
}

pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A robot file in the temp directory, removed on drop.
pub struct TempRobot(pub PathBuf);

impl TempRobot {
    pub fn new(tag: &str, contents: &str) -> Self {
        let path = std::env::temp_dir().join(format!(
            "flexrobot-cli-test-{}-{tag}.urdf",
            std::process::id()
        ));
        std::fs::write(&path, contents).unwrap();
        Self(path)
    }
}

impl Drop for TempRobot {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// The rig with `old` (which must occur exactly once) replaced by `new`.
pub fn broken_rig(old: &str, new: &str) -> String {
    let t = std::fs::read_to_string(rig()).unwrap();
    assert_eq!(
        t.matches(old).count(),
        1,
        "`{old}` must occur once in the rig"
    );
    t.replacen(old, new, 1)
}

/// The data rows of a CSV file written by the CLI (the header skipped), as numbers.
pub fn csv_rows(path: &std::path::Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse::<f64>().expect(f)).collect())
        .collect()
}

pub fn line_of(text: &str, needle: &str) -> usize {
    1 + text[..text.find(needle).unwrap()].matches('\n').count()
}

/// The rig's beam frequencies (Hz) from flexlink's own paper rig.
pub fn reference_hz(plane: Plane) -> Vec<f64> {
    FlexibleLink::new(LinkParams::paper_rig())
        .unwrap()
        .basis_frequencies(plane)
        .iter()
        .map(|w| w / TAU)
        .collect()
}

/// A temporary directory, removed on drop.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        let path = std::env::temp_dir().join(format!("flexrobot-cli-{}-{tag}", std::process::id()));
        std::fs::create_dir_all(&path).unwrap();
        Self(path)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

pub const RIG_CSV_HEADER: &str = "t,q:motor,qd:motor,tip_w:beam,tip_v:beam,beam.w1,beam.w2,beam.v1,beam.v2,ee_x,ee_y,ee_z,ee_dx,ee_dy,ee_dz,ee_rx,ee_ry,ee_rz,tau:motor";
