//! `flexrobot sweep`: tolerance and worst-case studies over parameter intervals ([`flexrobot::study`]).

use super::common::{
    Failure, bad, emit, emit_json, failed, load, note, output_path, plot_path, progress_bar,
    read_text, write_whole,
};
use super::maneuver::{ManeuverArgs, study_failure};
use flexrobot::output::{OutputKind, OutputPath};
use flexrobot::plot::ScatterPanel;
use flexrobot::study::{Design, Metric, Parameter, Sample, Sampling, StudyError, SweepResult};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The parameters, metrics and examples, for `--help`.
pub const EXAMPLES: &str = "\
PARAMETERS (NAME[@TARGET]=FROM:TO, SI units, angles in rad; TARGET is the joint or flexible link, needed
only when the robot has several candidates):
  zeta_L  mounting roll of the joint carrying a flexible link    zeta_A  tilt (pitch) of a moving joint
  payload payload mass (kg), below  width / thickness  sides of the rectangular section along z / y (m)
  length  beam length (m)           E / density        material (Pa, kg/m³)
  q:JOINT the joint's start position (rad, m if prismatic): a prescribed joint's profile is taken from it
          (--prescribe JOINT=const:0 holds the joint there), another joint starts there at rest; the
          modal metrics hold the joint there
payload@LINK is the mass of the payload the chain beyond LINK's tip carries: the rigid link at the end of
that chain of joints, its inertia scaled with it. With nothing mounted on LINK, a 2 cm solid sphere is added
at its tip. A chain that branches or reaches another flexible link (payload@ that one), or a payload link
without mass, is refused.
METRICS (m unless noted) of the end-point error d = p - p_rigid in world axes (the --end-point against
the undeformed robot at the same joint angles), peak over the run or residual (t >= --residual-from):
  peak_error, residual_error        |d|
  peak_error_h, residual_error_h    |d_xy|, horizontal      peak_error_v, residual_error_v  |d_z|, vertical
  peak_error_x|_y|_z, residual_error_x|_y|_z                one world axis
  peak_out_of_plane, residual_out_of_plane   along the normal of the plane of the rigid end-point path
                                    (|d_z| for a yaw move; a straight path: its vertical plane; none: z)
  peak_tip_v  max |v(L)| of the flexible links, in each link's own (rolled) frame
  settling_time[:BAND] (s, band in m, default 1 mm; `not settled` if the run ends outside the band:
    null with a not_settled flag in JSON, an empty CSV cell)
  f1, f2, ... (Hz, at the maneuver's start pose, gravity off, prescribed joints held)

Examples:
  flexrobot sweep robots/paper_rig_roll0.urdf --param zeta_L=-0.26:0.26 --grid 9 \\
      --prescribe motor=cycloidal:0.3,1 --t-end 2 --metric peak_out_of_plane --metric peak_error \\
      --out sweep.csv --json-file sweep.json --plot sweep.png
  flexrobot sweep robots/paper_rig_roll0.urdf --param zeta_L=-0.1:0.1 --param payload=0:0.2 \\
      --param thickness=0.0018:0.0022 --samples 64 --seed 1 --prescribe motor=cycloidal:0.3,1 --t-end 2 \\
      --metric residual_error --metric f1
  flexrobot sweep robots/elbow_roll_arm.urdf --param q:elbow_roll=0:1.5708 --grid 5 \
      --prescribe base_yaw=cycloidal:1,1 --prescribe elbow_roll=const:0 --prescribe shoulder_pitch=const:0 \
      --prescribe elbow_pitch=const:0 --prescribe wrist_pitch=const:0 --t-end 2 --gravity off \
      --metric peak_error_h --metric f1";

/// Tolerance and worst-case study: vary parameters (mounting roll, tilt, payload, section, length,
/// material) over intervals, simulate a maneuver for each sample in parallel, and report the worst
/// case of each metric with the parameters that cause it.
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES, allow_negative_numbers = true)]
pub struct SweepArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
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
    /// A figure to compute for each sample (repeatable; each is plotted).
    #[arg(long = "metric", value_name = "METRIC", required = true)]
    metrics: Vec<String>,
    /// Write every sample as CSV.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print the samples and the worst cases as JSON on standard output, instead of the summary.
    #[arg(long)]
    json: bool,
    /// Write the samples and the worst cases as JSON to this file (whole or not at all).
    #[arg(long, value_name = "FILE")]
    json_file: Option<PathBuf>,
    /// Plot every metric against each parameter (.png or .svg): one panel per metric, stacked; the x
    /// axis is the parameter, or, when several vary, each parameter normalised to its interval (0 =
    /// FROM, 1 = TO).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Record each sample in this journal as it finishes (created if absent), and take the samples
    /// already in it instead of computing them: a sweep stopped by Ctrl-C or a crash is finished by the
    /// same command. The journal holds only this study's samples (another study's is refused).
    #[arg(long, value_name = "FILE")]
    resume: Option<PathBuf>,
}

/// Runs the command.
pub fn run(a: &SweepArgs) -> Result<(), Failure> {
    let out = output_path("--out", a.out.as_deref(), OutputKind::File)?;
    let json = output_path("--json-file", a.json_file.as_deref(), OutputKind::File)?;
    let plot_out = plot_path(a.plot.as_deref())?;
    let journal = output_path("--resume", a.resume.as_deref(), OutputKind::File)?;
    if journal.as_ref().is_some_and(OutputPath::is_stdout) {
        return Err(bad("--resume -: the journal must be a file"));
    }
    let journal = journal.map(|j| j.path().to_path_buf());
    if let Some(j) = &journal
        && [&a.out, &a.json_file, &a.plot].contains(&&Some(j.clone()))
    {
        return Err(bad(format!(
            "--resume {}: the journal must not be one of the outputs",
            j.display()
        )));
    }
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
    load(&a.robot, a.load)?;
    let source = read_text(&a.robot)?;
    let name = a.robot.display().to_string();
    let design = Design::new_with_loading(
        &source,
        &name,
        &params,
        a.maneuver.maneuver()?,
        &metrics,
        a.maneuver.end_point()?,
        a.load.options(),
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
    let result = match &journal {
        None => design.sweep(&sampling, &report),
        Some(path) => sweep_with_journal(&design, &sampling, path, &report)?,
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let result = result.map_err(study_failure)?;
    if a.json {
        emit_json(&result.to_json())?;
    } else {
        emit(&summary(&result, started.elapsed().as_secs_f64()));
    }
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
    if let Some(out) = &out {
        write_whole(out, result.to_csv().as_bytes())?;
        note(&format!("wrote {}\n", out.path().display()));
    }
    if let Some(out) = &json {
        let text = serde_json::to_string_pretty(&result.to_json())
            .map_err(|e| failed(format!("--json-file: {e}")))?;
        write_whole(out, text.as_bytes())?;
        note(&format!("wrote {}\n", out.path().display()));
    }
    if let Some(out) = &plot_out {
        plot(out.path(), &result, &design)?;
        note(&format!("wrote {}\n", out.path().display()));
    }
    Ok(())
}

/// The sweep with its journal at `path` ([`SweepArgs::resume`]): the samples already in it are taken,
/// the journal is rewritten whole with them (dropping an incomplete last line), and each new sample is
/// appended as it finishes. A journal that cannot be read or written is exit 1 (2 if it is another
/// study's), before the sweep.
fn sweep_with_journal(
    design: &Design,
    sampling: &Sampling,
    path: &Path,
    report: &(dyn Fn(usize, usize) + Sync),
) -> Result<Result<SweepResult, StudyError>, Failure> {
    let named = |e: &dyn std::fmt::Display| format!("--resume {}: {e}", path.display());
    let header = design
        .journal_header(sampling)
        .map_err(|e| bad(named(&e)))?;
    let finished = match std::fs::read_to_string(path) {
        Ok(text) => design
            .read_journal(sampling, &text)
            .map_err(|e| bad(named(&e)))?,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => return Err(failed(named(&e))),
    };
    let mut text = header;
    for (index, sample) in &finished {
        text.push_str(&design.journal_line(*index, sample));
    }
    flexrobot::output::write_atomically(path, |w| w.write_all(text.as_bytes()))
        .map_err(|e| failed(e.to_string()))?;
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(|e| failed(named(&e)))?;
    let file = Mutex::new(file);
    let write_error = Mutex::new(None::<std::io::Error>);
    // One write per line (O_APPEND), so that a crash leaves at most an incomplete last line.
    let record = |index: usize, sample: &Sample| {
        let line = design.journal_line(index, sample);
        let written = match file.lock() {
            Ok(mut f) => f.write_all(line.as_bytes()),
            Err(_) => Ok(()),
        };
        if let (Err(e), Ok(mut slot)) = (written, write_error.lock()) {
            slot.get_or_insert(e);
        }
    };
    if !finished.is_empty() {
        note(&format!(
            "--resume {}: {} samples taken from the journal\n",
            path.display(),
            finished.len()
        ));
    }
    let result = design.sweep_resuming(sampling, &finished, report, &record);
    if let Some(e) = write_error.into_inner().ok().flatten() {
        return Err(failed(named(&e)));
    }
    if let Err(StudyError::Interrupted(_)) = &result {
        note(&format!(
            "--resume {}: the finished samples are kept; the same command finishes the sweep\n",
            path.display()
        ));
    }
    Ok(result)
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
            let value = metric.format_value(v);
            let at: Vec<String> = r
                .parameters
                .iter()
                .zip(&r.parameter_units)
                .zip(&w.values)
                .map(|((p, u), x)| format!("{p} = {x:.6e} {u}"))
                .collect();
            let _ = writeln!(s, "worst {metric}: {value} at {}", at.join(", "));
        }
    }
    for sample in r.samples.iter().filter(|s| s.outcome.is_err()).take(3) {
        if let Err(e) = &sample.outcome {
            let _ = writeln!(s, "failed: {e}");
        }
    }
    s
}

/// `--plot`: one panel per metric, stacked, each metric against every parameter that varies. With
/// one varying parameter the x axis is its value; with several, each is normalised to its interval
/// (0 = FROM, 1 = TO) so that they share the axis. Samples that failed, and values that are not
/// numbers (a settling time that did not settle), are left out and counted in the legend.
fn plot(path: &Path, r: &SweepResult, design: &Design) -> Result<(), Failure> {
    let ok: Vec<(&Vec<f64>, &Vec<f64>)> = r
        .samples
        .iter()
        .filter_map(|s| s.outcome.as_ref().ok().map(|m| (&s.values, m)))
        .collect();
    // Held parameters (FROM = TO) are skipped.
    let varying: Vec<usize> = (0..r.parameters.len())
        .filter(|&i| {
            let range = &r.parameter_ranges[i];
            range.end > range.start
        })
        .collect();
    if varying.is_empty() {
        return Err(failed(
            "--plot: no parameter varies (every interval is a single value)",
        ));
    }
    let single = varying.len() == 1;
    let panels: Vec<ScatterPanel> = r
        .metrics
        .iter()
        .enumerate()
        .map(|(m, metric)| {
            let points: Vec<(&Vec<f64>, f64)> = ok
                .iter()
                .map(|(v, ms)| (*v, ms[m]))
                .filter(|(_, y)| y.is_finite())
                .collect();
            let left_out = ok.len() - points.len();
            let note = if left_out == 0 {
                String::new()
            } else {
                let why = if matches!(metric, Metric::SettlingTime { .. }) {
                    flexrobot::study::NOT_SETTLED
                } else {
                    "not finite"
                };
                format!(" ({left_out} {why}, not drawn)")
            };
            let series = varying
                .iter()
                .map(|&i| {
                    let name = if single {
                        format!("{} samples{note}", points.len())
                    } else {
                        format!("{}{note}", r.parameters[i])
                    };
                    let x = points
                        .iter()
                        .map(|(v, _)| {
                            if single {
                                v[i]
                            } else {
                                r.interval_fraction(i, v[i])
                            }
                        })
                        .collect();
                    (name, x, points.iter().map(|(_, y)| *y).collect())
                })
                .collect();
            ScatterPanel {
                y_label: format!("{metric} ({})", metric.unit()),
                series,
            }
        })
        .filter(|p: &ScatterPanel| {
            let drawn = p.series.iter().all(|(_, x, _)| !x.is_empty());
            if !drawn {
                note(&format!("--plot: no sample has a {} to draw\n", p.y_label));
            }
            drawn
        })
        .collect();
    if panels.is_empty() {
        return Err(failed("--plot: no sample has a value to draw"));
    }
    let x_label = if single {
        let i = varying[0];
        format!("{} ({})", r.parameters[i], r.parameter_units[i])
    } else {
        "parameter, normalised to its interval (0 = from, 1 = to)".to_string()
    };
    let metrics: Vec<String> = r.metrics.iter().map(ToString::to_string).collect();
    let title = format!(
        "{}: {} over {} samples",
        design.nominal().name(),
        metrics.join(", "),
        r.samples.len()
    );
    flexrobot::plot::plot_scatter_panels(path, &title, &x_label, &panels)
        .map_err(|e| failed(format!("--plot: {e}")))
}
