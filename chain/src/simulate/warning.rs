//! [`SimulationWarning`]: what a finished run should tell its reader, each naming the link and the time;
//! and the run's result that carries them with the integrator statistics ([`RunReport`]).

use super::trajectory::RunStats;

/// The tip deflection, as a fraction of the link's length, up to which the second-order beam model was
/// measured against a geometrically exact beam: 0.05, where the converged model is within 0.5 % of it
/// (within 0.1 % at about 0.02, 4-5 % off at 0.11; docs/model.md §6.9, "How far the second order
/// reaches"). Beyond it the energies' third-order terms, which the model leaves out, matter.
pub const MEASURED_DEFLECTION_RANGE: f64 = 0.05;

/// The same for a beam with `curvature="nonlinear"` (docs/model.md §2.8): 0.15, where the converged model
/// is within 0.7 % of a geometrically exact beam (0.25 % at 0.11, 2.4 % at 0.21: the two-link arm's
/// manoeuvre scaled, BENCHMARKS.md).
pub const MEASURED_DEFLECTION_RANGE_NONLINEAR: f64 = 0.15;

/// The deflection range of a link's beam model: [`MEASURED_DEFLECTION_RANGE_NONLINEAR`] with the nonlinear
/// curvature, else [`MEASURED_DEFLECTION_RANGE`].
pub fn measured_deflection_range(link: &flexlink::FlexibleLink) -> f64 {
    if link.params().nonlinear_curvature {
        MEASURED_DEFLECTION_RANGE_NONLINEAR
    } else {
        MEASURED_DEFLECTION_RANGE
    }
}

/// A property of a finished run that its reader should know.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationWarning {
    /// A flexible link's tip deflection |[w(L), v(L)]| / L (link frame) exceeded `limit`
    /// ([`MEASURED_DEFLECTION_RANGE`]) during the run: the model was not measured that far
    /// (docs/model.md §6.9). Named once per link, at its peak over the accepted steps and output rows.
    #[error(
        "flexible link `{link}`: the tip deflected {:.2} % of the link's length at t = {time:.6} s, \
         beyond the {:.0} % up to which its beam model was measured against an exact beam \
         (docs/model.md §6.9; with `curvature=\"nonlinear\"` the range is 15 %, §2.8)",
        .peak * 100.0, .limit * 100.0
    )]
    DeflectionBeyondRange {
        /// The flexible link.
        link: String,
        /// The peak tip deflection |[w(L), v(L)]| / L, a fraction of the link's length.
        peak: f64,
        /// Time of the peak (s).
        time: f64,
        /// The limit it exceeded, a fraction of the length ([`MEASURED_DEFLECTION_RANGE`]).
        limit: f64,
    },
}

impl SimulationWarning {
    /// The link the warning names.
    pub fn link(&self) -> &str {
        match self {
            SimulationWarning::DeflectionBeyondRange { link, .. } => link,
        }
    }

    /// The time the warning names (s).
    pub fn time(&self) -> f64 {
        match self {
            SimulationWarning::DeflectionBeyondRange { time, .. } => *time,
        }
    }
}

/// What a finished [`Simulation::run_into`](super::Simulation::run_into) returns besides its rows.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct RunReport {
    /// Integrator statistics.
    pub stats: RunStats,
    /// What the run should tell its reader, in the order of the model's flexible links.
    pub warnings: Vec<SimulationWarning>,
}

/// Each flexible link's peak tip deflection over a run, as a fraction of its length, and its time;
/// sized once per run, updated without allocating.
#[derive(Debug, Clone, Default)]
pub(super) struct DeflectionPeaks {
    /// Per flexible link, in the model's order: (peak |[w(L), v(L)]| / L, time (s)).
    peaks: Vec<(f64, f64)>,
}

impl DeflectionPeaks {
    /// No peak yet for `links` flexible links.
    pub(super) fn new(links: usize) -> Self {
        Self {
            peaks: vec![(0.0, 0.0); links],
        }
    }

    /// Takes link `k`'s tip deflection `[w, v]` (m) at time `t` for a link of length `length` (m); the
    /// earliest time keeps a tie.
    pub(super) fn note(&mut self, k: usize, t: f64, [w, v]: [f64; 2], length: f64) {
        let ratio = w.hypot(v) / length;
        if let Some(p) = self.peaks.get_mut(k)
            && ratio > p.0
        {
            *p = (ratio, t);
        }
    }

    /// A warning for each link whose peak exceeded its range; `links` names them, each with its range
    /// ([`measured_deflection_range`]).
    pub(super) fn warnings<'a>(
        &self,
        links: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Vec<SimulationWarning> {
        links
            .into_iter()
            .zip(&self.peaks)
            .filter(|((_, limit), (peak, _))| peak > limit)
            .map(
                |((link, limit), &(peak, time))| SimulationWarning::DeflectionBeyondRange {
                    link: link.to_string(),
                    peak,
                    time,
                    limit,
                },
            )
            .collect()
    }
}
