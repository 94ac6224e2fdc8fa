//! [`ColumnSelection`]: the CSV columns a [`CsvWriter`](super::CsvWriter) keeps, chosen by name or glob
//! from a run's [`TrajectoryHeader::csv_header`], and whether the kept ones need each row's evaluation of
//! the dynamics, the end point's pose and its rigid pose.

use super::sink::TrajectoryHeader;
use crate::suggest::nearest;
use std::fmt;

/// How many valid column names an error lists, nearest first.
const NEAREST: usize = 5;

/// A pattern of a column selection that names no column of the run.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ColumnError {
    /// A name (or glob) that matches no column.
    #[error("`{pattern}` matches no column{nearest}")]
    NoMatch {
        /// The name or glob given.
        pattern: String,
        /// The valid column names nearest to it.
        nearest: NearestColumns,
    },
    /// An empty entry of the list (`a,,b`).
    #[error("an empty column name in the list (names are comma-separated)")]
    Empty,
}

/// The column names nearest to a pattern, displayed as `; nearest: `a`, `b``.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct NearestColumns(pub Vec<String>);

impl fmt::Display for NearestColumns {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return Ok(());
        }
        let names: Vec<String> = self.0.iter().map(|c| format!("`{c}`")).collect();
        write!(f, "; nearest: {}", names.join(", "))
    }
}

/// The kept columns of a run's CSV: indices into [`TrajectoryHeader::csv_header`], in the CSV's order,
/// `t` always first.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ColumnSelection {
    /// Indices of the kept columns, increasing (0 is `t`).
    kept: Vec<usize>,
    /// Their names (checked against the header a writer is given).
    names: Vec<String>,
    /// Whether a kept column is a drive torque (`tau:*`) or a motor current (`i:*`): values of the
    /// row's evaluation of the dynamics (q̈, the prescribed joints' driving torques, the motors' drive
    /// pass), which a row without them skips.
    dynamics: bool,
    /// Whether a kept column is one of the end point's position (`ee_x`, `ee_y`, `ee_z`).
    end_point_position: bool,
    /// Whether a kept column is one of its deviation or orientation error (`ee_dx` … `ee_rz`): values
    /// against the end point's rigid pose, which a row without them skips.
    end_point_deviation: bool,
}

impl ColumnSelection {
    /// The columns of `header` named by `patterns`: exact names or globs (`*` any run of characters, `?`
    /// one character) of [`TrajectoryHeader::csv_header`]. `t` is kept whether named or not; the order
    /// and repetitions of the patterns do not matter.
    ///
    /// # Errors
    /// [`ColumnError::NoMatch`] for a pattern that matches no column, with the nearest names;
    /// [`ColumnError::Empty`] for an empty pattern.
    pub fn resolve<S: AsRef<str>>(
        header: &TrajectoryHeader,
        patterns: &[S],
    ) -> Result<Self, ColumnError> {
        let columns = header.csv_header();
        let mut keep = vec![false; columns.len()];
        keep[0] = true;
        for p in patterns {
            let p = p.as_ref().trim();
            if p.is_empty() {
                return Err(ColumnError::Empty);
            }
            let mut any = false;
            for (k, c) in columns.iter().enumerate() {
                if glob_match(p.as_bytes(), c.as_bytes()) {
                    keep[k] = true;
                    any = true;
                }
            }
            if !any {
                return Err(ColumnError::NoMatch {
                    pattern: p.to_string(),
                    nearest: nearest_columns(p, &columns),
                });
            }
        }
        let kept: Vec<usize> = (0..columns.len()).filter(|&k| keep[k]).collect();
        let names: Vec<String> = kept.iter().map(|&k| columns[k].clone()).collect();
        let dynamics = names
            .iter()
            .any(|c| c.starts_with("tau:") || c.starts_with("i:"));
        let ee = header.end_point_column();
        let any = |columns: std::ops::Range<usize>| kept.iter().any(|k| columns.contains(k));
        let end_point_position = any(ee..ee + 3);
        let end_point_deviation = any(ee + 3..ee + 9);
        Ok(Self {
            kept,
            names,
            dynamics,
            end_point_position,
            end_point_deviation,
        })
    }

    /// The kept columns' names, in the CSV's order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Whether a kept column needs each row's evaluation of the dynamics (a `tau:*` or `i:*` column).
    pub fn needs_dynamics(&self) -> bool {
        self.dynamics
    }

    /// Whether a kept column is one of the end point's position (`ee_x`, `ee_y`, `ee_z`).
    pub fn needs_end_point_position(&self) -> bool {
        self.end_point_position
    }

    /// Whether a kept column needs the end point's rigid pose (`ee_dx` … `ee_rz`).
    pub fn needs_end_point_deviation(&self) -> bool {
        self.end_point_deviation
    }

    /// The kept columns' indices into the full header.
    pub(super) fn kept(&self) -> &[usize] {
        &self.kept
    }

    /// Whether this selection was made from a header with the columns `columns`.
    pub(super) fn fits(&self, columns: &[String]) -> bool {
        self.kept
            .iter()
            .zip(&self.names)
            .all(|(&k, n)| columns.get(k) == Some(n))
    }
}

/// `pattern` (with `*` and `?`) matches the whole of `name`.
fn glob_match(pattern: &[u8], name: &[u8]) -> bool {
    let (mut p, mut n) = (0, 0);
    // The last `*` seen and the name position it was tried at.
    let mut star: Option<(usize, usize)> = None;
    while n < name.len() {
        match pattern.get(p) {
            Some(b'*') => {
                star = Some((p, n));
                p += 1;
            }
            Some(&c) if c == b'?' || c == name[n] => {
                p += 1;
                n += 1;
            }
            _ => match star {
                Some((sp, sn)) => {
                    p = sp + 1;
                    n = sn + 1;
                    star = Some((sp, sn + 1));
                }
                None => return false,
            },
        }
    }
    pattern[p..].iter().all(|&c| c == b'*')
}

/// Up to [`NEAREST`] column names closest to `pattern`: the suggestion's rule first, then by similarity.
fn nearest_columns(pattern: &str, columns: &[String]) -> NearestColumns {
    let mut scored: Vec<(f64, &String)> = columns
        .iter()
        .map(|c| (strsim::normalized_damerau_levenshtein(pattern, c), c))
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut names: Vec<String> = Vec::new();
    if let Some(best) = nearest(pattern, columns.iter().map(String::as_str)).0 {
        names.push(best);
    }
    for (_, c) in scored {
        if names.len() >= NEAREST {
            break;
        }
        if !names.contains(c) {
            names.push(c.clone());
        }
    }
    NearestColumns(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> TrajectoryHeader {
        TrajectoryHeader {
            robot: "r".into(),
            coordinate_names: vec!["a".into(), "beam.w1".into()],
            joints: vec!["a".into()],
            joint_coordinates: vec![0],
            prescribed: vec![true],
            motors: vec![],
            flexible_links: vec!["beam".into()],
            twisting_links: vec![],
            end_point: "tip:beam".into(),
        }
    }

    #[test]
    fn globs_match_whole_names() {
        assert!(glob_match(b"tip_w:*", b"tip_w:link1"));
        assert!(glob_match(b"*", b"t"));
        assert!(glob_match(b"ee_?", b"ee_x"));
        assert!(!glob_match(b"ee_?", b"ee_dx"));
        assert!(glob_match(b"*:link*", b"tip_v:link2"));
        assert!(!glob_match(b"q:", b"q:a"));
        assert!(glob_match(b"a*b*c", b"aXbYbc"));
    }

    #[test]
    fn keeps_t_first_in_the_csv_order() {
        let h = header();
        let s = ColumnSelection::resolve(&h, &["ee_x", "tip_w:*", "ee_x"]).unwrap();
        assert_eq!(s.names(), ["t", "tip_w:beam", "ee_x"]);
        assert!(!s.needs_dynamics());
        assert!(s.needs_end_point_position());
        assert!(!s.needs_end_point_deviation());
        assert!(s.fits(&h.csv_header()));
        let s = ColumnSelection::resolve(&h, &["tau:*"]).unwrap();
        assert_eq!(s.names(), ["t", "tau:a"]);
        assert!(s.needs_dynamics());
        assert!(!s.needs_end_point_position());
        assert!(!s.needs_end_point_deviation());
        let s = ColumnSelection::resolve(&h, &["ee_r?"]).unwrap();
        assert!(!s.needs_end_point_position());
        assert!(s.needs_end_point_deviation());
        let s = ColumnSelection::resolve(&h, &["ee_z", "ee_dx"]).unwrap();
        assert!(s.needs_end_point_position());
        assert!(s.needs_end_point_deviation());
    }

    #[test]
    fn names_the_nearest_columns() {
        let e = ColumnSelection::resolve(&header(), &["tip_x:beam"]).unwrap_err();
        let ColumnError::NoMatch { pattern, nearest } = &e else {
            panic!("{e}")
        };
        assert_eq!(pattern, "tip_x:beam");
        assert!(nearest.0.len() <= NEAREST);
        assert!(nearest.0[0] == "tip_w:beam" || nearest.0[0] == "tip_v:beam");
        assert!(e.to_string().contains("nearest: `tip_"), "{e}");
        assert_eq!(
            ColumnSelection::resolve(&header(), &["q:*", " "]),
            Err(ColumnError::Empty)
        );
    }
}
