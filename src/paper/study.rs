//! Both experiments with the one controller, and the files they write.

use chain::{ChainModel, RobotDescription};
use control::DiscreteController;
use std::path::{Path, PathBuf};

use super::{
    DesignModel, ExperimentFigures, ExperimentRun, PaperError, RIG_ROLL0_URDF, RIG_ROLL15_URDF,
    Report, Sensors, StudyParameters, band_pass, decay_damping_ratio, design_controller,
    design_model, hub_drive, out_of_plane_mode, p1_window, run_experiment, zero_crossing_frequency,
};

/// Both experiments with the one controller, and the report.
#[derive(Debug, Clone)]
pub struct Study {
    /// The parameters used.
    pub parameters: StudyParameters,
    /// The ζ_L = 0 design model.
    pub design: DesignModel,
    /// The rig's sensors (ζ_L = 0 rig).
    pub sensors: Sensors,
    /// The controller as designed (at rest).
    pub controller: DiscreteController,
    /// Experiment 1 (ζ_L = 0).
    pub exp1: ExperimentRun,
    /// Experiment 2 (ζ_L = 15°).
    pub exp2: ExperimentRun,
    /// The figures.
    pub report: Report,
}

/// Loads one of the shipped rigs.
fn shipped(name: &str, text: &str) -> Result<RobotDescription, PaperError> {
    chain::from_str(text).map_err(|source| PaperError::Load {
        rig: name.to_string(),
        source: Box::new(source),
    })
}

impl Study {
    /// Runs the study on the shipped rigs (`robots/paper_rig_roll0.urdf`, `paper_rig_roll15.urdf`).
    ///
    /// # Errors
    /// [`PaperError::Option`] for a non-positive time parameter, and the errors of [`design_model`],
    /// [`design_controller`], [`run_experiment`].
    pub fn run(parameters: StudyParameters) -> Result<Self, PaperError> {
        let rig0 = shipped("paper_rig_roll0", RIG_ROLL0_URDF)?;
        let rig15 = shipped("paper_rig_roll15", RIG_ROLL15_URDF)?;
        Self::run_on(&rig0, &rig15, parameters)
    }

    /// Runs the study on two rigs: `rig0` (the design rig and Experiment 1) and `rig15` (Experiment 2).
    ///
    /// # Errors
    /// As for [`Study::run`].
    pub fn run_on(
        rig0: &RobotDescription,
        rig15: &RobotDescription,
        parameters: StudyParameters,
    ) -> Result<Self, PaperError> {
        let p = parameters;
        for (option, value) in [
            ("sample_time", p.sample_time),
            ("t_end", p.t_end),
            ("output_interval", p.output_interval),
            ("step", p.step.abs()),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PaperError::Option { option, value });
            }
        }
        let model0 = ChainModel::new(rig0, [0.0; 3]).map_err(|source| PaperError::Load {
            rig: rig0.name().to_owned(),
            source: Box::new(source),
        })?;
        let design = design_model(rig0, &model0)?;
        let sensors = Sensors::new(rig0, &model0, design.coordinates)?;
        let controller = design_controller(&design, &sensors, &p)?;
        let exp1 = run_experiment("Experiment 1", rig0, &controller, &p)?;
        let exp2 = run_experiment("Experiment 2", rig15, &controller, &p)?;
        let f1 = ExperimentFigures::of(&exp1, p.step);
        let f2 = ExperimentFigures::of(&exp2, p.step);
        let f_v1 = model0
            .bodies()
            .iter()
            .find_map(|b| b.flexible.as_ref())
            .map_or(f64::NAN, |f| {
                f.basis_frequencies(flexlink::Plane::V)[0] / std::f64::consts::TAU
            });
        let dt = p.output_interval;
        let filtered = band_pass(&exp2.p1_rate, dt, p.sample_time, f_v1);
        let window = p1_window(&exp2.t, &filtered, f_v1);
        let p1_frequency = zero_crossing_frequency(&exp2.t, &filtered, window.0, window.1);
        let f_v1_free_hub = out_of_plane_mode(rig15, None).map_or(f64::NAN, |m| m.0);
        let p1_mode_voltage_held =
            out_of_plane_mode(rig15, Some(design.back_emf_damping)).unwrap_or((f64::NAN, f64::NAN));
        let p1_damping = p1_frequency
            .and_then(|f| decay_damping_ratio(&exp2.t, &filtered, window.0, window.1, f));
        let (fq, fp) = hub_drive(rig15, &exp2)?;
        let num: f64 = fq.iter().zip(&fp).map(|(a, b)| a * b).sum();
        let den: f64 = fq.iter().map(|a| a * a).sum();
        let max_diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        };
        let report = Report {
            exp1: f1,
            exp2: f2,
            f_v1,
            f_v1_free_hub,
            p1_mode_voltage_held,
            p1_damping,
            p1_frequency,
            p1_window: window,
            drive_ratio: num / den,
            expected_drive_ratio: -exp2.roll.tan(),
            theta_e_difference: max_diff(&exp1.theta_e, &exp2.theta_e),
            q1_difference: max_diff(&exp1.q[0], &exp2.q[0]),
        };
        Ok(Self {
            parameters: p,
            design,
            sensors,
            controller,
            exp1,
            exp2,
            report,
        })
    }

    /// The file names [`Study::write`] writes, in order.
    pub const FILES: [&'static str; 6] = [
        "exp1.csv",
        "exp2.csv",
        "fig4_theta_e.png",
        "fig5_p1_exp1.png",
        "fig6_q1.png",
        "fig7_p1_exp2.png",
    ];

    /// Writes [`Study::FILES`] into `dir` (created if absent), all or none: everything is written into a
    /// fresh staging directory inside `dir` first, and only when every file is complete are they renamed
    /// into place (renames within one directory, which replace each target atomically). Returns the
    /// paths.
    ///
    /// CSV columns: `t` (s), `theta_b`, `theta_e` (rad), `q1`, `q2`, `p1`, `p2` (m), `u` (V), `i` (A).
    ///
    /// # Errors
    /// [`PaperError::Write`] naming the file. A failure while writing leaves `dir`'s files as they were;
    /// only a failing rename (which the operating system does not do within a writable directory) could
    /// leave some replaced. The staging directory is removed either way. [`PaperError::Interrupted`] once
    /// a stop is requested ([`crate::interrupt`]): nothing is replaced.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, PaperError> {
        let write_error = |path: &Path, message: String| PaperError::Write {
            path: path.to_path_buf(),
            message,
        };
        std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e.to_string()))?;
        let staging = dir.join(format!(".flexrobot-paper.{}.tmp", std::process::id()));
        let _ = std::fs::remove_dir_all(&staging);
        std::fs::create_dir(&staging).map_err(|e| write_error(&staging, e.to_string()))?;
        let result = self.write_into(&staging);
        // An interrupted process leaves the directory as it was.
        let result = result.and_then(|()| Ok(crate::interrupt::check()?));
        let result = result.and_then(|()| {
            let mut written = Vec::new();
            for name in Self::FILES {
                let target = dir.join(name);
                std::fs::rename(staging.join(name), &target)
                    .map_err(|e| write_error(&target, e.to_string()))?;
                written.push(target);
            }
            Ok(written)
        });
        let _ = std::fs::remove_dir_all(&staging);
        result
    }

    fn write_into(&self, dir: &Path) -> Result<(), PaperError> {
        for (run, name) in [(&self.exp1, Self::FILES[0]), (&self.exp2, Self::FILES[1])] {
            let path = dir.join(name);
            write_csv(run, &path).map_err(|e| PaperError::Write {
                path: path.clone(),
                message: e.to_string(),
            })?;
        }
        let plot_error = |name: &str, e: crate::plot::PlotError| PaperError::Write {
            path: dir.join(name),
            message: e.to_string(),
        };
        let (e1, e2) = (&self.exp1, &self.exp2);
        let r = self.parameters.step;
        let figures: [(&str, &str, &ExperimentRun, Vec<crate::plot::Panel>); 4] = [
            (
                Self::FILES[2],
                "Fig. 4: end-point angle θ_e, both experiments",
                e1,
                vec![crate::plot::Panel {
                    y_label: "end-point angle θ_e (rad)".into(),
                    series: vec![
                        ("θ_e, Exp. 1 (ζ_L = 0)".into(), e1.theta_e.clone()),
                        ("θ_e, Exp. 2 (ζ_L = 15°)".into(), e2.theta_e.clone()),
                    ],
                    references: vec![("reference".into(), r)],
                }],
            ),
            (
                Self::FILES[3],
                "Fig. 5: first out-of-plane mode p1, Exp. 1 (ζ_L = 0)",
                e1,
                vec![crate::plot::Panel {
                    y_label: "p1 (m)".into(),
                    series: vec![
                        ("p1, Exp. 1 (ζ_L = 0)".into(), e1.p[0].clone()),
                        ("p1, Exp. 2, for scale".into(), e2.p[0].clone()),
                    ],
                    references: Vec::new(),
                }],
            ),
            (
                Self::FILES[4],
                "Fig. 6: first in-plane mode q1, both experiments",
                e1,
                vec![crate::plot::Panel {
                    y_label: "q1 (m)".into(),
                    series: vec![
                        ("q1, Exp. 1 (ζ_L = 0)".into(), e1.q[0].clone()),
                        ("q1, Exp. 2 (ζ_L = 15°)".into(), e2.q[0].clone()),
                    ],
                    references: Vec::new(),
                }],
            ),
            (
                Self::FILES[5],
                "Fig. 7: first out-of-plane mode p1, Exp. 2 (ζ_L = 15°)",
                e2,
                vec![crate::plot::Panel {
                    y_label: "p1 (m)".into(),
                    series: vec![("p1, Exp. 2".into(), e2.p[0].clone())],
                    references: Vec::new(),
                }],
            ),
        ];
        for (name, title, run, panels) in figures {
            crate::plot::plot_panels(&dir.join(name), title, &run.t, &panels)
                .map_err(|e| plot_error(name, e))?;
        }
        Ok(())
    }
}

/// Writes one run's CSV (the columns of [`Study::write`]).
fn write_csv(run: &ExperimentRun, path: &Path) -> Result<(), crate::output::WriteError> {
    crate::output::write_atomically(path, |w| write_csv_to(run, w))
}

/// One run's CSV onto `w`.
fn write_csv_to(run: &ExperimentRun, w: &mut dyn std::io::Write) -> std::io::Result<()> {
    writeln!(w, "t,theta_b,theta_e,q1,q2,p1,p2,u,i")?;
    for k in 0..run.t.len() {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            run.t[k],
            run.theta_b[k],
            run.theta_e[k],
            run.q[0][k],
            run.q[1][k],
            run.p[0][k],
            run.p[1][k],
            run.voltage[k],
            run.current[k]
        )?;
    }
    Ok(())
}
