//! The operating point `linearize` and `modes` share: `--at STATE.json`, `--q VALUES`,
//! `--from-equilibrium`, and the report of how far that point is from an equilibrium.

use super::args::values;
use super::common::{Failure, bad, failure_of, linearize_failure, read_text};
use chain::{ChainModel, EquilibriumOptions, OperatingPoint, static_equilibrium};
use flexrobot::run::{
    StateError, StateMember, equilibrium_failure_kind, operating_point_from_state,
};
use std::convert::Infallible;
use std::path::{Path, PathBuf};

/// The pose options of `linearize` and `modes`.
#[derive(clap::Args, Debug)]
pub struct PoseArgs {
    /// Operating point: {"q": {COORD: v}, "qd": {COORD: v}, "inputs": {INPUT: v}, "currents": {JOINT: A}}
    /// (default: rest).
    #[arg(long, value_name = "STATE.json")]
    at: Option<PathBuf>,
    /// Coordinates of the operating point, one per coordinate in `flexrobot info` order (rad, m; instead
    /// of --at's "q"); a roll joint's angle included.
    #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
    q: Vec<String>,
    /// Replace the modal coordinates of the operating point by the flexible links' static equilibrium
    /// under gravity, the joints held at its angles (as `simulate --from-equilibrium`; the rates and
    /// the input values of --at, such as tip forces or a base acceleration, are not taken into account).
    #[arg(long)]
    from_equilibrium: bool,
}

impl PoseArgs {
    /// The operating point: rest, then `--at`, then `--q` over its coordinates.
    ///
    /// # Errors
    /// Bad input naming the file, member or option.
    pub fn operating_point(&self, model: &ChainModel) -> Result<OperatingPoint, Failure> {
        let mut op = match &self.at {
            Some(p) => read_operating_point(p, model)?,
            None => OperatingPoint::rest(model),
        };
        if let Some(q) = values("q", &self.q, model.coordinate_names())? {
            op.q = q;
        }
        Ok(op)
    }

    /// With `--from-equilibrium`, moves the modal coordinates of `op` to the static equilibrium at its
    /// joint coordinates ([`static_equilibrium`]); otherwise leaves `op` alone.
    ///
    /// # Errors
    /// A failed equilibrium (no stable one, no convergence) is exit 1; a non-finite pose is bad input.
    pub fn settle(&self, model: &ChainModel, op: &mut OperatingPoint) -> Result<(), Failure> {
        if !self.from_equilibrium {
            return Ok(());
        }
        let eq = static_equilibrium(model, &op.q, &EquilibriumOptions::default()).map_err(|e| {
            failure_of(
                equilibrium_failure_kind(&e),
                format!("--from-equilibrium: {e}"),
            )
        })?;
        op.q = eq.q;
        Ok(())
    }
}

/// Reads STATE.json ([`operating_point_from_state`]): a JSON object whose members are `{"q": {COORD:
/// value}, "qd": {COORD: value}, "inputs": {INPUT: value}, "currents": {JOINT: amperes}}`, every member
/// optional.
fn read_operating_point(path: &Path, model: &ChainModel) -> Result<OperatingPoint, Failure> {
    let text = read_text(path)?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| bad(format!("{}: not JSON: {e}", path.display())))?;
    let obj = v
        .as_object()
        .ok_or_else(|| bad(format!("{}: expected a JSON object", path.display())))?;
    let member = |key: &str| {
        Ok(obj.get(key).map(|m| match m.as_object() {
            Some(m) => {
                StateMember::Map(m.iter().map(|(n, x)| Ok((n.clone(), x.as_f64()))).collect())
            }
            None => StateMember::Other,
        }))
    };
    operating_point_from_state::<Infallible>(model, obj.keys().cloned().map(Ok), member).map_err(
        |e| match e {
            StateError::Name(e) => linearize_failure(e),
            StateError::Read(never) => match never {},
            e => bad(format!("{}: {e}", path.display())),
        },
    )
}

/// The operating point is an equilibrium when every |ẋ₀| is below this: 10⁻⁶ g (g = 9.81 m/s²) in the
/// states' SI units (m/s² and rad/s² for the accelerations, m/s and rad/s for the rates, A/s for the
/// currents). A beam released undeflected under gravity has modal accelerations of the order of g; a
/// static equilibrium solved by `--from-equilibrium` leaves round-off, many orders below.
pub const EQUILIBRIUM_TOLERANCE: f64 = 1e-6 * 9.81;

/// How far an operating point is from an equilibrium: the largest |ẋ₀| and its state.
pub struct Drift<'a> {
    /// The state with the largest |ẋ₀| (`None` when every one is 0).
    pub state: Option<&'a str>,
    /// max |f(x₀, u₀)|.
    pub value: f64,
}

impl<'a> Drift<'a> {
    /// The largest |ẋ₀| over `states` (names) and `xdot` (values).
    pub fn new(states: &'a [String], xdot: &[f64]) -> Self {
        let mut d = Self {
            state: None,
            value: 0.0,
        };
        // Strictly larger: a point with every ẋ₀ = 0 names no state.
        for (n, v) in states.iter().zip(xdot) {
            if v.abs() > d.value {
                d = Self {
                    state: Some(n),
                    value: v.abs(),
                };
            }
        }
        d
    }

    /// Below [`EQUILIBRIUM_TOLERANCE`].
    pub fn is_equilibrium(&self) -> bool {
        self.value < EQUILIBRIUM_TOLERANCE
    }

    /// The JSON member `equilibrium`: `{max_abs_xdot, state, tolerance, is_equilibrium}`.
    pub fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "max_abs_xdot": self.value,
            "state": self.state,
            "tolerance": EQUILIBRIUM_TOLERANCE,
            "is_equilibrium": self.is_equilibrium(),
        })
    }

    /// The text line `max |f(x0, u0)| = … at STATE (0 at an equilibrium)`.
    pub fn line(&self) -> String {
        let at = self.state.map(|s| format!(" at {s}")).unwrap_or_default();
        format!(
            "max |f(x0, u0)| = {:.3e}{at} (0 at an equilibrium)\n",
            self.value
        )
    }

    /// Warns on stderr when the point is not an equilibrium; with `gravity` on and the largest drift in
    /// a modal coordinate, names --from-equilibrium.
    pub fn warn(&self, gravity: bool) {
        if !self.is_equilibrium() {
            let state = self.state.unwrap_or("?");
            // Modal coordinates are named LINK.w1, LINK.v2 …: their drift under gravity is a beam's
            // undeflected weight.
            let hint = if gravity && state.contains('.') {
                "; --from-equilibrium takes the flexible links' static deflection"
            } else {
                ""
            };
            eprintln!(
                "warning: the operating point is not an equilibrium: max |f(x0, u0)| = {:.3e} at {state} \
                 (tolerance {:.1e}){hint}",
                self.value, EQUILIBRIUM_TOLERANCE
            );
        }
    }
}
