//! The robot as data, built and validated once: the file's elements ([`description`]), the kinematic tree
//! with the coordinate order ([`graph`]), the loaded robot ([`robot`]), the dynamics model
//! ([`chain_model`]) and its drives ([`drives`]), and the errors of loading and building ([`error`]).

pub(crate) mod attachment;
pub(crate) mod chain_model;
pub(crate) mod description;
pub(crate) mod drives;
pub(crate) mod error;
pub(crate) mod graph;
pub(crate) mod lump;
pub(crate) mod robot;
pub(crate) mod tip_body;
pub(crate) mod warning;

pub(crate) use chain_model::station;
pub use chain_model::{
    Body, BodyFrame, ChainModel, CoordinateRole, Motion, Mount, Station, rpy_matrix,
};
pub use drives::{CoulombFriction, DcMotor, MovingJoint};
pub use lump::lump_fixed_bodies;
