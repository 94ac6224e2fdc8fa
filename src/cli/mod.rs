//! The commands of the `flexrobot` command line, one file each with its options (a `clap::Args` struct
//! whose doc comment is the command's help) and its `run`; `common` and `args` hold what they share.

pub mod args;
pub mod common;

pub mod check;
pub mod codegen;
pub mod columns;
pub mod compare;
pub mod dynamics;
pub mod equations;
pub mod info;
pub mod linearize;
pub mod maneuver;
pub mod modes;
pub mod paper;
pub mod partial;
pub mod pose;
pub mod simulate;
pub mod size;
pub mod sweep;
