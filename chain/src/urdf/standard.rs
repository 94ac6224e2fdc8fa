//! The standard URDF part, checked with positions (urdf-rs's own errors carry none), and the inertial
//! data of a link.

use super::positions::{child_element, fmt_value, line, non_physical};
use crate::model::description::*;
use crate::model::error::{LoadError, Owner};
use crate::suggest::nearest;
use roxmltree::{Document, Node};

/// Checks the standard URDF part with positions, because urdf-rs's own errors carry none: required
/// attributes and elements, numeric attributes (count and finiteness), single elements given twice, joint
/// types, `rpy` together with `quat_xyzw`, and limits.
pub(super) fn check_standard_values(doc: &Document, robot: Node) -> Result<(), LoadError> {
    // (element, [(attribute, number of values, required)])
    /// (attribute, number of values, required)
    type Attrs = &'static [(&'static str, usize, bool)];
    const FIELDS: &[(&str, Attrs)] = &[
        (
            "origin",
            &[
                ("xyz", 3, false),
                ("rpy", 3, false),
                ("quat_xyzw", 4, false),
            ],
        ),
        ("axis", &[("xyz", 3, false)]),
        ("mass", &[("value", 1, true)]),
        (
            "inertia",
            &[
                ("ixx", 1, true),
                ("ixy", 1, true),
                ("ixz", 1, true),
                ("iyy", 1, true),
                ("iyz", 1, true),
                ("izz", 1, true),
            ],
        ),
        (
            "limit",
            &[
                ("lower", 1, false),
                ("upper", 1, false),
                ("effort", 1, false),
                ("velocity", 1, false),
            ],
        ),
        ("dynamics", &[("damping", 1, false), ("friction", 1, false)]),
        ("mimic", &[("multiplier", 1, false), ("offset", 1, false)]),
        ("box", &[("size", 3, true)]),
        ("cylinder", &[("radius", 1, true), ("length", 1, true)]),
        ("capsule", &[("radius", 1, true), ("length", 1, true)]),
        ("sphere", &[("radius", 1, true)]),
        ("mesh", &[("scale", 3, false)]),
        (
            "calibration",
            &[("rising", 1, false), ("falling", 1, false)],
        ),
        (
            "safety_controller",
            &[
                ("soft_lower_limit", 1, false),
                ("soft_upper_limit", 1, false),
                ("k_position", 1, false),
                ("k_velocity", 1, true),
            ],
        ),
    ];
    // Elements of which URDF allows one per parent.
    const SINGLE: &[&str] = &[
        "inertial",
        "origin",
        "mass",
        "inertia",
        "axis",
        "parent",
        "child",
        "limit",
        "dynamics",
        "mimic",
        "calibration",
        "safety_controller",
        "geometry",
    ];
    const JOINT_TYPES: &[&str] = &[
        "revolute",
        "continuous",
        "prismatic",
        "fixed",
        "floating",
        "planar",
        "spherical",
    ];
    for top in robot
        .children()
        .filter(|n| n.is_element() && n.tag_name().namespace().is_none())
    {
        let kind = top.tag_name().name();
        if !matches!(kind, "link" | "joint") {
            continue;
        }
        let Some(name) = top.attribute("name") else {
            return Err(LoadError::MissingAttribute {
                element: kind.into(),
                owner: Owner::default(),
                attribute: "name".into(),
                line: line(doc, top),
            });
        };
        let owner = Owner(Some((
            if kind == "link" { "link" } else { "joint" },
            name.to_string(),
        )));
        if kind == "joint" {
            for (child, attr) in [("parent", "link"), ("child", "link")] {
                match child_element(top, child) {
                    None => {
                        return Err(LoadError::MissingElement {
                            element: "joint".into(),
                            owner,
                            child: child.into(),
                            line: line(doc, top),
                        });
                    }
                    Some(c) if c.attribute(attr).is_none() => {
                        return Err(LoadError::MissingAttribute {
                            element: child.into(),
                            owner,
                            attribute: attr.into(),
                            line: line(doc, c),
                        });
                    }
                    _ => {}
                }
            }
            match top.attribute("type") {
                None => {
                    return Err(LoadError::MissingAttribute {
                        element: "joint".into(),
                        owner,
                        attribute: "type".into(),
                        line: line(doc, top),
                    });
                }
                Some(t) if !JOINT_TYPES.contains(&t) => {
                    return Err(LoadError::InvalidValue {
                        element: "joint".into(),
                        owner,
                        attribute: "type".into(),
                        value: t.into(),
                        expected: format!(
                            "one of {}{}",
                            JOINT_TYPES.join(", "),
                            nearest(t, JOINT_TYPES.iter().copied())
                        ),
                        line: line(doc, top),
                    });
                }
                _ => {}
            }
        } else if let Some(inertial) = child_element(top, "inertial") {
            for required in ["mass", "inertia"] {
                if child_element(inertial, required).is_none() {
                    return Err(LoadError::MissingElement {
                        element: "inertial".into(),
                        owner,
                        child: required.into(),
                        line: line(doc, inertial),
                    });
                }
            }
        }
        for n in top
            .descendants()
            .filter(|n| n.is_element() && n.tag_name().namespace().is_none())
        {
            let ename = n.tag_name().name();
            if SINGLE.contains(&ename) {
                let twins = n.parent_element().map_or(0, |p| {
                    p.children()
                        .filter(|c| {
                            c.is_element()
                                && c.tag_name().namespace().is_none()
                                && c.tag_name().name() == ename
                        })
                        .count()
                });
                if twins > 1 {
                    return Err(LoadError::Duplicate {
                        what: "element",
                        name: format!("<{ename}> in {kind} `{name}`"),
                        line: line(doc, n),
                    });
                }
            }
            let Some((_, attrs)) = FIELDS.iter().find(|(e, _)| *e == ename) else {
                continue;
            };
            for (attr, count, required) in attrs.iter() {
                let Some(text) = n.attribute(*attr) else {
                    if *required {
                        return Err(LoadError::MissingAttribute {
                            element: ename.into(),
                            owner: owner.clone(),
                            attribute: (*attr).into(),
                            line: line(doc, n),
                        });
                    }
                    continue;
                };
                let values: Vec<Option<f64>> = text
                    .split_whitespace()
                    .map(|t| t.parse::<f64>().ok())
                    .collect();
                let ok =
                    values.len() == *count && values.iter().all(|v| v.is_some_and(f64::is_finite));
                if !ok {
                    let expected = if *count == 1 {
                        "a finite number".to_string()
                    } else {
                        format!("{count} finite numbers")
                    };
                    return Err(LoadError::InvalidValue {
                        element: ename.into(),
                        owner: owner.clone(),
                        attribute: (*attr).into(),
                        value: text.into(),
                        expected,
                        line: line(doc, n),
                    });
                }
            }
            if ename == "origin"
                && n.attribute("rpy").is_some()
                && n.attribute("quat_xyzw").is_some()
            {
                return Err(LoadError::InvalidValue {
                    element: "origin".into(),
                    owner: owner.clone(),
                    attribute: "quat_xyzw".into(),
                    value: n.attribute("quat_xyzw").unwrap_or("").into(),
                    expected: "either rpy or quat_xyzw, not both".into(),
                    line: line(doc, n),
                });
            }
            if ename == "origin"
                && let Some(qt) = n.attribute("quat_xyzw")
            {
                let norm: f64 = qt
                    .split_whitespace()
                    .filter_map(|t| t.parse::<f64>().ok())
                    .map(|v| v * v)
                    .sum::<f64>()
                    .sqrt();
                if norm.is_nan() || norm <= 1e-9 {
                    return Err(LoadError::InvalidValue {
                        element: "origin".into(),
                        owner: owner.clone(),
                        attribute: "quat_xyzw".into(),
                        value: qt.into(),
                        expected: "a nonzero quaternion".into(),
                        line: line(doc, n),
                    });
                }
            }
            if ename == "limit" {
                let get = |a: &str| n.attribute(a).and_then(|t| t.trim().parse::<f64>().ok());
                for attr in ["effort", "velocity"] {
                    if let Some(v) = get(attr)
                        && v < 0.0
                    {
                        return Err(non_physical(
                            "limit",
                            &owner,
                            attr,
                            v,
                            "must be non-negative",
                            line(doc, n),
                        ));
                    }
                }
                if let (Some(lo), Some(hi)) = (get("lower"), get("upper"))
                    && lo > hi
                {
                    return Err(non_physical(
                        "limit",
                        &owner,
                        "lower",
                        lo,
                        &format!("exceeds the upper limit {}", fmt_value(hi)),
                        line(doc, n),
                    ));
                }
            }
        }
    }
    Ok(())
}

pub(super) fn inertial_of(
    doc: &Document,
    node: Node,
    l: &urdf_rs::Link,
) -> Result<Option<Inertial>, LoadError> {
    let Some(el) = child_element(node, "inertial") else {
        return Ok(None);
    };
    let owner = Owner(Some(("link", l.name.clone())));
    let ln = line(doc, el);
    let i = &l.inertial;
    let m = i.mass.value;
    let t = [
        i.inertia.ixx,
        i.inertia.ixy,
        i.inertia.ixz,
        i.inertia.iyy,
        i.inertia.iyz,
        i.inertia.izz,
    ];
    let mass_line = child_element(el, "mass").map_or(ln, |n| line(doc, n));
    let inertia_line = child_element(el, "inertia").map_or(ln, |n| line(doc, n));
    if !(m.is_finite() && m >= 0.0) {
        return Err(non_physical(
            "mass",
            &owner,
            "value",
            m,
            "the mass must be non-negative and finite",
            mass_line,
        ));
    }
    let mat = nalgebra::Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5]);
    if m == 0.0 {
        if t.iter().any(|v| *v != 0.0) {
            return Err(LoadError::NonPhysical {
                element: "inertia".into(),
                owner,
                attribute: "ixx".into(),
                value: format!("{t:?}"),
                reason: "a massless body cannot have rotary inertia".into(),
                line: inertia_line,
            });
        }
    } else {
        let eig = mat.symmetric_eigenvalues();
        let (e0, e1, e2) = (eig[0], eig[1], eig[2]);
        let tol = 1e-9 * (e0.abs() + e1.abs() + e2.abs());
        let pd = e0 > 0.0 && e1 > 0.0 && e2 > 0.0;
        let triangle = e0 + e1 >= e2 - tol && e1 + e2 >= e0 - tol && e0 + e2 >= e1 - tol;
        if !(pd && triangle) {
            let reason = if pd {
                "the principal moments violate the triangle inequality (no rigid body has them)"
                    .to_string()
            } else {
                format!(
                    "the inertia tensor is not positive definite (principal moments {e0:.3e}, {e1:.3e}, {e2:.3e})"
                )
            };
            return Err(LoadError::NonPhysical {
                element: "inertia".into(),
                owner,
                attribute: "ixx".into(),
                value: format!("{t:?}"),
                reason,
                line: inertia_line,
            });
        }
    }
    Ok(Some(Inertial {
        origin: Origin {
            xyz: *i.origin.xyz,
            rpy: *i.origin.rpy,
        },
        mass: m,
        inertia: t,
    }))
}
