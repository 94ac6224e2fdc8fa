//! [`lump_fixed_bodies`]: the same chain with its fixed rigid bodies merged into their parents, the form
//! the symbolic equations are built in (fewer bodies per Newton-Euler pass, the same M and h).

use super::chain_model::{ChainModel, Motion, Mount};
use nalgebra::Matrix3;

/// The same chain with every rigid body that hangs by a fixed joint from a rigid parent merged into that
/// parent (its mass, first moment and inertia moved to the parent's frame, its children re-mounted on
/// the parent): the two move as one body, so M and h are unchanged (to round-off), and the generic
/// algorithms do one body's work less per Newton-Euler pass (the elbow-roll arm's payload, fixed to
/// the wrist housing, saves it in each of the 13 mass-matrix columns). A body on a beam, or carrying a
/// beam, is kept as it is.
pub fn lump_fixed_bodies(model: &ChainModel) -> ChainModel {
    let mut out = model.clone();
    let rigid_fixed = |m: &ChainModel, b: usize| {
        let body = &m.bodies[b];
        body.motion == Motion::Fixed
            && body.flexible.is_none()
            && matches!(body.mount, Mount::Rigid { .. })
            && body.parent.is_some_and(|p| m.bodies[p].flexible.is_none())
    };
    while let Some(b) = (1..out.bodies.len()).find(|&b| rigid_fixed(&out, b)) {
        let body = out.bodies.remove(b);
        let (Some(p), Mount::Rigid { translation: r }) = (body.parent, body.mount) else {
            unreachable!("checked by rigid_fixed")
        };
        let rot = body.mount_rotation;
        // Xᵀ I X of `algorithm/mass_matrix.rs`: (m, Rh + m r, R I Rᵀ + 2(r·Rh)𝟙 − Rh rᵀ −
        // r (Rh)ᵀ + m(|r|²𝟙 − r rᵀ)).
        let h = rot * body.first_moment;
        let m = body.mass;
        let inertia = rot * body.inertia * rot.transpose()
            + Matrix3::identity() * (2.0 * r.dot(&h) + m * r.dot(&r))
            - h * r.transpose()
            - r * h.transpose()
            - r * r.transpose() * m;
        let parent = &mut out.bodies[p];
        parent.mass += m;
        parent.first_moment += h + r * m;
        parent.inertia += inertia;
        for c in out.bodies.iter_mut() {
            match c.parent {
                Some(x) if x == b => {
                    c.parent = Some(p);
                    if let Mount::Rigid { translation } = &mut c.mount {
                        *translation = r + rot * *translation;
                    }
                    c.mount_rotation = rot * c.mount_rotation;
                }
                Some(x) if x > b => c.parent = Some(x - 1),
                _ => {}
            }
        }
        for f in out.frames.iter_mut() {
            if f.body == b {
                f.body = p;
                if let Mount::Rigid { translation } = &mut f.mount {
                    *translation = r + rot * *translation;
                }
                f.rotation = rot * f.rotation;
            } else if f.body > b {
                f.body -= 1;
            }
        }
    }
    out
}
