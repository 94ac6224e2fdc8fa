//! Stopping long work on request: a process-wide stop flag, set by SIGINT (Ctrl-C) or SIGTERM once
//! [`install`] has put the handlers in place, or directly by [`request`].
//!
//! The long loops of this crate poll [`requested`]: each simulation step (through
//! [`chain::Simulation::stop_when`]), each sample of a sweep or a sizing scan, each experiment of the
//! paper study, each speed of a Campbell diagram ([`chain::campbell_diagram_until`]), and every write of an output file ([`crate::output`]), which then removes its temporary
//! file and never renames it into place. They stop with a typed error ([`Interrupted`]); the command line
//! turns it into the exit code 128 + the signal's number (130 for SIGINT, 143 for SIGTERM).
//!
//! The handlers are written here on `libc::sigaction` because no signal-handling crate is available to
//! the build. A handler does nothing but store the signal's number in an atomic, which is
//! async-signal-safe. It is installed with `SA_RESETHAND`: a second Ctrl-C gets the default action and
//! ends the process at once (for a loop that does not poll), and with `SA_RESTART`, so that the
//! interrupted system calls of ordinary I/O resume.

use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A signal that asks the process to stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Signal {
    /// SIGINT, number 2: Ctrl-C at a terminal.
    Interrupt,
    /// SIGTERM, number 15: the polite request to end (`kill`, service managers).
    Terminate,
}

impl Signal {
    /// The signal's number (POSIX).
    pub fn number(self) -> u8 {
        match self {
            Signal::Interrupt => 2,
            Signal::Terminate => 15,
        }
    }

    /// The shells' exit status of a process ended by the signal: 128 + its number.
    pub fn exit_code(self) -> u8 {
        128 + self.number()
    }

    /// `SIGINT` or `SIGTERM`.
    pub fn name(self) -> &'static str {
        match self {
            Signal::Interrupt => "SIGINT",
            Signal::Terminate => "SIGTERM",
        }
    }

    fn from_number(n: usize) -> Option<Self> {
        match n {
            2 => Some(Signal::Interrupt),
            15 => Some(Signal::Terminate),
            _ => None,
        }
    }
}

impl fmt::Display for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Work stopped because a stop was requested ([`requested`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("interrupted by {signal}")]
#[non_exhaustive]
pub struct Interrupted {
    /// The first signal received.
    pub signal: Signal,
}

/// The number of the first stop signal received, 0 before any.
static RECEIVED: AtomicUsize = AtomicUsize::new(0);

/// The first stop requested, if any.
pub fn requested() -> Option<Signal> {
    Signal::from_number(RECEIVED.load(Ordering::Relaxed))
}

/// `Err` once a stop was requested: the check the long loops make.
///
/// # Errors
/// [`Interrupted`] with the first signal received.
pub fn check() -> Result<(), Interrupted> {
    match requested() {
        Some(signal) => Err(Interrupted { signal }),
        None => Ok(()),
    }
}

/// The [`Interrupted`] error of a loop that stopped because [`requested`] said so (SIGINT if the request
/// could not be read back, which does not happen: the flag is never cleared).
pub(crate) fn stopped() -> Interrupted {
    Interrupted {
        signal: requested().unwrap_or(Signal::Interrupt),
    }
}

/// Requests a stop as if `signal` had been received (the first request wins).
pub fn request(signal: Signal) {
    record(usize::from(signal.number()));
}

/// Stores the first signal's number; async-signal-safe (one atomic compare-and-swap).
fn record(number: usize) {
    let _ = RECEIVED.compare_exchange(0, number, Ordering::SeqCst, Ordering::SeqCst);
}

#[cfg(unix)]
extern "C" fn on_signal(number: libc::c_int) {
    record(usize::try_from(number).unwrap_or(0));
}

/// Installs the SIGINT and SIGTERM handlers (module docs); a no-op where there are no POSIX signals.
///
/// # Errors
/// The operating system's error from `sigaction`.
#[cfg(unix)]
pub fn install() -> std::io::Result<()> {
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: `sigaction` is a plain C struct for which all-zero bytes are a valid value (no handler,
        // no flags, an empty mask); the fields set next make it the intended action.
        let mut action: libc::sigaction = unsafe { std::mem::zeroed() };
        action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        action.sa_flags = libc::SA_RESTART | libc::SA_RESETHAND;
        // SAFETY: `action.sa_mask` is a valid, writable signal set; the handler only stores into an
        // atomic (async-signal-safe), and the old action is not asked for (null).
        let status = unsafe {
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(signal, &action, std::ptr::null_mut())
        };
        if status != 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok(())
}

/// Installs the SIGINT and SIGTERM handlers (module docs); a no-op where there are no POSIX signals.
///
/// # Errors
/// None here.
#[cfg(not(unix))]
pub fn install() -> std::io::Result<()> {
    Ok(())
}

/// A writer that fails once a stop is requested, so that an interrupted output is abandoned (its
/// temporary file removed) instead of completed.
pub(crate) struct Checked<W>(pub(crate) W);

impl<W: std::io::Write> std::io::Write for Checked<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        check().map_err(std::io::Error::other)?;
        self.0.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        check().map_err(std::io::Error::other)?;
        self.0.flush()
    }
}
