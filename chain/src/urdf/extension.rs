//! The `flex:` extension (`docs/urdf-extension.md`): where its elements may sit, and the beam, strain
//! gauge and actuator elements.

use super::NAMESPACE;
use super::positions::{
    Elem, attribute_display, flex_children, fmt_value, line, non_physical, unknown_element,
};
use crate::model::description::*;
use crate::model::error::{LoadError, Owner};
use crate::suggest::nearest;
use flexlink::{BasisKind, MAX_MODES};

/// Normal modes per plane of a `<flex:beam>` without `modes`: with the default loaded basis, 2 modes are
/// within 7e-4 of the converged tip histories on the shipped multi-link arms (`docs/model.md` §3.8, "Bases
/// on multi-link arms").
pub const DEFAULT_MODES: usize = 2;
/// The basis of a `<flex:beam>` without `basis`: the modes of the beam loaded by what its tip carries (on
/// a bare tip exactly the clamped-free modes). Its highest shape stays near the link's own second mode, so
/// it adds no stiffness, and its modal damping ratios refer to the loaded link's modes.
pub const DEFAULT_BASIS: BasisKind = BasisKind::ClampedTipMass;
/// The correction shapes of a `<flex:beam>` without `corrections`: none (the tip pair makes static tip
/// loads exact, at the price of shapes at several kHz, `docs/model.md` §3.8).
pub const DEFAULT_CORRECTIONS: CorrectionSet = CorrectionSet::None;
use roxmltree::{Document, Node};

/// Every element of the flex namespace sits where the extension allows it; other versions of the namespace,
/// or the `flex` prefix bound to another URI, are rejected; flex attributes on standard elements do not
/// exist; standard elements inside flex elements and namespaced `<link>`/`<joint>` (which urdf-rs would read
/// as URDF) are rejected.
pub(super) fn check_namespaces(doc: &Document) -> Result<(), LoadError> {
    let robot = doc.root_element();
    for n in doc.descendants().filter(|n| n.is_element()) {
        for decl in n.namespaces() {
            let declared_here = n
                .parent_element()
                .is_none_or(|p| p.lookup_namespace_uri(decl.name()) != Some(decl.uri()));
            let wrong_version = decl.uri() != NAMESPACE && decl.uri().starts_with("urn:flexrobot:");
            let wrong_uri = decl.name() == Some("flex") && decl.uri() != NAMESPACE;
            if declared_here && (wrong_version || wrong_uri) {
                return Err(LoadError::InvalidValue {
                    element: n.tag_name().name().into(),
                    owner: Owner::default(),
                    attribute: format!("xmlns:{}", decl.name().unwrap_or("")),
                    value: decl.uri().into(),
                    expected: format!("the namespace {NAMESPACE}"),
                    line: line(doc, n),
                });
            }
        }
        let parent = n.parent_element();
        let parent_is_flex = parent.is_some_and(|p| p.tag_name().namespace() == Some(NAMESPACE));
        match n.tag_name().namespace() {
            Some(NAMESPACE) => {
                let (pname, pflex) = parent
                    .map(|p| (p.tag_name().name(), parent_is_flex))
                    .unwrap_or_default();
                let name = n.tag_name().name();
                let allowed: &[&str] = match (pname, pflex) {
                    ("link", false) => &["beam", "strain_gauge", "frame"],
                    ("joint", false) => &["actuator", "angle_sensor", "tachometer"],
                    ("beam", true) => &["material", "rectangle", "section", "damping"],
                    _ => &[],
                };
                if !allowed.contains(&name) {
                    let shown = if pflex {
                        format!("flex:{pname}")
                    } else {
                        pname.to_string()
                    };
                    return Err(unknown_element(doc, n, name, &shown, allowed));
                }
            }
            Some(ns)
                if matches!(n.tag_name().name(), "link" | "joint")
                    && parent.is_some_and(|p| p == robot) =>
            {
                return Err(LoadError::ForeignElement {
                    element: format!("{{{ns}}}{}", n.tag_name().name()),
                    parent: "robot".into(),
                    reason: "a namespaced link or joint is not URDF (urdf-rs would read it as one)",
                    line: line(doc, n),
                });
            }
            None if parent_is_flex => {
                let pname = parent.map(|p| p.tag_name().name()).unwrap_or_default();
                return Err(LoadError::ForeignElement {
                    element: n.tag_name().name().into(),
                    parent: format!("flex:{pname}"),
                    reason: "flex elements contain only the flex elements listed in docs/urdf-extension.md",
                    line: line(doc, n),
                });
            }
            _ => {}
        }
        if n.tag_name().namespace().is_none()
            && let Some(a) = n.attributes().find(|a| a.namespace() == Some(NAMESPACE))
        {
            return Err(LoadError::UnknownAttribute {
                element: n.tag_name().name().into(),
                attribute: format!("flex:{}", a.name()),
                suggestion: Default::default(),
                line: line(doc, n),
            });
        }
    }
    Ok(())
}

fn parse_beam(doc: &Document, node: Node, link: &str) -> Result<BeamDescription, LoadError> {
    let owner = Owner(Some(("link", link.to_string())));
    let ln = line(doc, node);
    // The beam element has children, so check its attributes directly.
    const BEAM_ATTRS: &[&str] = &[
        "length",
        "modes",
        "modes_w",
        "modes_v",
        "modes_t",
        "basis",
        "corrections",
        "curvature",
    ];
    for a in node.attributes() {
        if a.namespace().is_some() || !BEAM_ATTRS.contains(&a.name()) {
            return Err(LoadError::UnknownAttribute {
                element: "flex:beam".into(),
                attribute: attribute_display(&a),
                suggestion: nearest(a.name(), BEAM_ATTRS.iter().copied()),
                line: ln,
            });
        }
    }
    let e = Elem {
        node,
        owner: owner.clone(),
        line: ln,
    };
    let length = e.required_positive("length")?;
    let modes = e.optional_usize("modes")?.unwrap_or(DEFAULT_MODES);
    let modes_w = e.optional_usize("modes_w")?.unwrap_or(modes);
    let modes_v = e.optional_usize("modes_v")?.unwrap_or(modes);
    let modes_t = e.optional_usize("modes_t")?.unwrap_or(0);
    for (attr, n) in [
        ("modes_w", modes_w),
        ("modes_v", modes_v),
        ("modes_t", modes_t),
    ] {
        if n > MAX_MODES {
            // Name the attribute the file gave: `modes` sets both planes (not the twist).
            let given = if node.attribute(attr).is_some() || attr == "modes_t" {
                attr
            } else {
                "modes"
            };
            return Err(e.invalid(
                given,
                &n.to_string(),
                &format!(
                    "at most {MAX_MODES} {} (the count up to which flexlink's shapes are verified to \
                     evaluate to ~1e-14 and its root scan to find every frequency)",
                    if attr == "modes_t" {
                        "twist modes"
                    } else {
                        "modes per plane"
                    }
                ),
            ));
        }
    }
    let basis = match node.attribute("basis") {
        None => DEFAULT_BASIS,
        Some("clamped-free") => BasisKind::ClampedFree,
        Some("clamped-tip-mass") => BasisKind::ClampedTipMass,
        Some(other) => {
            return Err(e.invalid("basis", other, "one of `clamped-free`, `clamped-tip-mass`"));
        }
    };
    let corrections = match node.attribute("corrections") {
        None => DEFAULT_CORRECTIONS,
        Some(name) => CorrectionSet::from_name(name).ok_or_else(|| {
            let valid: Vec<String> = CorrectionSet::NAMES
                .iter()
                .map(|n| format!("`{n}`"))
                .collect();
            e.invalid("corrections", name, &format!("one of {}", valid.join(", ")))
        })?,
    };
    let nonlinear_curvature = match node.attribute("curvature") {
        None | Some("linear") => false,
        Some("nonlinear") => true,
        Some(other) => {
            return Err(e.invalid("curvature", other, "one of `linear`, `nonlinear`"));
        }
    };
    let mut material = None;
    let mut section = None;
    let mut polar_moment = None;
    let mut damping = None;
    for child in flex_children(node) {
        let cl = line(doc, child);
        let dup = |seen: bool, name: &str| {
            if seen {
                Err(LoadError::Duplicate {
                    what: "element",
                    name: name.into(),
                    line: cl,
                })
            } else {
                Ok(())
            }
        };
        match child.tag_name().name() {
            "material" => {
                dup(material.is_some(), "flex:material")?;
                let m = Elem::new(
                    doc,
                    child,
                    owner.clone(),
                    &["youngs_modulus", "density", "shear_modulus", "poisson"],
                )?;
                let youngs_modulus = m.required_positive("youngs_modulus")?;
                material = Some((
                    youngs_modulus,
                    m.required_positive("density")?,
                    shear(&m)?,
                    cl,
                ));
            }
            "rectangle" => {
                dup(section.is_some(), "flex:rectangle")?;
                let r = Elem::new(doc, child, owner.clone(), &["along_y", "along_z"])?;
                section = Some((
                    SectionSpec::Rectangle {
                        along_y: r.required_positive("along_y")?,
                        along_z: r.required_positive("along_z")?,
                    },
                    cl,
                ));
            }
            "section" => {
                dup(section.is_some(), "flex:section")?;
                let s = Elem::new(
                    doc,
                    child,
                    owner.clone(),
                    &["area", "i_y", "i_z", "torsion", "polar_moment"],
                )?;
                let torsion = s
                    .optional_f64("torsion")?
                    .map(|t| s.positive("torsion", t))
                    .transpose()?;
                let (area, i_y, i_z) = (
                    s.required_positive("area")?,
                    s.required_positive("i_y")?,
                    s.required_positive("i_z")?,
                );
                if let Some(j) = torsion {
                    // St-Venant: the torsion constant of any solid or hollow section is at most its polar
                    // moment about the centroid, I_y + I_z, equal only for circles and rings.
                    s.check(
                        "torsion",
                        j,
                        j <= (i_y + i_z) * (1.0 + 1e-9),
                        &format!(
                            "the torsion constant cannot exceed the polar moment I_y + I_z = {} m⁴",
                            fmt_value(i_y + i_z)
                        ),
                    )?;
                }
                polar_moment = s
                    .optional_f64("polar_moment")?
                    .map(|ip| s.positive("polar_moment", ip))
                    .transpose()?;
                section = Some((
                    SectionSpec::General {
                        area,
                        i_y,
                        i_z,
                        torsion,
                    },
                    cl,
                ));
            }
            "damping" => {
                dup(damping.is_some(), "flex:damping")?;
                let d = Elem::new(doc, child, owner.clone(), &["w", "v", "t"])?;
                damping = Some((
                    damping_ratios(&d, link, "w", modes_w)?,
                    damping_ratios(&d, link, "v", modes_v)?,
                    damping_ratios(&d, link, "t", modes_t)?,
                ));
            }
            other => {
                return Err(unknown_element(
                    doc,
                    child,
                    other,
                    "flex:beam",
                    &["material", "rectangle", "section", "damping"],
                ));
            }
        }
    }
    let Some((youngs_modulus, density, (shear_modulus, poisson), material_line)) = material else {
        return Err(LoadError::MissingElement {
            element: "flex:beam".into(),
            owner,
            child: "flex:material".into(),
            line: ln,
        });
    };
    let Some((section, section_line)) = section else {
        return Err(LoadError::MissingElement {
            element: "flex:beam".into(),
            owner,
            child: "flex:rectangle or flex:section".into(),
            line: ln,
        });
    };
    if modes_t > 0 {
        // A twisting beam needs GJ: G from the material, J from the section (a rectangle computes it).
        if shear_modulus.is_none() && poisson.is_none() {
            return Err(LoadError::MissingForTwist {
                element: "flex:material",
                owner,
                attribute: "shear_modulus` or `poisson",
                line: material_line,
            });
        }
        if let SectionSpec::General { torsion: None, .. } = section {
            return Err(LoadError::MissingForTwist {
                element: "flex:section",
                owner,
                attribute: "torsion",
                line: section_line,
            });
        }
    }
    let (damping_w, damping_v, damping_t) =
        damping.unwrap_or_else(|| (vec![0.0; modes_w], vec![0.0; modes_v], vec![0.0; modes_t]));
    Ok(BeamDescription {
        length,
        modes_w,
        modes_v,
        basis,
        corrections,
        correction_stations: Vec::new(),
        tip_body: None,
        youngs_modulus,
        density,
        section,
        damping_w,
        damping_v,
        modes_t,
        shear_modulus,
        poisson,
        polar_moment,
        damping_t,
        tip_inertia_t: None,
        foreshortening: true,
        nonlinear_curvature,
        line: ln,
    })
}

/// The shear data of a `<flex:material>`: `shear_modulus` G (Pa) or Poisson's ratio `poisson` ν (an
/// isotropic material, G = E/(2(1 + ν))), each checked; neither is `(None, None)`, both at once an error.
fn shear(m: &Elem) -> Result<(Option<f64>, Option<f64>), LoadError> {
    let g = m
        .optional_f64("shear_modulus")?
        .map(|g| m.positive("shear_modulus", g))
        .transpose()?;
    let Some(nu) = m.optional_f64("poisson")? else {
        return Ok((g, None));
    };
    if g.is_some() {
        return Err(m.invalid(
            "poisson",
            &fmt_value(nu),
            "absent when shear_modulus is given (give one of the two)",
        ));
    }
    // An isotropic material is stable (positive definite strain energy) for −1 < ν < ½; ν = ½ is the
    // incompressible limit, where G = E/3 is still finite.
    m.check(
        "poisson",
        nu,
        nu.is_finite() && nu > -1.0 && nu <= 0.5,
        "must lie in (−1, 0.5] for an isotropic material",
    )?;
    Ok((None, Some(nu)))
}

/// The modal damping ratios of one field (`attr` = `w`, `v` or `t`) of a `<flex:damping>` element: one value for
/// every mode, or one per mode; zero when the attribute is absent.
fn damping_ratios(
    d: &Elem,
    link: &str,
    attr: &'static str,
    modes: usize,
) -> Result<Vec<f64>, LoadError> {
    let Some(text) = d.node.attribute(attr) else {
        return Ok(vec![0.0; modes]);
    };
    let vals = text
        .split_whitespace()
        .map(|t| d.parse_f64(attr, t).and_then(|v| d.non_negative(attr, v)))
        .collect::<Result<Vec<f64>, _>>()?;
    match vals.len() {
        1 => Ok(vec![vals[0]; modes]),
        n if n == modes => Ok(vals),
        given => Err(LoadError::ModeListLength {
            link: link.to_string(),
            plane: attr,
            given,
            modes,
            line: d.line,
        }),
    }
}

fn parse_strain_gauge(
    doc: &Document,
    node: Node,
    link: &str,
    beam: &BeamDescription,
) -> Result<Sensor, LoadError> {
    let e = Elem::new(
        doc,
        node,
        Owner(Some(("link", link.to_string()))),
        &["name", "station", "face", "offset", "gauge_factor"],
    )?;
    let name = e.required_str("name")?.to_string();
    let station = e.required_f64("station")?;
    e.check(
        "station",
        station,
        station.is_finite()
            && station >= -1e-9 * beam.length.max(1.0)
            && station <= beam.length * (1.0 + 1e-9) + 1e-9,
        &format!(
            "the station must lie on the beam, 0 ≤ x ≤ {} m",
            beam.length
        ),
    )?;
    let face_text = e.required_str("face")?;
    let face = match face_text {
        "+y" => Face::PlusY,
        "-y" => Face::MinusY,
        "+z" => Face::PlusZ,
        "-z" => Face::MinusZ,
        other => return Err(e.invalid("face", other, "`+y`, `-y`, `+z` or `-z`")),
    };
    let offset = match (e.optional_f64("offset")?, beam.section) {
        (Some(o), _) => e.positive("offset", o)?,
        (None, SectionSpec::Rectangle { along_y, along_z }) => {
            0.5 * if matches!(face, Face::PlusY | Face::MinusY) {
                along_y
            } else {
                along_z
            }
        }
        (None, SectionSpec::General { .. }) => {
            return Err(LoadError::MissingAttribute {
                element: e.name(),
                owner: e.owner.clone(),
                attribute: "offset".into(),
                line: e.line,
            });
        }
    };
    let gauge_factor = e.optional_f64("gauge_factor")?.unwrap_or(2.0);
    e.finite("gauge_factor", gauge_factor)?;
    Ok(Sensor::StrainGauge {
        name,
        link: link.to_string(),
        station,
        face,
        offset,
        gauge_factor,
    })
}

fn parse_actuator(
    doc: &Document,
    node: Node,
    owner: &Owner,
) -> Result<(Actuator, f64, f64), LoadError> {
    let e = Elem::new(
        doc,
        node,
        owner.clone(),
        &[
            "type",
            "torque_constant",
            "resistance",
            "inductance",
            "rotor_inertia",
            "gear_ratio",
            "viscous_friction",
            "coulomb_friction",
        ],
    )?;
    let viscous = e.optional_non_negative("viscous_friction", 0.0)?;
    let coulomb = e.optional_non_negative("coulomb_friction", 0.0)?;
    let actuator = match e.required_str("type")? {
        "torque" => {
            for attr in [
                "torque_constant",
                "resistance",
                "inductance",
                "rotor_inertia",
                "gear_ratio",
            ] {
                if node.attribute(attr).is_some() {
                    return Err(e.invalid(
                        attr,
                        node.attribute(attr).unwrap_or(""),
                        "no motor data on a `torque` actuator (use type=\"dc_motor\")",
                    ));
                }
            }
            Actuator::Torque
        }
        "dc_motor" => Actuator::DcMotor {
            torque_constant: e.required_positive("torque_constant")?,
            resistance: e.required_positive("resistance")?,
            inductance: e.optional_non_negative("inductance", 0.0)?,
            rotor_inertia: e.optional_non_negative("rotor_inertia", 0.0)?,
            gear_ratio: {
                let g = e.optional_f64("gear_ratio")?.unwrap_or(1.0);
                e.positive("gear_ratio", g)?
            },
        },
        other => return Err(e.invalid("type", other, "`torque` or `dc_motor`")),
    };
    Ok((actuator, viscous, coulomb))
}

/// Three numbers separated by white space (`xyz`, `rpy`), zero when the attribute is absent.
fn triple(e: &Elem, attr: &str) -> Result<[f64; 3], LoadError> {
    let Some(text) = e.node.attribute(attr) else {
        return Ok([0.0; 3]);
    };
    let vals = text
        .split_whitespace()
        .map(|t| e.parse_f64(attr, t).and_then(|v| e.finite(attr, v)))
        .collect::<Result<Vec<f64>, _>>()?;
    match vals[..] {
        [a, b, c] => Ok([a, b, c]),
        _ => Err(e.invalid(attr, text, "three numbers")),
    }
}

/// A `<flex:frame name xyz rpy [station]>`: a station only on a flexible link, within its beam.
fn parse_frame(
    doc: &Document,
    node: Node,
    link: &str,
    beam: Option<&BeamDescription>,
) -> Result<FrameDescription, LoadError> {
    let e = Elem::new(
        doc,
        node,
        Owner(Some(("link", link.to_string()))),
        &["name", "xyz", "rpy", "station"],
    )?;
    let name = e.required_str("name")?.trim();
    if name.is_empty() {
        return Err(e.invalid("name", name, "a non-empty name"));
    }
    let (xyz, rpy) = (triple(&e, "xyz")?, triple(&e, "rpy")?);
    let station = match (e.optional_f64("station")?, beam) {
        (None, _) => None,
        (Some(x), None) => {
            return Err(non_physical(
                &e.name(),
                &e.owner,
                "station",
                x,
                "a station needs a flexible link (a <flex:beam>); on a rigid link the frame is fixed \
                 in the link frame: give xyz alone",
                e.line,
            ));
        }
        (Some(x), Some(b)) => Some(e.check(
            "station",
            x,
            x.is_finite() && x >= 0.0 && x <= b.length,
            &format!("the station must lie on the beam, 0 ≤ x ≤ {} m", b.length),
        )?),
    };
    Ok(FrameDescription {
        name: name.to_string(),
        xyz,
        rpy,
        station,
        line: e.line,
    })
}

/// A link's `flex:` children: its beam (at most one; the loader builds its flexible link once the tree
/// is known), its strain gauges, appended to `sensors` with their lines, and its named frames.
pub(super) fn link_extension(
    doc: &Document,
    node: Node,
    link: &str,
    sensors: &mut Vec<(Sensor, u32)>,
    frames: &mut Vec<FrameDescription>,
) -> Result<Option<BeamDescription>, LoadError> {
    let owner = Owner(Some(("link", link.to_string())));
    let mut beam = None;
    for child in flex_children(node) {
        match child.tag_name().name() {
            "beam" => {
                if beam.is_some() {
                    return Err(LoadError::Duplicate {
                        what: "element",
                        name: "flex:beam".into(),
                        line: line(doc, child),
                    });
                }
                beam = Some(parse_beam(doc, child, link)?);
            }
            "strain_gauge" | "frame" => {}
            other => {
                return Err(unknown_element(
                    doc,
                    child,
                    other,
                    "link",
                    &["beam", "strain_gauge", "frame"],
                ));
            }
        }
    }
    for child in flex_children(node).filter(|c| c.tag_name().name() == "strain_gauge") {
        let Some(b) = &beam else {
            return Err(LoadError::NonPhysical {
                element: "flex:strain_gauge".into(),
                owner,
                attribute: "station".into(),
                value: child.attribute("station").unwrap_or("").into(),
                reason: "strain gauges need a flexible link (a <flex:beam>)".into(),
                line: line(doc, child),
            });
        };
        sensors.push((parse_strain_gauge(doc, child, link, b)?, line(doc, child)));
    }
    for child in flex_children(node).filter(|c| c.tag_name().name() == "frame") {
        frames.push(parse_frame(doc, child, link, beam.as_ref())?);
    }
    Ok(beam)
}

/// A joint's `flex:` children: its actuator (at most one, whose friction adds to the joint's) and its
/// angle sensors and tachometers, appended to `sensors` with their lines.
pub(super) fn joint_extension(
    doc: &Document,
    node: Node,
    joint: &mut JointDescription,
    sensors: &mut Vec<(Sensor, u32)>,
) -> Result<(), LoadError> {
    let owner = Owner(Some(("joint", joint.name.clone())));
    let mut actuator = None;
    for child in flex_children(node) {
        let cl = line(doc, child);
        match child.tag_name().name() {
            "actuator" => {
                if actuator.is_some() {
                    return Err(LoadError::Duplicate {
                        what: "element",
                        name: "flex:actuator".into(),
                        line: cl,
                    });
                }
                if !joint.kind.is_actuated() {
                    return Err(LoadError::NonPhysical {
                        element: "flex:actuator".into(),
                        owner,
                        attribute: "type".into(),
                        value: child.attribute("type").unwrap_or("").into(),
                        reason: "a fixed joint cannot carry an actuator".into(),
                        line: cl,
                    });
                }
                let (a, v, c) = parse_actuator(doc, child, &owner)?;
                joint.viscous_friction += v;
                joint.coulomb_friction += c;
                actuator = Some(a);
            }
            "angle_sensor" | "tachometer" => {
                let e = Elem::new(doc, child, owner.clone(), &["name", "gain"])?;
                let name = e.required_str("name")?.to_string();
                let gain = e.optional_f64("gain")?.unwrap_or(1.0);
                e.finite("gain", gain)?;
                let sensor = if child.tag_name().name() == "angle_sensor" {
                    Sensor::Angle {
                        name,
                        joint: joint.name.clone(),
                        gain,
                    }
                } else {
                    Sensor::Tachometer {
                        name,
                        joint: joint.name.clone(),
                        gain,
                    }
                };
                sensors.push((sensor, cl));
            }
            other => {
                return Err(unknown_element(
                    doc,
                    child,
                    other,
                    "joint",
                    &["actuator", "angle_sensor", "tachometer"],
                ));
            }
        }
    }
    joint.actuator = actuator;
    Ok(())
}
