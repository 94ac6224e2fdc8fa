//! [`RobotDescription`]: a loaded, validated robot file (its elements in [`super::description`], its tree
//! in [`super::graph`]), read through accessors and changed only by the edits here, each of which keeps a
//! flexible link's model the one built from its beam's numbers.

use super::attachment::torsion_free_attachment;
use super::description::{
    Beam, BeamDescription, CorrectionSet, JointDescription, LinkDescription, Sensor,
};
use super::error::{EditError, LoadError};
use super::graph::KinematicGraph;
use crate::parameter::ParameterKind;

/// A loaded, validated robot.
#[derive(Debug, Clone)]
pub struct RobotDescription {
    pub(crate) name: String,
    pub(crate) links: Vec<LinkDescription>,
    pub(crate) joints: Vec<JointDescription>,
    pub(crate) sensors: Vec<Sensor>,
    pub(crate) graph: KinematicGraph,
    pub(crate) warnings: Vec<crate::LoadWarning>,
}

impl RobotDescription {
    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Links, in file order.
    pub fn links(&self) -> &[LinkDescription] {
        &self.links
    }
    /// Joints, in file order.
    pub fn joints(&self) -> &[JointDescription] {
        &self.joints
    }
    /// Sensors, in file order.
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }
    /// What the loader accepted from the file but a reader should know, in file order
    /// (`docs/urdf-extension.md`, "Loading existing URDF files"); empty for a standard, physical file.
    pub fn warnings(&self) -> &[crate::LoadWarning] {
        &self.warnings
    }
    /// The kinematic graph (links as nodes, joints as edges).
    pub fn graph(&self) -> &KinematicGraph {
        &self.graph
    }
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

    /// Sets parameter `kind` of link or joint `target` to `value`, in place: a beam's Young's modulus E or
    /// bending stiffness E·I_z (w plane) or E·I_y (v plane, each held by changing I at fixed E; the beam's
    /// model is rebuilt from the changed numbers), a twisting beam's torsional stiffness G·J (by changing
    /// G at fixed J; a G that came from Poisson's ratio follows E otherwise), a rigid link's `<inertial>` mass, a joint origin's x (the
    /// hub offset) or roll. The tree and the coordinates do not change. A clamped-tip-mass beam keeps the
    /// tip body resolved when the file was loaded.
    ///
    /// # Errors
    /// [`EditError`] naming the link or joint that is missing or lacks the part, a kind that changes the
    /// structure, or the beam that the value makes invalid.
    pub fn set_parameter(
        &mut self,
        kind: ParameterKind,
        target: &str,
        value: f64,
    ) -> Result<(), EditError> {
        match kind {
            ParameterKind::YoungsModulus
            | ParameterKind::BendingStiffnessW
            | ParameterKind::BendingStiffnessV => self.edit_beam(target, |b| {
                if kind == ParameterKind::YoungsModulus {
                    b.youngs_modulus = value;
                    return;
                }
                let mut s = b.section();
                if kind == ParameterKind::BendingStiffnessW {
                    s.i_z = value / b.youngs_modulus;
                } else {
                    s.i_y = value / b.youngs_modulus;
                }
                b.section = general(s);
            }),
            ParameterKind::TorsionalStiffness => {
                let beam = self
                    .link(target)
                    .ok_or_else(|| EditError::NoLink {
                        link: target.into(),
                    })?
                    .beam()
                    .ok_or_else(|| EditError::NotFlexible {
                        link: target.into(),
                    })?;
                let torsion = beam.section().torsion.filter(|_| beam.modes_t > 0);
                let Some(j) = torsion else {
                    return Err(EditError::NoTwist {
                        link: target.into(),
                    });
                };
                self.edit_beam(target, |b| {
                    b.shear_modulus = Some(value / j);
                    b.poisson = None;
                })
            }
            ParameterKind::BodyMass => {
                let inertial = self.link_mut(target)?.inertial.as_mut().ok_or_else(|| {
                    EditError::NoInertial {
                        link: target.into(),
                    }
                })?;
                inertial.mass = value;
                Ok(())
            }
            ParameterKind::HubOffset | ParameterKind::Roll => {
                let joint = self
                    .joints
                    .iter_mut()
                    .find(|j| j.name == target)
                    .ok_or_else(|| EditError::NoJoint {
                        joint: target.into(),
                    })?;
                if kind == ParameterKind::HubOffset {
                    joint.origin.xyz[0] = value;
                } else {
                    joint.origin.rpy[0] = value;
                }
                Ok(())
            }
            _ => Err(EditError::NotSettable {
                parameter: kind.name(),
            }),
        }
    }

    /// The robot without the beams' axial foreshortening (the linear "conventional" flexible model: no
    /// geometric stiffening), every beam's model and every beam mount rebuilt without it.
    ///
    /// # Errors
    /// [`LoadError::Model`] if a beam's model cannot be rebuilt.
    pub fn without_foreshortening(&self) -> Result<Self, LoadError> {
        self.with_every_beam(|b| b.foreshortening = false)
    }

    /// The robot without dissipation: zero modal damping on every beam and zero viscous friction at every
    /// joint (Coulomb friction, which the simulation alone applies, is kept).
    ///
    /// # Errors
    /// [`LoadError::Model`] if a beam's model cannot be rebuilt.
    pub fn without_damping(&self) -> Result<Self, LoadError> {
        let mut robot = self.with_every_beam(|b| {
            b.damping_w.iter_mut().for_each(|z| *z = 0.0);
            b.damping_v.iter_mut().for_each(|z| *z = 0.0);
            b.damping_t.iter_mut().for_each(|z| *z = 0.0);
        })?;
        for j in &mut robot.joints {
            j.viscous_friction = 0.0;
        }
        Ok(robot)
    }

    /// The robot's rigid limit: every beam rigid (no shapes in either plane, no twist), each flexible link
    /// keeping its rigid-body inertia, the standard `<inertial>` URDF tools read
    /// ([`LinkDescription::rigid_limit`]; a twisting beam's polar inertia ρI_pL joins its link's attachment).
    /// Joints, drives, friction and sensors are kept; the coordinates are the joints' alone.
    ///
    /// # Errors
    /// [`LoadError::Model`] if a beam's model cannot be rebuilt.
    pub fn rigid_limit(&self) -> Result<Self, LoadError> {
        let mut robot = self.clone();
        for l in &mut robot.links {
            let Some(beam) = &l.beam else {
                continue;
            };
            let line = beam.description().line;
            l.inertial = torsion_free_attachment(beam.description(), l.inertial.as_ref());
            l.beam = Some(
                beam.edited(|b| {
                    b.modes_w = 0;
                    b.modes_v = 0;
                    b.modes_t = 0;
                    b.corrections = CorrectionSet::None;
                    b.correction_stations.clear();
                    b.damping_w.clear();
                    b.damping_v.clear();
                    b.damping_t.clear();
                    b.basis = flexlink::BasisKind::ClampedFree;
                    b.tip_body = None;
                    b.tip_inertia_t = None;
                })
                .map_err(|source| LoadError::Model {
                    link: l.name.clone(),
                    source,
                    line,
                })?,
            );
        }
        let beams: Vec<Option<BeamDescription>> =
            robot.links.iter().map(|l| l.beam().cloned()).collect();
        robot.graph = KinematicGraph::build(&robot.links, &beams, &robot.joints)?;
        Ok(robot)
    }

    fn with_every_beam(&self, edit: impl Fn(&mut BeamDescription)) -> Result<Self, LoadError> {
        let mut robot = self.clone();
        for l in &mut robot.links {
            if let Some(beam) = &l.beam {
                let line = beam.description().line;
                l.beam = Some(beam.edited(&edit).map_err(|source| LoadError::Model {
                    link: l.name.clone(),
                    source,
                    line,
                })?);
            }
        }
        Ok(robot)
    }

    fn link_mut(&mut self, name: &str) -> Result<&mut LinkDescription, EditError> {
        self.links
            .iter_mut()
            .find(|l| l.name == name)
            .ok_or_else(|| EditError::NoLink { link: name.into() })
    }

    fn edit_beam(
        &mut self,
        link: &str,
        edit: impl FnOnce(&mut BeamDescription),
    ) -> Result<(), EditError> {
        let l = self.link_mut(link)?;
        let beam: &Beam = l
            .beam
            .as_ref()
            .ok_or_else(|| EditError::NotFlexible { link: link.into() })?;
        l.beam = Some(beam.edited(edit).map_err(|source| EditError::Beam {
            link: link.into(),
            source,
        })?);
        Ok(())
    }
}

/// The section written as its four numbers.
fn general(s: flexlink::Section) -> super::description::SectionSpec {
    super::description::SectionSpec::General {
        area: s.area,
        i_y: s.i_y,
        i_z: s.i_z,
        torsion: s.torsion,
    }
}
