//! Positions and errors of the loader: lines of XML nodes, display forms of names and values, the typed
//! errors built in several places, and [`Elem`], one flex element with its attributes checked.

use super::NAMESPACE;
use crate::model::error::{LoadError, Owner};
use crate::suggest::nearest;
use roxmltree::{Document, Node};

/// An attribute's name as written, with its namespace shown (`flex:density`, `{uri}name`).
pub(super) fn attribute_display(a: &roxmltree::Attribute) -> String {
    match a.namespace() {
        Some(NAMESPACE) => format!("flex:{}", a.name()),
        Some(ns) => format!("{{{ns}}}{}", a.name()),
        None => a.name().to_string(),
    }
}

/// XML attribute-value normalisation of a raw string (line ends, tabs and line feeds become spaces).
pub(super) fn xml_normalize(s: &str) -> String {
    s.replace("\r\n", "\n").replace(['\r', '\n', '\t'], " ")
}

/// A number for a message: plain for ordinary magnitudes, scientific otherwise.
pub(super) fn fmt_value(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

pub(super) fn line(doc: &Document, node: Node) -> u32 {
    doc.text_pos_at(node.range().start).row
}

pub(super) fn flex_children<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(|n| n.is_element() && n.tag_name().namespace() == Some(NAMESPACE))
}

pub(super) fn child_element<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|n| {
        n.is_element() && n.tag_name().namespace().is_none() && n.tag_name().name() == name
    })
}

pub(super) fn unknown_element(
    doc: &Document,
    node: Node,
    name: &str,
    parent: &str,
    allowed: &[&str],
) -> LoadError {
    LoadError::UnknownElement {
        element: name.into(),
        parent: parent.into(),
        suggestion: nearest(name, allowed.iter().copied()),
        line: line(doc, node),
    }
}

pub(super) fn non_physical(
    element: &str,
    owner: &Owner,
    attribute: &str,
    value: f64,
    reason: &str,
    line: u32,
) -> LoadError {
    LoadError::NonPhysical {
        element: element.into(),
        owner: owner.clone(),
        attribute: attribute.into(),
        value: fmt_value(value),
        reason: reason.into(),
        line,
    }
}

/// One flex element with its allowed attributes checked.
pub(super) struct Elem<'a, 'i> {
    pub(super) node: Node<'a, 'i>,
    pub(super) owner: Owner,
    pub(super) line: u32,
}

impl<'a, 'i> Elem<'a, 'i> {
    pub(super) fn new(
        doc: &Document<'i>,
        node: Node<'a, 'i>,
        owner: Owner,
        allowed: &[&str],
    ) -> Result<Self, LoadError> {
        let e = Self {
            node,
            owner,
            line: line(doc, node),
        };
        for a in node.attributes() {
            if a.namespace().is_some() || !allowed.contains(&a.name()) {
                return Err(LoadError::UnknownAttribute {
                    element: e.name(),
                    attribute: attribute_display(&a),
                    suggestion: nearest(a.name(), allowed.iter().copied()),
                    line: e.line,
                });
            }
        }
        if let Some(c) = node.children().find(|c| c.is_element()) {
            return Err(unknown_element(doc, c, c.tag_name().name(), &e.name(), &[]));
        }
        Ok(e)
    }
    pub(super) fn name(&self) -> String {
        format!("flex:{}", self.node.tag_name().name())
    }
    pub(super) fn required_str(&self, attr: &str) -> Result<&'a str, LoadError> {
        self.node
            .attribute(attr)
            .ok_or_else(|| LoadError::MissingAttribute {
                element: self.name(),
                owner: self.owner.clone(),
                attribute: attr.into(),
                line: self.line,
            })
    }
    pub(super) fn parse_f64(&self, attr: &str, text: &str) -> Result<f64, LoadError> {
        text.trim()
            .parse::<f64>()
            .map_err(|_| self.invalid(attr, text, "a number"))
    }
    pub(super) fn invalid(&self, attr: &str, text: &str, expected: &str) -> LoadError {
        LoadError::InvalidValue {
            element: self.name(),
            owner: self.owner.clone(),
            attribute: attr.into(),
            value: text.into(),
            expected: expected.into(),
            line: self.line,
        }
    }
    pub(super) fn required_f64(&self, attr: &str) -> Result<f64, LoadError> {
        let t = self.required_str(attr)?;
        self.parse_f64(attr, t)
    }
    pub(super) fn optional_f64(&self, attr: &str) -> Result<Option<f64>, LoadError> {
        self.node
            .attribute(attr)
            .map(|t| self.parse_f64(attr, t))
            .transpose()
    }
    pub(super) fn optional_usize(&self, attr: &str) -> Result<Option<usize>, LoadError> {
        self.node
            .attribute(attr)
            .map(|t| {
                t.trim()
                    .parse::<usize>()
                    .map_err(|_| self.invalid(attr, t, "a non-negative integer"))
            })
            .transpose()
    }
    pub(super) fn check(
        &self,
        attr: &str,
        value: f64,
        ok: bool,
        reason: &str,
    ) -> Result<f64, LoadError> {
        if ok {
            Ok(value)
        } else {
            Err(non_physical(
                &self.name(),
                &self.owner,
                attr,
                value,
                reason,
                self.line,
            ))
        }
    }
    pub(super) fn positive(&self, attr: &str, value: f64) -> Result<f64, LoadError> {
        self.check(
            attr,
            value,
            value.is_finite() && value > 0.0,
            "must be positive and finite",
        )
    }
    pub(super) fn non_negative(&self, attr: &str, value: f64) -> Result<f64, LoadError> {
        self.check(
            attr,
            value,
            value.is_finite() && value >= 0.0,
            "must be non-negative and finite",
        )
    }
    pub(super) fn finite(&self, attr: &str, value: f64) -> Result<f64, LoadError> {
        self.check(attr, value, value.is_finite(), "must be finite")
    }
    pub(super) fn required_positive(&self, attr: &str) -> Result<f64, LoadError> {
        let v = self.required_f64(attr)?;
        self.positive(attr, v)
    }
    pub(super) fn optional_non_negative(&self, attr: &str, default: f64) -> Result<f64, LoadError> {
        let v = self.optional_f64(attr)?.unwrap_or(default);
        self.non_negative(attr, v)
    }
}
