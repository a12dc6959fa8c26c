//! [`UrdfPlant`]: a URDF [`Model`] as a [`Plant`].

use std::path::Path;

use nalgebra::{DMatrix, DVector};

use crate::plant::Plant;

use super::aba::aba_slices;
use super::coriolis_matrix::{mass_matrix_and_dot_slices, mass_matrix_dot_slices};
use super::crba::crba_slices;
use super::data::Data;
use super::energy::energy_unchecked;
use super::error::RobotError;
use super::forward_dynamics::forward_dynamics_slices;
use super::friction::{friction_add, friction_slices, friction_unchecked};
use super::gravity::gravity_slices;
use super::model::Model;
use super::model_options::ModelOptions;
use super::rnea::{coriolis_product_unchecked, rnea_slices};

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

    // The plant's terms on slices of `dof()` entries (matrices column-major), written
    // straight into the caller's buffers: the `Plant` impl below passes its `DVector`s'
    // slices and the fixed-size simulation path (`crate::dim_plant`) its `Const<N>` vectors',
    // so neither copies anything in or out. Lengths are the caller's contract (checked once
    // before a run); a wrong one panics on indexing.

    /// `M(q)` into `out` (n x n).
    pub(crate) fn mass_matrix_into(&self, ws: &mut Data, q: &[f64], out: &mut [f64]) {
        // Pairs not on one root-to-leaf path are structural zeros the CRBA never writes.
        out.fill(0.0);
        crba_slices(&self.model, ws, q, out);
    }

    /// `Mdot(q, q')` into `out` (n x n).
    pub(crate) fn mass_matrix_dot_into(
        &self,
        ws: &mut Data,
        q: &[f64],
        qdot: &[f64],
        out: &mut [f64],
    ) {
        mass_matrix_dot_slices(&self.model, ws, q, qdot, out);
    }

    /// `M(q)` into `mass` and `Mdot(q, q')` into `mass_dot` (n x n each) in one pass (the
    /// same numbers as [`Self::mass_matrix_into`] and [`Self::mass_matrix_dot_into`]).
    pub(crate) fn mass_matrix_and_dot_into(
        &self,
        ws: &mut Data,
        args: [&[f64]; 2],
        mass: &mut [f64],
        mass_dot: &mut [f64],
    ) {
        mass.fill(0.0);
        mass_matrix_and_dot_slices(&self.model, ws, args, mass, mass_dot);
    }

    /// `G(q)` into `out`.
    pub(crate) fn gravity_into(&self, ws: &mut Data, q: &[f64], out: &mut [f64]) {
        gravity_slices(&self.model, ws, q, out);
    }

    /// `F(q')` into `out`.
    pub(crate) fn friction_into(&self, qdot: &[f64], out: &mut [f64]) {
        friction_slices(&self.model, qdot, out);
    }

    /// `M q'' + C q' + G + F` into `out`.
    pub(crate) fn inverse_dynamics_into(
        &self,
        ws: &mut Data,
        [q, qdot, qddot]: [&[f64]; 3],
        out: &mut [f64],
    ) {
        rnea_slices(&self.model, ws, q, qdot, qddot, out);
        friction_add(&self.model, qdot, out);
    }

    /// `q''` under `tau` into `out`; `false` when `M(q)` could not be factorised.
    pub(crate) fn forward_dynamics_into(
        &self,
        ws: &mut Data,
        args: [&[f64]; 3],
        out: &mut [f64],
    ) -> bool {
        if self.model.dof() >= Self::ABA_MIN_DOF {
            aba_slices(&self.model, ws, args, true, out)
        } else {
            forward_dynamics_slices(&self.model, ws, args, true, out)
        }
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
        self.mass_matrix_into(ws, q.as_slice(), out.as_mut_slice());
    }

    fn mass_matrix_dot(
        &self,
        ws: &mut Data,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        out: &mut DMatrix<f64>,
    ) {
        self.mass_matrix_dot_into(ws, q.as_slice(), qdot.as_slice(), out.as_mut_slice());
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
        self.gravity_into(ws, q.as_slice(), out.as_mut_slice());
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
        self.inverse_dynamics_into(
            ws,
            [q.as_slice(), qdot.as_slice(), qddot.as_slice()],
            out.as_mut_slice(),
        );
    }

    fn forward_dynamics(
        &self,
        ws: &mut Data,
        q: &DVector<f64>,
        qdot: &DVector<f64>,
        tau: &DVector<f64>,
        out: &mut DVector<f64>,
    ) -> bool {
        // On failure `out` holds partial values (unspecified by the contract).
        self.forward_dynamics_into(
            ws,
            [q.as_slice(), qdot.as_slice(), tau.as_slice()],
            out.as_mut_slice(),
        )
    }

    fn energy(&self, ws: &mut Data, q: &DVector<f64>, qdot: &DVector<f64>) -> f64 {
        energy_unchecked(&self.model, ws, q, qdot)
    }
}
