//! The paper's Experiments 1 and 2 reproduced: an LQG servo with an integral state, designed on the
//! linearized ζ_L = 0 rig, steps the end-point angle by 0.3 rad on the full nonlinear model at ζ_L = 0 and
//! at ζ_L = 15° (the same controller). Prints the design (the state ordering, the end-point angle row,
//! the closed-loop eigenvalues, the Riccati residuals) and the report, and writes the CSV files and the
//! figures like the paper's Figs. 4-7.
//!
//! Run with `cargo run --release --example paper [DIR]` (default: a `flexrobot-paper` directory in the
//! system's temporary directory).

use flexrobot::paper::{PRINTED_ORDER, Study, StudyParameters};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("flexrobot-paper"));
    let started = std::time::Instant::now();
    let study = Study::run(StudyParameters::default())?;
    let elapsed = started.elapsed().as_secs_f64();

    let c_e = study.controller.integrated_output();
    println!(
        "Design model: x = [θ_b, q1, q2, θ̇_b, q̇1, q̇2] (printed eq. (25) state i is x[{PRINTED_ORDER:?}[i]])"
    );
    println!(
        "  θ_e = C_e x, C_e = [{}]  (eq. (26); docs/model.md §5.3: [1, 1.1471, −3.9840, 0, 0, 0])",
        c_e.iter()
            .map(|v| format!("{v:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let mut eig = study.controller.closed_loop_eigenvalues();
    eig.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    println!(
        "  loop eigenvalues: {} of them, largest |z| = {:.6} (T_s = {} s)",
        eig.len(),
        eig[0].norm(),
        study.parameters.sample_time
    );
    println!(
        "  Riccati relative residuals: regulator {:.1e}, Kalman filter {:.1e}",
        study.controller.regulator().relative_residual,
        study.controller.filter().relative_residual
    );
    let row = |m: &nalgebra::DMatrix<f64>| {
        m.iter()
            .map(|v| format!("{v:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!(
        "  gains (V per state unit): K_x = [{}], K_I = [{}]",
        row(study.controller.state_gain()),
        row(study.controller.integral_gain())
    );
    println!();
    print!("{}", study.report);
    let written = study.write(&dir)?;
    println!();
    for path in written {
        println!("wrote {}", path.display());
    }
    println!(
        "(2 × {} s simulated in {elapsed:.1} s)",
        study.parameters.t_end
    );
    Ok(())
}
