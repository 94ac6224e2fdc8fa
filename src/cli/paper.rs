//! `flexrobot paper --out DIR`: the paper's Experiments 1 and 2 reproduced ([`flexrobot::paper`]).

use super::common::{Failure, bad, emit, failed, output_path};
use flexrobot::output::{OutputKind, OutputPath};
use flexrobot::paper::{PaperError, Study, StudyParameters};
use std::path::PathBuf;

/// The long help of the command.
pub const PAPER_HELP: &str = "\
Designs an LQG servo with an integral state on the linearized ζ_L = 0 rig (robots/paper_rig_roll0.urdf,
two in-plane modes, the DC motor's voltage input, sampled at 5 ms), then simulates the full nonlinear
model (both planes, centrifugal terms, motor current, Coulomb friction, gravity removed) under the sampled
controller for a 0.3 rad step of the end-point angle at t = 0: Experiment 1 at ζ_L = 0 and Experiment 2
at ζ_L = 15° (robots/paper_rig_roll15.urdf), with the same controller. Prints the report and writes, all
or none:

  DIR/exp1.csv, DIR/exp2.csv   t (s), theta_b, theta_e (rad), q1, q2, p1, p2 (m), u (V), i (A)
  DIR/fig4_theta_e.png         θ_e of both experiments (paper Fig. 4)
  DIR/fig5_p1_exp1.png         p1, Experiment 1 (Fig. 5: zero; Experiment 2 drawn for scale)
  DIR/fig6_q1.png              q1 of both experiments (Fig. 6)
  DIR/fig7_p1_exp2.png         p1, Experiment 2 (Fig. 7)

Example:
  flexrobot paper --out paper-run";

/// Reproduce the paper's Experiments 1 and 2 (LQG with an integral state, 0.3 rad step, ζ_L = 0 and
/// 15°): print the report, write CSV files and figures like the paper's Figs. 4-7 into DIR.
#[derive(clap::Args, Debug)]
#[command(after_long_help = PAPER_HELP, allow_negative_numbers = true)]
pub struct PaperArgs {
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
}

/// Runs the study and writes its files into `--out`.
pub fn run(a: &PaperArgs) -> Result<(), Failure> {
    let t_end = a.t_end;
    let out = output_path("--out", Some(&a.out), OutputKind::Directory)?;
    let out = out.as_ref().map_or(a.out.as_path(), OutputPath::path);
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(bad(format!("--t-end {t_end}: must be positive and finite")));
    }
    let parameters = StudyParameters {
        t_end,
        ..StudyParameters::default()
    };
    let started = std::time::Instant::now();
    let study = Study::run(parameters).map_err(|e| match e {
        PaperError::Option { .. } => bad(e.to_string()),
        other => failed(format!("paper study failed: {other}")),
    })?;
    emit(&format!(
        "simulated Experiments 1 and 2 to t = {t_end} s in {:.1} s (T_s = {} s, {} loop eigenvalues, \
         max |z| = {:.6}; Riccati residuals {:.1e} and {:.1e})\n\n",
        started.elapsed().as_secs_f64(),
        study.parameters.sample_time,
        study.controller.closed_loop_eigenvalues().len(),
        study
            .controller
            .closed_loop_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max),
        study.controller.regulator().relative_residual,
        study.controller.filter().relative_residual,
    ));
    emit(&study.report.to_string());
    let written = study.write(out).map_err(|e| failed(e.to_string()))?;
    for path in written {
        emit(&format!("wrote {}\n", path.display()));
    }
    Ok(())
}
