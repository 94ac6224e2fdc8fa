//! `flexrobot equations` and `flexrobot codegen`: output shape, LaTeX well-formedness, kept parameters, the
//! exit codes of bad input (2, never 101), and output directories written whole or not at all.

use assert_cmd::Command;
use std::path::PathBuf;

fn robot(stem: &str) -> PathBuf {
    testkit::robots::robot_path(&format!("{stem}.urdf"))
}

fn flexrobot(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A fresh directory path under the temp dir (not created), removed on drop.
struct TempPath(PathBuf);

impl TempPath {
    fn new(tag: &str) -> Self {
        let p = std::env::temp_dir().join(format!(
            "flexrobot-cli-symbolic-{}-{tag}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&p);
        Self(p)
    }
    fn s(&self) -> &str {
        self.0.to_str().unwrap()
    }
}

impl Drop for TempPath {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Braces balance and never close before they open; `\left(` pairs with `\right)`.
fn well_formed(latex: &str) -> bool {
    let mut depth = 0i64;
    for c in latex.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        if depth < 0 {
            return false;
        }
    }
    depth == 0 && latex.matches(r"\left(").count() == latex.matches(r"\right)").count()
}

#[test]
fn equations_of_the_rig_have_one_row_per_coordinate() {
    // Reference: the rig's five coordinates (motor, two w modes, two v modes), and the structure of the
    // corrected eqs. (23)-(24) and the hub equation: the hub row equals τ, the modal rows 0, each modal row
    // has its stiffness term K q_i and the centrifugal term in θ̇².
    let out = flexrobot(&["equations", robot("paper_rig_roll15").to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    let rows: Vec<&str> = s.lines().filter(|l| l.starts_with('[')).collect();
    assert_eq!(rows.len(), 5);
    assert!(rows[0].starts_with("[motor]") && rows[0].ends_with("= tau[0]"));
    for (row, q) in rows[1..].iter().zip(["q[1]", "q[2]", "q[3]", "q[4]"]) {
        assert!(row.ends_with("= 0"), "{row}");
        assert!(row.contains(&format!("*{q} ")), "{row}");
        assert!(row.contains("qd[0]^2"), "{row}");
    }
}

#[test]
fn latex_equations_are_well_formed_and_use_the_named_symbols() {
    let out = flexrobot(&[
        "equations",
        robot("paper_rig_roll15").to_str().unwrap(),
        "--latex",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(well_formed(&s), "{s}");
    assert!(s.contains(r"\begin{align}") && s.contains(r"\end{align}"));
    for term in [
        r"\ddot{\theta}",
        r"\dot{\theta}",
        r"\ddot{q}_{1}",
        r"\ddot{p}_{2}",
        r"{\dot{\theta}}^{2}",
        r"&= \tau",
        r"&= 0",
    ] {
        assert!(s.contains(term), "missing {term}");
    }
    assert_eq!(s.matches(r" \\").count(), 4, "rows separated by \\\\");
}

#[test]
fn kept_parameters_appear_as_symbols() {
    // Reference: the modal stiffness is K_w = EI_z ∫φ''φ'' and the damping 2ζωμ with ω ∝ √EI_z (docs/model.md
    // §3), so EI_z appears linearly and as √EI_z; ζ_L through sin and cos.
    let out = flexrobot(&[
        "equations",
        robot("paper_rig_roll15").to_str().unwrap(),
        "--latex",
        "--keep",
        "EI_z",
        "--keep",
        "zeta_L",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(well_formed(&s));
    assert!(s.contains(r"\sqrt{EI_{z}}"));
    assert!(s.contains(r"EI_{z} q_{1}"));
    assert!(s.contains(r"\sin\left(\zeta_{L}\right)"));
    assert!(s.contains("kept parameters: EI_z (nominal 1.8666666666666667e0), zeta_L"));
}

#[test]
fn bad_parameters_exit_2_with_the_reason() {
    let rig = robot("paper_rig_roll15");
    for (keep, expect) in [
        ("L", "is not a parameter that can be kept"),
        ("mass", "candidates: none"),
        ("m_p", "`m_p` is ambiguous"),
        ("zeta_L:motor", "candidates: clamp"),
    ] {
        let out = flexrobot(&["equations", rig.to_str().unwrap(), "--keep", keep]);
        assert_eq!(out.status.code(), Some(2), "{keep}");
        assert!(
            text(&out.stderr).contains(expect),
            "{keep}: {}",
            text(&out.stderr)
        );
    }
    let arm = robot("elbow_roll_arm");
    let out = flexrobot(&["equations", arm.to_str().unwrap(), "--keep", "EI_z"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("candidates: upper_arm, forearm"));
}

#[test]
fn codegen_writes_the_directory_whole_and_reports_sizes() {
    let dir = TempPath::new("c");
    let rig = robot("paper_rig_roll15");
    let out = flexrobot(&[
        "codegen",
        rig.to_str().unwrap(),
        "--lang",
        "c",
        "--out",
        dir.s(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    assert!(s.contains("forward_dynamics") && s.contains("common-subexpression"));
    let c = std::fs::read_to_string(dir.0.join("paper_rig_roll15.c")).unwrap();
    let h = std::fs::read_to_string(dir.0.join("paper_rig_roll15.h")).unwrap();
    assert!(c.contains("void paper_rig_roll15_forward_dynamics(const double q[5]"));
    assert!(h.contains("#define PAPER_RIG_ROLL15_NQ 5"));
    // Regenerating into the same directory replaces it.
    let again = flexrobot(&[
        "codegen",
        rig.to_str().unwrap(),
        "--lang",
        "c",
        "--out",
        dir.s(),
    ]);
    assert!(again.status.success());
    // A directory holding someone else's file is refused and left as it was.
    std::fs::write(dir.0.join("notes.txt"), "mine").unwrap();
    let refused = flexrobot(&[
        "codegen",
        rig.to_str().unwrap(),
        "--lang",
        "rust",
        "--out",
        dir.s(),
    ]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(text(&refused.stderr).contains("notes.txt"));
    assert!(!dir.0.join("paper_rig_roll15.rs").exists());
    assert_eq!(
        std::fs::read_to_string(dir.0.join("notes.txt")).unwrap(),
        "mine"
    );
    // No partial directories are left behind.
    let parent = dir.0.parent().unwrap();
    let stem = dir.0.file_name().unwrap().to_string_lossy().into_owned();
    assert!(
        std::fs::read_dir(parent)
            .unwrap()
            .filter_map(|e| e.ok())
            .all(|e| !e
                .file_name()
                .to_string_lossy()
                .starts_with(&format!(".{stem}.")))
    );
}

#[test]
fn codegen_rust_with_a_kept_parameter_takes_params() {
    let dir = TempPath::new("rust");
    let out = flexrobot(&[
        "codegen",
        robot("paper_rig_roll15").to_str().unwrap(),
        "--lang",
        "rust",
        "--out",
        dir.s(),
        "--keep",
        "h",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let rs = std::fs::read_to_string(dir.0.join("paper_rig_roll15.rs")).unwrap();
    assert!(rs.contains("pub const NP: usize = 1;"));
    assert!(rs.contains(
        "pub fn forward_dynamics(q: &[f64; 5], qd: &[f64; 5], tau: &[f64; 5], params: &[f64; 1], out: &mut [f64; 5])"
    ));
}
