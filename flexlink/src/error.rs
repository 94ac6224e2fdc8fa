//! Typed errors of the link model. Each names the parameter (field) at fault.

use thiserror::Error;

/// A link or hub parameter that is not physical, or a model that cannot be built from it.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ParamError {
    /// A quantity that must be strictly positive and finite (a length, a modulus, a density, an area, a
    /// second moment of area) is zero, negative, NaN or infinite.
    #[error("`{field}` must be positive and finite, got {value}")]
    NotPositive {
        /// The parameter's name, as in [`crate::LinkParams`] or [`crate::HubParams`].
        field: &'static str,
        /// The offending value (SI units).
        value: f64,
    },
    /// A quantity that must be non-negative and finite (a payload mass, a damping ratio, a friction
    /// coefficient) is negative, NaN or infinite.
    #[error("`{field}` must be non-negative and finite, got {value}")]
    Negative {
        /// The parameter's name.
        field: &'static str,
        /// The offending value (SI units).
        value: f64,
    },
    /// A quantity that may take any sign (an angle, an offset) is NaN or infinite.
    #[error("`{field}` must be finite, got {value}")]
    NotFinite {
        /// The parameter's name.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A combination of values that no physical body has.
    #[error("`{field}` = {value}: {reason}")]
    Unphysical {
        /// The parameter's name.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A quantity the requested model needs was not given.
    #[error("`{field}` is missing: {reason}")]
    Missing {
        /// The parameter's name.
        field: &'static str,
        /// What needs it.
        reason: &'static str,
    },
    /// A per-mode list (damping ratios) has the wrong length.
    #[error("`{field}` lists {given} values for {modes} modes")]
    WrongLength {
        /// The parameter's name.
        field: &'static str,
        /// How many values were given.
        given: usize,
        /// How many modes the plane has.
        modes: usize,
    },
    /// A per-shape list (damping ratios) of a plane with correction shapes has neither one value per normal
    /// mode nor one per shape.
    #[error("`{field}` lists {given} values for {modes} normal modes and {shapes} shapes")]
    WrongShapeLength {
        /// The parameter's name.
        field: &'static str,
        /// How many values were given.
        given: usize,
        /// How many normal modes the plane has.
        modes: usize,
        /// How many shapes (normal modes plus corrections) the plane has.
        shapes: usize,
    },
    /// The mode basis could not be computed (no eigenvalue bracketed, too many modes).
    #[error("mode basis: {0}")]
    Basis(#[from] BasisError),
    /// The paper's published modal form has a singular mass matrix I − G for these parameters (the sign
    /// error of the paper's eqs. (21) and (23), see docs/model.md §3, §7).
    #[error(
        "the paper's published mass matrix (I − G) is singular for payload mass {payload_mass} kg"
    )]
    PaperFormSingular {
        /// Payload mass that makes (I − G) singular.
        payload_mass: f64,
    },
    /// The paper's published form needs the same number of modes in both planes.
    #[error("the paper's published form needs n_w = n_v, got n_w = {modes_w}, n_v = {modes_v}")]
    PaperFormModes {
        /// Modes in the w plane.
        modes_w: usize,
        /// Modes in the v plane.
        modes_v: usize,
    },
}

/// Failure to compute a mode basis.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum BasisError {
    /// The frequency equation's root number `mode` (1-based) was not bracketed.
    #[error("no root of the frequency equation found for mode {mode}")]
    RootNotFound {
        /// 1-based mode number.
        mode: usize,
    },
    /// More shapes were requested than the basis supports.
    #[error("`{field}`: {requested} requested, at most {max} supported ({reason})")]
    TooManyShapes {
        /// The count's name (`modes`, `corrections.stations`).
        field: &'static str,
        /// Requested number.
        requested: usize,
        /// Supported maximum.
        max: usize,
        /// Why the cap is there.
        reason: &'static str,
    },
    /// The tip body of the eigenproblem is not physical, or given where the basis has none.
    #[error("`{field}` = {value}: {reason}")]
    InvalidTipBody {
        /// The tip body's field (`tip_body.mass`, `tip_body.first_moment`, `tip_body.inertia`; ratios to
        /// the beam's ρAL, ρAL², ρAL³ when raised by [`crate::ModeBasis::new`]).
        field: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A correction station is outside the open interval (0, L), at the tip, or repeated.
    #[error("`corrections.stations[{index}]` = {value} m (L = {length} m): {reason}")]
    InvalidStation {
        /// 0-based position in the station list.
        index: usize,
        /// The station (m).
        value: f64,
        /// The beam length (m).
        length: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A correction shape lies almost in the span of the retained normal modes: it would be a small
    /// difference of large terms, its values accurate to worse than ~1e-6 (cancellation factor above 1e9,
    /// see [`crate::ModeBasis::cancellation`]). Drop the correction, or retain fewer modes.
    #[error(
        "correction shape {shape} is already represented by the normal modes (its terms cancel by {cancellation:.1e}); drop it or retain fewer modes"
    )]
    CorrectionCaptured {
        /// 0-based index: among the static shapes (tip force, tip moment, then force and moment per station)
        /// when its residual is rounding only, else among the Ritz shapes.
        shape: usize,
        /// The cancellation factor.
        cancellation: f64,
    },
    /// The correction shapes depend on each other once the normal modes are removed (stations too close).
    #[error("correction shapes: {reason}")]
    DependentCorrections {
        /// What was found.
        reason: &'static str,
    },
}
