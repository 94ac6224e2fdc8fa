//! What every command shares: the exit-code failure, the `--quiet` flag, printing, progress bars, the
//! robot file and the output files.

use super::args::Loading;
use chain::{LinearizeError, ModesError};
use flexrobot::output::{OutputKind, OutputPath};
use flexrobot::run::{FailureKind, linearize_failure_kind, modes_failure_kind};
use std::io::{IsTerminal, Write as _};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// A failure of a command: the message (printed after `error: `) and its exit code.
#[derive(Debug)]
pub struct Failure {
    /// 2 for bad input, 1 for any other failure.
    pub code: u8,
    /// What went wrong, naming the option, file or place.
    pub message: String,
}

/// Bad input (exit 2): a robot file that does not load, a bad option value.
pub fn bad(message: impl Into<String>) -> Failure {
    Failure {
        code: 2,
        message: message.into(),
    }
}

/// A failure of the computation or of writing (exit 1).
pub fn failed(message: impl Into<String>) -> Failure {
    Failure {
        code: 1,
        message: message.into(),
    }
}

/// A failure of `kind` ([`flexrobot::run::FailureKind`]): bad input is exit 2, any other failure exit 1.
pub fn failure_of(kind: FailureKind, message: impl Into<String>) -> Failure {
    match kind {
        FailureKind::BadInput => bad(message),
        FailureKind::Computation => failed(message),
    }
}

/// A linearization's error, sorted by [`flexrobot::run::linearize_failure_kind`].
pub fn linearize_failure(e: LinearizeError) -> Failure {
    failure_of(linearize_failure_kind(&e), e.to_string())
}

/// A modal analysis's error, sorted by [`flexrobot::run::modes_failure_kind`].
pub fn modes_failure(e: ModesError) -> Failure {
    failure_of(modes_failure_kind(&e), e.to_string())
}

/// `--quiet`, set once from the command line.
static QUIET: AtomicBool = AtomicBool::new(false);

/// Sets `--quiet` for the whole run.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// `true` under `--quiet`.
fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// Set once an output file goes to standard output (`--out -`): the reports then go to stderr.
static STDOUT_TAKEN: AtomicBool = AtomicBool::new(false);

/// Prints to stdout, or to stderr when an output file goes to stdout; a closed pipe (`| head`) is not an
/// error.
pub fn emit(text: &str) {
    let _ = if STDOUT_TAKEN.load(Ordering::Relaxed) {
        let mut err = std::io::stderr().lock();
        err.write_all(text.as_bytes()).and_then(|()| err.flush())
    } else {
        let mut out = std::io::stdout().lock();
        out.write_all(text.as_bytes()).and_then(|()| out.flush())
    };
}

/// Prints a "wrote FILE" note unless `--quiet`.
pub fn note(text: &str) {
    if !quiet() {
        emit(text);
    }
}

/// Prints `value` as pretty JSON and a newline.
pub fn emit_json(value: &impl serde::Serialize) -> Result<(), Failure> {
    let s = serde_json::to_string_pretty(value)
        .map_err(|e| failed(format!("cannot write JSON: {e}")))?;
    emit(&format!("{s}\n"));
    Ok(())
}

/// A matrix as rows of numbers (JSON).
pub fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

/// A progress bar on stderr when it is a terminal and not `--quiet`; `None` otherwise. The template shows
/// what is counted (position/length); its `{eta}` is the remaining time in hours and minutes
/// ([`eta_text`]), so that a run whose first steps predict hours says so.
pub fn progress_bar(template: &str) -> Option<indicatif::ProgressBar> {
    if quiet() || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .with_key(
                "eta",
                |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = w.write_str(&eta_text(state.eta(), state.pos() > 0));
                },
            )
            .progress_chars("=> "),
    );
    Some(bar)
}

/// A progress bar's remaining time, rounded to the second: `42 s`, `4 min 05 s`, `3 h 07 min` (hours
/// beyond a day stay hours: `52 h 00 min`); `?` before the first progress (`started` false), when no rate
/// is known.
pub fn eta_text(eta: std::time::Duration, started: bool) -> String {
    if !started {
        return "?".into();
    }
    let s = eta.as_secs_f64().round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, s % 3600 / 60),
    }
}

/// Loads and validates a robot file as `loading` says, printing its warnings on stderr (`PATH: warning:
/// …`, also under `--quiet`); its errors are bad input.
pub fn load(path: &Path, loading: Loading) -> Result<chain::RobotDescription, Failure> {
    let robot = chain::from_file_with(path, &loading.options()).map_err(|e| match e {
        // The reading error names the path already.
        chain::LoadError::Io { .. } => bad(e.to_string()),
        e => bad(format!("{}: {e}", path.display())),
    })?;
    for w in robot.warnings() {
        eprintln!("{}: warning: {w}", path.display());
    }
    Ok(robot)
}

/// Reads a text file named on the command line; a missing or unreadable file is bad input.
pub fn read_text(path: &Path) -> Result<String, Failure> {
    std::fs::read_to_string(path).map_err(|e| bad(format!("{}: {e}", path.display())))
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

/// Checks an output path given by `option` before any work ([`OutputPath::check`]); a bad one is bad
/// input (exit 2). At most one output may go to standard output, and the reports then go to stderr.
pub fn output_path(
    option: &'static str,
    path: Option<&Path>,
    kind: OutputKind,
) -> Result<Option<OutputPath>, Failure> {
    let Some(path) = path else {
        return Ok(None);
    };
    let out = OutputPath::check(option, path, kind).map_err(|e| bad(e.to_string()))?;
    if out.is_stdout() && STDOUT_TAKEN.swap(true, Ordering::Relaxed) {
        return Err(bad(format!(
            "{option} {}: another output already goes to standard output",
            path.display()
        )));
    }
    Ok(Some(out))
}

/// Checks a `--plot` path: its extension ([`check_plot_path`]) and the path itself ([`output_path`]).
pub fn plot_path(path: Option<&Path>) -> Result<Option<OutputPath>, Failure> {
    check_plot_path(path)?;
    output_path("--plot", path, OutputKind::File)
}

/// Writes `bytes` to the checked output `out`: a regular file whole or not at all, a FIFO, device or
/// standard output in place ([`flexrobot::output`]). A failure (a full disk) is exit 1 naming the path.
pub fn write_whole(out: &OutputPath, bytes: &[u8]) -> Result<(), Failure> {
    out.write(|w| w.write_all(bytes))
        .map_err(|e| failed(e.to_string()))
}

/// Installs the SIGINT/SIGTERM handlers of [`flexrobot::interrupt`] for a command whose long loops poll
/// them (`simulate`, `sweep`, `size`, `compare`, `paper`, `modes --sweep-spin`); the other commands keep
/// the default action.
pub fn stop_on_signals() -> Result<(), Failure> {
    flexrobot::interrupt::install()
        .map_err(|e| failed(format!("cannot install the SIGINT/SIGTERM handlers: {e}")))
}

/// A failure after a stop request is the interruption's (a cancelled run, an abandoned write): exit
/// 128 + the signal's number, as the shells report a process the signal ended.
pub fn after_stop(f: Failure) -> Failure {
    match flexrobot::interrupt::requested() {
        Some(signal) => Failure {
            code: signal.exit_code(),
            message: format!("interrupted by {signal}"),
        },
        None => f,
    }
}

#[cfg(test)]
mod tests {
    use super::eta_text;
    use std::time::Duration;

    /// Seconds under a minute, minutes and seconds under an hour, hours and minutes beyond (the case of a
    /// run whose first steps predict hours); rounded to the nearest second.
    #[test]
    fn the_eta_reads_in_hours_and_minutes() {
        let eta = |s: f64| eta_text(Duration::from_secs_f64(s), true);
        assert_eq!(eta(0.0), "0 s");
        assert_eq!(eta(42.4), "42 s");
        assert_eq!(eta(59.6), "1 min 00 s");
        assert_eq!(eta(245.0), "4 min 05 s");
        assert_eq!(eta(3599.4), "59 min 59 s");
        assert_eq!(eta(3600.0), "1 h 00 min");
        assert_eq!(eta(3.0 * 3600.0 + 7.0 * 60.0 + 29.0), "3 h 07 min");
        assert_eq!(eta(52.0 * 3600.0), "52 h 00 min");
        assert_eq!(eta_text(Duration::from_secs(5), false), "?");
    }
}
