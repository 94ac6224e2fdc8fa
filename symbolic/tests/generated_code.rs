//! Generated Rust and C of every shipped robot compile (rustc and the system C compiler, no network, no dependencies) and compute
//! what the generic f64 path computes.
//!
//! Reference: `chain`'s f64 mass matrix, bias and forward dynamics at random states: M and h to 1e-12 of
//! their scale (the generated code performs the DAG's operations; only the simplifier's reassociations
//! differ); q̈ by its backward error (1e-12) and within cond(M)·10³ε of the f64 solve.

mod common;

use common::*;
use std::path::Path;
use std::process::{Command, Stdio};
use symbolic::{Lang, SymbolicRobot, robot_module};

const RUST_MAIN: &str = r#"
#[allow(clippy::all, unused_parens)]
mod robot {
    include!("robot.rs");
}
use robot::NQ;
fn main() {
    let text = std::io::read_to_string(std::io::stdin()).unwrap();
    let v: Vec<f64> = text.split_whitespace().map(|s| s.parse().unwrap()).collect();
    for c in v.chunks(3 * NQ) {
        let q: [f64; NQ] = c[..NQ].try_into().unwrap();
        let qd: [f64; NQ] = c[NQ..2 * NQ].try_into().unwrap();
        let tau: [f64; NQ] = c[2 * NQ..].try_into().unwrap();
        let mut m = [0.0; NQ * NQ];
        let mut h = [0.0; NQ];
        let mut a = [0.0; NQ];
        robot::mass_matrix(&q, &mut m);
        robot::bias(&q, &qd, &mut h);
        robot::forward_dynamics(&q, &qd, &tau, &mut a);
        for x in m.iter().chain(&h).chain(&a) {
            println!("{x:?}");
        }
    }
}
"#;

fn c_main(prefix: &str, nq: usize) -> String {
    format!(
        r#"#include <stdio.h>
#include "{prefix}.h"
int main(void) {{
    double q[{nq}], qd[{nq}], tau[{nq}], m[{nn}], h[{nq}], a[{nq}];
    for (;;) {{
        for (int i = 0; i < {nq}; i++) if (scanf("%lf", &q[i]) != 1) return 0;
        for (int i = 0; i < {nq}; i++) if (scanf("%lf", &qd[i]) != 1) return 1;
        for (int i = 0; i < {nq}; i++) if (scanf("%lf", &tau[i]) != 1) return 1;
        {prefix}_mass_matrix(q, m);
        {prefix}_bias(q, qd, h);
        {prefix}_forward_dynamics(q, qd, tau, a);
        for (int i = 0; i < {nn}; i++) printf("%.17g\n", m[i]);
        for (int i = 0; i < {nq}; i++) printf("%.17g\n", h[i]);
        for (int i = 0; i < {nq}; i++) printf("%.17g\n", a[i]);
    }}
}}
"#,
        nn = nq * nq
    )
}

fn run(exe: &Path, input: &str) -> Vec<f64> {
    use std::io::Write;
    let mut child = Command::new(exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("the compiled program runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout)
        .unwrap()
        .split_whitespace()
        .map(|s| s.parse().unwrap())
        .collect()
}

fn compile(cmd: &mut Command) {
    let out = cmd.output().expect("the compiler runs");
    assert!(
        out.status.success(),
        "compilation failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Compiles the generated code of each robot with `build` (which returns the executable) and checks it.
fn check(lang: Lang, build: impl Fn(&Path, &SymbolicRobot, &str) -> std::path::PathBuf) {
    let mut rng = SplitMix(23);
    for path in robot_files() {
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let dir = tempfile::tempdir().unwrap();
        let model = model(&path);
        let sym = SymbolicRobot::new(&model);
        let nq = sym.nq();
        let module = robot_module(&sym, lang, "robot");
        let exe = build(dir.path(), &sym, &module.source);
        if lang == Lang::C {
            assert!(module.header.contains("void robot_forward_dynamics"));
        }
        let mut input = String::new();
        let mut refs = Vec::new();
        let mut taus = Vec::new();
        for _ in 0..3 {
            let (q, qd) = random_state(&mut rng, &sym.is_joint);
            let tau: Vec<f64> = (0..nq).map(|_| rng.symmetric(1.0)).collect();
            for x in q.iter().chain(&qd).chain(&tau) {
                input.push_str(&format!("{x:?}\n"));
            }
            refs.push(reference(&model, &q, &qd, &tau));
            taus.push(tau);
        }
        let got = run(&exe, &input);
        assert_eq!(got.len(), 3 * (nq * nq + 2 * nq), "{stem}: output count");
        for (k, (m, h, a)) in refs.iter().enumerate() {
            let g = &got[k * (nq * nq + 2 * nq)..(k + 1) * (nq * nq + 2 * nq)];
            let (gm, rest) = g.split_at(nq * nq);
            let (gh, ga) = rest.split_at(nq);
            for (what, x, y) in [("M", gm, m), ("h", gh, h)] {
                let e = rel_err(x, y);
                assert!(e < 1e-12, "{lang:?} {stem}: {what} differs by {e:e}");
            }
            check_accelerations(&format!("{lang:?} {stem}"), m, h, &taus[k], ga, a);
        }
    }
}

#[test]
fn generated_rust_compiles_and_matches_the_generic_path() {
    check(Lang::Rust, |dir, _, source| {
        std::fs::write(dir.join("robot.rs"), source).unwrap();
        std::fs::write(dir.join("main.rs"), RUST_MAIN).unwrap();
        let exe = dir.join("main");
        compile(
            Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
                .args(["--edition", "2024", "-C", "opt-level=1", "-o"])
                .arg(&exe)
                .arg(dir.join("main.rs")),
        );
        exe
    });
}

#[test]
fn generated_c_compiles_and_matches_the_generic_path() {
    check(Lang::C, |dir, sym, source| {
        let module = robot_module(sym, Lang::C, "robot");
        std::fs::write(dir.join("robot.c"), source).unwrap();
        std::fs::write(dir.join("robot.h"), &module.header).unwrap();
        std::fs::write(dir.join("main.c"), c_main("robot", sym.nq())).unwrap();
        let exe = dir.join("main");
        compile(
            Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
                .args(["-std=c99", "-O1", "-Wall", "-Werror", "-o"])
                .arg(&exe)
                .arg(dir.join("main.c"))
                .arg(dir.join("robot.c"))
                .arg("-lm"),
        );
        exe
    });
}

const RUST_MAIN_PARAMS: &str = r#"
#[allow(clippy::all, unused_parens)]
mod robot {
    include!("robot.rs");
}
use robot::{NP, NQ};
fn main() {
    let text = std::io::read_to_string(std::io::stdin()).unwrap();
    let v: Vec<f64> = text.split_whitespace().map(|s| s.parse().unwrap()).collect();
    let q: [f64; NQ] = v[..NQ].try_into().unwrap();
    let qd: [f64; NQ] = v[NQ..2 * NQ].try_into().unwrap();
    let tau: [f64; NQ] = v[2 * NQ..3 * NQ].try_into().unwrap();
    let p: [f64; NP] = v[3 * NQ..].try_into().unwrap();
    let mut m = [0.0; NQ * NQ];
    let mut h = [0.0; NQ];
    let mut a = [0.0; NQ];
    robot::mass_matrix(&q, &p, &mut m);
    robot::bias(&q, &qd, &p, &mut h);
    robot::forward_dynamics(&q, &qd, &tau, &p, &mut a);
    for x in m.iter().chain(&h).chain(&a) {
        println!("{x:?}");
    }
}
"#;

/// Kept parameters as inputs of the generated code. Reference: the f64 path of the rig file edited to
/// E = 55 GPa and h = 0.08 m (the loader reads the edited text): M and h to 1e-12 of their scale, q̈ by its
/// backward error (as in `tests/parameters.rs`).
#[test]
fn generated_rust_with_kept_parameters_matches_the_edited_robot() {
    let text = std::fs::read_to_string(robot("paper_rig_roll15")).unwrap();
    let r = chain::from_str(&text).unwrap();
    let keep = ["E".to_string(), "h".to_string()];
    let sym = SymbolicRobot::with_parameters(&r, [0.0, 0.0, -9.81], &keep).unwrap();
    let nq = sym.nq();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("robot.rs"),
        robot_module(&sym, Lang::Rust, "robot").source,
    )
    .unwrap();
    std::fs::write(dir.path().join("main.rs"), RUST_MAIN_PARAMS).unwrap();
    let exe = dir.path().join("main");
    compile(
        Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
            .args(["--edition", "2024", "-C", "opt-level=1", "-o"])
            .arg(&exe)
            .arg(dir.path().join("main.rs")),
    );
    let edited = text
        .replace(r#"youngs_modulus="70e9""#, r#"youngs_modulus="55e9""#)
        .replace(
            r#"<origin xyz="0.05 0 0" rpy="0.2617"#,
            r#"<origin xyz="0.08 0 0" rpy="0.2617"#,
        );
    assert_ne!(edited, text);
    let model =
        chain::ChainModel::new(&chain::from_str(&edited).unwrap(), [0.0, 0.0, -9.81]).unwrap();
    let mut rng = SplitMix(31);
    let (q, qd) = random_state(&mut rng, &sym.is_joint);
    let tau: Vec<f64> = (0..nq).map(|_| rng.symmetric(1.0)).collect();
    let mut input = String::new();
    for x in q.iter().chain(&qd).chain(&tau).chain(&[55e9, 0.08]) {
        input.push_str(&format!("{x:?}\n"));
    }
    let got = run(&exe, &input);
    let (m, h, _) = reference(&model, &q, &qd, &tau);
    let (gm, rest) = got.split_at(nq * nq);
    let (gh, ga) = rest.split_at(nq);
    assert!(rel_err(gm, &m) < 1e-12, "M {:e}", rel_err(gm, &m));
    assert!(rel_err(gh, &h) < 1e-12, "h {:e}", rel_err(gh, &h));
    let r: Vec<f64> = tau.iter().zip(&h).map(|(t, h)| t - h).collect();
    assert!(backward_error(&m, ga, &r) < 1e-12);
}
