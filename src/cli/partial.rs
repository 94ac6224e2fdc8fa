//! `simulate --keep-partial`: the rows of a run that does not finish are kept, in a file of their own
//! that says so, and the output file itself is still written whole or not at all.
//!
//! The rows stream to `FILE.partial`, whose first line is a `# partial` comment. A run that finishes
//! writes them to FILE through the atomic output ([`OutputPath::write`]) and removes `FILE.partial`. A run
//! that is interrupted or fails leaves FILE as it was and `FILE.partial` with every row computed so far,
//! ending with a `# stopped` line that says where and why. Its writes go on after a stop request (unlike
//! the atomic output's, which then fail), so the rows up to the stop are all there. Readers that skip `#`
//! lines (numpy's `genfromtxt`, pandas with `comment="#"`, flexrobot's `csv:` profiles) read it as is.

use super::common::{Failure, bad, failed};
use chain::{ColumnSelection, RowSink, RunReport, Simulation, SimulationError, SimulationOptions};
use flexrobot::output::{OutputKind, OutputPath};
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Where the rows of `--out FILE` are kept: `FILE.partial`, checked before the run as an output of its
/// own. `--out` must name a file to be replaced (not standard output, a FIFO or a device, whose rows are
/// already written as they come).
pub fn partial_path(out: Option<&OutputPath>) -> Result<PathBuf, Failure> {
    let Some(out) = out.filter(|o| o.replaces_a_file()) else {
        return Err(bad(
            "--keep-partial needs --out FILE naming a regular file (rows sent to standard output, a \
             FIFO or a device are written as they come already)",
        ));
    };
    let mut name = out.path().as_os_str().to_owned();
    name.push(".partial");
    let partial = PathBuf::from(name);
    match OutputPath::check("--keep-partial", &partial, OutputKind::File) {
        Ok(p) if p.replaces_a_file() => Ok(partial),
        Ok(_) => Err(bad(format!(
            "--keep-partial: {} exists and is not a regular file",
            partial.display()
        ))),
        Err(e) => Err(bad(e.to_string())),
    }
}

/// Runs the simulation with its CSV rows (also handed to `rest`) kept in `partial` as described in the
/// module documentation. `failure` maps a simulation error to the command's failure.
pub fn stream_csv_keeping(
    out: &OutputPath,
    partial: &Path,
    sim: &mut Simulation<'_>,
    options: &SimulationOptions,
    (columns, mut rest): (Option<&ColumnSelection>, impl RowSink),
    failure: fn(SimulationError) -> Failure,
) -> Result<RunReport, Failure> {
    let cannot = |e: std::io::Error| failed(format!("cannot write {}: {e}", partial.display()));
    let mut w = BufWriter::new(File::create(partial).map_err(cannot)?);
    writeln!(
        w,
        "# partial: the rows of a flexrobot simulate run that has not finished; once it finishes they are \
         in {} and this file is removed",
        out.path().display()
    )
    .map_err(cannot)?;
    let mut csv = super::columns::writer(&mut w, columns);
    let run = sim.run_into(options, &mut (&mut csv, &mut rest));
    csv.finish().map_err(cannot)?;
    match run {
        Ok(report) => {
            w.flush().map_err(cannot)?;
            drop(w);
            out.write(|dst| {
                let mut rows = BufReader::new(File::open(partial)?);
                let mut comment = String::new();
                rows.read_line(&mut comment)?;
                std::io::copy(&mut rows, dst).map(drop)
            })
            .map_err(|e| failed(e.to_string()))?;
            std::fs::remove_file(partial).map_err(cannot)?;
            Ok(report)
        }
        Err(e) => {
            let why = match (flexrobot::interrupt::requested(), &e) {
                (Some(signal), SimulationError::Cancelled { time }) => {
                    format!("interrupted by {signal} at t = {time} s")
                }
                _ => e.to_string(),
            };
            writeln!(w, "# stopped: {why}").map_err(cannot)?;
            w.flush().map_err(cannot)?;
            // On standard error with the failure itself (and under --quiet): where the rows are.
            eprintln!(
                "kept the rows computed so far in {} ({why}; {} not written)",
                partial.display(),
                out.path().display()
            );
            Err(failure(e))
        }
    }
}
