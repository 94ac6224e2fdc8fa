//! A prescribed joint starts where its profile does: an initial state that says otherwise would be
//! overridden, so it is refused rather than silently changed.

use chain::{ChainModel, Profile};

/// An initial position or rate of a prescribed joint that differs from its profile's value at t = 0.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "`{coordinate}` = {given} for the prescribed joint `{joint}`, whose profile starts at {start}; a \
     prescribed joint follows its profile"
)]
#[non_exhaustive]
pub struct PrescribedStart {
    /// `q0` or `qd0`.
    pub option: &'static str,
    /// The joint's coordinate.
    pub coordinate: String,
    /// The prescribed joint.
    pub joint: String,
    /// The value given.
    pub given: f64,
    /// The profile's position or rate at t = 0.
    pub start: f64,
}

/// Checks the entries of `q0` and `qd0` (full coordinate vectors, when given) for the joint `joint`
/// prescribed by `profile` against the profile at t = 0, to 1e-12 relative; a joint the model does not
/// move is left to the drive's own error.
///
/// # Errors
/// [`PrescribedStart`] for the first entry that differs.
pub fn check_prescribed_start(
    model: &ChainModel,
    joint: &str,
    profile: &Profile,
    q0: Option<&[f64]>,
    qd0: Option<&[f64]>,
) -> Result<(), PrescribedStart> {
    let Some(j) = model.moving_joints().iter().find(|j| j.name() == joint) else {
        return Ok(());
    };
    let start = profile.sample(0.0);
    let c = j.coordinate();
    for (option, given, value) in [("q0", q0, start.position), ("qd0", qd0, start.velocity)] {
        if let Some(v) = given.and_then(|v| v.get(c)).copied()
            && (v - value).abs() > 1e-12 * value.abs().max(1.0)
        {
            return Err(PrescribedStart {
                option,
                coordinate: model.coordinate_names()[c].clone(),
                joint: joint.to_string(),
                given: v,
                start: value,
            });
        }
    }
    Ok(())
}
