//! `flexrobot sweep` (tolerance and worst-case studies) and `flexrobot size` (dimension selection).

use crate::{Failure, bad, check_plot_path, emit, failed, note, progress_bar};
use chain::Profile;
use flexrobot::study::{
    Design, EndPoint, Maneuver, ManeuverDrive, Metric, Parameter, Sampling, SectionScale,
    StudyError, SweepResult, smallest_section,
};
use std::path::{Path, PathBuf};

pub const SWEEP_EXAMPLES: &str = "\
PARAMETERS (NAME[@TARGET]=FROM:TO, SI units, angles in rad; TARGET is the joint or flexible link, needed
only when the robot has several candidates):
  zeta_L  mounting roll of the joint carrying a flexible link    zeta_A  tilt (pitch) of a moving joint
  payload tip payload mass (kg)     width / thickness  sides of the rectangular section along z / y (m)
  length  beam length (m)           E / density        material (Pa, kg/m³)
METRICS: peak_error, residual_error (t >= --residual-from), peak_out_of_plane (m), settling_time[:BAND]
(s, band in m, default 1 mm), f1, f2, ... (Hz, at rest, prescribed joints held).
The end-point error is |p - p_rigid|: the end point against the undeformed robot at the same joint angles.

Examples:
  flexrobot sweep robots/paper_rig_roll0.urdf --param zeta_L=-0.26:0.26 --grid 9 \\
      --maneuver motor=cycloidal:0.3,1 --t-end 2 --metric peak_out_of_plane --metric peak_error \\
      --out sweep.csv --json sweep.json --plot sweep.png
  flexrobot sweep robots/paper_rig_roll0.urdf --param zeta_L=-0.1:0.1 --param payload=0:0.2 \\
      --param thickness=0.0018:0.0022 --samples 64 --seed 1 --maneuver motor=cycloidal:0.3,1 --t-end 2 \\
      --metric residual_error --metric f1";

pub const SIZE_EXAMPLES: &str = "\
Finds the smallest scale s in --bounds of the nominal rectangular section (thickness, width or both) for
which --metric meets --require (<= for errors and times, >= for frequencies), by a coarse scan of 9 scales
then bisection.

Example:
  flexrobot size robots/paper_rig_roll0.urdf --scale thickness --bounds 0.5:4 \\
      --maneuver motor=cycloidal:0.3,1 --t-end 2 --metric peak_error --require 0.02";

/// The maneuver options shared by `sweep` and `size`.
#[derive(clap::Args, Debug)]
pub struct ManeuverArgs {
    /// Prescribe a joint's motion: JOINT=PROFILE (repeatable; profiles as in `simulate`).
    #[arg(long, alias = "prescribe", value_name = "JOINT=PROFILE")]
    maneuver: Vec<String>,
    /// Drive a joint with a torque (N·m) or force (N): JOINT=PROFILE (repeatable).
    #[arg(long, value_name = "JOINT=PROFILE")]
    torque: Vec<String>,
    /// Drive a DC-motor joint with a voltage (V): JOINT=PROFILE (repeatable).
    #[arg(long, value_name = "JOINT=PROFILE")]
    voltage: Vec<String>,
    /// Duration of each run (s).
    #[arg(long, value_name = "T")]
    t_end: f64,
    /// Residual metrics look at t >= this time (s); default half of --t-end.
    #[arg(long, value_name = "T")]
    residual_from: Option<f64>,
    /// Gravity along −z (9.81 m/s²), or none.
    #[arg(long, value_enum, default_value_t = crate::OnOff::On)]
    gravity: crate::OnOff,
    /// DOP853 relative tolerance.
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// The point whose accuracy counts: tip:LINK (a flexible link's tip) or origin:LINK; default the last
    /// link (its tip if flexible).
    #[arg(long, value_name = "tip:LINK|origin:LINK")]
    end_point: Option<String>,
}

impl ManeuverArgs {
    fn maneuver(&self) -> Result<Maneuver, Failure> {
        let mut drives = Vec::new();
        for (option, specs) in [
            ("maneuver", &self.maneuver),
            ("torque", &self.torque),
            ("voltage", &self.voltage),
        ] {
            for spec in specs {
                let (joint, profile) = spec.split_once('=').ok_or_else(|| {
                    bad(format!(
                        "--{option} `{spec}`: expected JOINT=PROFILE, e.g. motor=cycloidal:0.3,1"
                    ))
                })?;
                let p =
                    Profile::parse(profile).map_err(|e| bad(format!("--{option} {spec}: {e}")))?;
                let drive = match option {
                    "maneuver" => ManeuverDrive::Prescribed(p),
                    "torque" => ManeuverDrive::Torque(p),
                    _ => ManeuverDrive::Voltage(p),
                };
                drives.push((joint.trim().to_string(), drive));
            }
        }
        if drives.is_empty() {
            return Err(bad(
                "no maneuver: give --maneuver JOINT=PROFILE (or --torque / --voltage)",
            ));
        }
        let mut m = Maneuver::new(self.t_end, drives);
        m.residual_from = self.residual_from;
        m.gravity = self.gravity.vector();
        m.rtol = self.rtol;
        m.atol = self.rtol * 1e-2;
        Ok(m)
    }

    fn end_point(&self) -> Result<EndPoint, Failure> {
        match self.end_point.as_deref() {
            None => Ok(EndPoint::Auto),
            Some(s) => match s.split_once(':') {
                Some(("tip", l)) => Ok(EndPoint::Tip(l.to_string())),
                Some(("origin", l)) => Ok(EndPoint::Origin(l.to_string())),
                _ => Err(bad(format!(
                    "--end-point `{s}`: expected tip:LINK or origin:LINK"
                ))),
            },
        }
    }
}

/// `flexrobot sweep`.
#[derive(clap::Args, Debug)]
#[command(after_long_help = SWEEP_EXAMPLES)]
pub struct SweepArgs {
    /// The robot file.
    robot: PathBuf,
    /// A parameter and its interval: NAME[@TARGET]=FROM:TO (repeatable).
    #[arg(
        long = "param",
        value_name = "NAME=FROM:TO",
        required = true,
        allow_hyphen_values = true
    )]
    params: Vec<String>,
    /// Latin-hypercube samples (seeded); the default design, 32 samples.
    #[arg(long, conflicts_with = "grid")]
    samples: Option<usize>,
    /// A full grid with this many values per parameter, bounds included.
    #[arg(long, value_name = "PER_AXIS")]
    grid: Option<usize>,
    /// Plain Monte-Carlo sampling instead of a Latin hypercube.
    #[arg(long, requires = "samples")]
    monte_carlo: bool,
    /// Random seed of the sampling.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[command(flatten)]
    maneuver: ManeuverArgs,
    /// A figure to compute for each sample (repeatable; the first is plotted).
    #[arg(long = "metric", value_name = "METRIC", required = true)]
    metrics: Vec<String>,
    /// Write every sample as CSV.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write the samples and the worst cases as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Plot the first metric against each parameter (.png or .svg).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

fn study_failure(e: StudyError) -> Failure {
    match e {
        StudyError::Simulation { .. } | StudyError::Modes { .. } => failed(e.to_string()),
        _ => bad(e.to_string()),
    }
}

fn read(path: &Path) -> Result<String, Failure> {
    std::fs::read_to_string(path).map_err(|e| bad(format!("{}: {e}", path.display())))
}

pub fn sweep(a: &SweepArgs) -> Result<(), Failure> {
    check_plot_path(a.plot.as_deref())?;
    let params = a
        .params
        .iter()
        .map(|s| Parameter::parse(s).map_err(|e| bad(format!("--param {e}"))))
        .collect::<Result<Vec<_>, _>>()?;
    let metrics = a
        .metrics
        .iter()
        .map(|s| Metric::parse(s).map_err(|e| bad(format!("--metric {e}"))))
        .collect::<Result<Vec<_>, _>>()?;
    let sampling = match (a.grid, a.samples) {
        (Some(per_axis), _) => Sampling::Grid { per_axis },
        (None, samples) if a.monte_carlo => Sampling::MonteCarlo {
            samples: samples.unwrap_or(32),
            seed: a.seed,
        },
        (None, samples) => Sampling::LatinHypercube {
            samples: samples.unwrap_or(32),
            seed: a.seed,
        },
    };
    let source = read(&a.robot)?;
    let name = a.robot.display().to_string();
    let design = Design::new(
        &source,
        &name,
        &params,
        a.maneuver.maneuver()?,
        &metrics,
        a.maneuver.end_point()?,
    )
    .map_err(study_failure)?;
    let bar = progress_bar("sweep [{bar:40}] {pos}/{len} samples, {elapsed} (eta {eta})");
    let report = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let started = std::time::Instant::now();
    let result = design.sweep(&sampling, &report).map_err(study_failure)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    emit(&summary(&result, started.elapsed().as_secs_f64()));
    if result.failures() == result.samples.len() {
        let first = result
            .samples
            .first()
            .and_then(|s| s.outcome.as_ref().err());
        return Err(failed(format!(
            "every sample failed; the first: {}",
            first.map_or("(none)", String::as_str)
        )));
    }
    if let Some(path) = &a.out {
        write_whole(path, result.to_csv().as_bytes())?;
        note(&format!("wrote {}\n", path.display()));
    }
    if let Some(path) = &a.json {
        let text = serde_json::to_string_pretty(&result.to_json())
            .map_err(|e| failed(format!("--json: {e}")))?;
        write_whole(path, text.as_bytes())?;
        note(&format!("wrote {}\n", path.display()));
    }
    if let Some(path) = &a.plot {
        plot(path, &result, &design)?;
        note(&format!("wrote {}\n", path.display()));
    }
    Ok(())
}

fn summary(r: &SweepResult, elapsed: f64) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} samples in {elapsed:.2} s ({} failed)",
        r.samples.len(),
        r.failures()
    );
    for (m, metric) in r.metrics.iter().enumerate() {
        if let Some(w) = r.worst(m) {
            let v = w.outcome.as_ref().map(|v| v[m]).unwrap_or(f64::NAN);
            let at: Vec<String> = r
                .parameters
                .iter()
                .zip(&r.parameter_units)
                .zip(&w.values)
                .map(|((p, u), x)| format!("{p} = {x:.6e} {u}"))
                .collect();
            let _ = writeln!(
                s,
                "worst {metric}: {v:.6e} {} at {}",
                metric.unit(),
                at.join(", ")
            );
        }
    }
    for sample in r.samples.iter().filter(|s| s.outcome.is_err()).take(3) {
        if let Err(e) = &sample.outcome {
            let _ = writeln!(s, "failed: {e}");
        }
    }
    s
}

fn plot(path: &Path, r: &SweepResult, design: &Design) -> Result<(), Failure> {
    let metric = r.metrics[0];
    let ok: Vec<(&Vec<f64>, f64)> = r
        .samples
        .iter()
        .filter_map(|s| s.outcome.as_ref().ok().map(|v| (&s.values, v[0])))
        .filter(|(_, v)| v.is_finite())
        .collect();
    // One scatter per parameter that varies, metric on the y axis; held parameters are skipped.
    let varying: Vec<usize> = (0..r.parameters.len())
        .filter(|&i| {
            let first = ok.first().map(|(v, _)| v[i]);
            ok.iter().any(|(v, _)| Some(v[i]) != first)
        })
        .collect();
    let series: Vec<(String, Vec<f64>, Vec<f64>)> = if varying.len() == 1 {
        let i = varying[0];
        vec![(
            format!("{} samples", ok.len()),
            ok.iter().map(|(v, _)| v[i]).collect(),
            ok.iter().map(|(_, m)| *m).collect(),
        )]
    } else {
        // Several parameters: each on its own normalised axis, 0 = FROM, 1 = TO.
        varying
            .iter()
            .map(|&i| {
                let (lo, hi) = ok
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (v, _)| {
                        (a.min(v[i]), b.max(v[i]))
                    });
                (
                    r.parameters[i].clone(),
                    ok.iter().map(|(v, _)| (v[i] - lo) / (hi - lo)).collect(),
                    ok.iter().map(|(_, m)| *m).collect(),
                )
            })
            .collect()
    };
    let x_label = if varying.len() == 1 {
        let i = varying[0];
        format!("{} ({})", r.parameters[i], r.parameter_units[i])
    } else {
        "parameter, normalised to its interval (0 = from, 1 = to)".to_string()
    };
    let title = format!(
        "{}: {metric} over {} samples",
        design.nominal().name,
        r.samples.len()
    );
    flexrobot::plot::plot_scatter(
        path,
        &title,
        &x_label,
        &format!("{metric} ({})", metric.unit()),
        &series,
    )
    .map_err(|e| failed(format!("--plot: {e}")))
}

/// Writes `bytes` to a temporary file beside `path`, then renames it: the file is whole or absent.
fn write_whole(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    flexrobot::plot::write_atomically(path, bytes).map_err(|e| failed(e.to_string()))
}

/// `flexrobot size`.
#[derive(clap::Args, Debug)]
#[command(after_long_help = SIZE_EXAMPLES)]
pub struct SizeArgs {
    /// The robot file.
    robot: PathBuf,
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
    /// Write the result as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy)]
pub enum ScaleArg {
    Thickness,
    Width,
    Both,
}

pub fn size(a: &SizeArgs) -> Result<(), Failure> {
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
    let source = read(&a.robot)?;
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
    )
    .map_err(|e| match e {
        StudyError::Infeasible { .. } => failed(e.to_string()),
        e => study_failure(e),
    })?;
    emit(&format!(
        "smallest section of `{}` meeting {metric} {} {:e} {}: {:.4e} m (along y) x {:.4e} m (along z), scale {:.4} of nominal, beam mass {:.4} kg; {metric} = {:.6e} {} ({} runs in {:.1} s{})\n",
        r.link,
        if metric.larger_is_worse() { "<=" } else { ">=" },
        a.require,
        metric.unit(),
        r.section[0],
        r.section[1],
        r.scale,
        r.beam_mass,
        r.value,
        metric.unit(),
        r.evaluations.len(),
        started.elapsed().as_secs_f64(),
        if r.monotone {
            ""
        } else {
            "; WARNING: the metric is not monotone in the scale over the bounds"
        }
    ));
    if let Some(path) = &a.json {
        let v = serde_json::json!({
            "link": r.link, "scale": r.scale, "section_m": r.section, "value": r.value,
            "metric": metric.to_string(), "unit": metric.unit(), "required": a.require,
            "beam_mass_kg": r.beam_mass, "monotone": r.monotone,
            "evaluations": r.evaluations.iter().map(|(s, v)| serde_json::json!({"scale": s, "value": v})).collect::<Vec<_>>(),
        });
        let text = serde_json::to_string_pretty(&v).map_err(|e| failed(e.to_string()))?;
        write_whole(path, text.as_bytes())?;
        note(&format!("wrote {}\n", path.display()));
    }
    Ok(())
}
