//! `flexrobot size`: the smallest section of a flexible link that meets a requirement
//! ([`flexrobot::study::smallest_section`]).

use super::common::{
    Failure, bad, emit, emit_json, failed, load, note, output_path, read_text, write_whole,
};
use super::maneuver::{ManeuverArgs, study_failure};
use flexrobot::output::OutputKind;
use flexrobot::study::{Metric, SectionScale, StudyError, smallest_section};
use std::path::PathBuf;

/// The search and an example, for `--help`.
pub const EXAMPLES: &str = "\
Finds the smallest scale s in --bounds of the nominal rectangular section (thickness, width or both) for
which --metric meets --require (≤ for errors and times, ≥ for frequencies), by a coarse scan of 9 scales
then bisection.

Example:
  flexrobot size robots/paper_rig_roll0.urdf --scale thickness --bounds 0.5:4 \\
      --prescribe motor=cycloidal:0.3,1 --t-end 2 --metric peak_error --require 0.02";

/// Dimension selection: the smallest rectangular section of a flexible link that meets a required
/// end-point accuracy (or frequency) for a maneuver.
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES, allow_negative_numbers = true)]
pub struct SizeArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
    /// The flexible link to size (default: the only one).
    #[arg(long)]
    link: Option<String>,
    /// Which sides scale: thickness (along y), width (along z) or both.
    #[arg(long, value_enum, default_value_t = ScaleArg::Thickness)]
    scale: ScaleArg,
    /// Scale factors on the nominal section to search: LO:HI.
    #[arg(long, default_value = "0.25:4")]
    bounds: String,
    #[command(flatten)]
    maneuver: ManeuverArgs,
    /// The requirement's metric (as in `sweep`).
    #[arg(long, value_name = "METRIC")]
    metric: String,
    /// The required value: the metric must be at most this (errors, times) or at least this (frequencies).
    #[arg(long, value_name = "VALUE")]
    require: f64,
    /// Relative width of the final bracket on the scale.
    #[arg(long, default_value_t = 1e-3)]
    tolerance: f64,
    /// Print the result as JSON on standard output, instead of the sentence.
    #[arg(long)]
    json: bool,
    /// Write the result as JSON to this file (whole or not at all).
    #[arg(long, value_name = "FILE")]
    json_file: Option<PathBuf>,
}

/// Which sides of the section scale.
#[derive(clap::ValueEnum, Debug, Clone, Copy)]
pub enum ScaleArg {
    Thickness,
    Width,
    Both,
}

/// Runs the command.
pub fn run(a: &SizeArgs) -> Result<(), Failure> {
    let json = output_path("--json-file", a.json_file.as_deref(), OutputKind::File)?;
    let (lo, hi) = a
        .bounds
        .split_once(':')
        .and_then(|(l, h)| Some((l.trim().parse().ok()?, h.trim().parse().ok()?)))
        .ok_or_else(|| {
            bad(format!(
                "--bounds `{}`: expected LO:HI, e.g. 0.5:4",
                a.bounds
            ))
        })?;
    let metric = Metric::parse(&a.metric).map_err(|e| bad(format!("--metric {e}")))?;
    if !(a.require.is_finite() && a.require > 0.0) {
        // Every metric is a magnitude (an error, a time, a frequency).
        return Err(bad(format!(
            "--require {}: must be positive and finite ({metric} is a magnitude)",
            a.require
        )));
    }
    load(&a.robot, a.load)?;
    let source = read_text(&a.robot)?;
    let scale = match a.scale {
        ScaleArg::Thickness => SectionScale::Thickness,
        ScaleArg::Width => SectionScale::Width,
        ScaleArg::Both => SectionScale::Both,
    };
    let started = std::time::Instant::now();
    let r = smallest_section(
        &source,
        &a.robot.display().to_string(),
        a.link.as_deref(),
        scale,
        (lo, hi),
        a.require,
        metric,
        a.maneuver.maneuver()?,
        a.maneuver.end_point()?,
        a.tolerance,
        a.load.options(),
    )
    .map_err(|e| match e {
        StudyError::Infeasible { .. } => failed(e.to_string()),
        e => study_failure(e),
    })?;
    let sentence = format!(
        "smallest section of `{}` meeting {metric} {} {:e} {}: {:.4e} m (along y) x {:.4e} m (along z), scale {:.4} of nominal, beam mass {:.4} kg; {metric} = {} ({} runs in {:.1} s{})\n",
        r.link,
        if metric.larger_is_worse() {
            "≤"
        } else {
            "≥"
        },
        a.require,
        metric.unit(),
        r.section[0],
        r.section[1],
        r.scale,
        r.beam_mass,
        metric.format_value(r.value),
        r.evaluations.len(),
        started.elapsed().as_secs_f64(),
        if r.monotone {
            ""
        } else {
            "; WARNING: the metric is not monotone in the scale over the bounds"
        }
    );
    let evaluations: Vec<serde_json::Value> = r
        .evaluations
        .iter()
        .map(|(s, v)| {
            let mut e = serde_json::json!({"scale": s, "value": v});
            if metric.is_not_settled(*v) {
                e["not_settled"] = serde_json::json!(true);
            }
            e
        })
        .collect();
    let v = serde_json::json!({
        "link": r.link, "scale": r.scale, "section_m": r.section, "value": r.value,
        "metric": metric.to_string(), "unit": metric.unit(), "required": a.require,
        "relation": if metric.larger_is_worse() { "≤" } else { "≥" },
        "beam_mass_kg": r.beam_mass, "monotone": r.monotone,
        "evaluations": evaluations,
    });
    if a.json {
        emit_json(&v)?;
    } else {
        emit(&sentence);
    }
    if let Some(out) = &json {
        let text = serde_json::to_string_pretty(&v).map_err(|e| failed(e.to_string()))?;
        write_whole(out, text.as_bytes())?;
        note(&format!("wrote {}\n", out.path().display()));
    }
    Ok(())
}
