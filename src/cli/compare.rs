//! `flexrobot compare`: one maneuver on several designs, one table ([`flexrobot::study::compare`]).

use super::common::{
    Failure, bad, emit, emit_json, failed, load, note, output_path, plot_path, progress_bar,
    read_text, write_whole,
};
use super::maneuver::{ManeuverArgs, study_failure};
use flexrobot::output::OutputKind;
use flexrobot::study::{Candidate, CompareOptions, Comparison, compare};
use std::path::PathBuf;

/// What the table holds and an example, for `--help`.
pub const EXAMPLES: &str = "\
For each design: the total mass and the mass some moving joint carries; the first natural frequencies
(joints of the maneuver held, the others free, gravity off, as the sweep metric fK); the peak and the
residual end-point error as |d| and per axis of the root frame (x, y, z vertical, and horizontal), where
d = p - p_rigid is the end point against the undeformed robot at the same joint angles; and the peak
|torque| of every moving joint. The designs need not have the same joints: a drive applies to each
design that has its joint (the table's row of driven joints says which), a joint in no design is an
error, and every moving joint not driven is held at 0 unless --free names it.

Example (the elbow-roll wrist against the conventional one, a 1 rad base yaw in 1 s):
  flexrobot compare robots/conventional_wrist_arm.urdf robots/elbow_roll_arm.urdf \\
      --prescribe base_yaw=cycloidal:1,1 --t-end 2 --gravity off --plot compare.png
The same with the roll joint of each design turned by 90 degrees (each design has one of the two):
  ... --prescribe wrist_roll=const:1.5708 --prescribe elbow_roll=const:1.5708";

/// Runs the same maneuver on several designs and prints one table: masses, first natural frequencies,
/// peak and residual end-point error per axis, peak joint torques.
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES, allow_negative_numbers = true)]
pub struct CompareArgs {
    /// The robot files, one per design (in the table's column order).
    #[arg(required = true, num_args = 1..)]
    robots: Vec<PathBuf>,
    #[command(flatten)]
    load: super::args::Loading,
    #[command(flatten)]
    maneuver: ManeuverArgs,
    /// Leave this moving joint free (repeatable); every other joint the maneuver does not drive is held
    /// at 0.
    #[arg(long, value_name = "JOINT")]
    free: Vec<String>,
    /// How many first natural frequencies to list.
    #[arg(long, value_name = "N", default_value_t = 2)]
    frequencies: usize,
    /// Plot every design's end-point error over time, overlaid (.png or .svg).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write the end-point error histories as CSV: t, then ee_dx, ee_dy, ee_dz of each design.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(a: &CompareArgs) -> Result<(), Failure> {
    let out = output_path("--out", a.out.as_deref(), OutputKind::File)?;
    let plot_out = plot_path(a.plot.as_deref())?;
    if a.frequencies == 0 {
        return Err(bad("--frequencies 0: list at least one"));
    }
    let candidates = a
        .robots
        .iter()
        .map(|p| {
            load(p, a.load)?;
            Ok(Candidate {
                name: p.display().to_string(),
                source: read_text(p)?,
            })
        })
        .collect::<Result<Vec<_>, Failure>>()?;
    let options = CompareOptions {
        end_point: a.maneuver.end_point()?,
        frequencies: a.frequencies,
        free: a.free.clone(),
        loading: a.load.options(),
    };
    let maneuver = a.maneuver.maneuver()?;
    let bar = progress_bar(&format!(
        "compare: {} designs, {{elapsed}}",
        candidates.len()
    ));
    if let Some(b) = &bar {
        b.enable_steady_tick(std::time::Duration::from_millis(200));
    }
    let result = compare(&candidates, &maneuver, &options);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let result = result.map_err(study_failure)?;
    if a.json {
        emit_json(&result.to_json())?;
    } else {
        emit(&result.to_text());
    }
    if let Some(out) = &out {
        write_whole(out, histories_csv(&result).as_bytes())?;
        note(&format!("wrote {}\n", out.path().display()));
    }
    if let Some(out) = &plot_out {
        result
            .plot(out.path())
            .map_err(|e| failed(format!("--plot: {e}")))?;
        note(&format!("wrote {}\n", out.path().display()));
    }
    Ok(())
}

/// A CSV field: quoted, with quotes doubled, when it holds a comma, a quote or a line break (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `t`, then `ee_dx:NAME, ee_dy:NAME, ee_dz:NAME` per design (m, root frame); the designs share the
/// maneuver's output times.
fn histories_csv(r: &Comparison) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("t");
    for d in &r.designs {
        for axis in ["x", "y", "z"] {
            let _ = write!(s, ",{}", csv_field(&format!("ee_d{axis}:{}", d.name)));
        }
    }
    s.push('\n');
    for (k, t) in r.designs[0].times.iter().enumerate() {
        let _ = write!(s, "{t}");
        for d in &r.designs {
            let e = d.deviations[k];
            let _ = write!(s, ",{},{},{}", e.x, e.y, e.z);
        }
        s.push('\n');
    }
    s
}
