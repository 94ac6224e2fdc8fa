//! [`RobotDescription`]: a loaded, validated robot file (its elements in [`super::description`], its tree
//! in [`super::graph`]).

use super::description::{JointDescription, LinkDescription, Sensor};
use super::graph::KinematicGraph;

/// A loaded, validated robot.
#[derive(Debug, Clone)]
pub struct RobotDescription {
    /// The robot's name.
    pub name: String,
    /// Links, in file order.
    pub links: Vec<LinkDescription>,
    /// Joints, in file order.
    pub joints: Vec<JointDescription>,
    /// Sensors, in file order.
    pub sensors: Vec<Sensor>,
    /// The kinematic graph (links as nodes, joints as edges).
    pub graph: KinematicGraph,
}

impl RobotDescription {
    /// The link called `name`.
    pub fn link(&self, name: &str) -> Option<&LinkDescription> {
        self.links.iter().find(|l| l.name == name)
    }
    /// The joint called `name`.
    pub fn joint(&self, name: &str) -> Option<&JointDescription> {
        self.joints.iter().find(|j| j.name == name)
    }
    /// Total mass (kg).
    pub fn mass(&self) -> f64 {
        self.links.iter().map(LinkDescription::mass).sum()
    }
}
