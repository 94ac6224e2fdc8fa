//! The kinematic graph: links as nodes, joints as edges (petgraph `StableDiGraph`), checked to be a tree,
//! with one documented ordering of the generalised coordinates.
//!
//! **Coordinate order.** Depth-first from the root, children in the order their joints appear in the file;
//! for each link in that order, first its joint's coordinate (named after the joint, e.g. `motor`; fixed
//! joints have none), then, for a flexible link, its modal coordinates `LINK.w1 … LINK.wN`, `LINK.v1 …
//! LINK.vM` and, for a twisting link, its twist coordinates `LINK.t1 … LINK.tK`.

use crate::model::description::{BeamDescription, JointDescription, LinkDescription};
use crate::model::error::LoadError;
use flexlink::Plane;
use petgraph::Direction;
use petgraph::stable_graph::{NodeIndex, StableDiGraph};
use std::collections::HashMap;

/// What a generalised coordinate is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateKind {
    /// The coordinate of joint `joint` (index into [`crate::RobotDescription::joints`]): rad or m.
    Joint {
        /// Joint index.
        joint: usize,
    },
    /// Modal coordinate `mode` (0-based) of plane `plane` of link `link` (index into the links): m.
    Modal {
        /// Link index.
        link: usize,
        /// Bending plane.
        plane: Plane,
        /// 0-based mode number.
        mode: usize,
    },
    /// Twist coordinate `mode` (0-based) of link `link` (index into the links): rad.
    Twist {
        /// Link index.
        link: usize,
        /// 0-based mode number.
        mode: usize,
    },
}

/// A generalised coordinate with its stable name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coordinate {
    /// Stable name: the joint name, or `LINK.wK` / `LINK.vK` / `LINK.tK` (K 1-based).
    pub name: String,
    /// What it is.
    pub kind: CoordinateKind,
}

/// A tree of links (nodes, weighted by link index) and joints (edges, weighted by joint index).
#[derive(Debug, Clone)]
pub struct KinematicGraph {
    graph: StableDiGraph<usize, usize>,
    nodes: Vec<NodeIndex>,
    root: usize,
    order: Vec<usize>,
    parent_joint: Vec<Option<usize>>,
    coordinates: Vec<Coordinate>,
}

/// The error for a cycle reached by walking up the parent joints from link `start` (which is on a cycle or
/// below one): names a joint and a link that are on the cycle itself.
fn cycle_error(
    start: usize,
    parent_joint: &[Option<usize>],
    joints: &[JointDescription],
    links: &[LinkDescription],
) -> LoadError {
    let index: HashMap<&str, usize> = links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let mut seen = vec![false; links.len()];
    let mut l = start;
    // Walk up until a link repeats: that link is on the cycle.
    while !seen[l] {
        seen[l] = true;
        match parent_joint[l].and_then(|j| index.get(joints[j].parent.as_str())) {
            Some(&p) => l = p,
            None => break,
        }
    }
    match parent_joint[l] {
        Some(j) => LoadError::Cycle {
            joint: joints[j].name.clone(),
            link: links[l].name.clone(),
            line: joints[j].line,
        },
        None => LoadError::Cycle {
            joint: String::new(),
            link: links[l].name.clone(),
            line: links[l].line,
        },
    }
}

impl KinematicGraph {
    /// Builds and checks the graph: every joint's links exist, no link has two parents, exactly one root,
    /// no cycle. `beams[l]` is link `l`'s beam, whose shapes give the link's modal coordinates.
    pub(crate) fn build(
        links: &[LinkDescription],
        beams: &[Option<BeamDescription>],
        joints: &[JointDescription],
    ) -> Result<Self, LoadError> {
        let mut graph = StableDiGraph::with_capacity(links.len(), joints.len());
        let nodes: Vec<NodeIndex> = (0..links.len()).map(|i| graph.add_node(i)).collect();
        let index: HashMap<&str, usize> = links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        for (ji, j) in joints.iter().enumerate() {
            let find = |role: &'static str, name: &str| {
                index
                    .get(name)
                    .copied()
                    .ok_or_else(|| LoadError::UnknownLink {
                        joint: j.name.clone(),
                        role,
                        link: name.to_string(),
                        suggestion: crate::suggest::nearest(
                            name,
                            links.iter().map(|l| l.name.as_str()),
                        ),
                        line: j.line,
                    })
            };
            let p = find("parent", &j.parent)?;
            let c = find("child", &j.child)?;
            if let Some(first) = parent_joint[c] {
                return Err(LoadError::TwoParents {
                    link: j.child.clone(),
                    first: joints[first].name.clone(),
                    second: j.name.clone(),
                    line: j.line,
                });
            }
            if p == c {
                return Err(LoadError::Cycle {
                    joint: j.name.clone(),
                    link: j.child.clone(),
                    line: j.line,
                });
            }
            parent_joint[c] = Some(ji);
            graph.add_edge(nodes[p], nodes[c], ji);
        }
        if links.is_empty() {
            return Err(LoadError::MissingElement {
                element: "robot".into(),
                owner: Default::default(),
                child: "link".into(),
                line: 1,
            });
        }
        let roots: Vec<usize> = (0..links.len())
            .filter(|&i| parent_joint[i].is_none())
            .collect();
        if roots.len() > 1 {
            return Err(LoadError::MultipleRoots {
                links: roots.iter().map(|&i| links[i].name.clone()).collect(),
            });
        }
        // With at most one parent per link, every link lies on a path to the root or on a cycle; if there
        // is no root, every link does (walking up from any link repeats a link).
        let Some(&root) = roots.first() else {
            return Err(cycle_error(0, &parent_joint, joints, links));
        };
        // Depth-first order from the root, children in file order of their joints.
        let mut order = Vec::with_capacity(links.len());
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            order.push(l);
            let mut kids: Vec<(usize, usize)> = graph
                .edges_directed(nodes[l], Direction::Outgoing)
                .map(|e| (*e.weight(), graph[petgraph::visit::EdgeRef::target(&e)]))
                .collect();
            kids.sort_unstable();
            stack.extend(kids.iter().rev().map(|&(_, child)| child));
        }
        if order.len() < links.len() {
            let unreached = (0..links.len())
                .find(|i| !order.contains(i))
                .unwrap_or(root);
            let ji = parent_joint[unreached].unwrap_or(0);
            return Err(LoadError::Cycle {
                joint: joints[ji].name.clone(),
                link: links[unreached].name.clone(),
                line: joints[ji].line,
            });
        }
        let mut coordinates = Vec::new();
        for &l in &order {
            if let Some(ji) = parent_joint[l]
                && joints[ji].kind.is_actuated()
            {
                coordinates.push(Coordinate {
                    name: joints[ji].name.clone(),
                    kind: CoordinateKind::Joint { joint: ji },
                });
            }
            if let Some(beam) = &beams[l] {
                let name = &links[l].name;
                for (plane, tag, n) in [
                    (Plane::W, 'w', beam.shapes(Plane::W)),
                    (Plane::V, 'v', beam.shapes(Plane::V)),
                ] {
                    for mode in 0..n {
                        coordinates.push(Coordinate {
                            name: format!("{name}.{tag}{}", mode + 1),
                            kind: CoordinateKind::Modal {
                                link: l,
                                plane,
                                mode,
                            },
                        });
                    }
                }
                for mode in 0..beam.twist_shapes() {
                    coordinates.push(Coordinate {
                        name: format!("{name}.t{}", mode + 1),
                        kind: CoordinateKind::Twist { link: l, mode },
                    });
                }
            }
        }
        // Names are unique; a clash between a joint and a modal coordinate (a joint called `beam.w1`) is
        // reported at the joint.
        let mut names: HashMap<&str, CoordinateKind> = HashMap::new();
        for c in &coordinates {
            if let Some(first) = names.insert(c.name.as_str(), c.kind) {
                let line = match (first, c.kind) {
                    (CoordinateKind::Joint { joint }, _) | (_, CoordinateKind::Joint { joint }) => {
                        joints[joint].line
                    }
                    (
                        _,
                        CoordinateKind::Modal { link, .. } | CoordinateKind::Twist { link, .. },
                    ) => links[link].line,
                };
                return Err(LoadError::Duplicate {
                    what: "coordinate",
                    name: c.name.clone(),
                    line,
                });
            }
        }
        Ok(Self {
            graph,
            nodes,
            root,
            order,
            parent_joint,
            coordinates,
        })
    }

    /// Index of the root link.
    pub fn root(&self) -> usize {
        self.root
    }
    /// Link indices in depth-first (topological) order from the root.
    pub fn order(&self) -> &[usize] {
        &self.order
    }
    /// The joint whose child is link `link`, if any (none for the root).
    pub fn parent_joint(&self, link: usize) -> Option<usize> {
        self.parent_joint[link]
    }
    /// The joints whose parent is link `link`, in file order.
    pub fn child_joints(&self, link: usize) -> Vec<usize> {
        let mut v: Vec<usize> = self
            .graph
            .edges_directed(self.nodes[link], Direction::Outgoing)
            .map(|e| *e.weight())
            .collect();
        v.sort_unstable();
        v
    }
    /// The generalised coordinates, in the documented order.
    pub fn coordinates(&self) -> &[Coordinate] {
        &self.coordinates
    }
    /// The underlying petgraph graph (node weight: link index; edge weight: joint index).
    pub fn petgraph(&self) -> &StableDiGraph<usize, usize> {
        &self.graph
    }
}
