//! `flexrobot dynamics`: M(q), h(q, q̇) and the inverse- or forward-dynamics vector at one state.

use super::args::{Gravity, OnOff, values};
use super::common::{Failure, bad, emit, emit_json, failed, load, rows};
use chain::{ChainModel, ChainWorkspace};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The value lists and examples, for `--help`.
pub const EXAMPLES: &str = "\
VALUES are the coordinates in the order `flexrobot info` lists them, separated by commas or spaces
(quote a space-separated list, or give the values one after another). A missing --q or --qd is zero.

Examples:
  flexrobot dynamics robots/paper_rig_roll15.urdf --q 0.3,0.01,0,0.001,0 --qd 1,0,0,0,0 --qdd 2,0,0,0,0
  flexrobot dynamics robots/paper_rig_roll15.urdf --q \"0.3 0.01 0 0.001 0\" --tau 0.5,0,0,0,0 --json
  flexrobot dynamics robots/ur5.urdf --gravity off";

/// Print the mass matrix M(q) and bias vector h(q, q̇) at a state, with the inverse-dynamics forces
/// τ = M q̈ + h (--qdd) or the forward-dynamics accelerations q̈ = M⁻¹(τ − h) (--tau).
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES, allow_negative_numbers = true)]
pub struct DynamicsArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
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
    #[command(flatten)]
    gravity: Gravity,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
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

/// Runs the command.
pub fn run(a: &DynamicsArgs) -> Result<(), Failure> {
    let gravity = a.gravity.gravity;
    let robot = load(&a.robot, a.load)?;
    let model = ChainModel::new(&robot, gravity.vector())
        .map_err(|e| bad(format!("{}: {e}", a.robot.display())))?;
    let names = &model.coordinate_names();
    let nq = model.nq();
    let zeros = || vec![0.0; nq];
    let q = values("q", &a.q, names)?.unwrap_or_else(zeros);
    let qd = values("qd", &a.qd, names)?.unwrap_or_else(zeros);
    let qdd = values("qdd", &a.qdd, names)?;
    let tau = values("tau", &a.tau, names)?;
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
            let a = chain::forward_dynamics(&model, &mut ws, &q, &qd, &t)
                .map_err(|e| failed(e.to_string()))?
                .clone();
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
    if a.json {
        let mut v = serde_json::json!({
            "robot": model.name(),
            "gravity": gravity == OnOff::On,
            "coordinates": names,
            "q": q,
            "qd": qd,
            "mass_matrix": rows(&m),
            "bias": h.as_slice(),
        });
        if let Some(r) = &result {
            let (a, t) = r.pair();
            v["qdd"] = serde_json::json!(a);
            v["tau"] = serde_json::json!(t);
        }
        return emit_json(&v);
    }
    emit(&text(
        &model,
        gravity,
        &q,
        &qd,
        &m,
        h.as_slice(),
        result.as_ref(),
    ));
    Ok(())
}

/// The text report: the state, M(q), h(q, q̇) and the given and computed vectors.
fn text(
    model: &ChainModel,
    gravity: OnOff,
    q: &[f64],
    qd: &[f64],
    m: &nalgebra::DMatrix<f64>,
    h: &[f64],
    result: Option<&Solved>,
) -> String {
    let names = &model.coordinate_names();
    let nq = model.nq();
    let w = names.iter().map(|n| n.len()).max().unwrap_or(1).max(5);
    const CELL: usize = 13;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "robot `{}`, gravity {}, {nq} coordinates",
        model.name(),
        gravity.word()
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
    vector(&mut s, "bias h(q, qd)", h);
    match result {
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
    s
}
