//! [`JetPass`]: the scratch of one inverse-dynamics pass on [`Jet<N>`].

use super::Jet;
use super::width::Family;
use crate::model::ChainModel;
use crate::workspace::ChainWorkspace;

/// The scratch of one forward-mode pass of the inverse dynamics on [`Jet<N>`]: a workspace and the
/// coordinates, rates and accelerations (length nq, zero until seeded), for derivatives along N
/// directions (the simulator's state Jacobian, the static equilibrium's stiffness).
pub(crate) struct JetPass<const N: usize> {
    pub(crate) ws: ChainWorkspace<Jet<N>>,
    pub(crate) q: Vec<Jet<N>>,
    pub(crate) qd: Vec<Jet<N>>,
    pub(crate) qdd: Vec<Jet<N>>,
}

impl<const N: usize> JetPass<N> {
    pub(crate) fn new(model: &ChainModel) -> Self {
        let z = vec![Jet::<N>::from(0.0); model.nq()];
        Self {
            ws: ChainWorkspace::new(model),
            q: z.clone(),
            qd: z.clone(),
            qdd: z,
        }
    }
}

/// [`JetPass`] at each width, for [`super::width::ByWidth`].
pub(crate) struct JetPasses;

impl Family for JetPasses {
    type At<const N: usize> = JetPass<N>;
}
