//! The commands that live in their own files (the older ones are still in `main.rs`).

pub mod codegen;
pub mod equations;
pub mod paper;
pub mod sweep;
