//! Checks of the caller's data before anything is drawn: non-empty, finite, axis ranges that can be drawn.

use std::ops::Range;

use super::{Curve, CurveKind, Figure, PlotError};

pub(super) fn empty(what: &str) -> PlotError {
    PlotError::Empty {
        what: what.to_owned(),
    }
}

pub(super) fn check_finite(series: &str, values: &[f64]) -> Result<(), PlotError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PlotError::NonFinite {
            series: series.to_owned(),
            index,
        }),
        None => Ok(()),
    }
}

pub(super) fn check_time(t: &[f64]) -> Result<(), PlotError> {
    if t.is_empty() {
        return Err(empty("the time samples"));
    }
    check_finite("time", t)
}

pub(super) fn time_curves<'a>(
    series: &'a [(String, Vec<f64>)],
    t: &'a [f64],
) -> Result<Vec<Curve<'a>>, PlotError> {
    series
        .iter()
        .map(|(name, y)| {
            if y.len() != t.len() {
                return Err(PlotError::LengthMismatch {
                    series: name.clone(),
                    expected: t.len(),
                    got: y.len(),
                });
            }
            check_finite(name, y)?;
            Ok(Curve {
                name,
                x: t,
                y,
                kind: CurveKind::Line,
            })
        })
        .collect()
}

/// The range of finite `values`, widened when degenerate; `margin` adds 5 % on each side (for y axes,
/// so curves do not run along the frame).
pub(super) fn padded_range(values: impl Iterator<Item = f64>, margin: bool) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let span = hi - lo;
    if !span.is_finite() {
        // Values near ±f64::MAX of both signs: the span overflows; `check_ranges` reports it.
        return lo..hi;
    }
    let usable = |r: Range<f64>| (r.end - r.start).is_finite().then_some(r);
    // A constant (or nearly constant, relative to its magnitude) signal: give it a visible band,
    // reaching to zero if a band around it would overflow.
    if span <= 1e-12 * lo.abs().max(hi.abs()) {
        let half = if lo == 0.0 { 1.0 } else { 0.5 * lo.abs() };
        return usable((lo - half)..(hi + half)).unwrap_or(if lo > 0.0 {
            0.0..hi
        } else {
            lo..0.0
        });
    }
    let pad = 0.05 * span;
    margin
        .then(|| usable((lo - pad)..(hi + pad)))
        .flatten()
        .unwrap_or(lo..hi)
}

/// Axis ranges must have a finite span (finite values of both signs near ±`f64::MAX` do not).
pub(super) fn check_ranges(figure: &Figure<'_>) -> Result<(), PlotError> {
    let ranges = std::iter::once(&figure.x_range).chain(figure.panels.iter().map(|p| &p.y_range));
    for range in ranges {
        if !(range.end - range.start).is_finite() {
            return Err(PlotError::Backend {
                message: format!(
                    "cannot draw an axis from {:e} to {:e}: its span overflows",
                    range.start, range.end
                ),
            });
        }
    }
    Ok(())
}
