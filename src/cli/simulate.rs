//! `flexrobot simulate`: a run from rest (or a given state) under prescribed motions, torques or voltages,
//! written as CSV and plotted.

use super::args::{Gravity, drive_profile, drive_spec, values};
use super::common::{Failure, bad, emit, failed, load, note, output_path, plot_path, progress_bar};
use chain::{
    ChainModel, Drive, EndPoint, Method, OutputTimes, Row, RowSink, RunReport, RunStats, Signal,
    Simulation, SimulationError, SimulationOption, SimulationOptions, Trajectory,
};
use flexrobot::bounds::{TRAJECTORY_MEMORY_LIMIT, TrajectoryShape, check_trajectory_memory};
use flexrobot::output::{OutputKind, OutputPath};
use flexrobot::run::{AutoChoice, Integrator, MethodError, MethodRequest, check_prescribed_start};
use std::path::PathBuf;

/// Profiles, CSV columns and examples, for `--help`.
pub const EXAMPLES: &str = "\
Profiles (PROFILE):
  const:VALUE                 VALUE at all times
  step:VALUE,T0               0 before t = T0, VALUE from T0 (T0 ≥ 0)
  step:VALUE                  T0 = 0: the same as const:VALUE in a run, which starts at t = 0
  cycloidal:ANGLE,DURATION    rest-to-rest cycloid through ANGLE in DURATION s, then held
  quintic:ANGLE,DURATION      rest-to-rest quintic 10τ³ − 15τ⁴ + 6τ⁵, then held
  spinup:OMEGA,DURATION       rate rising smoothly from 0 to OMEGA rad/s in DURATION s (Kane, Ryan & Banerjee 1987)
  csv:FILE                    natural cubic spline through the rows `t,value` of FILE; before the
                              first row and after the last it holds that row's value, at rest
A prescribed joint follows its profile exactly (the driving torque is reported); a torque profile is the
joint torque (N·m, or N for a prismatic joint); a voltage profile feeds the joint's DC motor (V). Joints
without a drive are free.

CSV columns (--out): t, q:<joint>..., qd:<joint>..., tip_w:<link>, tip_v:<link> for each flexible link, the
modal coordinates by name (beam.w1, ...), the end point (--end-point) in world axes: ee_x, ee_y, ee_z its
position (m), ee_dx, ee_dy, ee_dz its deviation from the rigid pose (the same joint coordinates with every
modal coordinate zero, m) and ee_rx, ee_ry, ee_rz its orientation error (the rotation vector of
R R_rigid^T, twist included, rad), then tau:<joint>... (drive torques; for prescribed joints the driving
torque) and i:<joint> for voltage-driven motors.

Examples:
  flexrobot simulate robots/paper_rig_roll15.urdf --t-end 2 --prescribe motor=cycloidal:1.5708,1 --out run.csv
  flexrobot simulate robots/rotating_beam.urdf --t-end 30 --prescribe hub_joint=spinup:6,15 --gravity off \\
      --dt-out 0.05 --out krb.csv --plot krb.png
  flexrobot simulate robots/paper_rig_roll0.urdf --t-end 1 --voltage motor=step:2 --fixed-step 1e-4
  flexrobot simulate robots/two_link_arm.urdf --t-end 3 --gravity off --prescribe shoulder=cycloidal:1.2,1.6 \\
      --prescribe elbow=cycloidal:0.8,0.8 --method rosw --rtol 1e-4 --atol 1e-6 --out two_link.csv
  flexrobot simulate robots/two_link_arm.urdf --t-end 3 --gravity off --torque shoulder=const:0.1 \\
      --method galpha --fixed-step 2e-3 --rho-inf 0.8

--method auto: generalized-α with --fixed-step; otherwise DOP853 while t_end·ω_max/3.3 < 1000 steps, or < 3000
at --rtol 1e-7 or tighter (ω_max the highest basis frequency of the flexible links: DOP853's step is bounded by
about 3.3/ω_max, and at tight tolerances ROS34PW2, of order 3, needs more steps than that), RODAS4 when a
--voltage drive feeds a motor with inductance, ROS34PW2 otherwise (measured in BENCHMARKS.md, \"Stiff
integration\"). The default stays DOP853.";

/// Simulate a robot from rest (or --q0/--qd0) to --t-end, with prescribed motions, torques or motor
/// voltages on its joints.
///
/// Integrates with the error-controlled DOP853 method (or fixed-step RK4 with --fixed-step; see --method
/// for the others) and writes the trajectory as CSV (--out) and a plot of the tip deflections (--plot).
/// Prints a summary.
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES, allow_negative_numbers = true)]
pub struct SimulateArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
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
    #[command(flatten)]
    gravity: Gravity,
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
    /// The integrator [default: dop853; with --fixed-step alone, RK4].
    #[arg(long, value_enum)]
    method: Option<Integrator>,
    /// The fixed step (s): of RK4 without --method, of generalized-α with --method galpha or auto.
    #[arg(long, value_name = "DT", allow_negative_numbers = true)]
    fixed_step: Option<f64>,
    /// Generalized-α's spectral radius at ωh → ∞, in [0, 1] (1: no numerical damping).
    #[arg(
        long,
        value_name = "RHO",
        default_value_t = chain::DEFAULT_RHO_INFINITY,
        allow_negative_numbers = true
    )]
    rho_inf: f64,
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
    /// The end point of the ee_* columns: LINK (its beam tip if flexible, else its origin), tip:LINK,
    /// origin:LINK, LINK@S (the deformed section S m along the beam) or a <flex:frame>'s name
    /// [default: the last link in depth-first order, its beam tip if flexible].
    #[arg(long, value_name = "SPEC")]
    end_point: Option<String>,
    /// Stop when a flexible link's tip deflection exceeds RATIO × its length (`off`: never).
    #[arg(long, value_name = "RATIO", default_value = "1")]
    deflection_limit: String,
    /// Write the trajectory as CSV to this file, row by row as the run computes them (a run without
    /// --plot holds no row in memory); a regular file is renamed into place only when the run finished,
    /// so it is written whole or not at all (`-`: standard output, and the summary goes to stderr).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    #[arg(long, value_name = "LIST", help = super::columns::HELP)]
    columns: Option<String>,
    /// Keep the rows of a run that does not finish (interrupted, or failed): they stream to FILE.partial,
    /// which starts with a `# partial` line and, if the run stops, ends with a `# stopped` line saying
    /// where and why; FILE itself is still written only by a run that finishes (FILE.partial is then
    /// removed). Needs --out naming a regular file.
    #[arg(long)]
    keep_partial: bool,
    /// Plot the tip deflections (or, without flexible links, the joint coordinates) to this .png or
    /// .svg file: w and v in one panel, or one panel each when their peaks differ by more than 10×;
    /// tip twists in a panel of their own. A plot holds the whole trajectory in memory, so a run whose
    /// rows would exceed 4 GiB is refused before it starts.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

/// A simulation's error, sorted by [`flexrobot::run::simulation_failure_kind`], with the option's flag.
fn simulation_failure(e: SimulationError) -> Failure {
    let kind = flexrobot::run::simulation_failure_kind(&e);
    let input = kind == flexrobot::run::FailureKind::BadInput;
    let message = if let SimulationError::InvalidOption {
        option,
        value,
        reason,
    } = &e
    {
        let flag = match option {
            SimulationOption::TEnd => "--t-end",
            SimulationOption::Dt => "--dt-out",
            SimulationOption::Step => "--fixed-step",
            SimulationOption::RhoInfinity => "--rho-inf",
            SimulationOption::Method => "--method",
            SimulationOption::Rtol => "--rtol",
            SimulationOption::Atol => "--atol",
            SimulationOption::DeflectionLimit => "--deflection-limit",
            other => other.name(),
        };
        format!("{flag} {value}: {reason}")
    } else if input {
        e.to_string()
    } else {
        format!("simulation failed: {e}")
    };
    super::common::failure_of(kind, message)
}

/// Runs the command.
pub fn run(a: &SimulateArgs) -> Result<(), Failure> {
    // Check what can be checked before the (possibly long) run.
    let out = output_path("--out", a.out.as_deref(), OutputKind::File)?;
    let partial = if a.keep_partial {
        Some(super::partial::partial_path(out.as_ref())?)
    } else {
        None
    };
    let plot_out = plot_path(a.plot.as_deref())?;
    let robot = load(&a.robot, a.load)?;
    let model = ChainModel::new(&robot, a.gravity.vector())
        .map_err(|e| bad(format!("{}: {e}", a.robot.display())))?;
    let mut sim = Simulation::new(&model);
    drive(a, &mut sim)?;
    if let Some(spec) = &a.end_point {
        EndPoint::parse(spec)
            .map_err(SimulationError::from)
            .and_then(|p| sim.end_point(&p).map(|_| ()))
            .map_err(|e| bad(format!("--end-point: {e}")))?;
    }
    let options = options(a, &model)?;
    let columns = super::columns::selection(
        a.columns.as_deref(),
        out.is_some(),
        &sim,
        &options,
        simulation_failure,
    )?;
    // Only a plot needs the whole trajectory; the CSV streams.
    if a.plot.is_some() {
        check_memory(a, &model)?;
    }
    // Progress on a terminal only, in per mille of the simulated time.
    let bar = progress_bar("simulating [{bar:40}] {percent:>3} % of t_end, {elapsed} (eta {eta})");
    if let Some(b) = bar.clone() {
        b.set_length(1000);
        sim.on_progress(move |f| b.set_position((f * 1000.0).round() as u64));
    }
    sim.stop_when(|| flexrobot::interrupt::requested().is_some());
    let started = std::time::Instant::now();
    let mut summary = Summary {
        skip_torques: columns.as_ref().is_some_and(|c| !c.needs_dynamics()),
        ..Summary::default()
    };
    let mut held = a
        .plot
        .is_some()
        .then(|| Trajectory::with_header(Default::default()));
    let streamed = match (&out, &partial) {
        (Some(out), Some(partial)) => super::partial::stream_csv_keeping(
            out,
            partial,
            &mut sim,
            &options,
            (columns.as_ref(), (&mut summary, &mut held)),
            simulation_failure,
        )
        .map(Some),
        (Some(out), None) => stream_csv(
            out,
            &mut sim,
            &options,
            (columns.as_ref(), (&mut summary, &mut held)),
        ),
        (None, _) => sim
            .run_into(&options, &mut (&mut summary, &mut held))
            .map(Some)
            .map_err(simulation_failure),
    };
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let elapsed = started.elapsed().as_secs_f64();
    drop(sim);
    let Some(report) = streamed? else {
        // Standard output was closed by its reader (`| head`): the run stopped there, as a pipe's writer does.
        note(&format!(
            "standard output closed at t = {} s; the run stopped there\n",
            summary.last_time()
        ));
        return Ok(());
    };
    // On standard error, as the robot file's load warnings, and under --quiet too.
    for w in &report.warnings {
        eprintln!("{}: warning: {w}", a.robot.display());
    }
    emit(&summary.text(&report.stats, elapsed));
    if let Some(out) = &out {
        note(&format!(
            "wrote {} ({} rows, {} columns)\n",
            out.path().display(),
            summary.rows,
            columns
                .as_ref()
                .map_or(summary.columns, |c| c.names().len())
        ));
    }
    if let (Some(out), Some(run)) = (&plot_out, &held) {
        plot(out, run)?;
        note(&format!("wrote {}\n", out.path().display()));
    }
    Ok(())
}

/// Runs the simulation with its CSV rows streamed to `out` as they are computed (and handed to `rest`
/// too). A regular file is renamed into place only when the run finished and every row was written
/// ([`OutputPath::write`]): a failed or interrupted run leaves no file. `None`: standard output was closed
/// by its reader, which stopped the run.
fn stream_csv(
    out: &OutputPath,
    sim: &mut Simulation<'_>,
    options: &SimulationOptions,
    (columns, mut rest): (Option<&chain::ColumnSelection>, impl RowSink),
) -> Result<Option<RunReport>, Failure> {
    let mut outcome = None;
    let written = out.write(|w| {
        let mut csv = super::columns::writer(w, columns);
        let run = sim.run_into(options, &mut (&mut csv, &mut rest));
        let abandon = match &run {
            Ok(_) => None,
            // The sink's own error goes back to the file's writer, which names the path.
            Err(SimulationError::Output { kind, message, .. }) => {
                Some(std::io::Error::new(*kind, message.clone()))
            }
            Err(_) => Some(std::io::Error::other("the run failed")),
        };
        outcome = Some(run);
        match abandon {
            None => csv.finish().map(drop),
            Some(e) => Err(e),
        }
    });
    match (outcome, written) {
        (
            Some(Err(SimulationError::Output {
                kind: std::io::ErrorKind::BrokenPipe,
                ..
            })),
            Ok(()),
        ) => Ok(None),
        (Some(Err(SimulationError::Output { .. })), Err(e)) | (Some(Ok(_)), Err(e)) => {
            Err(failed(e.to_string()))
        }
        (Some(Err(e)), _) => Err(simulation_failure(e)),
        (Some(Ok(report)), Ok(())) => Ok(Some(report)),
        // The file could not be opened: the run never started.
        (None, written) => Err(failed(match written {
            Err(e) => e.to_string(),
            Ok(()) => format!("{}: nothing was written", out.path().display()),
        })),
    }
}

/// Refuses a run whose trajectory would not fit in memory ([`flexrobot::bounds`]); an invalid output step
/// or end time is left to the run's own validation.
fn check_memory(a: &SimulateArgs, model: &ChainModel) -> Result<(), Failure> {
    let dt = a.dt_out.unwrap_or(a.t_end / 500.0);
    if !(dt.is_finite() && dt > 0.0 && a.t_end.is_finite() && a.t_end > 0.0) {
        return Ok(());
    }
    // The output times 0, dt, 2dt, … and t_end itself (as the run lays them out); `as` saturates.
    let rows = ((a.t_end / dt + 1e-9).floor() + 2.0) as u64;
    let shape = TrajectoryShape {
        rows,
        coordinates: model.nq(),
        joints: model.moving_joints().len(),
        motors: a.voltage.len(),
        flexible_links: model
            .bodies()
            .iter()
            .filter(|b| b.flexible.is_some())
            .count(),
    };
    check_trajectory_memory(&shape, TRAJECTORY_MEMORY_LIMIT)
        .map(|_| ())
        .map_err(|e| bad(format!("--dt-out {dt:e}: {e}")))
}

/// Puts the drives of `--prescribe`, `--torque` and `--voltage` on their joints, at most one per joint.
fn drive(a: &SimulateArgs, sim: &mut Simulation<'_>) -> Result<(), Failure> {
    let mut driven: Vec<(String, &str)> = Vec::new();
    for (option, specs) in [
        ("prescribe", &a.prescribe),
        ("torque", &a.torque),
        ("voltage", &a.voltage),
    ] {
        for spec in specs {
            let (joint, profile) = drive_spec(option, spec, "motor=cycloidal:1.57,1")?;
            if let Some((_, prev)) = driven.iter().find(|(j, _)| j == joint) {
                return Err(bad(format!(
                    "--{option} {spec}: joint `{joint}` already has a drive (--{prev})"
                )));
            }
            let p = drive_profile(option, spec, profile)?;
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
    Ok(())
}

/// The integrator of `--method` and `--fixed-step` (the rule of `--method auto` in [`Integrator::Auto`]).
fn method(a: &SimulateArgs, model: &ChainModel) -> Result<Method, Failure> {
    let voltage_joints: Vec<&str> = a
        .voltage
        .iter()
        .map(|v| v.split('=').next().unwrap_or_default())
        .collect();
    let request = MethodRequest {
        method: a.method,
        fixed_step: a.fixed_step,
        rtol: a.rtol,
        atol: a.atol,
        rho_inf: a.rho_inf,
        t_end: a.t_end,
        voltage_joints: &voltage_joints,
    };
    let choice = request.choose(model).map_err(|e| {
        bad(match e {
            MethodError::FixedStepAdaptive(m) => format!(
                "--fixed-step: --method {} is adaptive (a fixed step applies to RK4, without --method, and to \
                 --method galpha or auto)",
                m.name()
            ),
            MethodError::GalphaWithoutStep => {
                "--method galpha: generalized-α runs at a fixed step; give it with --fixed-step".into()
            }
            other => other.to_string(),
        })
    })?;
    if let Some(AutoChoice {
        chosen,
        bound,
        inductive,
    }) = choice.auto
    {
        note(&format!(
            "--method auto: {} (t_end·ω_max/3.3 = {bound:.3e} steps{})\n",
            chosen.name(),
            if inductive {
                ", a motor with inductance"
            } else {
                ""
            }
        ));
    }
    Ok(choice.method)
}

/// The run's options: the integrator, the output times, the deflection limit and the initial state.
fn options(a: &SimulateArgs, model: &ChainModel) -> Result<SimulationOptions, Failure> {
    let names = &model.coordinate_names();
    let mut options = SimulationOptions::new(a.t_end)
        .method(method(a, model)?)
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
    prescribed_start(a, model, &options)?;
    options.from_static_equilibrium = a.from_equilibrium;
    Ok(options)
}

/// A prescribed joint starts where its profile does: a `--q0` or `--qd0` entry for it that differs from
/// the profile's position or rate at t = 0 would be overridden, so it is refused.
fn prescribed_start(
    a: &SimulateArgs,
    model: &ChainModel,
    options: &SimulationOptions,
) -> Result<(), Failure> {
    for spec in &a.prescribe {
        let (joint, profile) = drive_spec("prescribe", spec, "motor=cycloidal:1.57,1")?;
        let profile = drive_profile("prescribe", spec, profile)?;
        check_prescribed_start(
            model,
            joint,
            &profile,
            options.q0.as_deref(),
            options.qd0.as_deref(),
        )
        .map_err(|e| {
            let (option, value) = (e.option, e.start);
            bad(format!(
                "--{option}: `{}` = {} for the prescribed joint `{joint}`, whose profile starts at {value}; \
                 a prescribed joint follows its profile (give its entry as {value} or leave --{option} out)",
                e.coordinate, e.given
            ))
        })?;
    }
    Ok(())
}

/// `--plot`: the tip deflections, or the joint coordinates of a robot without flexible links. The w
/// and v deflections share a panel unless their peaks differ by more than [`PANEL_RATIO`]; tip twists
/// (rad) have a panel of their own.
fn plot(out: &OutputPath, run: &Trajectory) -> Result<(), Failure> {
    use flexrobot::plot::{Panel, panels_by_magnitude, plot_panels};
    let title = |what: &str| format!("{}: {what}", run.header.robot);
    if run.header.flexible_links.is_empty() {
        let series: Vec<(String, Vec<f64>)> = run
            .header
            .joints
            .iter()
            .zip(&run.header.joint_coordinates)
            .map(|(j, &c)| (j.clone(), run.q.iter().map(|q| q[c]).collect()))
            .collect();
        let label = "joint coordinate (rad or m)";
        return flexrobot::plot::plot_time_series(
            out.path(),
            &title("joint coordinate"),
            &series,
            &run.times,
            label,
        )
        .map_err(|e| failed(format!("--plot: {e}")));
    }
    let field = |p: usize, label: &str| Panel {
        y_label: label.into(),
        series: run
            .header
            .flexible_links
            .iter()
            .enumerate()
            .map(|(i, l)| {
                (
                    format!("{}(L) of {l}", ["w", "v"][p]),
                    run.tip_deflections.iter().map(|d| d[i][p]).collect(),
                )
            })
            .collect(),
        references: Vec::new(),
    };
    let mut panels = panels_by_magnitude(
        vec![
            field(0, "tip deflection w, along y (m)"),
            field(1, "tip deflection v, along z (m)"),
        ],
        "tip deflection (m)",
        PANEL_RATIO,
    );
    if !run.header.twisting_links.is_empty() {
        panels.push(Panel {
            y_label: "tip twist (rad)".into(),
            series: run
                .header
                .twisting_links
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    (
                        format!("twist(L) of {l}"),
                        run.tip_twists.iter().map(|t| t[i]).collect(),
                    )
                })
                .collect(),
            references: Vec::new(),
        });
    }
    plot_panels(out.path(), &title("tip deflection"), &run.times, &panels)
        .map_err(|e| failed(format!("--plot: {e}")))
}

/// w and v share a panel of `--plot` unless one's peak exceeds the other's by more than this factor.
const PANEL_RATIO: f64 = 10.0;

/// The printed summary, gathered from the rows as they pass: their number, the final state, the peak
/// tip deflections and the peak driving torques of prescribed joints, each with its time.
#[derive(Debug, Default)]
struct Summary {
    header: chain::TrajectoryHeader,
    /// CSV columns of a row.
    columns: usize,
    rows: usize,
    /// The last row's time, coordinates and rates.
    last: (f64, Vec<f64>, Vec<f64>),
    /// Per flexible link and plane (w, v), the largest |deflection| and its time (the first at ties).
    tip_peaks: Vec<[(f64, f64); 2]>,
    /// Per joint, the largest |drive torque| and its time.
    torque_peaks: Vec<(f64, f64)>,
    /// The rows' driving torques are not needed here (`--columns` keeps no column that needs them).
    skip_torques: bool,
    /// A row came with driving torques (another sink, `--plot`'s trajectory, needed them).
    torques_seen: bool,
}

/// Keeps `(value, time)` of the largest |value|; the first row's time starts it, at 0.
fn keep_peak(peak: &mut (f64, f64), first: bool, value: f64, t: f64) {
    if first {
        *peak = (0.0, t);
    }
    if value.abs() > peak.0.abs() {
        *peak = (value, t);
    }
}

impl RowSink for Summary {
    fn begin(&mut self, header: &chain::TrajectoryHeader) -> std::io::Result<()> {
        *self = Summary {
            header: header.clone(),
            columns: header.csv_header().len(),
            tip_peaks: vec![[(0.0, 0.0); 2]; header.flexible_links.len()],
            torque_peaks: vec![(0.0, 0.0); header.joints.len()],
            skip_torques: self.skip_torques,
            ..Summary::default()
        };
        Ok(())
    }

    fn needs_dynamics(&self) -> bool {
        !self.skip_torques
    }

    // The summary reports no end point.
    fn needs_end_point_position(&self) -> bool {
        false
    }

    fn needs_end_point_deviation(&self) -> bool {
        false
    }

    fn row(&mut self, row: &Row<'_>) -> std::io::Result<()> {
        let first = self.rows == 0;
        self.rows += 1;
        self.last.0 = row.t;
        self.last.1.clear();
        self.last.1.extend_from_slice(row.q);
        self.last.2.clear();
        self.last.2.extend_from_slice(row.qd);
        for (peaks, d) in self.tip_peaks.iter_mut().zip(row.tip_deflections) {
            for (peak, &v) in peaks.iter_mut().zip(d) {
                keep_peak(peak, first, v, row.t);
            }
        }
        self.torques_seen |= !row.joint_torques.is_empty();
        for (peak, &v) in self.torque_peaks.iter_mut().zip(row.joint_torques) {
            keep_peak(peak, first, v, row.t);
        }
        Ok(())
    }
}

impl Summary {
    /// The time of the last row taken.
    fn last_time(&self) -> f64 {
        self.last.0
    }

    /// The summary's text: the run's statistics, the final state, the peaks.
    fn text(&self, stats: &RunStats, elapsed: f64) -> String {
        use std::fmt::Write as _;
        let h = &self.header;
        let mut s = String::new();
        let n = self.rows;
        let (t_end, q, qd) = &self.last;
        let _ = writeln!(
            s,
            "simulated `{}` to t = {t_end} s in {elapsed:.6} s: {n} samples, {} steps ({} rejected), {} evaluations",
            h.robot, stats.accepted_steps, stats.rejected_steps, stats.evaluations
        );
        let _ = writeln!(s, "final state:");
        let width = h
            .coordinate_names
            .iter()
            .map(|c| c.len())
            .max()
            .unwrap_or(1);
        for ((name, q), qd) in h.coordinate_names.iter().zip(q).zip(qd) {
            let _ = writeln!(s, "  {name:<width$}  q = {q:>13.6e}  qd = {qd:>13.6e}");
        }
        for (link, peaks) in h.flexible_links.iter().zip(&self.tip_peaks) {
            for (plane, (v, t)) in ["w", "v"].iter().zip(peaks) {
                let _ = writeln!(
                    s,
                    "max |tip {plane}| of `{link}`: {:.4e} m at t = {t:.6} s",
                    v.abs()
                );
            }
        }
        for ((joint, &prescribed), (v, t)) in
            h.joints.iter().zip(&h.prescribed).zip(&self.torque_peaks)
        {
            if prescribed && self.skip_torques && !self.torques_seen {
                let _ = writeln!(
                    s,
                    "driving torque of `{joint}` not computed (--columns keeps no tau:* or i:* column)"
                );
            } else if prescribed {
                let _ = writeln!(
                    s,
                    "max |driving torque| of `{joint}`: {:.4e} N·m (N if prismatic) at t = {t:.6} s",
                    v.abs()
                );
            }
        }
        s
    }
}
