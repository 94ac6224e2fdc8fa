//! Edits of an extended-URDF text by byte ranges (found with roxmltree): everything outside the edited
//! attribute values and inserted elements, comments and formatting included, stays byte for byte. The
//! study writes its samples this way, and `flexrobot check --fix-inertials` its `<inertial>`s.

use std::ops::Range;

/// One replacement: the bytes `range` of the source become `text`; `by` names who asked (for conflicts).
#[derive(Debug)]
pub(crate) struct Edit {
    /// The bytes replaced (empty for an insertion).
    pub(crate) range: Range<usize>,
    /// What they become.
    pub(crate) text: String,
    /// Who asked for it.
    pub(crate) by: String,
}

pub(crate) fn fmt_value(v: f64) -> String {
    // `{:?}` of an f64 round-trips exactly.
    format!("{v:?}")
}

pub(crate) fn find_joint<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    name: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    doc.root_element()
        .children()
        .find(|n| n.has_tag_name("joint") && n.attribute("name") == Some(name))
}

pub(crate) fn find_link<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    name: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    doc.root_element()
        .children()
        .find(|n| n.has_tag_name("link") && n.attribute("name") == Some(name))
}

pub(crate) fn flex_child<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    tag: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    node.children()
        .find(|n| n.has_tag_name((chain::NAMESPACE, tag)))
}

pub(crate) fn plain_child<'a, 'i>(
    node: roxmltree::Node<'a, 'i>,
    tag: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|n| {
        n.is_element() && n.tag_name().name() == tag && n.tag_name().namespace().is_none()
    })
}

pub(crate) fn attribute_range(node: roxmltree::Node<'_, '_>, name: &str) -> Option<Range<usize>> {
    node.attributes()
        .find(|a| a.name() == name && a.namespace().is_none())
        .map(|a| a.range_value())
}

/// Byte offset just after the element's start-tag name (where a new attribute can go).
pub(crate) fn after_tag_name(source: &str, node: roxmltree::Node<'_, '_>) -> usize {
    let start = node.range().start;
    let rest = &source[start + 1..];
    let len = rest
        .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .unwrap_or(0);
    start + 1 + len
}

/// Byte offset just after the element's start tag `<…>` (where a new child can go), and whether the
/// element is self-closing.
pub(crate) fn after_start_tag(source: &str, node: roxmltree::Node<'_, '_>) -> (usize, bool) {
    let from = node
        .attributes()
        .map(|a| a.range().end)
        .max()
        .unwrap_or_else(|| after_tag_name(source, node));
    let close = source[from..].find('>').map_or(from, |i| from + i);
    let self_closing = source[..close].ends_with('/');
    (close + 1, self_closing)
}

/// `source` with `edits` applied, later ones first so that earlier byte ranges stay valid.
///
/// # Errors
/// The `by` of two edits whose ranges overlap (two edits of one attribute).
pub(crate) fn apply_edits(source: &str, mut edits: Vec<Edit>) -> Result<String, (String, String)> {
    edits.sort_by_key(|e| std::cmp::Reverse(e.range.start));
    for pair in edits.windows(2) {
        if pair[1].range.end > pair[0].range.start {
            return Err((pair[1].by.clone(), pair[0].by.clone()));
        }
    }
    let mut out = source.to_string();
    for e in &edits {
        out.replace_range(e.range.clone(), &e.text);
    }
    Ok(out)
}
