//! The validated content of an extended-URDF file: links, joints, beams, actuators and sensors (f64, SI).
//!
//! A [`crate::RobotDescription`] holds them after every check of the loader ([`crate::from_str`],
//! [`crate::from_file`]) has passed; it is immutable. Positions in the file are kept (`line`) so that later stages can name
//! the place too.

use flexlink::{BasisKind, Corrections, FlexibleLink, Plane, TipBody};

/// A rigid transform from a parent frame to a child frame: translation `xyz` (m) and URDF roll-pitch-yaw
/// `rpy` (rad, R = R_z(yaw) R_y(pitch) R_x(roll)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Origin {
    /// Translation (m), in the parent frame.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw (rad).
    pub rpy: [f64; 3],
}

/// Mass properties of a rigid body: mass (kg), centre of mass in the link frame (m), and the inertia tensor
/// about the centre of mass in the `origin`-rotated frame (kg·m²), as URDF's `<inertial>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Pose of the inertial frame in the link frame.
    pub origin: Origin,
    /// Mass (kg).
    pub mass: f64,
    /// [ixx, ixy, ixz, iyy, iyz, izz] (kg·m²) about the centre of mass.
    pub inertia: [f64; 6],
}

/// The cross-section of a beam as written in the file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SectionSpec {
    /// `<flex:rectangle along_y along_z>` (m).
    Rectangle {
        /// Side along the link's y axis (m).
        along_y: f64,
        /// Side along the link's z axis (m).
        along_z: f64,
    },
    /// `<flex:section area i_y i_z torsion>` (m², m⁴).
    General {
        /// Area (m²).
        area: f64,
        /// I_y = ∫z² dA (m⁴).
        i_y: f64,
        /// I_z = ∫y² dA (m⁴).
        i_z: f64,
        /// Torsion constant (m⁴).
        torsion: Option<f64>,
    },
}

/// A `<flex:beam>`: the flexible part of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamDescription {
    /// Beam length L (m).
    pub length: f64,
    /// Modes for w (along y).
    pub modes_w: usize,
    /// Modes for v (along z).
    pub modes_v: usize,
    /// Mode basis (the normal modes' tip condition).
    pub basis: BasisKind,
    /// Which static correction shapes each plane adds to its normal modes.
    pub corrections: CorrectionSet,
    /// The interior stations (m, ascending) of the `joints` corrections: every station strictly inside
    /// the beam that carries a child joint (empty for the other sets). Resolved by the loader.
    pub correction_stations: Vec<f64>,
    /// The tip body of a [`BasisKind::ClampedTipMass`] eigenproblem: what the tip station carries at the
    /// reference pose (`docs/urdf-extension.md`); `None` for clamped-free. Resolved by the loader.
    pub tip_body: Option<TipBody>,
    /// Young's modulus (Pa).
    pub youngs_modulus: f64,
    /// Density (kg/m³).
    pub density: f64,
    /// Cross-section.
    pub section: SectionSpec,
    /// Modal damping ratios of w, one per mode.
    pub damping_w: Vec<f64>,
    /// Modal damping ratios of v, one per mode.
    pub damping_v: Vec<f64>,
    /// Normal modes of the twist about the beam axis (`modes_t`; 0, the default, is a link rigid in
    /// torsion, `docs/model.md` §9).
    pub modes_t: usize,
    /// Shear modulus G (Pa) as the file gives it (`shear_modulus`); see [`Self::shear_modulus_value`].
    pub shear_modulus: Option<f64>,
    /// Poisson's ratio ν as the file gives it (`poisson`), for G = E/(2(1 + ν)) of an isotropic material.
    pub poisson: Option<f64>,
    /// The section's polar second moment I_p (m⁴) when the file gives one; `None` takes I_y + I_z.
    pub polar_moment: Option<f64>,
    /// Modal damping ratios of the twist, one per twist mode.
    pub damping_t: Vec<f64>,
    /// The tip body's inertia about the beam axis through the tip point (kg·m²), for the twist's
    /// clamped-tip-mass shapes; `None` for clamped-free. Resolved by the loader with [`Self::tip_body`].
    pub tip_inertia_t: Option<f64>,
    /// Keep the axial foreshortening u = −½∫(w'² + v'²) (flexlink's `LinkParams::foreshortening`): `true`
    /// for every beam read from a file; [`crate::RobotDescription::without_foreshortening`] clears it.
    pub foreshortening: bool,
    /// Keep the curvature's fourth-order strain energy (`curvature="nonlinear"`; flexlink's
    /// `LinkParams::nonlinear_curvature`, docs/model.md §2.8).
    pub nonlinear_curvature: bool,
    /// Line of the `<flex:beam>` element.
    pub line: u32,
}

impl BeamDescription {
    /// The section as flexlink's [`flexlink::Section`].
    pub fn section(&self) -> flexlink::Section {
        match self.section {
            SectionSpec::Rectangle { along_y, along_z } => {
                flexlink::Section::rectangle(along_y, along_z)
            }
            SectionSpec::General {
                area,
                i_y,
                i_z,
                torsion,
            } => flexlink::Section {
                area,
                i_y,
                i_z,
                torsion,
            },
        }
    }

    /// Shapes (generalised coordinates) of one plane: its normal modes plus the correction shapes (none
    /// when the plane has no normal modes: it is rigid).
    pub fn shapes(&self, plane: Plane) -> usize {
        let modes = match plane {
            Plane::W => self.modes_w,
            Plane::V => self.modes_v,
        };
        if modes == 0 {
            0
        } else {
            modes + self.flexlink_corrections().count()
        }
    }

    /// Shapes (generalised coordinates) of the twist: its normal modes plus one torque correction shape per
    /// load point of the correction set (none without twist modes).
    pub fn twist_shapes(&self) -> usize {
        if self.modes_t == 0 {
            0
        } else {
            self.modes_t + self.flexlink_corrections().twist_count()
        }
    }

    /// The shear modulus G (Pa): the given one, or E/(2(1 + ν)) from Poisson's ratio (so that it follows
    /// an edited E); `None` when the file gives neither.
    pub fn shear_modulus_value(&self) -> Option<f64> {
        self.shear_modulus.or_else(|| {
            self.poisson
                .map(|nu| self.youngs_modulus / (2.0 * (1.0 + nu)))
        })
    }

    /// `true` if station `x` (m) is the beam's tip, to the loader's tolerance 1e-9·max(L, 1 m).
    pub fn is_tip_station(&self, x: f64) -> bool {
        (x - self.length).abs() <= 1e-9 * self.length.max(1.0)
    }

    /// The correction shapes as flexlink's [`Corrections`].
    pub fn flexlink_corrections(&self) -> Corrections {
        match self.corrections {
            CorrectionSet::None => Corrections::none(),
            CorrectionSet::Tip => Corrections::tip(),
            CorrectionSet::Joints => {
                Corrections::tip().with_stations(self.correction_stations.iter().copied())
            }
        }
    }

    /// flexlink parameters of the beam: clamp at the link frame origin, no payload (the bodies it carries
    /// are the chain's), its basis with the tip body and the correction shapes.
    pub fn link_params(&self) -> flexlink::LinkParams {
        let params = flexlink::LinkParams::new(
            self.length,
            self.youngs_modulus,
            self.density,
            self.section(),
        )
        .with_modes(self.modes_w, self.modes_v)
        .with_damping(
            flexlink::ModalDamping::PerMode(self.damping_w.clone()),
            flexlink::ModalDamping::PerMode(self.damping_v.clone()),
        )
        .with_basis(self.basis)
        .with_corrections(self.flexlink_corrections());
        let params = if self.foreshortening {
            params
        } else {
            params.without_foreshortening()
        };
        let params = if self.nonlinear_curvature {
            params.with_nonlinear_curvature()
        } else {
            params
        };
        let params = match self.tip_body {
            Some(tb) if self.basis == BasisKind::ClampedTipMass => params.with_tip_body(tb),
            _ => params,
        };
        if self.modes_t == 0 {
            return params;
        }
        // G may be absent here only for a description that bypassed the loader; flexlink then refuses
        // the link, naming the field.
        let mut params =
            params.with_torsion_damping(flexlink::ModalDamping::PerMode(self.damping_t.clone()));
        params.modes_t = self.modes_t;
        params.shear_modulus = self.shear_modulus_value();
        if let Some(ip) = self.polar_moment {
            params = params.with_polar_moment(ip);
        }
        match self.tip_inertia_t {
            Some(jt) if self.basis == BasisKind::ClampedTipMass => params.with_tip_inertia_t(jt),
            _ => params,
        }
    }
}

/// The static correction shapes of a beam (`corrections` attribute of `<flex:beam>`, see
/// `docs/urdf-extension.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum CorrectionSet {
    /// `none`: normal modes only (the default).
    #[default]
    None,
    /// `tip`: the static shapes of a unit tip force and a unit tip moment.
    Tip,
    /// `joints`: `tip`, plus a force and a moment shape at every interior station carrying a child joint.
    Joints,
}

impl CorrectionSet {
    /// The attribute values, in the order of the variants.
    pub const NAMES: [&'static str; 3] = ["none", "tip", "joints"];

    /// The set named `name` in the file, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "none" => Some(Self::None),
            "tip" => Some(Self::Tip),
            "joints" => Some(Self::Joints),
            _ => None,
        }
    }

    /// The attribute value.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Tip => "tip",
            Self::Joints => "joints",
        }
    }
}

/// The face a strain gauge is bonded to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// +y face (measures w).
    PlusY,
    /// −y face (measures w).
    MinusY,
    /// +z face (measures v).
    PlusZ,
    /// −z face (measures v).
    MinusZ,
}

/// A sensor declared in the file.
#[derive(Debug, Clone, PartialEq)]
pub enum Sensor {
    /// `<flex:strain_gauge>` on a flexible link.
    StrainGauge {
        /// Sensor name.
        name: String,
        /// Link it is bonded to.
        link: String,
        /// Station x along the beam (m).
        station: f64,
        /// Face.
        face: Face,
        /// Distance from the neutral axis (m).
        offset: f64,
        /// Gauge factor (ΔR/R per strain).
        gauge_factor: f64,
    },
    /// `<flex:angle_sensor>` on a joint.
    Angle {
        /// Sensor name.
        name: String,
        /// Joint.
        joint: String,
        /// Signal per rad.
        gain: f64,
    },
    /// `<flex:tachometer>` on a joint.
    Tachometer {
        /// Sensor name.
        name: String,
        /// Joint.
        joint: String,
        /// Signal per rad/s.
        gain: f64,
    },
}

impl Sensor {
    /// The sensor's name.
    pub fn name(&self) -> &str {
        match self {
            Sensor::StrainGauge { name, .. }
            | Sensor::Angle { name, .. }
            | Sensor::Tachometer { name, .. } => name,
        }
    }
}

/// A joint's drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuator {
    /// An ideal torque (or force) source.
    Torque,
    /// A DC motor with a backlash-free gear (see docs/urdf-extension.md).
    DcMotor {
        /// Torque constant k_t (N·m/A).
        torque_constant: f64,
        /// Armature resistance (Ω).
        resistance: f64,
        /// Armature inductance (H).
        inductance: f64,
        /// Rotor inertia at the motor shaft (kg·m²).
        rotor_inertia: f64,
        /// Gear ratio N (motor angle per joint angle).
        gear_ratio: f64,
    },
}

/// Joint kinds flexrobot supports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Revolute with limits.
    Revolute,
    /// Revolute without limits.
    Continuous,
    /// Prismatic.
    Prismatic,
    /// Rigid connection.
    Fixed,
}

impl JointKind {
    /// `true` for joints with a coordinate.
    pub fn is_actuated(self) -> bool {
        !matches!(self, JointKind::Fixed)
    }
    /// The URDF type name.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
        }
    }
}

/// A joint of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDescription {
    /// Joint name.
    pub name: String,
    /// Kind.
    pub kind: JointKind,
    /// Parent link name.
    pub parent: String,
    /// Child link name.
    pub child: String,
    /// Pose of the child frame in the parent frame at zero joint coordinate (on a flexible parent: `xyz[0]`
    /// is the station along the beam).
    pub origin: Origin,
    /// Unit joint axis in the child frame.
    pub axis: [f64; 3],
    /// Position limits (lower, upper), if given (rad or m).
    pub limits: Option<(f64, f64)>,
    /// The drive, if declared.
    pub actuator: Option<Actuator>,
    /// Viscous friction at the joint (N·m·s/rad or N·s/m).
    pub viscous_friction: f64,
    /// Coulomb friction at the joint (N·m or N).
    pub coulomb_friction: f64,
    /// Line of the `<joint>` element.
    pub line: u32,
}

/// A link of the file.
///
/// Its fields are read through a [`crate::RobotDescription`] (by shared reference only); the beam is held
/// once, as the file's numbers together with the flexlink model built from them ([`LinkDescription::beam`],
/// [`LinkDescription::flexible`]), so that the two cannot disagree.
#[derive(Debug, Clone)]
pub struct LinkDescription {
    /// Link name.
    pub name: String,
    /// The rigid body of the link frame, if any. For a flexible link it is the **attachment**, the body in
    /// addition to the beam: the file's `<inertial>` (the whole link's rigid limit) minus the beam's own
    /// part ([`crate::split_attachment`]); [`Self::rigid_limit`] gives the whole link's.
    pub inertial: Option<Inertial>,
    /// The beam, for a flexible link.
    pub(crate) beam: Option<Beam>,
    /// The link's named frames (`<flex:frame>`), in file order.
    pub(crate) frames: Vec<FrameDescription>,
    /// Line of the `<link>` element.
    pub line: u32,
}

/// A named frame on a link (`<flex:frame name xyz rpy station>`, docs/urdf-extension.md).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameDescription {
    /// The frame's name (unique among frames and links).
    pub name: String,
    /// Offset (m): in the link frame, or with a station in the deformed section frame at the station.
    pub xyz: [f64; 3],
    /// Roll-pitch-yaw of the frame relative to the same axes (rad).
    pub rpy: [f64; 3],
    /// Station x along the beam (m, 0 ≤ x ≤ L) for a frame riding on the deformed section there.
    pub station: Option<f64>,
    /// Line of the element.
    pub line: u32,
}

/// A flexible link's beam: the file's description and the flexlink model built from it (clamped at the link
/// origin, no payload). Built only by [`Beam::new`], so the model is always the description's.
#[derive(Debug, Clone)]
pub(crate) struct Beam {
    description: BeamDescription,
    model: FlexibleLink,
}

impl Beam {
    /// Builds the flexlink model of `description` ([`BeamDescription::link_params`]).
    pub(crate) fn new(description: BeamDescription) -> Result<Self, flexlink::ParamError> {
        let model = FlexibleLink::new(description.link_params())?;
        Ok(Self { description, model })
    }
    pub(crate) fn description(&self) -> &BeamDescription {
        &self.description
    }
    pub(crate) fn model(&self) -> &FlexibleLink {
        &self.model
    }
    /// The beam with its description changed by `edit` and its model rebuilt from it.
    pub(crate) fn edited(
        &self,
        edit: impl FnOnce(&mut BeamDescription),
    ) -> Result<Self, flexlink::ParamError> {
        let mut description = self.description.clone();
        edit(&mut description);
        Self::new(description)
    }
}

impl LinkDescription {
    /// The beam as the file describes it, for a flexible link.
    pub fn beam(&self) -> Option<&BeamDescription> {
        self.beam.as_ref().map(Beam::description)
    }

    /// The beam's flexlink model (clamped at the link origin, no payload), for a flexible link.
    pub fn flexible(&self) -> Option<&FlexibleLink> {
        self.beam.as_ref().map(Beam::model)
    }

    /// The link's named frames (`<flex:frame>`), in file order.
    pub fn frames(&self) -> &[FrameDescription] {
        &self.frames
    }

    /// The link's rigid-body inertia as a whole, its standard `<inertial>` as URDF tools read it: for a
    /// flexible link its beam's rigid limit plus the attachment ([`crate::link_rigid_limit`]), for a rigid
    /// link its `<inertial>`.
    pub fn rigid_limit(&self) -> Option<Inertial> {
        match self.beam() {
            Some(b) => Some(crate::model::attachment::link_rigid_limit(
                b,
                self.inertial.as_ref(),
            )),
            None => self.inertial,
        }
    }

    /// Total mass of the link: its rigid body plus the beam's ρAL (kg).
    pub fn mass(&self) -> f64 {
        self.inertial.map_or(0.0, |i| i.mass)
            + self
                .flexible()
                .map_or(0.0, |f| f.mass_per_length() * f.params().length)
    }
}
