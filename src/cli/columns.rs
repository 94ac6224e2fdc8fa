//! `simulate --columns LIST`: the CSV's kept columns ([`chain::ColumnSelection`]), resolved against the
//! run's header before the run, and the CSV writer that honours them.

use super::common::{Failure, bad};
use chain::{ColumnSelection, CsvWriter, Simulation, SimulationError, SimulationOptions};
use std::io::Write;

/// The help of `--columns`.
pub const HELP: &str = "Write only these CSV columns (comma-separated names or globs with * and ?, e.g. \
`t,tip_w:*,ee_*`), in the CSV's order; `t` is always first. Without a tau:* or i:* column the rows skip \
their evaluation of the dynamics, and the summary then leaves out the driving torques (--plot still \
computes them). Needs --out";

/// The selection of `list` (the option's value) for the run of `sim` with `options`; `None` without
/// the option.
///
/// # Errors
/// Exit 2 naming `--columns`: without `--out` (`has_out`), for a name or glob that matches no column
/// (with the nearest column names); options the run refuses as `failure` maps them.
pub fn selection(
    list: Option<&str>,
    has_out: bool,
    sim: &Simulation<'_>,
    options: &SimulationOptions,
    failure: fn(SimulationError) -> Failure,
) -> Result<Option<ColumnSelection>, Failure> {
    let Some(list) = list else {
        return Ok(None);
    };
    if !has_out {
        return Err(bad(format!(
            "--columns {list}: selects the CSV's columns, so it needs --out"
        )));
    }
    let header = sim.header(options).map_err(failure)?;
    let patterns: Vec<&str> = list.split(',').collect();
    ColumnSelection::resolve(&header, &patterns)
        .map(Some)
        .map_err(|e| bad(format!("--columns {list}: {e}")))
}

/// A CSV writer onto `w` keeping the columns of `selection` (all without one).
pub fn writer<W: Write>(w: W, selection: Option<&ColumnSelection>) -> CsvWriter<W> {
    let csv = CsvWriter::new(w);
    match selection {
        Some(s) => csv.select(s.clone()),
        None => csv,
    }
}
