//! "Did you mean …?" suggestions for misspelt names.

use std::fmt;

/// An optional nearest valid name, displayed as ` (did you mean `NAME`?)`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Suggestion(pub Option<String>);

impl fmt::Display for Suggestion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Some(s) => write!(f, " (did you mean `{s}`?)"),
            None => Ok(()),
        }
    }
}

impl Suggestion {
    /// The candidate closest to `name` (normalised Damerau-Levenshtein similarity ≥ 0.5), if any: the
    /// same rule as the loader's messages, for callers outside this crate.
    pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Self {
        nearest(name, candidates)
    }
}

/// The candidate closest to `name` by normalised Damerau-Levenshtein similarity, if it is reasonably close.
pub(crate) fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Suggestion {
    let best = candidates
        .into_iter()
        .map(|c| (strsim::normalized_damerau_levenshtein(name, c), c))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    Suggestion(best.filter(|(s, _)| *s >= 0.5).map(|(_, c)| c.to_string()))
}

/// A name that is not among the candidates, with what a message about it shows.
pub(crate) struct Unknown {
    /// The name given.
    pub(crate) name: String,
    /// The nearest candidate, if any.
    pub(crate) suggestion: Suggestion,
    /// The candidates, each in backticks, comma-separated.
    pub(crate) known: String,
}

/// The position of `name` among `candidates`, or the [`Unknown`] for a message.
pub(crate) fn position<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str> + Clone,
) -> Result<usize, Unknown> {
    candidates
        .clone()
        .into_iter()
        .position(|c| c == name)
        .ok_or_else(|| Unknown {
            name: name.to_string(),
            suggestion: nearest(name, candidates.clone()),
            known: candidates
                .into_iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", "),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names_only() {
        assert_eq!(
            nearest("youngs_modulos", ["density", "youngs_modulus"])
                .0
                .as_deref(),
            Some("youngs_modulus")
        );
        assert_eq!(nearest("zzz", ["density", "youngs_modulus"]).0, None);
        assert_eq!(nearest("x", []).0, None);
    }
}
