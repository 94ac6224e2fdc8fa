//! Dimension selection: the smallest rectangular section of a flexible link that meets a required
//! figure (an end-point accuracy, a frequency) for a maneuver.

use crate::study::design::{Design, Maneuver};
use crate::study::error::StudyError;
use crate::study::metric::Metric;
use crate::study::parameter::Parameter;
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
    /// `false` if the coarse scan found the metric meeting the requirement at some scale and missing it
    /// at a larger one: the requirement is then not monotone in the section and the answer is only the
    /// smallest feasible scale of the scan's bracket.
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
    // Parameters with placeholder ranges; the nominal sides come from the loaded file.
    let params: Vec<Parameter> = kinds
        .iter()
        .map(|&kind| Parameter {
            kind,
            target: link.map(str::to_string),
            range: 1.0..1.0,
        })
        .collect();
    let design = Design::new(source, source_name, &params, maneuver, &[metric], end_point)?;
    let target = design.parameter_labels()[0].clone();
    let link_name = match link {
        Some(l) => l.to_string(),
        None => design
            .nominal()
            .links()
            .iter()
            .find(|l| l.beam().is_some())
            .map(|l| l.name.clone())
            .unwrap_or_default(),
    };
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
    let feasible = |v: f64| {
        if metric.larger_is_worse() {
            v <= required
        } else {
            v >= required
        }
    };
    // A failed run counts as infeasible (NaN); an interruption ends the search.
    let eval = |s: f64| -> Result<f64, StudyError> {
        match design.evaluate(&values_at(s)) {
            Ok(v) => Ok(v[0]),
            Err(StudyError::Interrupted(e)) => Err(StudyError::Interrupted(e)),
            Err(_) => Ok(f64::NAN),
        }
    };
    // Coarse scan, geometric in the scale.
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
            .unwrap_or_else(|| "every run failed".into());
        return Err(StudyError::Infeasible {
            metric: metric.to_string(),
            required,
            lo,
            hi,
            reason: format!("at the largest scale: {best}"),
        });
    };
    let monotone = scanned[k..].iter().all(|(_, v)| feasible(*v));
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
    let section = sides(b);
    Ok(SizingResult {
        link: link_name,
        scale: b,
        section,
        value: vb,
        beam_mass: density * section[0] * section[1] * length,
        evaluations,
        monotone,
    })
}
