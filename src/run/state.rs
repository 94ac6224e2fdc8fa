//! The operating point of an `--at` state (`flexrobot linearize --at STATE.json`, `modes --at`; the Python
//! package's `at` dict): rest, then the members `q` and `qd` ({COORD: value}), `inputs` ({INPUT: value})
//! and `currents` ({JOINT: amperes}), every member optional. The caller reads its own form (a JSON
//! object, a Python dict) into members; the checks, their order and their messages are these.

use chain::{ChainModel, Input, LinearizeError, OperatingPoint};

/// The members a state may have.
const MEMBERS: [&str; 4] = ["q", "qd", "inputs", "currents"];

/// One member of a state as the caller read it.
#[derive(Debug)]
pub enum StateMember<E> {
    /// A map: its entries in order, each its name and value (`None`: not a number), or the caller's
    /// error reading the entry.
    Map(Vec<Result<(String, Option<f64>), E>>),
    /// Anything else.
    Other,
}

/// What is wrong with a state. The first three name the member; a caller puts where the state came
/// from before them (the file's path, `at`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StateError<E: std::error::Error + 'static> {
    /// A member other than `q`, `qd`, `inputs`, `currents`.
    #[error("unknown member `{member}` (expected q, qd, inputs, currents)")]
    UnknownMember {
        /// The member's name.
        member: String,
    },
    /// A member that is not a map.
    #[error("`{member}` must map names to numbers")]
    NotAMap {
        /// The member's name.
        member: String,
    },
    /// An entry whose value is not a finite number.
    #[error("`{member}.{name}` is not a finite number")]
    NotANumber {
        /// The member's name.
        member: String,
        /// The entry's name.
        name: String,
    },
    /// A coordinate or input name of the model's that is not one
    /// ([`OperatingPoint::coordinate`], [`Input::parse`]).
    #[error(transparent)]
    Name(LinearizeError),
    /// The caller's error reading the state.
    #[error(transparent)]
    Read(E),
}

/// The operating point of a state: `keys` are its members' names in order, `member` reads one by name
/// (`None`: absent). The names are checked first, in order; then `q`, `qd`, `inputs` and `currents` are
/// read and applied in turn, each entry checked in order.
///
/// # Errors
/// [`StateError`]: the first member, entry or name at fault, or the caller's own error.
pub fn operating_point_from_state<E: std::error::Error + 'static>(
    model: &ChainModel,
    keys: impl IntoIterator<Item = Result<String, E>>,
    mut member: impl FnMut(&str) -> Result<Option<StateMember<E>>, E>,
) -> Result<OperatingPoint, StateError<E>> {
    for k in keys {
        let k = k.map_err(StateError::Read)?;
        if !MEMBERS.contains(&k.as_str()) {
            return Err(StateError::UnknownMember { member: k });
        }
    }
    let mut members = |key: &str| -> Result<Vec<(String, f64)>, StateError<E>> {
        match member(key).map_err(StateError::Read)? {
            None => Ok(Vec::new()),
            Some(StateMember::Other) => Err(StateError::NotAMap {
                member: key.to_string(),
            }),
            Some(StateMember::Map(entries)) => entries
                .into_iter()
                .map(|entry| {
                    let (name, x) = entry.map_err(StateError::Read)?;
                    match x.filter(|x| x.is_finite()) {
                        Some(x) => Ok((name, x)),
                        None => Err(StateError::NotANumber {
                            member: key.to_string(),
                            name,
                        }),
                    }
                })
                .collect(),
        }
    };
    let mut op = OperatingPoint::rest(model);
    let at = |n: &str| OperatingPoint::coordinate(model, n).map_err(StateError::Name);
    for (n, x) in members("q")? {
        op.q[at(&n)?] = x;
    }
    for (n, x) in members("qd")? {
        op.qd[at(&n)?] = x;
    }
    for (n, x) in members("inputs")? {
        op = op.with_input(Input::parse(&n).map_err(StateError::Name)?, x);
    }
    op.currents = members("currents")?;
    Ok(op)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    fn two_link() -> ChainModel {
        let robot = testkit::robots::load("two_link_arm.urdf", chain::from_file);
        ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap()
    }

    type Entries = Vec<(&'static str, Option<f64>)>;

    /// The operating point of a state given as members (`None`: a member that is not a map).
    fn read(
        model: &ChainModel,
        state: &[(&str, Option<Entries>)],
    ) -> Result<OperatingPoint, StateError<Infallible>> {
        let keys = state.iter().map(|(k, _)| Ok(k.to_string()));
        operating_point_from_state(model, keys, |key| {
            Ok(state.iter().find(|(k, _)| *k == key).map(|(_, m)| match m {
                Some(entries) => StateMember::Map(
                    entries
                        .iter()
                        .map(|&(n, x)| Ok((n.to_string(), x)))
                        .collect(),
                ),
                None => StateMember::Other,
            }))
        })
    }

    #[test]
    fn applies_each_member_over_rest() {
        let model = two_link();
        let op = read(
            &model,
            &[
                (
                    "q",
                    Some(vec![("elbow", Some(0.5)), ("link1.w1", Some(1e-3))]),
                ),
                ("qd", Some(vec![("shoulder", Some(-0.25))])),
                ("currents", Some(vec![("shoulder", Some(2.0))])),
            ],
        )
        .unwrap();
        let mut rest = OperatingPoint::rest(&model);
        let c = |n| OperatingPoint::coordinate(&model, n).unwrap();
        rest.q[c("elbow")] = 0.5;
        rest.q[c("link1.w1")] = 1e-3;
        rest.qd[c("shoulder")] = -0.25;
        assert_eq!(op.q, rest.q);
        assert_eq!(op.qd, rest.qd);
        assert_eq!(op.currents, [("shoulder".to_string(), 2.0)]);
        assert_eq!(read(&model, &[]).unwrap().q, OperatingPoint::rest(&model).q);
    }

    #[test]
    fn names_the_member_or_entry_at_fault_first_in_order() {
        let model = two_link();
        let message =
            |state: &[(&str, Option<Entries>)]| read(&model, state).unwrap_err().to_string();
        // The names are checked before any member is read.
        assert_eq!(
            message(&[("q", None), ("bogus", Some(vec![]))]),
            "unknown member `bogus` (expected q, qd, inputs, currents)"
        );
        assert_eq!(message(&[("qd", None)]), "`qd` must map names to numbers");
        // Entries in order: the non-number before the unknown name after it.
        assert_eq!(
            message(&[(
                "q",
                Some(vec![("elbow", Some(f64::INFINITY)), ("nope", Some(0.0))])
            )]),
            "`q.elbow` is not a finite number"
        );
        assert_eq!(
            message(&[("currents", Some(vec![("shoulder", None)]))]),
            "`currents.shoulder` is not a finite number"
        );
        // `q` is applied before `qd` is read.
        let e = read(
            &model,
            &[("qd", None), ("q", Some(vec![("nope", Some(0.0))]))],
        )
        .unwrap_err();
        assert!(matches!(e, StateError::Name(_)), "{e}");
        assert!(e.to_string().contains("no coordinate `nope`"), "{e}");
        let e = read(&model, &[("inputs", Some(vec![("zz", Some(1.0))]))]).unwrap_err();
        assert!(e.to_string().starts_with("unknown input `zz`"), "{e}");
    }
}
