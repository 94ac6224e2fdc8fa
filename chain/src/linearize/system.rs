//! The results: the continuous [`LinearSystem`] with its [`SecondOrderForm`], state truncation, and the
//! zero-order-hold [`DiscreteSystem`].

use super::error::LinearizeError;
use crate::model::CoordinateRole;
use crate::suggest::nearest;
use control::zoh;
use nalgebra::DMatrix;

/// The second-order form over the coordinate states s: M q̈_s + D q̇_s + K q_s = B u + G i (deviations from
/// the operating point; for a prescribed joint with an acceleration input its row is q̈_P = u).
#[derive(Debug, Clone, PartialEq)]
pub struct SecondOrderForm {
    /// The coordinate names of s.
    pub coordinates: Vec<String>,
    /// Mass M (kg, kg·m, kg·m²), rows of free coordinates = ∂R/∂q̈.
    pub mass: DMatrix<f64>,
    /// Damping D = ∂R/∂q̇ (modal damping, friction, back-EMF, gyroscopic terms).
    pub damping: DMatrix<f64>,
    /// Stiffness K = ∂R/∂q (elastic, geometric, gravity, centrifugal terms).
    pub stiffness: DMatrix<f64>,
    /// Input matrix B (columns: the inputs).
    pub input: DMatrix<f64>,
    /// Current coupling G (columns: the current states; N k_t on the motor's joint row).
    pub current: DMatrix<f64>,
    /// The symmetric mass matrix M(q₀) restricted to s (for kinetic energies; equals `mass` when no
    /// joint is prescribed).
    pub kinetic_mass: DMatrix<f64>,
}

/// The linearized system ẋ = A x + B u, y = C x + D u in deviations from the operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// Robot name.
    pub robot: String,
    /// A, n × n.
    pub a: DMatrix<f64>,
    /// B, n × m.
    pub b: DMatrix<f64>,
    /// C, p × n.
    pub c: DMatrix<f64>,
    /// D, p × m (zero: every output is a function of the state).
    pub d: DMatrix<f64>,
    /// State names (`q:<coordinate>`, `qd:<coordinate>`, `i:<joint>`).
    pub state_names: Vec<String>,
    /// Input names ([`Input::name`](super::Input::name)).
    pub input_names: Vec<String>,
    /// Output names ([`Output::name`](super::Output::name)).
    pub output_names: Vec<String>,
    /// The role of each coordinate state (the first `coordinates.len()` states are their q, the next their
    /// q̇).
    pub coordinates: Vec<CoordinateRole>,
    /// x₀.
    pub state0: Vec<f64>,
    /// u₀.
    pub input0: Vec<f64>,
    /// y₀.
    pub output0: Vec<f64>,
    /// f(x₀, u₀) = ẋ at the operating point (zero at an equilibrium).
    pub state_derivative0: Vec<f64>,
    /// The second-order form of the coordinate states.
    pub second_order: SecondOrderForm,
}

/// A zero-order-hold discretization x_{k+1} = Φ x_k + Γ u_k, y_k = C x_k + D u_k.
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteSystem {
    /// Sample time (s).
    pub sample_time: f64,
    /// Φ = e^{AT}.
    pub phi: DMatrix<f64>,
    /// Γ = ∫₀ᵀ e^{As} ds B.
    pub gamma: DMatrix<f64>,
    /// C.
    pub c: DMatrix<f64>,
    /// D.
    pub d: DMatrix<f64>,
    /// State names.
    pub state_names: Vec<String>,
    /// Input names.
    pub input_names: Vec<String>,
    /// Output names.
    pub output_names: Vec<String>,
}

impl LinearSystem {
    /// Number of states.
    pub fn nx(&self) -> usize {
        self.state_names.len()
    }

    /// The index of state `name`.
    pub fn state(&self, name: &str) -> Option<usize> {
        self.state_names.iter().position(|n| n == name)
    }

    /// Zero-order-hold discretization with sample time `dt` (s) ([`control::zoh`]).
    ///
    /// # Errors
    /// [`LinearizeError::Discretize`] for a non-positive `dt` or a matrix exponential that overflows.
    pub fn discretize(&self, dt: f64) -> Result<DiscreteSystem, LinearizeError> {
        let (phi, gamma) = zoh(&self.a, &self.b, dt)?;
        Ok(DiscreteSystem {
            sample_time: dt,
            phi,
            gamma,
            c: self.c.clone(),
            d: self.d.clone(),
            state_names: self.state_names.clone(),
            input_names: self.input_names.clone(),
            output_names: self.output_names.clone(),
        })
    }

    /// Truncation to the states named in `keep` (in the system's order): the other states are held at zero
    /// (direct truncation of the assumed-modes basis: dropping `q:beam.v1` and `qd:beam.v1` removes that
    /// mode). The second-order form keeps the coordinates whose q and q̇ are both kept.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownState`] (with a suggestion).
    pub fn select_states(&self, keep: &[&str]) -> Result<LinearSystem, LinearizeError> {
        for k in keep {
            if self.state(k).is_none() {
                return Err(LinearizeError::UnknownState {
                    name: k.to_string(),
                    suggestion: nearest(k, self.state_names.iter().map(String::as_str)),
                });
            }
        }
        let idx: Vec<usize> = (0..self.nx())
            .filter(|&i| keep.contains(&self.state_names[i].as_str()))
            .collect();
        let ns = self.coordinates.len();
        let kept_coordinates: Vec<usize> = (0..ns)
            .filter(|&c| idx.contains(&c) && idx.contains(&(ns + c)))
            .collect();
        let n_i = self.second_order.current.ncols();
        let kept_currents: Vec<usize> = (0..n_i).filter(|&k| idx.contains(&(2 * ns + k))).collect();
        let so = &self.second_order;
        let sub = |m: &DMatrix<f64>, r: &[usize], c: &[usize]| {
            DMatrix::from_fn(r.len(), c.len(), |i, j| m[(r[i], c[j])])
        };
        let all_u: Vec<usize> = (0..self.b.ncols()).collect();
        let all_y: Vec<usize> = (0..self.c.nrows()).collect();
        Ok(LinearSystem {
            robot: self.robot.clone(),
            a: sub(&self.a, &idx, &idx),
            b: sub(&self.b, &idx, &all_u),
            c: sub(&self.c, &all_y, &idx),
            d: self.d.clone(),
            state_names: idx.iter().map(|&i| self.state_names[i].clone()).collect(),
            input_names: self.input_names.clone(),
            output_names: self.output_names.clone(),
            coordinates: kept_coordinates
                .iter()
                .map(|&c| self.coordinates[c].clone())
                .collect(),
            state0: idx.iter().map(|&i| self.state0[i]).collect(),
            input0: self.input0.clone(),
            output0: self.output0.clone(),
            state_derivative0: idx.iter().map(|&i| self.state_derivative0[i]).collect(),
            second_order: SecondOrderForm {
                coordinates: kept_coordinates
                    .iter()
                    .map(|&c| so.coordinates[c].clone())
                    .collect(),
                mass: sub(&so.mass, &kept_coordinates, &kept_coordinates),
                damping: sub(&so.damping, &kept_coordinates, &kept_coordinates),
                stiffness: sub(&so.stiffness, &kept_coordinates, &kept_coordinates),
                input: sub(&so.input, &kept_coordinates, &all_u),
                current: sub(&so.current, &kept_coordinates, &kept_currents),
                kinetic_mass: sub(&so.kinetic_mass, &kept_coordinates, &kept_coordinates),
            },
        })
    }

    /// Truncation to the named coordinates (their q and q̇ states) and every current state.
    ///
    /// # Errors
    /// [`LinearizeError::UnknownState`] for a coordinate that is not a state.
    pub fn keep_coordinates(&self, coordinates: &[&str]) -> Result<LinearSystem, LinearizeError> {
        let mut names = Vec::new();
        for c in coordinates {
            names.push(format!("q:{c}"));
            names.push(format!("qd:{c}"));
        }
        names.extend(
            self.state_names
                .iter()
                .filter(|n| n.starts_with("i:"))
                .cloned(),
        );
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        self.select_states(&refs)
    }
}
