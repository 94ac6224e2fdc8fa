//! The `flexrobot` command line: the library's jobs for people who don't write Rust.
//!
//! Exit codes: 0 success, 2 bad input (a robot file that does not load, bad arguments), 1 other failure.

use chain::{
    ChainModel, ChainWorkspace, Drive, Method, OutputTimes, Profile, Signal, Simulation,
    SimulationError, SimulationOptions, Trajectory,
};
use clap::{Parser, Subcommand, ValueEnum};
use flexrobot::info::RobotInfo;
use std::io::{IsTerminal, Write as _};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

mod cli;

/// Model, simulate and linearize robots with flexible links.
#[derive(Parser, Debug)]
#[command(name = "flexrobot", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// No progress bars and no "wrote FILE" notes (results and errors still print).
    #[arg(long, short, global = true)]
    quiet: bool,
}

/// `--quiet`, set once from the command line.
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// `true` under `--quiet`.
fn quiet() -> bool {
    QUIET.load(std::sync::atomic::Ordering::Relaxed)
}

/// `--plot FILE` must end in `.png` or `.svg`; checked before any long computation.
fn check_plot_path(p: Option<&Path>) -> Result<(), Failure> {
    match p {
        Some(p)
            if !matches!(
                p.extension()
                    .map(|e| e.to_string_lossy().to_ascii_lowercase())
                    .as_deref(),
                Some("png" | "svg")
            ) =>
        {
            Err(bad(format!(
                "--plot {}: the extension must be .png or .svg",
                p.display()
            )))
        }
        _ => Ok(()),
    }
}

/// Prints a "wrote FILE" note unless `--quiet`.
fn note(text: &str) {
    if !quiet() {
        emit(text);
    }
}

/// A progress bar on stderr when it is a terminal and not `--quiet`; `None` otherwise. `unit` names
/// what is counted (the template shows position/length).
fn progress_bar(template: &str) -> Option<indicatif::ProgressBar> {
    if quiet() || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    Some(bar)
}

/// Gravity along −z of the robot's root frame (9.81 m/s²), or none.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
enum OnOff {
    /// g = [0, 0, −9.81] m/s² in the root frame (z up).
    On,
    /// No gravity.
    Off,
}

/// The adaptive integrator of `simulate`.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
enum Integrator {
    /// DOP853: explicit, order 8; the fastest for non-stiff runs at tight tolerances.
    Dop853,
    /// RODAS4: a Rosenbrock method, order 4, L-stable; for stiff runs (a motor current with inductance,
    /// stiff modes not excited) at loose tolerances.
    Rodas,
    /// EXPRB43: an exponential Rosenbrock method, order 4; integrates each step's linearisation exactly,
    /// so lightly damped modes ringing for the whole run do not limit its step (long runs of flexible
    /// links, prescribed or slowly varying hub motion).
    #[value(alias = "exprb43")]
    Exponential,
}

impl OnOff {
    fn vector(self) -> [f64; 3] {
        match self {
            OnOff::On => [0.0, 0.0, -9.81],
            OnOff::Off => [0.0; 3],
        }
    }
}

const SIMULATE_EXAMPLES: &str = "\
Profiles (PROFILE):
  const:VALUE                 VALUE at all times
  step:VALUE                  0 before t = 0, VALUE from t = 0
  cycloidal:ANGLE,DURATION    rest-to-rest cycloid through ANGLE in DURATION s, then held
  quintic:ANGLE,DURATION      rest-to-rest quintic 10τ³ − 15τ⁴ + 6τ⁵, then held
  spinup:OMEGA,DURATION       rate rising smoothly from 0 to OMEGA rad/s in DURATION s (Kane, Ryan & Banerjee 1987)
  csv:FILE                    natural cubic spline through the rows `t,value` of FILE
A prescribed joint follows its profile exactly (the driving torque is reported); a torque profile is the
joint torque (N·m, or N for a prismatic joint); a voltage profile feeds the joint's DC motor (V). Joints
without a drive are free.

CSV columns (--out): t, q:<joint>..., qd:<joint>..., tip_w:<link>, tip_v:<link> for each flexible link, the
modal coordinates by name (beam.w1, ...), ee_x, ee_y, ee_z (the end-effector link's origin), then
tau:<joint>... (drive torques; for prescribed joints the driving torque) and i:<joint> for voltage-driven
motors.

Examples:
  flexrobot simulate robots/paper_rig_roll15.urdf --t-end 2 --prescribe motor=cycloidal:1.5708,1 --out run.csv
  flexrobot simulate robots/rotating_beam.urdf --t-end 30 --prescribe hub_joint=spinup:6,15 --gravity off \\
      --dt-out 0.05 --out krb.csv --plot krb.png
  flexrobot simulate robots/paper_rig_roll0.urdf --t-end 1 --voltage motor=step:2 --fixed-step 1e-4";

const DYNAMICS_EXAMPLES: &str = "\
VALUES are the coordinates in the order `flexrobot info` lists them, separated by commas or spaces
(quote a space-separated list, or give the values one after another). A missing --q or --qd is zero.

Examples:
  flexrobot dynamics robots/paper_rig_roll15.urdf --q 0.3,0.01,0,0.001,0 --qd 1,0,0,0,0 --qdd 2,0,0,0,0
  flexrobot dynamics robots/paper_rig_roll15.urdf --q \"0.3 0.01 0 0.001 0\" --tau 0.5,0,0,0,0 --json
  flexrobot dynamics robots/ur5.urdf --gravity off";

#[derive(Subcommand, Debug)]
enum Command {
    /// Load and validate a robot file (URDF with the flexrobot extension).
    ///
    /// Exits 0 when the file is valid, 2 with the error (naming the element, link or joint, attribute and
    /// line) when it is not.
    ///
    /// Example: flexrobot check robots/paper_rig_roll15.urdf
    Check {
        /// The robot file.
        robot: PathBuf,
    },
    /// Show a robot's tree, coordinates, masses and each flexible link's natural frequencies.
    ///
    /// Example: flexrobot info robots/elbow_roll_arm.urdf --json
    Info {
        /// The robot file.
        robot: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Simulate a robot from rest (or --q0/--qd0) to --t-end, with prescribed motions, torques or motor
    /// voltages on its joints.
    ///
    /// Integrates with the error-controlled DOP853 method (or fixed-step RK4 with --fixed-step) and writes
    /// the trajectory as CSV (--out) and a plot of the tip deflections (--plot). Prints a summary.
    #[command(after_long_help = SIMULATE_EXAMPLES)]
    Simulate {
        /// The robot file.
        robot: PathBuf,
        /// End time (s); the run starts at t = 0.
        #[arg(long, value_name = "T", allow_negative_numbers = true)]
        t_end: f64,
        /// Prescribe a joint's motion: JOINT=PROFILE (repeatable).
        #[arg(long, value_name = "JOINT=PROFILE")]
        prescribe: Vec<String>,
        /// Drive a joint with a torque (N·m) or force (N): JOINT=PROFILE (repeatable).
        #[arg(long, value_name = "JOINT=PROFILE")]
        torque: Vec<String>,
        /// Feed a joint's DC motor with a voltage (V): JOINT=PROFILE (repeatable).
        #[arg(long, value_name = "JOINT=PROFILE")]
        voltage: Vec<String>,
        /// Gravity (−9.81 m/s² along the root's z) on or off.
        #[arg(long, value_enum, default_value_t = OnOff::On)]
        gravity: OnOff,
        /// Relative tolerance of the adaptive integrator.
        #[arg(
            long,
            value_name = "R",
            default_value_t = 1e-8,
            allow_negative_numbers = true
        )]
        rtol: f64,
        /// Absolute tolerance of the adaptive integrator (rad, m, A).
        #[arg(
            long,
            value_name = "A",
            default_value_t = 1e-10,
            allow_negative_numbers = true
        )]
        atol: f64,
        /// The adaptive integrator.
        #[arg(long, value_enum, default_value_t = Integrator::Dop853)]
        method: Integrator,
        /// Use fixed-step RK4 with this step (s) instead of the adaptive integrator.
        #[arg(
            long,
            value_name = "DT",
            allow_negative_numbers = true,
            conflicts_with = "method"
        )]
        fixed_step: Option<f64>,
        /// Output interval (s) [default: t_end/500].
        #[arg(long, value_name = "DT", allow_negative_numbers = true)]
        dt_out: Option<f64>,
        /// Initial coordinates (comma- or space-separated, nq values) [default: 0].
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
        q0: Vec<String>,
        /// Initial rates (nq values) [default: 0].
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
        qd0: Vec<String>,
        /// Start the flexible links from their static equilibrium under gravity at the joints' t = 0
        /// positions (the modal entries of --q0 are replaced; leave --qd0 zero).
        #[arg(long)]
        from_equilibrium: bool,
        /// The link whose origin is reported as ee_x, ee_y, ee_z [default: the last link in depth-first
        /// order].
        #[arg(long, value_name = "LINK")]
        end_effector: Option<String>,
        /// Stop when a flexible link's tip deflection exceeds RATIO × its length (`off`: never).
        #[arg(long, value_name = "RATIO", default_value = "1")]
        deflection_limit: String,
        /// Write the trajectory as CSV to this file (written whole or not at all).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Plot the tip deflections (or, without flexible links, the joint coordinates) to this .png or
        /// .svg file.
        #[arg(long, value_name = "FILE")]
        plot: Option<PathBuf>,
    },
    /// Print the mass matrix M(q) and bias vector h(q, q̇) at a state, with the inverse-dynamics forces
    /// τ = M q̈ + h (--qdd) or the forward-dynamics accelerations q̈ = M⁻¹(τ − h) (--tau).
    #[command(after_long_help = DYNAMICS_EXAMPLES)]
    Dynamics {
        /// The robot file.
        robot: PathBuf,
        /// Coordinates (rad, m; modal coordinates in m).
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
        q: Vec<String>,
        /// Rates.
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
        qd: Vec<String>,
        /// Accelerations: print the inverse-dynamics forces τ.
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true, conflicts_with = "tau")]
        qdd: Vec<String>,
        /// Generalised forces (N·m, N; zero on modal coordinates): print the accelerations q̈.
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
        tau: Vec<String>,
        /// Gravity on or off.
        #[arg(long, value_enum, default_value_t = OnOff::On)]
        gravity: OnOff,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Linearize a robot about an operating point: A, B, C, D with named states, inputs and outputs.
    ///
    /// States are q then q̇ of the free coordinates, then the currents of voltage-driven motors with
    /// inductance (`q:motor`, `qd:beam.w1`, `i:motor`). Default inputs: each joint's motor voltage
    /// (u:JOINT) if it has a DC motor, else its torque (tau:JOINT); default outputs: joint angles and tip
    /// deflections.
    #[command(after_long_help = cli::linearize::EXAMPLES)]
    Linearize {
        /// The robot file.
        robot: PathBuf,
        /// Operating point: {"q": {COORD: v}, "qd": {COORD: v}, "inputs": {INPUT: v}, "currents": {JOINT: A}}
        /// (default: rest).
        #[arg(long, value_name = "STATE.json")]
        at: Option<PathBuf>,
        /// Coordinates of the operating point, one per coordinate in `flexrobot info` order (instead of
        /// --at's "q").
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
        q: Vec<String>,
        /// Rates of the operating point, one per coordinate.
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
        qd: Vec<String>,
        /// Joint torques of the operating point, one per coordinate (zero on modal coordinates).
        #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
        tau: Vec<String>,
        /// Inputs, comma-separated: tau:JOINT, u:JOINT, f_x|f_y|f_z:LINK, a_base:x|y|z, qdd:JOINT.
        #[arg(long, value_name = "NAMES")]
        inputs: Vec<String>,
        /// Outputs, comma-separated: q:JOINT, qd:JOINT, tip_w|tip_v:LINK, theta_e:LINK, SENSOR,
        /// ee_x|ee_y|ee_z:LINK.
        #[arg(long, value_name = "NAMES")]
        outputs: Vec<String>,
        /// Hold a joint at its operating motion (prescribed; repeatable).
        #[arg(long, value_name = "JOINT")]
        prescribe: Vec<String>,
        /// Also discretize with a zero-order hold of this sample time (s).
        #[arg(long, value_name = "DT")]
        dt: Option<f64>,
        /// Gravity on or off.
        #[arg(long, value_enum, default_value_t = OnOff::On)]
        gravity: OnOff,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Natural frequencies (Hz), damping ratios and mode shapes about rest or a steady spin, and in which
    /// link and plane each mode lives (kinetic-energy fractions). Joints are held unless --free.
    #[command(after_long_help = cli::modes::EXAMPLES)]
    Modes {
        /// The robot file.
        robot: PathBuf,
        /// Spin a joint steadily: JOINT=RAD_PER_S (repeatable).
        #[arg(long, value_name = "JOINT=RAD_PER_S")]
        spin: Vec<String>,
        /// Leave a joint free (repeatable).
        #[arg(long, value_name = "JOINT")]
        free: Vec<String>,
        /// Eigenproblem: auto, symmetric (undamped K φ = ω² M φ) or general (first-order A).
        #[arg(long, default_value = "auto")]
        method: String,
        /// Gravity on or off.
        #[arg(long, value_enum, default_value_t = OnOff::On)]
        gravity: OnOff,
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
    },
    /// Tolerance and worst-case study: vary parameters (mounting roll, tilt, payload, section, length,
    /// material) over intervals, simulate a maneuver for each sample in parallel, and report the worst
    /// case of each metric with the parameters that cause it.
    Sweep(cli::sweep::SweepArgs),
    /// Dimension selection: the smallest rectangular section of a flexible link that meets a required
    /// end-point accuracy (or frequency) for a maneuver.
    Size(cli::sweep::SizeArgs),
    /// Reproduce the paper's Experiments 1 and 2 (LQG with an integral state, 0.3 rad step, ζ_L = 0 and
    /// 15°): print the report, write CSV files and figures like the paper's Figs. 4-7 into DIR.
    #[command(after_long_help = cli::paper::PAPER_HELP)]
    Paper {
        /// The output directory (created if absent).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Simulated time (s).
        #[arg(
            long,
            value_name = "T",
            default_value_t = 4.0,
            allow_negative_numbers = true
        )]
        t_end: f64,
    },
    /// Print the equations of motion M(q) qdd + h(q, qd) = tau symbolically, as text or LaTeX, with chosen
    /// parameters kept as symbols (--keep) and the rest folded to numbers.
    #[command(after_long_help = cli::equations::EXAMPLES)]
    Equations {
        /// The robot file.
        robot: PathBuf,
        /// Print LaTeX (an align environment) instead of text.
        #[arg(long)]
        latex: bool,
        /// Keep a parameter as a symbol: NAME or NAME:TARGET (repeatable; see below).
        #[arg(long, value_name = "PARAM")]
        keep: Vec<String>,
        /// Gravity on or off.
        #[arg(long, value_enum, default_value_t = OnOff::On)]
        gravity: OnOff,
    },
    /// Generate allocation-free Rust or C for the mass matrix, bias and forward dynamics of a robot.
    #[command(after_long_help = cli::codegen::EXAMPLES)]
    Codegen {
        /// The robot file.
        robot: PathBuf,
        /// Target language.
        #[arg(long, value_enum)]
        lang: cli::codegen::CodegenLang,
        /// Output directory (written whole or not at all).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Keep a parameter as a symbol (an input `params` of every function): NAME or NAME:TARGET.
        #[arg(long, value_name = "PARAM")]
        keep: Vec<String>,
        /// Gravity on or off.
        #[arg(long, value_enum, default_value_t = OnOff::On)]
        gravity: OnOff,
    },
}

fn main() -> ExitCode {
    // A panic is a bug, never the user's fault: report it as a failure (exit 1), not Rust's 101.
    std::panic::catch_unwind(run).unwrap_or_else(|_| {
        eprintln!("error: internal error (a bug in flexrobot; please report it with the input that caused it)");
        ExitCode::from(1)
    })
}

/// A failure of a command: the message (printed after `error: `) and its exit code.
struct Failure {
    code: u8,
    message: String,
}

fn bad(message: impl Into<String>) -> Failure {
    Failure {
        code: 2,
        message: message.into(),
    }
}

fn failed(message: impl Into<String>) -> Failure {
    Failure {
        code: 1,
        message: message.into(),
    }
}

/// The options that take a list of numbers.
const VALUE_LISTS: [&str; 6] = ["--q", "--qd", "--qdd", "--tau", "--q0", "--qd0"];

/// `--q -0.1,0` would look like a flag to clap (`allow_negative_numbers` only accepts a single number), so a
/// value list that starts with a minus sign is attached to its option: `--q=-0.1,0`.
fn attach_negative_lists(
    args: impl Iterator<Item = std::ffi::OsString>,
) -> Vec<std::ffi::OsString> {
    let mut out: Vec<std::ffi::OsString> = Vec::new();
    let mut args = args.peekable();
    while let Some(a) = args.next() {
        let is_list_option = a.to_str().is_some_and(|s| VALUE_LISTS.contains(&s));
        let next_is_negative_list = args.peek().and_then(|n| n.to_str()).is_some_and(|n| {
            let mut c = n.chars();
            c.next() == Some('-')
                && c.next().is_some_and(|d| d.is_ascii_digit() || d == '.')
                && n.parse::<f64>().is_err()
        });
        if is_list_option && next_is_negative_list {
            let mut joined = a.clone();
            joined.push("=");
            joined.push(args.next().unwrap_or_default());
            out.push(joined);
        } else {
            out.push(a);
        }
    }
    out
}

/// Prints to stdout; a closed pipe (`| head`) is not an error.
fn emit(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}

fn run() -> ExitCode {
    let cli = match Cli::try_parse_from(attach_negative_lists(std::env::args_os())) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    let result = match cli.command {
        Command::Check { robot } => check(&robot),
        Command::Sweep(a) => cli::sweep::sweep(&a),
        Command::Size(a) => cli::sweep::size(&a),
        Command::Info { robot, json } => info(&robot, json),
        Command::Simulate {
            robot,
            t_end,
            prescribe,
            torque,
            voltage,
            gravity,
            rtol,
            atol,
            method,
            fixed_step,
            dt_out,
            q0,
            qd0,
            from_equilibrium,
            end_effector,
            deflection_limit,
            out,
            plot,
        } => simulate(&SimulateArgs {
            robot,
            t_end,
            prescribe,
            torque,
            voltage,
            gravity,
            rtol,
            atol,
            method,
            fixed_step,
            dt_out,
            q0,
            qd0,
            from_equilibrium,
            end_effector,
            deflection_limit,
            out,
            plot,
        }),
        Command::Dynamics {
            robot,
            q,
            qd,
            qdd,
            tau,
            gravity,
            json,
        } => dynamics(&robot, &q, &qd, &qdd, &tau, gravity, json),
        Command::Linearize {
            robot,
            at,
            q,
            qd,
            tau,
            inputs,
            outputs,
            prescribe,
            dt,
            gravity,
            json,
        } => cli::linearize::run(&cli::linearize::Args {
            robot,
            at,
            q,
            qd,
            tau,
            inputs,
            outputs,
            prescribe,
            dt,
            gravity,
            json,
        }),
        Command::Modes {
            robot,
            spin,
            free,
            method,
            gravity,
            json,
            sweep_spin,
            plot,
            out,
        } => cli::modes::run(&cli::modes::Args {
            robot,
            spin,
            free,
            method,
            gravity,
            json,
            sweep_spin,
            plot,
            out,
        }),
        Command::Paper { out, t_end } => cli::paper::paper(&out, t_end),
        Command::Equations {
            robot,
            latex,
            keep,
            gravity,
        } => cli::equations::run(&robot, latex, &keep, gravity),
        Command::Codegen {
            robot,
            lang,
            out,
            keep,
            gravity,
        } => cli::codegen::run(&robot, lang, &out, &keep, gravity),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

fn load(path: &Path) -> Result<chain::RobotDescription, Failure> {
    chain::from_file(path).map_err(|e| bad(format!("{}: {e}", path.display())))
}

fn check(path: &Path) -> Result<(), Failure> {
    let r = load(path)?;
    emit(&format!(
        "{}: ok: robot `{}`, {} links, {} joints, {} coordinates\n",
        path.display(),
        r.name,
        r.links.len(),
        r.joints.len(),
        r.graph.coordinates().len()
    ));
    Ok(())
}

fn info(path: &Path, json: bool) -> Result<(), Failure> {
    let r = load(path)?;
    let info = RobotInfo::new(&r);
    if json {
        let s = serde_json::to_string_pretty(&info)
            .map_err(|e| failed(format!("cannot write JSON: {e}")))?;
        emit(&format!("{s}\n"));
    } else {
        emit(&info.to_text());
    }
    Ok(())
}

/// Parses a value list (`--q 0.1,0 0.2` or `--q "0.1 0 0.2"`), checking the count against the coordinates.
fn values(option: &str, given: &[String], names: &[String]) -> Result<Option<Vec<f64>>, Failure> {
    if given.is_empty() {
        return Ok(None);
    }
    let mut v = Vec::new();
    for field in given
        .iter()
        .flat_map(|s| s.split(|c: char| c == ',' || c.is_whitespace()))
        .filter(|f| !f.is_empty())
    {
        let x: f64 = field
            .parse()
            .map_err(|_| bad(format!("--{option}: `{field}` is not a number")))?;
        if !x.is_finite() {
            return Err(bad(format!("--{option}: `{field}` is not finite")));
        }
        v.push(x);
    }
    if v.len() != names.len() {
        return Err(bad(format!(
            "--{option} has {} value(s), expected {} (one per coordinate: {})",
            v.len(),
            names.len(),
            names.join(", ")
        )));
    }
    Ok(Some(v))
}

struct SimulateArgs {
    robot: PathBuf,
    t_end: f64,
    prescribe: Vec<String>,
    torque: Vec<String>,
    voltage: Vec<String>,
    gravity: OnOff,
    rtol: f64,
    atol: f64,
    method: Integrator,
    fixed_step: Option<f64>,
    dt_out: Option<f64>,
    q0: Vec<String>,
    qd0: Vec<String>,
    from_equilibrium: bool,
    end_effector: Option<String>,
    deflection_limit: String,
    out: Option<PathBuf>,
    plot: Option<PathBuf>,
}

/// Set-up errors are bad input (exit 2); failures of the run or of writing are exit 1.
fn simulation_failure(e: SimulationError) -> Failure {
    let input = matches!(
        e,
        SimulationError::UnknownJoint { .. }
            | SimulationError::UnknownLink { .. }
            | SimulationError::NoMotor { .. }
            | SimulationError::InvalidOption { .. }
            | SimulationError::InitialState { .. }
            | SimulationError::Controller { .. }
    );
    let message = if let SimulationError::InvalidOption { option, .. } = &e {
        let flag = match *option {
            "t_end" => "--t-end",
            "dt" => "--dt-out",
            "step" => "--fixed-step",
            "rtol" => "--rtol",
            "atol" => "--atol",
            "deflection_limit" => "--deflection-limit",
            other => other,
        };
        format!("{flag}: {e}")
    } else if input {
        e.to_string()
    } else {
        format!("simulation failed: {e}")
    };
    Failure {
        code: if input { 2 } else { 1 },
        message,
    }
}

fn simulate(a: &SimulateArgs) -> Result<(), Failure> {
    // Check what can be checked before the (possibly long) run.
    check_plot_path(a.plot.as_deref())?;
    let robot = load(&a.robot)?;
    let model = ChainModel::new(&robot, a.gravity.vector())
        .map_err(|e| bad(format!("{}: {e}", a.robot.display())))?;
    let mut sim = Simulation::new(&model);
    let mut driven: Vec<(String, &str)> = Vec::new();
    for (option, specs) in [
        ("prescribe", &a.prescribe),
        ("torque", &a.torque),
        ("voltage", &a.voltage),
    ] {
        for spec in specs {
            let (joint, profile) = spec.split_once('=').ok_or_else(|| {
                bad(format!(
                    "--{option} `{spec}`: expected JOINT=PROFILE, e.g. motor=cycloidal:1.57,1"
                ))
            })?;
            let joint = joint.trim();
            if let Some((_, prev)) = driven.iter().find(|(j, _)| j == joint) {
                return Err(bad(format!(
                    "--{option} {spec}: joint `{joint}` already has a drive (--{prev})"
                )));
            }
            let p = Profile::parse(profile).map_err(|e| bad(format!("--{option} {spec}: {e}")))?;
            let drive = match option {
                "prescribe" => Drive::Prescribed(p),
                "torque" => Drive::Torque(Signal::from(p)),
                _ => Drive::Voltage(Signal::from(p)),
            };
            sim.drive(joint, drive)
                .map_err(|e| bad(format!("--{option} {spec}: {e}")))?;
            driven.push((joint.to_string(), option));
        }
    }
    if let Some(link) = &a.end_effector {
        sim.end_effector(link)
            .map_err(|e| bad(format!("--end-effector: {e}")))?;
    }
    let names = &model.coordinate_names;
    let mut options = SimulationOptions::new(a.t_end)
        .method(match a.fixed_step {
            Some(h) => Method::rk4(h),
            None => match a.method {
                Integrator::Dop853 => Method::dop853(a.rtol, a.atol),
                Integrator::Rodas => Method::rodas(a.rtol, a.atol),
                Integrator::Exponential => Method::exponential(a.rtol, a.atol),
            },
        })
        .output(OutputTimes::Even(a.dt_out.unwrap_or(a.t_end / 500.0)));
    options.deflection_limit = match a.deflection_limit.trim() {
        "off" | "none" => None,
        r => Some(r.parse::<f64>().map_err(|_| {
            bad(format!(
                "--deflection-limit: `{r}` is neither a number nor `off`"
            ))
        })?),
    };
    options.q0 = values("q0", &a.q0, names)?;
    options.qd0 = values("qd0", &a.qd0, names)?;
    options.from_static_equilibrium = a.from_equilibrium;
    // Progress on a terminal only, in per mille of the simulated time.
    let bar = progress_bar("simulating [{bar:40}] {percent:>3} % of t_end, {elapsed} (eta {eta})");
    if let Some(b) = bar.clone() {
        b.set_length(1000);
        sim.on_progress(move |f| b.set_position((f * 1000.0).round() as u64));
    }
    let started = std::time::Instant::now();
    let run = sim.run(&options).map_err(simulation_failure);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let run = run?;
    let elapsed = started.elapsed().as_secs_f64();
    drop(sim);
    emit(&summary(&run, elapsed));
    if let Some(path) = &a.out {
        flexrobot::output::write_atomically(path, |w| run.write_csv_to(w))
            .map_err(|e| failed(e.to_string()))?;
        note(&format!(
            "wrote {} ({} rows, {} columns)\n",
            path.display(),
            run.len(),
            run.csv_header().len()
        ));
    }
    if let Some(path) = &a.plot {
        let (series, label): (Vec<(String, Vec<f64>)>, &str) = if run.flexible_links.is_empty() {
            (
                run.joints
                    .iter()
                    .map(|j| (j.clone(), run.column(&format!("q:{j}")).unwrap_or_default()))
                    .collect(),
                "joint coordinate (rad or m)",
            )
        } else {
            (
                run.flexible_links
                    .iter()
                    .flat_map(|l| {
                        ["w", "v"].map(|p| {
                            (
                                format!("{p}(L) of {l}"),
                                run.column(&format!("tip_{p}:{l}")).unwrap_or_default(),
                            )
                        })
                    })
                    .collect(),
                "tip deflection (m)",
            )
        };
        let title = format!(
            "{}: {}",
            run.robot,
            label.split(" (").next().unwrap_or(label)
        );
        flexrobot::plot::plot_time_series(path, &title, &series, &run.times, label)
            .map_err(|e| failed(format!("--plot: {e}")))?;
        note(&format!("wrote {}\n", path.display()));
    }
    Ok(())
}

/// The index and value of the largest |x|.
fn max_abs(x: impl Iterator<Item = f64>) -> (usize, f64) {
    x.enumerate().fold(
        (0, 0.0),
        |m, (k, v)| if v.abs() > m.1.abs() { (k, v) } else { m },
    )
}

fn summary(run: &Trajectory, elapsed: f64) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let n = run.len();
    let t_end = run.times[n - 1];
    let _ = writeln!(
        s,
        "simulated `{}` to t = {t_end} s in {elapsed:.6} s: {n} samples, {} steps ({} rejected), {} evaluations",
        run.robot, run.stats.accepted_steps, run.stats.rejected_steps, run.stats.evaluations
    );
    let _ = writeln!(s, "final state:");
    let width = run
        .coordinate_names
        .iter()
        .map(|c| c.len())
        .max()
        .unwrap_or(1);
    for (c, name) in run.coordinate_names.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {name:<width$}  q = {:>13.6e}  qd = {:>13.6e}",
            run.q[n - 1][c],
            run.qd[n - 1][c]
        );
    }
    for (i, link) in run.flexible_links.iter().enumerate() {
        for (p, plane) in ["w", "v"].iter().enumerate() {
            let (k, v) = max_abs(run.tip_deflections.iter().map(|d| d[i][p]));
            let _ = writeln!(
                s,
                "max |tip {plane}| of `{link}`: {:.4e} m at t = {:.6} s",
                v.abs(),
                run.times[k]
            );
        }
    }
    for (j, joint) in run.joints.iter().enumerate() {
        if run.prescribed[j] {
            let (k, v) = max_abs(run.joint_torques.iter().map(|r| r[j]));
            let _ = writeln!(
                s,
                "max |driving torque| of `{joint}`: {:.4e} N·m (N if prismatic) at t = {:.6} s",
                v.abs(),
                run.times[k]
            );
        }
    }
    s
}

fn dynamics(
    path: &Path,
    q: &[String],
    qd: &[String],
    qdd: &[String],
    tau: &[String],
    gravity: OnOff,
    json: bool,
) -> Result<(), Failure> {
    let robot = load(path)?;
    let model = ChainModel::new(&robot, gravity.vector())
        .map_err(|e| bad(format!("{}: {e}", path.display())))?;
    let names = &model.coordinate_names;
    let nq = model.nq();
    let zeros = || vec![0.0; nq];
    let q = values("q", q, names)?.unwrap_or_else(zeros);
    let qd = values("qd", qd, names)?.unwrap_or_else(zeros);
    let qdd = values("qdd", qdd, names)?;
    let tau = values("tau", tau, names)?;
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let m = chain::mass_matrix(&model, &mut ws, &q).clone();
    let h = chain::bias_forces(&model, &mut ws, &q, &qd).clone();
    // (given, computed) and their labels.
    let result = match (qdd, tau) {
        (Some(a), _) => {
            let t = chain::inverse_dynamics(&model, &mut ws, &q, &qd, &a).clone();
            Some(Solved::Inverse {
                qdd: a,
                tau: t.as_slice().to_vec(),
            })
        }
        (None, Some(t)) => {
            if m.clone().cholesky().is_none() {
                return Err(failed(
                    "the mass matrix is not positive definite at this state (deflections outside the \
                     small-deflection range?)",
                ));
            }
            let a = chain::forward_dynamics(&model, &mut ws, &q, &qd, &t).clone();
            Some(Solved::Forward {
                tau: t,
                qdd: a.as_slice().to_vec(),
            })
        }
        (None, None) => None,
    };
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    if !finite(m.as_slice())
        || !finite(h.as_slice())
        || result.as_ref().is_some_and(|r| {
            let (a, t) = r.pair();
            !finite(a) || !finite(t)
        })
    {
        return Err(failed("a result is not finite at this state"));
    }
    if json {
        let rows: Vec<Vec<f64>> = (0..nq)
            .map(|i| m.row(i).iter().copied().collect())
            .collect();
        let mut v = serde_json::json!({
            "robot": model.name,
            "gravity": gravity == OnOff::On,
            "coordinates": names,
            "q": q,
            "qd": qd,
            "mass_matrix": rows,
            "bias": h.as_slice(),
        });
        if let Some(r) = &result {
            let (a, t) = r.pair();
            v["qdd"] = serde_json::json!(a);
            v["tau"] = serde_json::json!(t);
        }
        let s = serde_json::to_string_pretty(&v)
            .map_err(|e| failed(format!("cannot write JSON: {e}")))?;
        emit(&format!("{s}\n"));
        return Ok(());
    }
    use std::fmt::Write as _;
    let w = names.iter().map(|n| n.len()).max().unwrap_or(1).max(5);
    const CELL: usize = 13;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "robot `{}`, gravity {}, {nq} coordinates",
        model.name,
        if gravity == OnOff::On { "on" } else { "off" }
    );
    let columns = |s: &mut String, heads: &[&str]| {
        let _ = write!(s, "  {:<w$}", "");
        for h in heads {
            let _ = write!(s, " {h:>CELL$}");
        }
        let _ = writeln!(s);
    };
    let _ = writeln!(s, "state:");
    columns(&mut s, &["q", "qd"]);
    for (i, n) in names.iter().enumerate() {
        let _ = writeln!(s, "  {n:<w$} {:>CELL$.6e} {:>CELL$.6e}", q[i], qd[i]);
    }
    let _ = writeln!(s, "mass matrix M(q):");
    let heads: Vec<&str> = names.iter().map(String::as_str).collect();
    columns(&mut s, &heads);
    for (i, n) in names.iter().enumerate() {
        let _ = write!(s, "  {n:<w$}");
        for j in 0..nq {
            let _ = write!(s, " {:>CELL$.6e}", m[(i, j)]);
        }
        let _ = writeln!(s);
    }
    let vector = |s: &mut String, title: &str, v: &[f64]| {
        let _ = writeln!(s, "{title}:");
        for (i, n) in names.iter().enumerate() {
            let _ = writeln!(s, "  {n:<w$} {:>CELL$.6e}", v[i]);
        }
    };
    vector(&mut s, "bias h(q, qd)", h.as_slice());
    match &result {
        Some(Solved::Inverse { qdd, tau }) => {
            vector(&mut s, "accelerations qdd (given)", qdd);
            vector(&mut s, "inverse dynamics tau = M qdd + h", tau);
        }
        Some(Solved::Forward { tau, qdd }) => {
            vector(&mut s, "generalised forces tau (given)", tau);
            vector(&mut s, "forward dynamics qdd = M^-1 (tau - h)", qdd);
        }
        None => {}
    }
    emit(&s);
    Ok(())
}

/// The dynamics command's result: the input and the computed vector.
enum Solved {
    /// q̈ given, τ computed.
    Inverse { qdd: Vec<f64>, tau: Vec<f64> },
    /// τ given, q̈ computed.
    Forward { tau: Vec<f64>, qdd: Vec<f64> },
}

impl Solved {
    /// (q̈, τ).
    fn pair(&self) -> (&[f64], &[f64]) {
        match self {
            Solved::Inverse { qdd, tau } | Solved::Forward { tau, qdd } => (qdd, tau),
        }
    }
}
