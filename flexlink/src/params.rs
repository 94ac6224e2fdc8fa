//! Link and hub parameters (SI units, angles in radians), validated once when the model is built.
//!
//! **Frame convention** (docs/model.md §1). The link frame (3) has x₃ along the undeformed neutral axis,
//! from the hub's rotation axis outwards, and y₃, z₃ along the principal axes of the cross-section. The
//! beam occupies h ≤ x₃ ≤ h + L (h = hub offset). Deflection w is along y₃ and bends with EI_z,
//! I_z = ∫y² dA; deflection v is along z₃ and bends with EI_y, I_y = ∫z² dA.

use crate::basis::{BasisKind, Corrections, MAX_MODES};
use crate::error::{BasisError, ParamError};

/// The cross-section of a homogeneous beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Area A (m²).
    pub area: f64,
    /// I_y = ∫z² dA (m⁴): bending in the x₃–z₃ plane (deflection v).
    pub i_y: f64,
    /// I_z = ∫y² dA (m⁴): bending in the x₃–y₃ plane (deflection w).
    pub i_z: f64,
    /// Saint-Venant torsion constant J (m⁴), if known: the twist's stiffness is GJ (`docs/model.md` §9).
    /// Needed when the link twists ([`LinkParams::modes_t`] > 0).
    pub torsion: Option<f64>,
}

impl Section {
    /// A solid rectangle with side `along_y` (m) along y₃ and `along_z` (m) along z₃.
    ///
    /// I_z = along_z·along_y³/12, I_y = along_y·along_z³/12, and J from Roark's series for a rectangle
    /// a ≥ b: J = ab³[1/3 − 0.21(b/a)(1 − b⁴/(12a⁴))]. The paper's rig (2 mm side in the plane of
    /// rotation) is `Section::rectangle(0.002, 0.040)`.
    pub fn rectangle(along_y: f64, along_z: f64) -> Self {
        let (a, b) = if along_y >= along_z {
            (along_y, along_z)
        } else {
            (along_z, along_y)
        };
        let torsion =
            a * b.powi(3) * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - b.powi(4) / (12.0 * a.powi(4))));
        Self {
            area: along_y * along_z,
            i_y: along_y * along_z.powi(3) / 12.0,
            i_z: along_z * along_y.powi(3) / 12.0,
            torsion: Some(torsion),
        }
    }

    /// A general section from its area and principal second moments (m², m⁴).
    pub fn general(area: f64, i_y: f64, i_z: f64) -> Self {
        Self {
            area,
            i_y,
            i_z,
            torsion: None,
        }
    }
}

/// A rigid payload clamped to the tip section, axisymmetric about an axis parallel to the link axis through
/// its centre of mass: inertia diag(J_x, J_p, J_p) about its centre of mass in the tip section's frame. Its
/// centre of mass sits at `offset` from the tip point (the paper's payload has none); an offset couples the
/// bending planes with each other and with the twist (`docs/model.md` §9).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Payload {
    /// Mass m_p (kg).
    pub mass: f64,
    /// Rotary inertia J_p (kg·m²) about the transverse axes y₃ and z₃ through its centre of mass.
    pub inertia: f64,
    /// Rotary inertia J_x (kg·m²) about the link axis x₃ through its centre of mass.
    pub axial_inertia: f64,
    /// Position c = [c_x, c_y, c_z] (m) of its centre of mass from the tip point, in the tip section's
    /// frame (x along the beam axis).
    pub offset: [f64; 3],
}

impl Payload {
    /// `true` when the centre of mass is off the tip point.
    pub fn has_offset(&self) -> bool {
        self.offset.iter().any(|&c| c != 0.0)
    }

    /// Its inertia about the link axis through the tip point, J_x + m(c_y² + c_z²) (kg·m²).
    pub fn axial_inertia_about_tip(&self) -> f64 {
        let [_, cy, cz] = self.offset;
        self.axial_inertia + self.mass * (cy * cy + cz * cz)
    }
}

/// The rigid body at the tip that a [`BasisKind::ClampedTipMass`] eigenproblem includes
/// (`docs/model.md` §3.8): its mass, its first moment s = m·c_x (centre of mass at c_x beyond the tip along
/// the beam axis x₃) and its rotary inertias about the **tip point**, J_zz for the w plane (the
/// tip section turns by w'(L) about z₃) and J_yy for the v plane.
///
/// It shapes the basis only. The dynamics take the link's mass distribution from the beam and its
/// [`Payload`]; in a chain the tip's bodies are the child links, and the beam's tip body describes them for
/// the shapes alone. Physical when m ≥ 0, J ≥ 0 and J ≥ s²/m (J − s²/m is the inertia about its own
/// centre of mass; s = 0 when m = 0). The twist's loaded basis takes its tip inertia from
/// [`LinkParams::tip_inertia_t`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TipBody {
    /// Mass m (kg).
    pub mass: f64,
    /// First moment s = m·c_x (kg·m) about the tip point, along x₃.
    pub first_moment: f64,
    /// J_zz (kg·m²) about the tip point: the w plane's rotary inertia.
    pub inertia_w: f64,
    /// J_yy (kg·m²) about the tip point: the v plane's rotary inertia.
    pub inertia_v: f64,
}

impl TipBody {
    /// A body of mass `mass` (kg) with its centre of mass `offset` (m) beyond the tip on the axis and
    /// inertias `inertia_w` = J_zz, `inertia_v` = J_yy (kg·m²) about its own centre of mass (parallel axes
    /// give those about the tip point).
    pub fn from_centre_of_mass(mass: f64, offset: f64, inertia_w: f64, inertia_v: f64) -> Self {
        let shift = mass * offset * offset;
        Self {
            mass,
            first_moment: mass * offset,
            inertia_w: inertia_w + shift,
            inertia_v: inertia_v + shift,
        }
    }

    /// The payload as a tip body: its first moment along the axis m·c_x and its inertias about the tip
    /// point by parallel axes, J_zz = J_p + m(c_x² + c_y²), J_yy = J_p + m(c_x² + c_z²). (The eigenproblem
    /// keeps each plane separate; the products of inertia an offset creates stay in the dynamics.)
    pub fn from_payload(payload: &Payload) -> Self {
        let m = payload.mass;
        let [cx, cy, cz] = payload.offset;
        Self {
            mass: m,
            first_moment: m * cx,
            inertia_w: payload.inertia + m * (cx * cx + cy * cy),
            inertia_v: payload.inertia + m * (cx * cx + cz * cz),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        non_negative("tip_body.mass", self.mass)?;
        finite("tip_body.first_moment", self.first_moment)?;
        non_negative("tip_body.inertia_w", self.inertia_w)?;
        non_negative("tip_body.inertia_v", self.inertia_v)?;
        for (field, j) in [
            ("tip_body.inertia_w", self.inertia_w),
            ("tip_body.inertia_v", self.inertia_v),
        ] {
            if j * self.mass < self.first_moment * self.first_moment * (1.0 - 1e-12) {
                return Err(ParamError::Unphysical {
                    field,
                    value: j,
                    reason: "below s²/m: negative inertia about the tip body's centre of mass",
                });
            }
        }
        Ok(())
    }
}

/// Modal damping ratios of one bending plane.
///
/// With correction shapes, `PerMode` lists either one ratio per shape (normal modes first, then the
/// correction shapes in Ritz order) or one per normal mode, and then every correction shape takes the
/// ratio of the highest normal mode (the correction shapes lie above the retained modes in frequency).
#[derive(Debug, Clone, PartialEq)]
pub enum ModalDamping {
    /// The same ratio ζ for every mode.
    Uniform(f64),
    /// One ratio per mode, first mode first.
    PerMode(Vec<f64>),
}

impl Default for ModalDamping {
    fn default() -> Self {
        ModalDamping::Uniform(0.0)
    }
}

impl ModalDamping {
    /// The ratios of a plane with `modes` normal modes and `shapes` ≥ `modes` shapes (type docs).
    pub(crate) fn ratios(
        &self,
        field: &'static str,
        modes: usize,
        shapes: usize,
    ) -> Result<Vec<f64>, ParamError> {
        let v = match self {
            ModalDamping::Uniform(z) => vec![*z; shapes],
            ModalDamping::PerMode(v) if v.len() == shapes => v.clone(),
            ModalDamping::PerMode(v) if v.len() == modes && modes > 0 => {
                let mut all = v.clone();
                all.resize(shapes, v[modes - 1]);
                all
            }
            ModalDamping::PerMode(v) if modes == shapes => {
                return Err(ParamError::WrongLength {
                    field,
                    given: v.len(),
                    modes,
                });
            }
            ModalDamping::PerMode(v) => {
                return Err(ParamError::WrongShapeLength {
                    field,
                    given: v.len(),
                    modes,
                    shapes,
                });
            }
        };
        for z in &v {
            non_negative(field, *z)?;
        }
        Ok(v)
    }
}

/// Parameters of one homogeneous flexible link (Euler-Bernoulli, inextensible; St-Venant torsion when
/// [`Self::modes_t`] > 0, torsion-free otherwise).
///
/// Build a [`crate::FlexibleLink`] from it with [`crate::FlexibleLink::new`], which validates it.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkParams {
    /// Beam length L (m).
    pub length: f64,
    /// Hub offset h (m): distance from the rotation axis to the clamp, along x₃.
    pub hub_offset: f64,
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
    /// Cross-section.
    pub section: Section,
    /// Tip payload.
    pub payload: Payload,
    /// Number of normal modes for w (along y₃); 0 makes the link rigid in that plane (no correction shapes
    /// are added to it either).
    pub modes_w: usize,
    /// Number of normal modes for v (along z₃); 0 makes the link rigid in that plane.
    pub modes_v: usize,
    /// Modal damping ratios for w.
    pub damping_w: ModalDamping,
    /// Modal damping ratios for v.
    pub damping_v: ModalDamping,
    /// The normal modes' tip condition.
    pub basis: BasisKind,
    /// The tip body of a [`BasisKind::ClampedTipMass`] eigenproblem; `None` takes the [`Payload`]
    /// ([`TipBody::from_payload`]). Must be `None` for [`BasisKind::ClampedFree`].
    pub tip_body: Option<TipBody>,
    /// Static correction shapes added to each plane that has normal modes ([`Corrections`]). The number of
    /// shapes of a plane, its coordinates, is its normal modes plus [`Corrections::count`].
    pub corrections: Corrections,
    /// Number of normal modes of the twist θ_t about the beam axis (`docs/model.md` §9); 0 (the default)
    /// makes the link torsion-free. With twist modes the link needs [`Self::shear_modulus`] and
    /// [`Section::torsion`].
    pub modes_t: usize,
    /// Shear modulus G (Pa): the twist's stiffness is GJ.
    pub shear_modulus: Option<f64>,
    /// Polar second moment I_p = ∫(y² + z²) dA (m⁴) of the section, for the sections' polar inertia
    /// ρI_p per length; `None` takes I_y + I_z (a solid section about its centroid).
    pub polar_moment: Option<f64>,
    /// Modal damping ratios of the twist.
    pub damping_t: ModalDamping,
    /// The tip inertia J_t (kg·m²) about the beam axis in the twist's [`BasisKind::ClampedTipMass`]
    /// eigenproblem; `None` takes the payload's, J_x + m(c_y² + c_z²). Must be `None` for
    /// [`BasisKind::ClampedFree`].
    pub tip_inertia_t: Option<f64>,
    /// Keep the foreshortening u = −½∫(w'² + v'²) (default `true`). Switching it off removes the
    /// centrifugal and axial geometric stiffening and the axial shortening of the tip together (the
    /// "conventional" linear-deformation model that Kane, Ryan & Banerjee (1987) showed to diverge in spin-up);
    /// for comparisons only.
    pub foreshortening: bool,
    /// Keep the curvature to third order in the slopes, so that the bending strain energy gains its
    /// fourth-order part V₄ (`docs/model.md` §2.8; default `false`, the second-order energy ½∫EI w''²).
    /// The geometric hardening of a beam whose tip slopes reach a tenth of a radian and more. The sections'
    /// angles are then taken to third order too (§2.8): a chain's mounts on such a beam turn with them, and
    /// so does the hub link's own payload ([`crate::HubLink`]) in its coupling with the hub, J_p θ̇ n·ψ̇; the
    /// terms of a payload's offset from the tip point (§9.4) keep the first-order angle.
    pub nonlinear_curvature: bool,
}

impl LinkParams {
    /// A link with the given length (m), modulus (Pa), density (kg/m³) and section; no hub offset, no
    /// payload, two modes per plane, no damping, clamped-free modes.
    pub fn new(length: f64, youngs_modulus: f64, density: f64, section: Section) -> Self {
        Self {
            length,
            hub_offset: 0.0,
            youngs_modulus,
            density,
            section,
            payload: Payload::default(),
            modes_w: 2,
            modes_v: 2,
            damping_w: ModalDamping::default(),
            damping_v: ModalDamping::default(),
            basis: BasisKind::ClampedFree,
            tip_body: None,
            corrections: Corrections::none(),
            modes_t: 0,
            shear_modulus: None,
            polar_moment: None,
            damping_t: ModalDamping::default(),
            tip_inertia_t: None,
            foreshortening: true,
            nonlinear_curvature: false,
        }
    }

    /// The paper's rig link: aluminium 1200 × 40 × 2 mm, E = 70 GPa, ρ = 2700 kg/m³, the 2 mm side along
    /// y₃ in the plane of rotation (docs/model.md §5), no hub offset, two modes per plane.
    pub fn paper_rig() -> Self {
        Self::new(1.2, 70e9, 2700.0, Section::rectangle(0.002, 0.040))
    }

    /// Sets the hub offset h (m).
    pub fn with_hub_offset(mut self, h: f64) -> Self {
        self.hub_offset = h;
        self
    }
    /// Sets the payload: mass (kg) and rotary inertia (kg·m²), the same about every axis (a sphere-like
    /// body, J_x = J_p).
    pub fn with_payload(mut self, mass: f64, inertia: f64) -> Self {
        self.payload = Payload {
            mass,
            inertia,
            axial_inertia: inertia,
            offset: self.payload.offset,
        };
        self
    }
    /// Sets an axisymmetric payload: mass (kg), transverse inertia J_p and axial inertia J_x (kg·m²).
    pub fn with_axisymmetric_payload(
        mut self,
        mass: f64,
        transverse_inertia: f64,
        axial_inertia: f64,
    ) -> Self {
        self.payload = Payload {
            mass,
            inertia: transverse_inertia,
            axial_inertia,
            offset: self.payload.offset,
        };
        self
    }
    /// Sets the number of modes per plane.
    pub fn with_modes(mut self, modes_w: usize, modes_v: usize) -> Self {
        self.modes_w = modes_w;
        self.modes_v = modes_v;
        self
    }
    /// Sets the modal damping of both planes.
    pub fn with_damping(mut self, damping_w: ModalDamping, damping_v: ModalDamping) -> Self {
        self.damping_w = damping_w;
        self.damping_v = damping_v;
        self
    }
    /// Keeps the curvature's fourth-order strain energy (see [`LinkParams::nonlinear_curvature`]).
    pub fn with_nonlinear_curvature(mut self) -> Self {
        self.nonlinear_curvature = true;
        self
    }

    /// Drops the foreshortening terms (see [`LinkParams::foreshortening`]).
    pub fn without_foreshortening(mut self) -> Self {
        self.foreshortening = false;
        self
    }
    /// Sets the mode basis.
    pub fn with_basis(mut self, basis: BasisKind) -> Self {
        self.basis = basis;
        self
    }
    /// Sets a clamped-tip-mass basis with this tip body in its eigenproblem.
    pub fn with_tip_body(mut self, tip_body: TipBody) -> Self {
        self.basis = BasisKind::ClampedTipMass;
        self.tip_body = Some(tip_body);
        self
    }
    /// Sets the static correction shapes.
    pub fn with_corrections(mut self, corrections: Corrections) -> Self {
        self.corrections = corrections;
        self
    }
    /// Lets the link twist: `modes_t` twist modes and the shear modulus G (Pa).
    pub fn with_torsion(mut self, modes_t: usize, shear_modulus: f64) -> Self {
        self.modes_t = modes_t;
        self.shear_modulus = Some(shear_modulus);
        self
    }
    /// Sets the section's polar second moment I_p (m⁴).
    pub fn with_polar_moment(mut self, polar_moment: f64) -> Self {
        self.polar_moment = Some(polar_moment);
        self
    }
    /// Sets the tip inertia about the beam axis (kg·m²) of the twist's loaded basis (and selects the
    /// clamped-tip-mass basis).
    pub fn with_tip_inertia_t(mut self, tip_inertia_t: f64) -> Self {
        self.basis = BasisKind::ClampedTipMass;
        self.tip_inertia_t = Some(tip_inertia_t);
        self
    }
    /// The twist eigenproblem's tip inertia about the axis: none for clamped-free, else `tip_inertia_t` or
    /// the payload's.
    pub fn eigen_tip_inertia_t(&self) -> Option<f64> {
        match self.basis {
            BasisKind::ClampedFree => None,
            _ => Some(
                self.tip_inertia_t
                    .unwrap_or_else(|| self.payload.axial_inertia_about_tip()),
            ),
        }
    }
    /// Sets the twist's modal damping.
    pub fn with_torsion_damping(mut self, damping_t: ModalDamping) -> Self {
        self.damping_t = damping_t;
        self
    }
    /// Sets the payload's centre of mass `offset` (m) from the tip point, in the tip section's frame.
    pub fn with_payload_offset(mut self, offset: [f64; 3]) -> Self {
        self.payload.offset = offset;
        self
    }

    /// The polar second moment of the section: the given one, or I_y + I_z (m⁴).
    pub fn polar_moment_of_area(&self) -> f64 {
        self.polar_moment
            .unwrap_or(self.section.i_y + self.section.i_z)
    }
    /// GJ (N·m²), if both G and J are given.
    pub fn torsional_stiffness(&self) -> Option<f64> {
        Some(self.shear_modulus? * self.section.torsion?)
    }

    /// The tip body of the eigenproblem: none for clamped-free, else `tip_body` or the payload.
    pub fn eigen_tip_body(&self) -> Option<TipBody> {
        match self.basis {
            BasisKind::ClampedFree => None,
            _ => Some(
                self.tip_body
                    .unwrap_or_else(|| TipBody::from_payload(&self.payload)),
            ),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        positive("length", self.length)?;
        non_negative("hub_offset", self.hub_offset)?;
        positive("youngs_modulus", self.youngs_modulus)?;
        positive("density", self.density)?;
        positive("section.area", self.section.area)?;
        positive("section.i_y", self.section.i_y)?;
        positive("section.i_z", self.section.i_z)?;
        if let Some(j) = self.section.torsion {
            positive("section.torsion", j)?;
        }
        non_negative("payload.mass", self.payload.mass)?;
        non_negative("payload.inertia", self.payload.inertia)?;
        non_negative("payload.axial_inertia", self.payload.axial_inertia)?;
        for (field, c) in [
            "payload.offset[0]",
            "payload.offset[1]",
            "payload.offset[2]",
        ]
        .iter()
        .zip(self.payload.offset)
        {
            finite(field, c)?;
        }
        // Triangle inequality of the principal moments diag(J_x, J_p, J_p): J_x ≤ 2 J_p.
        if self.payload.axial_inertia > 2.0 * self.payload.inertia * (1.0 + 1e-12) {
            return Err(ParamError::Unphysical {
                field: "payload.axial_inertia",
                value: self.payload.axial_inertia,
                reason: "exceeds twice the transverse inertia (triangle inequality of a rigid body)",
            });
        }
        self.validate_torsion()?;
        for (field, n) in [
            ("modes_w", self.modes_w),
            ("modes_v", self.modes_v),
            ("modes_t", self.modes_t),
        ] {
            if n > MAX_MODES {
                return Err(ParamError::Basis(BasisError::TooManyShapes {
                    field,
                    requested: n,
                    max: MAX_MODES,
                    reason: "beyond it the root scan and the shapes' accuracy are not verified",
                }));
            }
        }
        if let Some(tb) = &self.tip_body {
            if self.basis == BasisKind::ClampedFree {
                return Err(ParamError::Unphysical {
                    field: "tip_body",
                    value: tb.mass,
                    reason: "clamped-free shapes have no tip body; use the clamped-tip-mass basis",
                });
            }
            tb.validate()?;
        }
        Ok(())
    }

    /// G, J and I_p: positive where given, and G and J present when the link twists.
    fn validate_torsion(&self) -> Result<(), ParamError> {
        if let Some(g) = self.shear_modulus {
            positive("shear_modulus", g)?;
        }
        if let Some(ip) = self.polar_moment {
            positive("polar_moment", ip)?;
        }
        if let Some(jt) = self.tip_inertia_t {
            non_negative("tip_inertia_t", jt)?;
            if self.basis == BasisKind::ClampedFree {
                return Err(ParamError::Unphysical {
                    field: "tip_inertia_t",
                    value: jt,
                    reason: "clamped-free shapes have no tip body; use the clamped-tip-mass basis",
                });
            }
        }
        if self.modes_t == 0 {
            return Ok(());
        }
        if self.shear_modulus.is_none() {
            return Err(ParamError::Missing {
                field: "shear_modulus",
                reason: "a twisting link (modes_t > 0) needs the shear modulus G",
            });
        }
        if self.section.torsion.is_none() {
            return Err(ParamError::Missing {
                field: "section.torsion",
                reason: "a twisting link (modes_t > 0) needs the section's torsion constant J",
            });
        }
        Ok(())
    }
}

/// Parameters of the hub joint that drives a single link (docs/model.md §1 and §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HubParams {
    /// J_h (kg·m²): rigid hub plus gear-reflected rotor inertia about the actuator axis.
    pub inertia: f64,
    /// Viscous friction B_h (N·m·s/rad).
    pub viscous_friction: f64,
    /// Coulomb friction torque T_c (N·m), applied as T_c·tanh(θ̇/ω_c) (smooth, no branch on θ̇).
    pub coulomb_friction: f64,
    /// Velocity scale ω_c (rad/s) of the smooth Coulomb law.
    pub coulomb_velocity: f64,
    /// Roll misalignment ζ_L (rad) of the section axes about x₂ (frame 3 = frame 2 rotated by +ζ_L).
    pub roll: f64,
    /// Actuator tilt ζ_A (rad) about x₁: the actuator axis is n⁽¹⁾ = R_x(ζ_A) e_z.
    pub tilt: f64,
    /// Gravity vector in the inertial frame (0) (m/s²); z₀ points up, so the default is [0, 0, −9.81].
    pub gravity: [f64; 3],
}

impl Default for HubParams {
    fn default() -> Self {
        Self {
            inertia: 0.0,
            viscous_friction: 0.0,
            coulomb_friction: 0.0,
            coulomb_velocity: 1e-3,
            roll: 0.0,
            tilt: 0.0,
            gravity: [0.0, 0.0, -9.81],
        }
    }
}

impl HubParams {
    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        non_negative("hub.inertia", self.inertia)?;
        non_negative("hub.viscous_friction", self.viscous_friction)?;
        non_negative("hub.coulomb_friction", self.coulomb_friction)?;
        positive("hub.coulomb_velocity", self.coulomb_velocity)?;
        finite("hub.roll", self.roll)?;
        finite("hub.tilt", self.tilt)?;
        for (name, g) in ["hub.gravity[0]", "hub.gravity[1]", "hub.gravity[2]"]
            .iter()
            .zip(self.gravity)
        {
            finite(name, g)?;
        }
        Ok(())
    }
}

pub(crate) fn positive(field: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::NotPositive { field, value })
    }
}

pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::Negative { field, value })
    }
}

pub(crate) fn finite(field: &'static str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::NotFinite { field, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rig_section_properties() {
        // Reference: docs/model.md §5: ρA = 0.216 kg/m, EI_z = 1.867 N·m², EI_y = 746.7 N·m².
        let p = LinkParams::paper_rig();
        assert_relative_eq!(p.density * p.section.area, 0.216, max_relative = 1e-12);
        assert_relative_eq!(
            p.youngs_modulus * p.section.i_z,
            1.8667,
            max_relative = 1e-4
        );
        assert_relative_eq!(
            p.youngs_modulus * p.section.i_y,
            746.67,
            max_relative = 1e-4
        );
        // Roark: J ≈ ab³/3·(1 − 0.63 b/a) = 40·2³/3·(1 − 0.0315) mm⁴ → GJ ≈ 2.8 N·m² with G = 26.3 GPa.
        let gj = 26.3e9 * p.section.torsion.unwrap();
        assert_relative_eq!(gj, 2.72, max_relative = 0.02);
    }
}
