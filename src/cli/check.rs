//! `flexrobot check`: load and validate a robot file, and keep its flexible links' `<inertial>`s their
//! rigid limits (`--fix-inertials`).

use super::common::{Failure, bad, emit, failed, load, read_text};
use flexrobot::inertials::{InertialFix, fix_inertials};
use std::path::{Path, PathBuf};

/// Load and validate a robot file (URDF with the flexrobot extension).
///
/// Lists the load warnings (stderr: non-physical rigid inertias with their repair, elements outside URDF,
/// a flexible link without `<inertial>` (other URDF tools see it as massless), a <robot> without a name;
/// errors under --strict). Warns (stderr) for each flexible link whose tip carries a joint and each plane
/// whose shapes leave more than 5 % of the beam's static tip compliance out (the tip's force and moment
/// then converge slowly). A flexible link's `<inertial>` is the whole link's rigid limit
/// (docs/urdf-extension.md); one that disagrees with its beam is an error, and one lighter than its beam (a
/// file written with the `<inertial>` as the body at the clamp alone) is what `--fix-inertials` repairs.
/// Exits 0 when the file is valid, 2 with the error (naming the element, link or joint, attribute and line)
/// when it is not.
///
/// Example: flexrobot check robots/paper_rig_roll15.urdf
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The robot file.
    robot: PathBuf,
    /// Rewrite, in place, each flexible link's `<inertial>` that is missing or weighs less than its beam as
    /// the link's rigid limit: the beam's own part plus the attachment, an `<inertial>` lighter than the
    /// beam being read as the attachment alone (the body at the clamp). Every other byte is kept.
    #[arg(long)]
    fix_inertials: bool,
    #[command(flatten)]
    load: super::args::Loading,
}

/// The fraction of a plane's static tip compliance the shapes may leave out before `check` warns.
const TRUNCATION_WARNING: f64 = 0.05;

/// Runs the command.
pub fn run(a: &CheckArgs) -> Result<(), Failure> {
    let path = &a.robot;
    if a.fix_inertials {
        fix(path)?;
    }
    let r = load(path, a.load).map_err(|f| match inertials_hint(path) {
        Some(hint) => bad(format!("{}\n{hint}", f.message)),
        None => f,
    })?;
    let info = flexrobot::info::RobotInfo::new(&r);
    for l in &info.links {
        let Some(b) = l.beam.as_ref().filter(|b| !b.tip_joints.is_empty()) else {
            continue;
        };
        for (tag, t) in [("w", &b.truncation_w), ("v", &b.truncation_v)] {
            if t.left_out() > TRUNCATION_WARNING {
                eprintln!(
                    "{}: warning: link `{}`, plane {tag}: the {} shapes capture {:.1} % of the static \
                     tip-force and {:.1} % of the tip-moment compliance (more than {:.0} % left out); \
                     add modes, basis=\"clamped-tip-mass\" or corrections=\"tip\" on its <flex:beam>",
                    path.display(),
                    l.name,
                    t.shapes,
                    100.0 * t.tip_force_captured,
                    100.0 * t.tip_moment_captured,
                    100.0 * TRUNCATION_WARNING
                );
            }
        }
    }
    let warned = match r.warnings().len() {
        0 => String::new(),
        1 => ", 1 load warning (above)".into(),
        n => format!(", {n} load warnings (above)"),
    };
    emit(&format!(
        "{}: ok: robot `{}`, {} links, {} joints, {} coordinates{warned}\n",
        path.display(),
        r.name(),
        r.links().len(),
        r.joints().len(),
        r.graph().coordinates().len()
    ));
    Ok(())
}

/// The hint for a file whose flexible-link `<inertial>`s disagree with their beams.
fn inertials_hint(path: &Path) -> Option<String> {
    let links = chain::flexible_inertials(&std::fs::read_to_string(path).ok()?).ok()?;
    let bad: Vec<&str> = links
        .iter()
        .filter(|l| {
            matches!(
                l.attachment,
                Err(chain::AttachmentProblem::NegativeMass { .. })
            )
        })
        .map(|l| l.link.as_str())
        .collect();
    (!bad.is_empty()).then(|| {
        format!(
            "note: the <inertial> of a flexible link is the whole link's rigid limit, beam included; if \
             that of {} holds only the body at the clamp, `flexrobot check --fix-inertials {}` rewrites it \
             as the beam plus that body",
            bad.join(", "),
            path.display()
        )
    })
}

/// Rewrites the file's flexible-link `<inertial>`s that are missing or disagree with their beams.
fn fix(path: &Path) -> Result<(), Failure> {
    let source = read_text(path)?;
    let (fixed, fixes) =
        fix_inertials(&source).map_err(|e| bad(format!("{}: {e}", path.display())))?;
    for f in &fixes {
        match f {
            InertialFix::Added { link, line } => eprintln!(
                "{}: line {line}: flexible link `{link}`: wrote its beam's rigid limit as its <inertial>",
                path.display()
            ),
            InertialFix::ReadAsAttachment {
                link,
                problem,
                line,
            } => eprintln!(
                "{}: line {line}: flexible link `{link}`: its <inertial> minus the beam leaves {problem}; \
                 read it as the body at the clamp and wrote the beam's rigid limit plus that body",
                path.display()
            ),
            _ => {}
        }
    }
    if fixed != source {
        flexrobot::output::write_atomically(path, |w| w.write_all(fixed.as_bytes()))
            .map_err(|e| failed(e.to_string()))?;
    }
    Ok(())
}
