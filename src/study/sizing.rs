//! Dimension selection: the smallest rectangular section of a flexible link that meets a required
//! figure (an end-point accuracy, a frequency) for a maneuver.

use crate::study::design::{Design, Maneuver};
use crate::study::error::StudyError;
use crate::study::metric::Metric;
use crate::study::parameter::Parameter;
use crate::study::target::flexible_links;
use chain::EndPoint;
use chain::ParameterKind;
use chain::SectionSpec;
use rayon::prelude::*;

/// Which sides of the section scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionScale {
    /// The side along y (the rig's 2 mm, bending in the plane of w).
    Thickness,
    /// The side along z.
    Width,
    /// Both sides by the same factor (a geometrically similar section).
    Both,
}

/// The result of [`smallest_section`].
#[derive(Debug, Clone, PartialEq)]
pub struct SizingResult {
    /// The flexible link sized.
    pub link: String,
    /// The chosen scale factor on the nominal section.
    pub scale: f64,
    /// The chosen section's sides (m): along y, along z.
    pub section: [f64; 2],
    /// The metric at the chosen section.
    pub value: f64,
    /// The beam's mass ρAL at the chosen section (kg).
    pub beam_mass: f64,
    /// Every evaluation made: (scale, metric value or NaN for a failed run), in scale order.
    pub evaluations: Vec<(f64, f64)>,
    /// `true` if the evaluated values are monotone in the scale (all finite, never rising after
    /// falling nor falling after rising). When `false` the answer is only the smallest feasible scale
    /// the scan and the bisection saw: a smaller one may meet the requirement between the evaluations.
    pub monotone: bool,
}

/// Finds the smallest scale s ∈ [lo, hi] of the nominal rectangular section of `link` (or the only
/// flexible link) for which `metric` meets `required` (≤ for errors and times, ≥ for frequencies) in
/// `maneuver`: a coarse scan of 9 scales in parallel brackets the boundary, then bisection narrows it to
/// a relative width `rel_tol`. The answer is feasible (it was evaluated and met the requirement).
///
/// # Errors
/// [`StudyError::Target`] if the link has no rectangular section, [`StudyError::InvalidOption`] for bad
/// bounds, [`StudyError::Infeasible`] if no scanned scale meets the requirement,
/// [`StudyError::Interrupted`] once a stop is requested ([`crate::interrupt`]), and the errors of
/// [`Design::new`].
#[allow(clippy::too_many_arguments)]
pub fn smallest_section(
    source: &str,
    source_name: &str,
    link: Option<&str>,
    scale: SectionScale,
    bounds: (f64, f64),
    required: f64,
    metric: Metric,
    maneuver: Maneuver,
    end_point: EndPoint,
    rel_tol: f64,
    loading: chain::LoadOptions,
) -> Result<SizingResult, StudyError> {
    let (lo, hi) = bounds;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
        return Err(StudyError::InvalidOption {
            option: "scale bounds",
            value: lo,
            reason: "need 0 < lo < hi, finite",
        });
    }
    if !(rel_tol.is_finite() && rel_tol > 0.0 && rel_tol < 1.0) {
        return Err(StudyError::InvalidOption {
            option: "rel_tol",
            value: rel_tol,
            reason: "must lie in (0, 1)",
        });
    }
    if !required.is_finite() {
        return Err(StudyError::InvalidOption {
            option: "required",
            value: required,
            reason: "must be finite",
        });
    }
    let kinds: &[ParameterKind] = match scale {
        SectionScale::Thickness => &[ParameterKind::Thickness],
        SectionScale::Width => &[ParameterKind::Width],
        SectionScale::Both => &[ParameterKind::Thickness, ParameterKind::Width],
    };
    let link_name = match link {
        Some(l) => l.to_string(),
        None => only_flexible_link(source, source_name, &loading)?,
    };
    // Parameters with placeholder ranges; the nominal sides come from the loaded file.
    let params: Vec<Parameter> = kinds
        .iter()
        .map(|&kind| Parameter {
            kind: kind.into(),
            target: Some(link_name.clone()),
            range: 1.0..1.0,
        })
        .collect();
    let design = Design::new_with_loading(
        source,
        source_name,
        &params,
        maneuver,
        &[metric],
        end_point,
        loading,
    )?;
    let target = design.parameter_labels()[0].clone();
    let beam = design
        .nominal()
        .link(&link_name)
        .and_then(|l| l.beam())
        .ok_or_else(|| StudyError::Target {
            parameter: target.clone(),
            reason: format!("`{link_name}` has no beam"),
        })?;
    let SectionSpec::Rectangle { along_y, along_z } = beam.section else {
        return Err(StudyError::Target {
            parameter: target,
            reason: format!("`{link_name}` has a general section; sizing needs flex:rectangle"),
        });
    };
    let (density, length) = (beam.density, beam.length);
    let sides = |s: f64| match scale {
        SectionScale::Thickness => [along_y * s, along_z],
        SectionScale::Width => [along_y, along_z * s],
        SectionScale::Both => [along_y * s, along_z * s],
    };
    let values_at = |s: f64| -> Vec<f64> {
        let [y, z] = sides(s);
        kinds
            .iter()
            .map(|k| if *k == ParameterKind::Thickness { y } else { z })
            .collect()
    };
    // A failed run counts as infeasible (NaN); an interruption ends the search.
    let eval = |s: f64| -> Result<f64, StudyError> {
        match design.evaluate(&values_at(s)) {
            Ok(v) => Ok(v[0]),
            Err(StudyError::Interrupted(e)) => Err(StudyError::Interrupted(e)),
            Err(_) => Ok(f64::NAN),
        }
    };
    let search = smallest_feasible(&eval, metric, required, bounds, rel_tol)?;
    let b = search.scale;
    let section = sides(b);
    Ok(SizingResult {
        link: link_name,
        scale: b,
        section,
        value: search.value,
        beam_mass: density * section[0] * section[1] * length,
        evaluations: search.evaluations,
        monotone: search.monotone,
    })
}

/// The robot's only flexible link, the default of [`smallest_section`]'s `link`.
fn only_flexible_link(
    source: &str,
    source_name: &str,
    loading: &chain::LoadOptions,
) -> Result<String, StudyError> {
    let robot = chain::from_str_with(source, loading).map_err(|e| StudyError::Load {
        sample: format!("nominal ({source_name})"),
        source: Box::new(e),
    })?;
    let flexible = flexible_links(&robot);
    let target = |reason: String| StudyError::Target {
        parameter: "link".into(),
        reason,
    };
    match flexible.as_slice() {
        [one] => Ok((*one).to_string()),
        [] => Err(target("the robot has no flexible link to size".into())),
        many => Err(target(format!(
            "several flexible links ({}): choose the one to size with --link LINK",
            many.join(", ")
        ))),
    }
}

/// What [`smallest_feasible`] found.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Search {
    /// The smallest feasible scale found.
    pub scale: f64,
    /// The metric there.
    pub value: f64,
    /// Every evaluation, in scale order.
    pub evaluations: Vec<(f64, f64)>,
    /// Whether the evaluations are monotone in the scale ([`monotone`]).
    pub monotone: bool,
}

/// The search of [`smallest_section`] on the metric `eval(scale)`: a coarse scan of 9 scales in
/// parallel, geometric over `bounds`, finds the first feasible one; bisection (geometric) between it
/// and the infeasible scale before it narrows the boundary to a relative width `rel_tol`.
///
/// # Errors
/// [`StudyError::Infeasible`] if no scanned scale meets the requirement; `eval`'s errors.
pub(crate) fn smallest_feasible(
    eval: &(dyn Fn(f64) -> Result<f64, StudyError> + Sync),
    metric: Metric,
    required: f64,
    (lo, hi): (f64, f64),
    rel_tol: f64,
) -> Result<Search, StudyError> {
    let at_least = !metric.larger_is_worse();
    let feasible = |v: f64| {
        if at_least {
            v >= required
        } else {
            v <= required
        }
    };
    let n = 9;
    let scan: Vec<f64> = (0..n)
        .map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64))
        .collect();
    let scanned: Vec<(f64, f64)> = scan
        .par_iter()
        .map(|&s| Ok((s, eval(s)?)))
        .collect::<Result<_, StudyError>>()?;
    let mut evaluations = scanned.clone();
    let first_ok = scanned.iter().position(|(_, v)| feasible(*v));
    let Some(k) = first_ok else {
        let best = scanned
            .iter()
            .filter(|(_, v)| v.is_finite())
            .map(|(s, v)| format!("{v:e} at scale {s:.3}"))
            .next_back()
            .unwrap_or_else(|| "no run gave a finite value".into());
        return Err(StudyError::Infeasible {
            metric: metric.to_string(),
            at_least,
            required,
            lo,
            hi,
            reason: format!("at the largest scale: {best}"),
        });
    };
    let (mut a, mut b) = (if k == 0 { lo } else { scanned[k - 1].0 }, scanned[k].0);
    let mut vb = scanned[k].1;
    if k > 0 {
        while (b - a) > rel_tol * b {
            let m = (a * b).sqrt();
            let v = eval(m)?;
            evaluations.push((m, v));
            if feasible(v) {
                b = m;
                vb = v;
            } else {
                a = m;
            }
        }
    }
    evaluations.sort_by(|x, y| x.0.total_cmp(&y.0));
    let monotone = monotone(&evaluations);
    Ok(Search {
        scale: b,
        value: vb,
        evaluations,
        monotone,
    })
}

/// Whether the values of `evaluations` (in scale order) are monotone: all finite (a failed run or a
/// settling time that did not settle breaks it) and never rising after falling, nor falling after
/// rising. Only then is the first feasible scale the boundary of the feasible set.
pub(crate) fn monotone(evaluations: &[(f64, f64)]) -> bool {
    if evaluations.iter().any(|(_, v)| !v.is_finite()) {
        return false;
    }
    let steps = evaluations.windows(2).map(|w| w[1].1 - w[0].1);
    let (rises, falls) = steps.fold((false, false), |(r, f), d| (r || d > 0.0, f || d < 0.0));
    !(rises && falls)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::metric::Component;

    /// An error that falls with the scale to 0.5 at s = 2, then rises again (a heavier section
    /// overshooting more) while staying within the requirement of 1: every scanned scale from the
    /// first feasible one on meets it, yet the values are not monotone and a smaller feasible scale
    /// could hide between evaluations, so `monotone` is false.
    #[test]
    fn monotone_means_the_evaluations_are() {
        let dip = |s: f64| {
            Ok(if s <= 2.0 {
                1.0 / s
            } else {
                0.5 + 0.1 * (s - 2.0)
            })
        };
        let r = smallest_feasible(
            &dip,
            Metric::PeakError(Component::Norm),
            1.0,
            (0.25, 4.0),
            1e-3,
        )
        .unwrap();
        assert!((r.scale - 1.0).abs() < 2e-3, "{}", r.scale);
        assert!(r.value <= 1.0);
        assert!(!r.monotone);
        // 1/s alone is monotone; the search finds s = 1 within the tolerance.
        let r = smallest_feasible(
            &|s| Ok(1.0 / s),
            Metric::PeakError(Component::Norm),
            1.0,
            (0.25, 4.0),
            1e-3,
        )
        .unwrap();
        assert!(r.monotone && (r.scale - 1.0).abs() < 2e-3);
        assert!(r.evaluations.windows(2).all(|w| w[0].0 < w[1].0));
        // A failed run (NaN) or an unsettled one (+∞) among the evaluations breaks monotonicity.
        assert!(!monotone(&[(1.0, 2.0), (2.0, f64::NAN), (3.0, 0.5)]));
        assert!(!monotone(&[(1.0, f64::INFINITY), (2.0, 1.0)]));
        assert!(monotone(&[(1.0, 2.0), (2.0, 2.0), (3.0, 0.5)]));
    }

    /// A frequency must be at least the requirement: the message says ≥, an error's says ≤.
    #[test]
    fn infeasible_requirements_print_their_relation() {
        let low = |s: f64| Ok(s);
        let e = smallest_feasible(&low, Metric::NaturalFrequency(1), 10.0, (0.5, 2.0), 1e-3)
            .unwrap_err()
            .to_string();
        assert!(e.contains("f1 ≥ 10"), "{e}");
        let e = smallest_feasible(
            &low,
            Metric::PeakError(Component::Norm),
            0.1,
            (0.5, 2.0),
            1e-3,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("peak_error ≤ 0.1"), "{e}");
    }
}
