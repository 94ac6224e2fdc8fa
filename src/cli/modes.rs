//! `flexrobot modes`: natural frequencies (Hz), damping ratios and where each mode lives.

use super::args::Gravity;
use super::common::{
    Failure, bad, emit, emit_json, failed, load, modes_failure, note, output_path, plot_path,
    write_whole,
};
use super::pose::{Drift, PoseArgs};
use chain::flexlink::Plane;
use chain::{
    CampbellDiagram, ChainModel, ModalAnalysis, Mode, ModeGroup, ModeMethod, ModeOptions,
    campbell_diagram_until, modal_analysis,
};
use flexrobot::output::{OutputKind, OutputPath};
use std::path::PathBuf;

/// Natural frequencies (Hz), damping ratios and mode shapes about a pose (rest by default) or a steady
/// spin, and in which link and plane each mode lives (kinetic-energy fractions). Joints are held at the
/// pose unless --free.
///
/// The damping ratios of `<flex:damping>` apply to each link's basis modes (the clamped shapes of each
/// plane); the ζ printed is that of each assembled mode of the whole structure, which mixes the links'
/// shapes, joints and motors, so it differs from the ratios in the file (a mode whose energy sits in
/// stiff, lightly damped shapes, or in a free hub, has less). The report gives max |f(x0, u0)|, the
/// operating point's distance from an equilibrium, and warns when it exceeds 1e-6 g.
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES, allow_negative_numbers = true)]
pub struct ModesArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
    /// Spin a joint steadily: JOINT=RAD_PER_S (repeatable).
    #[arg(long, value_name = "JOINT=RAD_PER_S")]
    spin: Vec<String>,
    /// Leave a joint free (repeatable).
    #[arg(long, value_name = "JOINT")]
    free: Vec<String>,
    #[command(flatten)]
    pose: PoseArgs,
    /// Eigenproblem: auto, symmetric (undamped K φ = ω² M φ) or general (first-order A).
    #[arg(long, default_value = "auto", value_name = "auto|symmetric|general")]
    eigen: String,
    #[command(flatten)]
    gravity: Gravity,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Campbell diagram: the frequencies at steady spin speeds JOINT=FROM:TO:STEP (rad/s).
    #[arg(long, value_name = "JOINT=FROM:TO:STEP", allow_hyphen_values = true)]
    sweep_spin: Option<String>,
    /// With --sweep-spin: plot the Campbell diagram (.png or .svg).
    #[arg(long, value_name = "FILE", requires = "sweep_spin")]
    plot: Option<PathBuf>,
    /// With --sweep-spin: write the diagram as CSV (speed, then one column per mode).
    #[arg(long, value_name = "FILE", requires = "sweep_spin")]
    out: Option<PathBuf>,
}

fn group_json(g: &ModeGroup, fraction: f64) -> serde_json::Value {
    match g {
        ModeGroup::Joint { joint } => {
            serde_json::json!({"group": g.to_string(), "joint": joint, "fraction": fraction})
        }
        ModeGroup::Link { link, plane } => serde_json::json!({
            "group": g.to_string(),
            "link": link,
            "plane": match plane { Plane::W => "w", Plane::V => "v" },
            "fraction": fraction,
        }),
        ModeGroup::Twist { link } => serde_json::json!({
            "group": g.to_string(),
            "link": link,
            "plane": "t",
            "fraction": fraction,
        }),
        ModeGroup::Electrical => serde_json::json!({"group": g.to_string(), "fraction": fraction}),
    }
}

impl ModesArgs {
    /// `true` with `--sweep-spin`: one modal analysis per speed, a loop that polls the stop flag.
    pub fn sweeps_spin(&self) -> bool {
        self.sweep_spin.is_some()
    }
}

/// Runs the command.
pub fn run(a: &ModesArgs) -> Result<(), Failure> {
    let outputs = CampbellOutputs {
        csv: output_path("--out", a.out.as_deref(), OutputKind::File)?,
        plot: plot_path(a.plot.as_deref())?,
    };
    let robot = load(&a.robot, a.load)?;
    let model = ChainModel::new(&robot, a.gravity.vector())
        .map_err(|e| bad(format!("{}: {e}", a.robot.display())))?;
    let mut spin = Vec::new();
    for s in &a.spin {
        let (j, w) = s
            .split_once('=')
            .ok_or_else(|| bad(format!("--spin `{s}`: expected JOINT=RAD_PER_S")))?;
        let w: f64 = w
            .trim()
            .parse()
            .ok()
            .filter(|w: &f64| w.is_finite())
            .ok_or_else(|| bad(format!("--spin `{s}`: `{w}` is not a finite number")))?;
        spin.push((j.trim().to_string(), w));
    }
    let method = match a.eigen.as_str() {
        "auto" => ModeMethod::Auto,
        "symmetric" => ModeMethod::Symmetric,
        "general" => ModeMethod::General,
        m => {
            return Err(bad(format!(
                "--eigen `{m}`: expected auto, symmetric or general"
            )));
        }
    };
    let mut op = a.pose.operating_point(&model)?;
    a.pose.settle(&model, &mut op)?;
    let options = ModeOptions {
        operating_point: Some(op),
        spin,
        free: a.free.clone(),
        method,
    };
    if let Some(spec) = &a.sweep_spin {
        return campbell(a, &robot, &model, spec, &options, &outputs);
    }
    let modes = modal_analysis(&model, &options).map_err(modes_failure)?;
    let drift = Drift::new(&modes.state_names, &modes.state_derivative0);
    drift.warn(a.gravity.vector() != [0.0; 3]);
    if a.json {
        let list: Vec<serde_json::Value> = modes
            .modes
            .iter()
            .map(|m| {
                let (g, f) = m.dominant();
                serde_json::json!({
                    "frequency_hz": m.frequency_hz,
                    "damped_frequency_hz": m.damped_frequency_hz,
                    "damping_ratio": m.damping_ratio,
                    "rigid_body": m.rigid_body,
                    "kind": kind(m),
                    "eigenvalue": [m.eigenvalue.re, m.eigenvalue.im],
                    "dominant": group_json(g, f),
                    "energy": m.energy.iter().map(|(g, f)| group_json(g, *f)).collect::<Vec<_>>(),
                    "shape": {
                        "re": m.shape.iter().map(|z| z.re).collect::<Vec<_>>(),
                        "im": m.shape.iter().map(|z| z.im).collect::<Vec<_>>(),
                    },
                })
            })
            .collect();
        let v = serde_json::json!({
            "robot": modes.robot,
            "method": format!("{:?}", modes.method).to_lowercase(),
            "coordinates": modes.coordinates,
            "equilibrium": drift.json(),
            "modes": list,
        });
        emit_json(&v)?;
    } else {
        emit(&table(&modes, &drift));
    }
    Ok(())
}

/// What a mode is: `vibration` (a complex pair, or a real ω² > 0 of the symmetric path), `rigid_body`
/// (λ = 0), `overdamped` (a real λ < 0: a decay without oscillation) or `divergent` (a real λ > 0).
fn kind(m: &Mode) -> &'static str {
    if m.rigid_body {
        "rigid_body"
    } else if m.is_real() && m.eigenvalue.re < 0.0 {
        "overdamped"
    } else if m.is_real() {
        "divergent"
    } else {
        "vibration"
    }
}

/// An energy fraction as a percentage with one decimal. The share of a group moving against an
/// inertially coupled one can come out slightly below zero; it is shown as 0.0, never -0.0.
fn percent(fraction: f64) -> String {
    format!("{:.1}", (100.0 * fraction).max(0.0) + 0.0)
}

/// The text report: a header, the distance from equilibrium, and one row per mode.
fn table(modes: &ModalAnalysis, drift: &Drift) -> String {
    let mut s = format!(
        "{}: {} modes ({:?} eigenproblem; coordinates {})\n",
        modes.robot,
        modes.modes.len(),
        modes.method,
        modes.coordinates.join(", ")
    );
    s.push_str(&drift.line());
    s.push_str(
        "ζ: damping ratio of each assembled mode (<flex:damping> gives the links' basis modes' ratios)\n",
    );
    s.push_str("   #       f (Hz)        ζ  lives in\n");
    for (k, m) in modes.modes.iter().enumerate() {
        let (g, f) = m.dominant();
        let second = m
            .energy
            .get(1)
            .filter(|(_, f)| *f > 0.01)
            .map(|(g, f)| format!(", {g} {} %", percent(*f)))
            .unwrap_or_default();
        let lives = format!("{g} {} %{second}", percent(f));
        let row = match kind(m) {
            "overdamped" => format!(
                "{:>4}   overdamped, λ = {:.5e} 1/s (time constant {:.5e} s)  {lives}\n",
                k + 1,
                m.eigenvalue.re,
                -1.0 / m.eigenvalue.re
            ),
            "divergent" => format!(
                "{:>4}   divergent, λ = +{:.5e} 1/s (unstable)  {lives}\n",
                k + 1,
                m.eigenvalue.re
            ),
            other => format!(
                "{:>4} {:>12.5} {:>8.4}  {lives}{}\n",
                k + 1,
                m.frequency_hz,
                m.damping_ratio,
                if other == "rigid_body" {
                    " (rigid body)"
                } else {
                    ""
                }
            ),
        };
        s.push_str(&row);
    }
    s
}

/// `flexrobot modes --help` examples.
pub const EXAMPLES: &str = "\
Examples:
  flexrobot modes robots/paper_rig_roll15.urdf                 # hub held: the beam's clamped modes
  flexrobot modes robots/paper_rig_roll15.urdf --free motor    # hub free (with its motor's inertia)
  flexrobot modes robots/elbow_roll_arm.urdf --at rolled.json --from-equilibrium   # forearm rolled 90°
  flexrobot modes robots/paper_rig_roll0.urdf --q 0,0.01,0,0,0 --eigen general --json
  flexrobot modes robots/rotating_beam.urdf --spin hub_joint=4 --gravity off --json
  flexrobot modes robots/rotating_beam.urdf --sweep-spin hub_joint=0:10:0.5 --gravity off \\
      --plot campbell.png --out campbell.csv   # Campbell diagram
where rolled.json is {\"q\": {\"elbow_roll\": 1.5708}} (any coordinate not named stays 0).";

/// The checked `--out` and `--plot` of a Campbell diagram.
struct CampbellOutputs {
    csv: Option<OutputPath>,
    plot: Option<OutputPath>,
}

/// `--sweep-spin JOINT=FROM:TO:STEP`: the Campbell diagram, printed, and written as CSV and a plot.
fn campbell(
    a: &ModesArgs,
    robot: &chain::RobotDescription,
    model: &ChainModel,
    spec: &str,
    options: &ModeOptions,
    outputs: &CampbellOutputs,
) -> Result<(), Failure> {
    let usage = || {
        bad(format!(
            "--sweep-spin `{spec}`: expected JOINT=FROM:TO:STEP (rad/s), e.g. hub_joint=0:10:0.5"
        ))
    };
    let (joint, range) = spec.split_once('=').ok_or_else(usage)?;
    let parts: Vec<f64> = range
        .split(':')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| usage())?;
    let [from, to, step] = parts[..] else {
        return Err(usage());
    };
    if !(from.is_finite() && to.is_finite() && step.is_finite() && step > 0.0 && to >= from) {
        return Err(bad(format!(
            "--sweep-spin `{spec}`: need FROM <= TO and STEP > 0, all finite"
        )));
    }
    // Counted in f64 and bounded before the conversion: a tiny STEP or a huge range would saturate the
    // integer count.
    let count = ((to - from) / step + 1e-9).floor() + 1.0;
    if count > 10_000.0 {
        let count = if count < 1e12 {
            format!("{count:.0}")
        } else {
            format!("{count:.1e}")
        };
        return Err(bad(format!(
            "--sweep-spin `{spec}`: {count} speeds; at most 10000"
        )));
    }
    let n = count as usize;
    let speeds: Vec<f64> = (0..n).map(|k| from + k as f64 * step).collect();
    let d = campbell_diagram_until(model, joint.trim(), &speeds, options, || {
        flexrobot::interrupt::requested().is_some()
    })
    .map_err(modes_failure)?;
    let m = d.modes();
    if m == 0 {
        return Err(failed("the structure has no vibration modes to plot"));
    }
    let mut csv = String::from("omega (rad/s)");
    for k in 0..m {
        csv.push_str(&format!(",f{} (Hz)", k + 1));
    }
    csv.push('\n');
    for (w, f) in d.speeds.iter().zip(&d.frequencies) {
        csv.push_str(&format!("{w:e}"));
        for x in &f[..m] {
            csv.push_str(&format!(",{x:e}"));
        }
        csv.push('\n');
    }
    if a.json {
        let v = serde_json::json!({
            "robot": robot.name(), "joint": d.joint, "speeds_rad_s": d.speeds,
            "frequencies_hz": d.frequencies, "dominant": d.dominant,
        });
        emit_json(&v)?;
    } else {
        emit(&summary(robot, &d, m));
    }
    if let Some(out) = &outputs.csv {
        write_whole(out, csv.as_bytes())?;
        note(&format!("wrote {}\n", out.path().display()));
    }
    if let Some(out) = &outputs.plot {
        let path = out.path();
        let shown = m.min(8);
        let mut series: Vec<(String, Vec<f64>, Vec<f64>)> = (0..shown)
            .map(|k| {
                (
                    campbell_label(&d, k),
                    d.speeds.clone(),
                    d.frequencies.iter().map(|f| f[k]).collect(),
                )
            })
            .collect();
        // The once-per-revolution excitation line f = Ω/2π.
        series.push((
            "1 × spin, Ω/2π".into(),
            d.speeds.clone(),
            d.speeds.iter().map(|w| w / std::f64::consts::TAU).collect(),
        ));
        flexrobot::plot::plot_xy(
            path,
            &format!("{}: Campbell diagram, spin of `{}`", robot.name(), d.joint),
            "spin speed Ω (rad/s)",
            "natural frequency (Hz)",
            &series,
        )
        .map_err(|e| failed(format!("--plot: {e}")))?;
        note(&format!("wrote {}\n", path.display()));
    }
    Ok(())
}

/// The legend entry of mode `k` in a Campbell diagram: the link and plane (or joint) that holds most of
/// its energy at the highest speed, and its rank, e.g. `forearm w (f1)`.
fn campbell_label(d: &CampbellDiagram, k: usize) -> String {
    match d.dominant_groups.last().and_then(|g| g.get(k)) {
        Some(group) => format!("{} (f{})", group.short_name(), k + 1),
        None => format!("f{}", k + 1),
    }
}

fn summary(robot: &chain::RobotDescription, d: &CampbellDiagram, m: usize) -> String {
    let shown = m.min(6);
    let mut s = format!(
        "{}: Campbell diagram of `{}`, {} speeds, {m} modes (first {shown} shown, Hz)\n  Ω (rad/s)",
        robot.name(),
        d.joint,
        d.speeds.len()
    );
    for k in 0..shown {
        s.push_str(&format!("  {:>10}", format!("f{}", k + 1)));
    }
    s.push('\n');
    for (w, f) in d.speeds.iter().zip(&d.frequencies) {
        s.push_str(&format!("{w:>11.4}"));
        for x in &f[..shown] {
            s.push_str(&format!("  {x:>10.5}"));
        }
        s.push('\n');
    }
    s
}
