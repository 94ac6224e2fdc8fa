//! The study's printed figures.

use std::fmt;

use super::ExperimentFigures;

/// The study's figures (printed by `flexrobot paper`).
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Experiment 1 (ζ_L = 0).
    pub exp1: ExperimentFigures,
    /// Experiment 2 (ζ_L = 15°).
    pub exp2: ExperimentFigures,
    /// The first out-of-plane basis frequency f_v1 of the rig (Hz).
    pub f_v1: f64,
    /// The first out-of-plane frequency of the ζ_L = 15° rig with the hub free and undamped
    /// ([`out_of_plane_mode`], Hz): the upper end of where p1 can oscillate (the held hub gives f_v1).
    pub f_v1_free_hub: f64,
    /// The first out-of-plane mode of the ζ_L = 15° rig with the motor's voltage held (the back-EMF
    /// damping on the hub, [`out_of_plane_mode`]): (damped frequency in Hz, damping ratio). The
    /// controller's feedback at 23 Hz comes on top.
    pub p1_mode_voltage_held: (f64, f64),
    /// The damping ratio of p1 in Experiment 2 measured from the decay of the band-passed ṗ1 in
    /// [`p1_window`] ([`decay_damping_ratio`]).
    pub p1_damping: Option<f64>,
    /// The frequency of p1 in Experiment 2, from the zero crossings of ṗ1 after [`band_pass`], in
    /// [`p1_window`] (Hz). ṗ1 rather than p1: differentiation weakens the slow quasi-static part
    /// −aα_1θ̈_b/ω_v1² (θ̈_b at ~1 Hz) 20-fold against the free oscillation near 23 Hz.
    pub p1_frequency: Option<f64>,
    /// The window [t0, t1] of that measurement (s).
    pub p1_window: (f64, f64),
    /// The least-squares ratio Σf_p1 f_q1 / Σf_q1² of the hub drives of p1 and q1 in Experiment 2.
    pub drive_ratio: f64,
    /// −tan ζ_L of Experiment 2.
    pub expected_drive_ratio: f64,
    /// max_t |θ_e,2 − θ_e,1| (rad).
    pub theta_e_difference: f64,
    /// max_t |q1,2 − q1,1| (m).
    pub q1_difference: f64,
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{:<36} {:>14} {:>14}",
            "", "Experiment 1", "Experiment 2"
        )?;
        writeln!(f, "{:<36} {:>14} {:>14}", "", "ζ_L = 0", "ζ_L = 15°")?;
        let row = |f: &mut fmt::Formatter<'_>, name: &str, a: f64, b: f64| {
            writeln!(f, "{name:<36} {a:>14.4e} {b:>14.4e}")
        };
        let (a, b) = (&self.exp1, &self.exp2);
        row(f, "peak |q1| (m)", a.peak_q1, b.peak_q1)?;
        row(f, "peak |p1| (m)", a.peak_p1, b.peak_p1)?;
        row(
            f,
            "θ_e settling time, 2 % (s)",
            a.settling_time,
            b.settling_time,
        )?;
        row(
            f,
            "θ_e overshoot (fraction of step)",
            a.overshoot,
            b.overshoot,
        )?;
        row(f, "θ_e at the end (rad)", a.final_theta_e, b.final_theta_e)?;
        row(f, "peak |u| (V)", a.peak_voltage, b.peak_voltage)?;
        match self.p1_frequency {
            Some(fr) => writeln!(
                f,
                "p1 frequency, Exp. 2, t in [{:.2}, {:.2}] s: {fr:.3} Hz (f_v1 = {:.3} Hz clamped, {:+.2} %; \
                 {:.3} Hz with the hub free)",
                self.p1_window.0,
                self.p1_window.1,
                self.f_v1,
                100.0 * (fr / self.f_v1 - 1.0),
                self.f_v1_free_hub
            )?,
            None => writeln!(f, "p1 frequency, Exp. 2: too few zero crossings")?,
        }
        writeln!(
            f,
            "p1 damping ratio, Exp. 2: {} (mode with the motor voltage held: {:.3} Hz, ζ = {:.4})",
            self.p1_damping
                .map_or("-".to_string(), |z| format!("{z:.4}")),
            self.p1_mode_voltage_held.0,
            self.p1_mode_voltage_held.1
        )?;
        writeln!(
            f,
            "p1/q1 hub-drive ratio, Exp. 2: {:.6} (−tan 15° = {:.6})",
            self.drive_ratio, self.expected_drive_ratio
        )?;
        writeln!(
            f,
            "Exp. 2 − Exp. 1: max |Δθ_e| = {:.3e} rad, max |Δq1| = {:.3e} m",
            self.theta_e_difference, self.q1_difference
        )
    }
}
