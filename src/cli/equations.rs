//! `flexrobot equations`: the equations of motion M(q)q̈ + h(q, q̇) = τ of a robot, symbolically.

use super::args::Gravity;
use super::common::{Failure, bad, emit, load};
use std::fmt::Write as _;
use std::path::PathBuf;
use symbolic::{Style, SymbolicRobot};

/// Examples and the `--keep` parameters, for `--help`.
pub const EXAMPLES: &str = "\
Kept parameters (PARAM = NAME or NAME:TARGET; TARGET may be omitted when the robot has one candidate):
  E        Young's modulus of a beam link (Pa)         basis 1, sqrt(E), E (damping ratios held)
  EI_z     w-plane bending stiffness of a beam (N m^2)  basis 1, sqrt(EI), EI
  EI_y     v-plane bending stiffness of a beam (N m^2)  basis 1, sqrt(EI), EI
  mass     mass of a rigid link, e.g. a payload (kg)   basis 1, m
  h        hub offset: x of a clamp joint's origin (m)  basis 1, h, h^2
  zeta_L   roll of a clamp joint's origin (rad)          basis 1, cos, sin, cos^2, sin cos
Every other parameter is folded to its number. A kept parameter is checked off its interpolation points
against the model rebuilt there; one that changes the mode shapes (the beam length, density, a payload
with the clamped-tip-mass basis) is refused.

Examples:
  flexrobot equations robots/paper_rig_roll15.urdf
  flexrobot equations robots/paper_rig_roll15.urdf --latex --keep EI_z --keep zeta_L
  flexrobot equations robots/elbow_roll_arm.urdf --gravity off";

/// Print the equations of motion M(q) qdd + h(q, qd) = tau symbolically, as text or LaTeX, with chosen
/// parameters kept as symbols (--keep) and the rest folded to numbers.
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES)]
pub struct EquationsArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
    /// Print LaTeX (an align environment) instead of text.
    #[arg(long)]
    latex: bool,
    /// Keep a parameter as a symbol: NAME or NAME:TARGET (repeatable; see below).
    #[arg(long, value_name = "PARAM")]
    keep: Vec<String>,
    #[command(flatten)]
    gravity: Gravity,
}

/// Runs the command.
pub fn run(a: &EquationsArgs) -> Result<(), Failure> {
    let latex = a.latex;
    let robot = load(&a.robot, a.load)?;
    let sym = SymbolicRobot::with_parameters(&robot, a.gravity.vector(), &a.keep)
        .map_err(|e| bad(format!("{}: --keep: {e}", a.robot.display())))?;
    let style = if latex {
        Style::Latex { digits: 5 }
    } else {
        Style::Text
    };
    let eq = symbolic::equations(&sym, style);
    let mut s = String::new();
    let comment = if latex { "%" } else { "#" };
    let _ = writeln!(
        s,
        "{comment} robot `{}`: M(q) qdd + h(q, qd) = tau, gravity {}, SI units",
        sym.name,
        a.gravity.gravity.word()
    );
    let kept = if sym.parameters.is_empty() {
        "none".to_string()
    } else {
        sym.parameters
            .iter()
            .map(|p| format!("{} (nominal {:e})", p.name(), p.nominal))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(s, "{comment} kept parameters: {kept}");
    if latex {
        let _ = writeln!(s, "\\begin{{align}}");
        for (name, def) in &eq.temporaries {
            let _ = writeln!(s, "  {name} &= {def} \\\\");
        }
        let n = eq.rows.len();
        for (i, row) in eq.rows.iter().enumerate() {
            let (l, r) = row.rsplit_once(" = ").unwrap_or((row, "0"));
            let _ = writeln!(s, "  {l} &= {r}{}", if i + 1 < n { " \\\\" } else { "" });
        }
        let _ = writeln!(s, "\\end{{align}}");
    } else {
        let _ = writeln!(
            s,
            "{comment} symbols: q[i], qd[i], qdd[i], tau[i] in the coordinate order: {}",
            sym.coordinates.join(", ")
        );
        for (name, def) in &eq.temporaries {
            let _ = writeln!(s, "{name} = {def}");
        }
        for (c, row) in sym.coordinates.iter().zip(&eq.rows) {
            let _ = writeln!(s, "[{c}] {row}");
        }
    }
    emit(&s);
    Ok(())
}
