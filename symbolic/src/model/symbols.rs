//! The names of the coordinate symbols (θ per joint; q, p and r per link), plain and LaTeX.

use chain::ChainModel;

/// `s` with LaTeX's special characters escaped (`_` → `\_`).
pub fn tex_escape(s: &str) -> String {
    s.replace('_', r"\_")
}

/// What a coordinate is, for naming its symbols.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct CoordinateSymbol {
    /// LaTeX base letter (`\theta`, `q`, `p`, `r`).
    pub(super) base: String,
    /// Subscript (joint name or mode number), if any.
    pub(super) sub: Option<String>,
    /// Superscript (link name when several links are flexible), if any.
    pub(super) sup: Option<String>,
}

impl CoordinateSymbol {
    pub(super) fn latex(&self, decoration: &str) -> String {
        let mut s = if decoration.is_empty() {
            self.base.clone()
        } else {
            format!(r"\{decoration}{{{}}}", self.base)
        };
        if let Some(sub) = &self.sub {
            s.push_str(&format!("_{{{sub}}}"));
        }
        if let Some(sup) = &self.sup {
            s.push_str(&format!(r"^{{\mathrm{{{sup}}}}}"));
        }
        s
    }
}

pub(super) fn coordinate_symbols(model: &ChainModel) -> Vec<CoordinateSymbol> {
    let nq = model.nq();
    let mut out: Vec<Option<CoordinateSymbol>> = vec![None; nq];
    let joints = model
        .bodies()
        .iter()
        .filter(|b| b.coordinate.is_some())
        .count();
    let flexible = model
        .bodies()
        .iter()
        .filter(|b| b.flexible.is_some())
        .count();
    for b in model.bodies() {
        if let Some(i) = b.coordinate {
            out[i] = Some(CoordinateSymbol {
                base: r"\theta".into(),
                sub: (joints > 1).then(|| format!(r"\mathrm{{{}}}", tex_escape(&b.joint))),
                sup: None,
            });
        }
        if let Some(f) = &b.flexible {
            let sup = (flexible > 1).then(|| tex_escape(&b.name));
            for k in 0..f.modes_w() {
                out[b.modal_offset + k] = Some(CoordinateSymbol {
                    base: "q".into(),
                    sub: Some((k + 1).to_string()),
                    sup: sup.clone(),
                });
            }
            for k in 0..f.modes_v() {
                out[b.modal_offset + f.modes_w() + k] = Some(CoordinateSymbol {
                    base: "p".into(),
                    sub: Some((k + 1).to_string()),
                    sup: sup.clone(),
                });
            }
            // The twist coordinates r (docs/model.md §9.3).
            for k in 0..f.modes_t() {
                out[b.modal_offset + f.modes_w() + f.modes_v() + k] = Some(CoordinateSymbol {
                    base: "r".into(),
                    sub: Some((k + 1).to_string()),
                    sup: sup.clone(),
                });
            }
        }
    }
    out.into_iter()
        .enumerate()
        .map(|(i, s)| {
            s.unwrap_or_else(|| CoordinateSymbol {
                base: "x".into(),
                sub: Some(i.to_string()),
                sup: None,
            })
        })
        .collect()
}
