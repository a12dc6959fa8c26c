//! [`UrdfPlant`]: a URDF [`Model`] as a [`Plant`].

use std::path::Path;

use nalgebra::{DMatrix, DVector};

use crate::plant::Plant;

use super::aba::aba_unchecked;
use super::coriolis_matrix::mass_matrix_dot_unchecked;
use super::crba::crba_unchecked;
use super::data::Data;
use super::energy::energy_unchecked;
use super::error::RobotError;
use super::forward_dynamics::forward_dynamics_unchecked;
use super::friction::friction_unchecked;
use super::gravity::gravity_unchecked;
use super::model::Model;
use super::model_options::ModelOptions;
use super::rnea::{coriolis_product_unchecked, rnea_unchecked};

const ABA_MIN_DOF_VALUE: usize = 12;

/// A rigid-body plant built from a URDF: `M(q) q'' + C(q, q') q' + G(q) + F(q') = tau`, with
/// the Christoffel-consistent `C` (`Vm` of the paper) and the smooth URDF friction `F`.
/// Its workspace is the model's [`Data`].
#[derive(Clone, Debug)]
pub struct UrdfPlant {
    model: Model,
}

impl UrdfPlant {
    /// From this many joints on, [`Plant::forward_dynamics`] uses the articulated-body
    /// algorithm ([`aba`](super::aba), O(n)) instead of CRBA + Cholesky
    /// ([`forward_dynamics`](super::forward_dynamics), O(n d + n^3)): the measured crossover
    /// (`cargo bench --bench dynamics -- forward_dynamics_crossover`, serial chains).
    pub const ABA_MIN_DOF: usize = ABA_MIN_DOF_VALUE;

    /// Wraps a model.
    pub fn new(model: Model) -> Self {
        Self { model }
    }

    /// Loads a URDF file (see [`Model::from_urdf_file`]).
    ///
    /// # Errors
    /// As [`Model::from_urdf_file`].
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        options: &ModelOptions,
    ) -> Result<Self, RobotError> {
        Model::from_urdf_file(path, options).map(Self::new)
    }

    /// Parses URDF text (see [`Model::from_urdf_str`]).
    ///
    /// # Errors
    /// As [`Model::from_urdf_str`].
    pub fn from_urdf_str(xml: &str, options: &ModelOptions) -> Result<Self, RobotError> {
        Model::from_urdf_str(xml, options).map(Self::new)
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
}

impl Plant for UrdfPlant {
    type Workspace = Data;

    fn dof(&self) -> usize {
        self.model.dof()
    }

    fn workspace(&self) -> Data {
        Data::new(&self.model)
    }

    fn mass_matrix(&self, ws: &mut Data, q: &DVector<f64>, out: &mut DMatrix<f64>) {
        crba_unchecked(&self.model, ws, q);
        out.copy_from(&ws.mass);
    }

    fn mass_matrix_dot(
        &self,
        ws: &mut Data,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        mass_matrix_dot_unchecked(&self.model, ws, q, qdot);
        out.copy_from(&ws.mass_dot);
    }

    fn coriolis_product(
        &self,
        ws: &mut Data,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        coriolis_product_unchecked(&self.model, ws, q, qdot);
        out.copy_from(&ws.coriolis_product);
    }

    fn gravity(&self, ws: &mut Data, q: &DVector<f64>, out: &mut DVector<f64>) {
        gravity_unchecked(&self.model, ws, q);
        out.copy_from(&ws.gravity);
    }

    fn friction(&self, qdot: &DVector<f64>, out: &mut DVector<f64>) {
        friction_unchecked(&self.model, qdot, out);
    }

    fn inverse_dynamics(
        &self,
        ws: &mut Data,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        qddot: &DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        rnea_unchecked(&self.model, ws, q, qdot, qddot);
        friction_unchecked(&self.model, qdot, out);
        *out += &ws.tau;
    }

    fn forward_dynamics(
        &self,
        ws: &mut Data,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        let ok = if self.model.dof() >= Self::ABA_MIN_DOF {
            aba_unchecked(&self.model, ws, q, qdot, tau, true)
        } else {
            forward_dynamics_unchecked(&self.model, ws, q, qdot, tau, true)
        };
        if ok {
            out.copy_from(&ws.qddot);
        }
        ok
    }

    fn energy(&self, ws: &mut Data, q: &DVector<f64>, qdot: &DVector<f64>) -> f64 {
        energy_unchecked(&self.model, ws, q, qdot)
    }
}
