//! Which joint or link a study parameter applies to, and the unit of its value.

use crate::study::error::StudyError;
use crate::study::parameter::{Parameter, Quantity};
use chain::{JointKind, ParameterKind, RobotDescription, Suggestion};

/// The names of the robot's flexible links, in file order.
pub(super) fn flexible_links(robot: &RobotDescription) -> Vec<&str> {
    robot
        .links()
        .iter()
        .filter(|l| l.beam().is_some())
        .map(|l| l.name.as_str())
        .collect()
}

/// The joint or link a parameter applies to (the one named, or the only candidate) and the unit of its
/// value.
pub(super) fn resolve_target(
    robot: &RobotDescription,
    p: &Parameter,
) -> Result<(String, &'static str), StudyError> {
    let target_error = |reason: String| StudyError::Target {
        parameter: p.to_string(),
        reason,
    };
    match p.kind {
        Quantity::JointPosition => {
            let moving = robot.joints().iter().filter(|j| j.kind.is_actuated());
            let joint = match &p.target {
                Some(t) => robot
                    .joint(t)
                    .filter(|j| j.kind.is_actuated())
                    .ok_or_else(|| {
                        target_error(format!(
                            "no moving joint `{t}`{}",
                            Suggestion::nearest(t, moving.clone().map(|j| j.name.as_str()))
                        ))
                    })?,
                None => {
                    return Err(target_error("name the joint: q:JOINT=FROM:TO".into()));
                }
            };
            let unit = if joint.kind == JointKind::Prismatic {
                "m"
            } else {
                "rad"
            };
            Ok((joint.name.clone(), unit))
        }
        Quantity::File(kind) => Ok((resolve_file_target(robot, p, kind)?, kind.unit())),
    }
}

/// The joint or flexible link a file parameter of `kind` applies to.
fn resolve_file_target(
    robot: &RobotDescription,
    p: &Parameter,
    kind: ParameterKind,
) -> Result<String, StudyError> {
    let flexible = flexible_links(robot);
    let target_error = |reason: String| StudyError::Target {
        parameter: p.to_string(),
        reason,
    };
    if kind.on_joint() {
        // ζ_L: the joint carrying a flexible link (its clamp); ζ_A: a moving joint.
        let candidates: Vec<&str> = robot
            .joints()
            .iter()
            .filter(|j| match kind {
                ParameterKind::Roll => flexible.contains(&j.child.as_str()),
                _ => j.kind.is_actuated(),
            })
            .map(|j| j.name.as_str())
            .collect();
        match &p.target {
            Some(t) => {
                if robot.joint(t).is_none() {
                    return Err(target_error(format!(
                        "no joint `{t}`{}",
                        Suggestion::nearest(t, robot.joints().iter().map(|j| j.name.as_str()))
                    )));
                }
                Ok(t.clone())
            }
            None => match candidates.as_slice() {
                [one] => Ok((*one).to_string()),
                [] => Err(target_error(
                    "no joint qualifies; name one with NAME@JOINT".into(),
                )),
                many => Err(target_error(format!(
                    "several joints qualify ({}); name one with {}@JOINT",
                    many.join(", "),
                    kind.name()
                ))),
            },
        }
    } else {
        match &p.target {
            Some(t) => {
                if !flexible.contains(&t.as_str()) {
                    return Err(target_error(format!(
                        "`{t}` is not a flexible link{}",
                        Suggestion::nearest(t, flexible.iter().copied())
                    )));
                }
                Ok(t.clone())
            }
            None => match flexible.as_slice() {
                [one] => Ok((*one).to_string()),
                [] => Err(target_error("the robot has no flexible link".into())),
                many => Err(target_error(format!(
                    "several flexible links ({}); name one with {}@LINK",
                    many.join(", "),
                    kind.name()
                ))),
            },
        }
    }
}
