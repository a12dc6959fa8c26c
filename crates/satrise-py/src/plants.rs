//! The plants: a `Plant` base class with the dynamics terms, and `TwoLinkArm`, `Pendulum`,
//! `NLinkArm` and `UrdfRobot`. Every input is shape-checked and must be finite before it
//! reaches a Rust algorithm.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use nalgebra::{DMatrix, DVector};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use satrise_sim::any_plant::{AnyPlant, AnyWorkspace};
use satrise_sim::forward_failure::{self, ForwardFailure};
use satrise_sim::plant::Plant as _;
use satrise_sim::robot::{self, ModelOptions, RobotError, UrdfPlant};
use satrise_sim::scenario::PlantSpec;

use crate::convert;
use crate::errors;
use crate::fast;

/// A rigid-body plant `M(q) q'' + Vm(q, q') q' + G(q) + F(q') = tau` in SI units. Vectors
/// have shape (dof,), matrices (dof, dof). Not constructed directly: use `TwoLinkArm`,
/// `Pendulum`, `NLinkArm` or `UrdfRobot`.
#[pyclass(module = "satrise._satrise", name = "Plant", subclass, frozen)]
#[derive(Debug)]
pub struct Plant {
    /// The plant.
    pub inner: AnyPlant,
    /// The plant's workspace, built once and reused by every call (the GIL serialises
    /// the calls; the lock only makes the frozen class `Sync`).
    workspace: Mutex<AnyWorkspace>,
}

impl Clone for Plant {
    fn clone(&self) -> Self {
        Self::new(self.inner.clone())
    }
}

impl Plant {
    /// A plant with its workspace.
    pub fn new(inner: AnyPlant) -> Self {
        let workspace = Mutex::new(inner.workspace());
        Self { inner, workspace }
    }

    /// Runs `f` with the cached workspace. A poisoned lock (a panic elsewhere while it was
    /// held, which no algorithm here does) is recovered: the workspace holds only scratch
    /// buffers that every algorithm overwrites before reading.
    fn with_workspace<R>(&self, f: impl FnOnce(&mut AnyWorkspace) -> R) -> R {
        let mut guard = self
            .workspace
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        f(&mut guard)
    }

    fn vec(&self, py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<DVector<f64>> {
        fast::vector(py, obj, name, self.inner.dof())
    }

    fn square(&self) -> DMatrix<f64> {
        let n = self.inner.dof();
        DMatrix::zeros(n, n)
    }

    /// A URDF robot's `M(q)` straight from the CRBA's workspace (no intermediate matrix);
    /// None for the other plants.
    fn urdf_mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &DVector<f64>,
    ) -> Option<PyResult<Bound<'py, PyArray2<f64>>>> {
        self.with_workspace(|ws| match (&self.inner, ws) {
            (AnyPlant::Urdf(p), AnyWorkspace::Urdf(data)) => {
                robot::crba(p.model(), data, q).ok()?;
                let m = data.mass_matrix();
                Some(
                    checked(py, (), m.iter(), "mass_matrix", "M(q)")
                        .map(|()| fast::symmetric_array(py, m)),
                )
            }
            _ => None,
        })
    }
}

/// The `InputError` of a plant method whose output `signal` overflowed from finite inputs
/// (as the controller's `Overflow`): `gravity([-1e308, 5e-324, -1e308])` sums the angles to
/// infinity, `energy([0, 0], [1e200, 0])` squares the rate.
fn overflow(py: Python<'_>, method: &str, signal: &str) -> PyErr {
    errors::input(
        py,
        format!(
            "{method}: {signal} overflowed although every input was finite (inputs out of range)"
        ),
    )
}

/// `out` when every entry is finite, else [`overflow`].
fn checked<'a, T>(
    py: Python<'_>,
    out: T,
    values: impl IntoIterator<Item = &'a f64>,
    method: &str,
    signal: &str,
) -> PyResult<T> {
    if values.into_iter().all(|x| x.is_finite()) {
        Ok(out)
    } else {
        Err(overflow(py, method, signal))
    }
}

fn plant_error(py: Python<'_>, e: &satrise_sim::scenario::ScenarioError) -> PyErr {
    errors::input(py, e.to_string().replace("invalid scenario: ", ""))
}

#[pymethods]
impl Plant {
    /// Number of generalized coordinates.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }

    /// The inertia matrix `M(q)` (symmetric positive definite).
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof, dof)
    ///     `M(q)`, a new array.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.vec(py, q, "q")?;
        if let Some(m) = self.urdf_mass_matrix(py, &q) {
            return m;
        }
        let mut out = self.square();
        self.with_workspace(|ws| self.inner.mass_matrix(ws, &q, &mut out));
        checked(py, (), out.iter(), "mass_matrix", "M(q)")?;
        Ok(fast::matrix_array(py, &out))
    }

    /// `Mdot(q, qdot) = sum_k dM/dq_k qdot_k`.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    /// qdot : array_like, shape (dof,)
    ///     Joint velocities.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof, dof)
    ///     `Mdot(q, qdot)`.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn mass_matrix_dot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.vec(py, q, "q")?;
        let qdot = self.vec(py, qdot, "qdot")?;
        let mut out = self.square();
        self.with_workspace(|ws| self.inner.mass_matrix_dot(ws, &q, &qdot, &mut out));
        checked(py, (), out.iter(), "mass_matrix_dot", "Mdot(q, qdot)")?;
        Ok(fast::matrix_array(py, &out))
    }

    /// The centripetal-Coriolis matrix `Vm(q, qdot)` (Christoffel-consistent: `Mdot - 2 Vm`
    /// is skew-symmetric).
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    /// qdot : array_like, shape (dof,)
    ///     Joint velocities.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof, dof)
    ///     `Vm(q, qdot)`.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.vec(py, q, "q")?;
        let qdot = self.vec(py, qdot, "qdot")?;
        let mut out = self.square();
        self.with_workspace(|ws| -> PyResult<()> {
            match (&self.inner, ws) {
                (AnyPlant::TwoLink(p), _) => p.coriolis_matrix(&q, &qdot, &mut out),
                (AnyPlant::NLink(p), AnyWorkspace::NLink(w)) => {
                    p.coriolis_matrix(w, &q, &qdot, &mut out);
                }
                (AnyPlant::Urdf(p), AnyWorkspace::Urdf(data)) => {
                    robot::coriolis_matrix(p.model(), data, &q, &qdot)
                        .map_err(|e| errors::robot(py, &e))?;
                    out.copy_from(data.coriolis_matrix());
                }
                // The pendulum has none; a workspace of another plant cannot occur (built
                // together in `Plant::new`).
                _ => {}
            }
            Ok(())
        })?;
        checked(py, (), out.iter(), "coriolis_matrix", "Vm(q, qdot)")?;
        Ok(fast::matrix_array(py, &out))
    }

    /// `Vm(q, qdot) qdot`.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    /// qdot : array_like, shape (dof,)
    ///     Joint velocities.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof,)
    ///     `Vm(q, qdot) qdot`.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn coriolis_product<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.vec(py, q, "q")?;
        let qdot = self.vec(py, qdot, "qdot")?;
        let mut out = DVector::zeros(self.inner.dof());
        self.with_workspace(|ws| self.inner.coriolis_product(ws, &q, &qdot, &mut out));
        checked(py, (), out.iter(), "coriolis_product", "Vm(q, qdot) qdot")?;
        Ok(convert::to_array1(py, &out))
    }

    /// The gravity vector `G(q)`.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof,)
    ///     `G(q)`, a new array.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.vec(py, q, "q")?;
        let mut out = DVector::zeros(self.inner.dof());
        self.with_workspace(|ws| self.inner.gravity(ws, &q, &mut out));
        checked(py, (), out.iter(), "gravity", "G(q)")?;
        Ok(convert::to_array1(py, &out))
    }

    /// The smooth friction `F(qdot) = fd qdot + fs tanh(k qdot)`.
    ///
    /// Parameters
    /// ----------
    /// qdot : array_like, shape (dof,)
    ///     Joint velocities.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof,)
    ///     `F(qdot)`.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn friction<'py>(
        &self,
        py: Python<'py>,
        qdot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let qdot = self.vec(py, qdot, "qdot")?;
        let mut out = DVector::zeros(self.inner.dof());
        self.inner.friction(&qdot, &mut out);
        checked(py, (), out.iter(), "friction", "F(qdot)")?;
        Ok(convert::to_array1(py, &out))
    }

    /// Inverse dynamics with friction, `tau = M qddot + Vm qdot + G + F`.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    /// qdot : array_like, shape (dof,)
    ///     Joint velocities.
    /// qddot : array_like, shape (dof,)
    ///     Joint accelerations.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof,)
    ///     `tau`.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.vec(py, q, "q")?;
        let qdot = self.vec(py, qdot, "qdot")?;
        let qddot = self.vec(py, qddot, "qddot")?;
        let mut out = DVector::zeros(self.inner.dof());
        self.with_workspace(|ws| {
            self.inner.inverse_dynamics(ws, &q, &qdot, &qddot, &mut out);
        });
        checked(py, (), out.iter(), "inverse_dynamics", "tau")?;
        Ok(convert::to_array1(py, &out))
    }

    /// Forward dynamics: `qddot` solving `M qddot = tau - Vm qdot - G - F`.
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    /// qdot : array_like, shape (dof,)
    ///     Joint velocities.
    /// tau : array_like, shape (dof,)
    ///     Joint torques (N m or N).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof,)
    ///     `qddot`, a new array.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf input, an `M(q)` that cannot be factorised, or an overflow.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.vec(py, q, "q")?;
        let qdot = self.vec(py, qdot, "qdot")?;
        let tau = self.vec(py, tau, "tau")?;
        let mut out = DVector::zeros(self.inner.dof());
        let why = self.with_workspace(|ws| {
            if self.inner.forward_dynamics(ws, &q, &qdot, &tau, &mut out) {
                None
            } else {
                let zero = DVector::zeros(q.len());
                Some(forward_failure::diagnose(
                    &self.inner,
                    ws,
                    &q,
                    &qdot,
                    &tau,
                    &zero,
                ))
            }
        });
        match why {
            None => Ok(convert::to_array1(py, &out)),
            Some(ForwardFailure::NotPositiveDefinite) => Err(errors::input(
                py,
                "forward_dynamics: M(q) is not positive definite: forward dynamics is undefined",
            )),
            Some(f) => Err(overflow(
                py,
                "forward_dynamics",
                errors::python_signal(f.signal()),
            )),
        }
    }

    /// Total mechanical energy (kinetic plus potential).
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    /// qdot : array_like, shape (dof,)
    ///     Joint velocities.
    ///
    /// Returns
    /// -------
    /// float
    ///     The energy (J).
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn energy(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qdot: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let q = self.vec(py, q, "q")?;
        let qdot = self.vec(py, qdot, "qdot")?;
        let e = self.with_workspace(|ws| self.inner.energy(ws, &q, &qdot));
        checked(py, e, [&e], "energy", "the energy")
    }

    fn __repr__(&self) -> String {
        match &self.inner {
            AnyPlant::TwoLink(p) => format!(
                "TwoLinkArm(p1={:?}, p2={:?}, p3={:?}, fd={:?}, fs={:?}, friction_sharpness={:?})",
                p.p1, p.p2, p.p3, p.fd, p.fs, p.friction_sharpness
            ),
            AnyPlant::Pendulum(p) => format!(
                "Pendulum(mass={:?}, com_distance={:?}, inertia={:?}, gravity={:?}, viscous={:?}, \
                 coulomb={:?})",
                p.mass, p.com_distance, p.inertia, p.gravity, p.viscous, p.coulomb
            ),
            AnyPlant::NLink(p) => format!(
                "NLinkArm(dof={}, gravity={:?})",
                p.links().len(),
                p.gravity_acceleration()
            ),
            AnyPlant::Urdf(p) => format!(
                "UrdfRobot(name={:?}, dof={}, joints={:?})",
                p.model().name(),
                p.model().dof(),
                p.model().joint_names()
            ),
        }
    }
}

/// The planar two-link direct-drive arm (no gravity); parameters default to the
/// literature's values (`p1 = 3.473, p2 = 0.196, p3 = 0.242` kg m^2, friction `fd`, `fs`).
///
/// Parameters
/// ----------
/// p1, p2, p3 : float, optional
///     The inertia parameters (kg m^2), `> 0` with `p1 p2 > (p2 + p3)^2`.
/// fd, fs : sequence of 2 float, optional
///     Viscous (N m s) and Coulomb (N m) friction per joint, `>= 0`.
/// friction_sharpness : float, optional
///     k of `tanh(k qdot)` in the Coulomb term, `>= 0`.
///
/// Raises
/// ------
/// InputError
///     A parameter out of range.
#[pyclass(module = "satrise._satrise", name = "TwoLinkArm", extends = Plant, frozen)]
#[derive(Debug)]
pub struct TwoLinkArm;

#[pymethods]
impl TwoLinkArm {
    /// Raises `InputError` unless `p1, p2, p3 > 0` with `p1 p2 > (p2 + p3)^2` and friction
    /// `>= 0`.
    #[new]
    #[pyo3(signature = (*, p1=None, p2=None, p3=None, fd=None, fs=None, friction_sharpness=None))]
    fn py_new(
        py: Python<'_>,
        p1: Option<&Bound<'_, PyAny>>,
        p2: Option<&Bound<'_, PyAny>>,
        p3: Option<&Bound<'_, PyAny>>,
        fd: Option<&Bound<'_, PyAny>>,
        fs: Option<&Bound<'_, PyAny>>,
        friction_sharpness: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (p1, p2, p3) = (
            convert::opt_real(p1, "p1")?,
            convert::opt_real(p2, "p2")?,
            convert::opt_real(p3, "p3")?,
        );
        let fd = convert::opt_array::<2>(py, fd, "fd")?;
        let fs = convert::opt_array::<2>(py, fs, "fs")?;
        let friction_sharpness = convert::opt_real(friction_sharpness, "friction_sharpness")?;
        if let Some(k) = friction_sharpness {
            if !(k.is_finite() && k >= 0.0) {
                return Err(errors::input(
                    py,
                    format!("friction_sharpness must be finite and >= 0, got {k}"),
                ));
            }
        }
        let spec = PlantSpec::TwoLink {
            p1,
            p2,
            p3,
            fd,
            fs,
            friction_sharpness,
            urdf: false,
        };
        let inner = spec
            .build(Path::new("."))
            .map_err(|e| plant_error(py, &e))?;
        Ok(PyClassInitializer::from(Plant::new(inner)).add_subclass(Self))
    }
}

/// A 1-DoF pendulum: a uniform rod of `length` (m) and `mass` (kg) under `gravity` (m/s^2;
/// 0 for a rotary joint on a vertical axis), with viscous (N m s) and Coulomb (N m) friction.
///
/// Parameters
/// ----------
/// length, mass : float
///     The rod's length (m) and mass (kg), `> 0`.
/// viscous, coulomb : float, default 0.0
///     Friction (N m s, N m), finite and `>= 0`.
/// gravity : float, default 9.81
///     m/s^2, finite.
///
/// Raises
/// ------
/// InputError
///     A parameter out of range.
#[pyclass(module = "satrise._satrise", name = "Pendulum", extends = Plant, frozen)]
#[derive(Debug)]
pub struct Pendulum;

#[pymethods]
impl Pendulum {
    /// Raises `InputError` unless `length > 0`, `mass > 0`, friction is finite and `>= 0`
    /// and gravity is finite.
    #[new]
    #[pyo3(
        signature = (length, mass, *, viscous=None, coulomb=None, gravity=None),
        text_signature = "(length, mass, *, viscous=0.0, coulomb=0.0, gravity=9.81)"
    )]
    fn py_new(
        py: Python<'_>,
        length: &Bound<'_, PyAny>,
        mass: &Bound<'_, PyAny>,
        viscous: Option<&Bound<'_, PyAny>>,
        coulomb: Option<&Bound<'_, PyAny>>,
        gravity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let (length, mass) = (
            convert::real(length, "length")?,
            convert::real(mass, "mass")?,
        );
        let viscous = convert::opt_real(viscous, "viscous")?.unwrap_or(0.0);
        let coulomb = convert::opt_real(coulomb, "coulomb")?.unwrap_or(0.0);
        let gravity = convert::opt_real(gravity, "gravity")?.unwrap_or(9.81);
        if !(viscous.is_finite() && viscous >= 0.0 && coulomb.is_finite() && coulomb >= 0.0) {
            return Err(errors::input(
                py,
                format!(
                    "friction must be finite and >= 0, got viscous={viscous}, coulomb={coulomb}"
                ),
            ));
        }
        let spec = PlantSpec::Pendulum {
            length,
            mass,
            viscous,
            coulomb,
            gravity: Some(gravity),
        };
        let inner = spec
            .build(Path::new("."))
            .map_err(|e| plant_error(py, &e))?;
        Ok(PyClassInitializer::from(Plant::new(inner)).add_subclass(Self))
    }
}

/// One link given as a mapping `{"length", "mass", "viscous"?, "coulomb"?}` or a tuple
/// `(length, mass[, viscous, coulomb])`.
fn link_spec(
    py: Python<'_>,
    index: usize,
    obj: &Bound<'_, PyAny>,
) -> PyResult<satrise_sim::scenario::LinkSpec> {
    let bad = || {
        errors::input(
            py,
            format!(
                "links[{index}] must be a dict with length and mass (and optional viscous, coulomb) or a tuple (length, mass[, viscous, coulomb]), got {}",
                convert::type_name(obj)
            ),
        )
    };
    let number = |v: Option<Bound<'_, PyAny>>, default: Option<f64>| -> PyResult<f64> {
        match v {
            Some(v) => v.extract::<f64>().map_err(|_| bad()),
            None => default.ok_or_else(bad),
        }
    };
    if let Ok(d) = obj.cast::<PyDict>() {
        for key in d.keys() {
            let k: String = key.extract().map_err(|_| bad())?;
            if !matches!(k.as_str(), "length" | "mass" | "viscous" | "coulomb") {
                return Err(errors::input(
                    py,
                    format!(
                        "links[{index}]: unknown key {k:?} (expected length, mass, viscous, coulomb)"
                    ),
                ));
            }
        }
        return Ok(satrise_sim::scenario::LinkSpec {
            length: number(d.get_item("length")?, None)?,
            mass: number(d.get_item("mass")?, None)?,
            viscous: number(d.get_item("viscous")?, Some(0.0))?,
            coulomb: number(d.get_item("coulomb")?, Some(0.0))?,
        });
    }
    let items: Vec<f64> = if obj.is_instance_of::<PyTuple>() || obj.is_instance_of::<PyList>() {
        obj.extract().map_err(|_| bad())?
    } else {
        return Err(bad());
    };
    match items.as_slice() {
        [length, mass] => Ok(satrise_sim::scenario::LinkSpec {
            length: *length,
            mass: *mass,
            viscous: 0.0,
            coulomb: 0.0,
        }),
        [length, mass, viscous, coulomb] => Ok(satrise_sim::scenario::LinkSpec {
            length: *length,
            mass: *mass,
            viscous: *viscous,
            coulomb: *coulomb,
        }),
        _ => Err(bad()),
    }
}

/// An n-link planar arm of uniform rods in a vertical plane (angles from hanging down).
///
/// Parameters
/// ----------
/// links : list of dict or tuple
///     Base first, non-empty: dicts `{"length": m, "mass": kg, "viscous": N m s,
///     "coulomb": N m}` or tuples `(length, mass[, viscous, coulomb])`.
/// gravity : float, default 9.81
///     m/s^2.
///
/// Raises
/// ------
/// InputError
///     An empty list or a bad link.
#[pyclass(module = "satrise._satrise", name = "NLinkArm", extends = Plant, frozen)]
#[derive(Debug)]
pub struct NLinkArm;

#[pymethods]
impl NLinkArm {
    /// `links`: a non-empty list, base first, of dicts `{"length": m, "mass": kg,
    /// "viscous": N m s, "coulomb": N m}` or tuples `(length, mass[, viscous, coulomb])`;
    /// `gravity` in m/s^2. Raises `InputError` for an empty list or a bad link.
    #[new]
    #[pyo3(signature = (links, *, gravity=None), text_signature = "(links, *, gravity=9.81)")]
    fn py_new(
        py: Python<'_>,
        links: &Bound<'_, PyAny>,
        gravity: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let gravity = convert::opt_real(gravity, "gravity")?.unwrap_or(9.81);
        let list: Vec<Bound<'_, PyAny>> =
            if links.is_instance_of::<PyList>() || links.is_instance_of::<PyTuple>() {
                links.try_iter()?.collect::<PyResult<_>>()?
            } else {
                return Err(errors::input(
                    py,
                    format!("links must be a list, got {}", convert::type_name(links)),
                ));
            };
        let links = list
            .iter()
            .enumerate()
            .map(|(i, l)| link_spec(py, i, l))
            .collect::<PyResult<Vec<_>>>()?;
        let spec = PlantSpec::NLink {
            links,
            gravity: Some(gravity),
        };
        let inner = spec
            .build(Path::new("."))
            .map_err(|e| plant_error(py, &e))?;
        Ok(PyClassInitializer::from(Plant::new(inner)).add_subclass(Self))
    }
}

/// A fixed-base robot loaded from URDF, with its own RNEA, CRBA, Coriolis matrix and
/// `Mdot`. `q` holds joint angles (rad) or displacements (m) in the order of
/// `joint_names`.
#[pyclass(module = "satrise._satrise", name = "UrdfRobot", extends = Plant, frozen)]
#[derive(Debug)]
pub struct UrdfRobot;

/// The keyword options of `UrdfRobot.from_file` / `from_string`.
struct UrdfKwargs<'a, 'py> {
    actuated: Option<Vec<String>>,
    locked: Option<BTreeMap<String, f64>>,
    gravity: Option<&'a Bound<'py, PyAny>>,
    friction_sharpness: Option<&'a Bound<'py, PyAny>>,
    joint_order: &'a str,
    accept_indefinite_inertia: bool,
}

fn options(py: Python<'_>, k: UrdfKwargs<'_, '_>) -> PyResult<ModelOptions> {
    let UrdfKwargs {
        actuated,
        locked,
        gravity,
        friction_sharpness,
        joint_order,
        accept_indefinite_inertia,
    } = k;
    let gravity = convert::opt_array::<3>(py, gravity, "gravity")?;
    let friction_sharpness = convert::opt_real(friction_sharpness, "friction_sharpness")?;
    let joint_order = match joint_order {
        "urdf" => robot::JointOrder::Urdf,
        "pinocchio" => robot::JointOrder::Pinocchio,
        other => {
            return Err(errors::input(
                py,
                format!("joint_order must be \"urdf\" or \"pinocchio\", got {other:?}"),
            ));
        }
    };
    let mut o = ModelOptions {
        actuated,
        locked: locked.unwrap_or_default().into_iter().collect(),
        joint_order,
        accept_indefinite_inertia,
        ..ModelOptions::default()
    };
    if let Some(g) = gravity {
        if !g.iter().all(|x| x.is_finite()) {
            return Err(convert::non_finite(py, "gravity"));
        }
        o.gravity = g.into();
    }
    if let Some(k) = friction_sharpness {
        // A URDF robot's Coulomb term is fs tanh(k q'): k = 0 turns it off, as on the
        // analytic plants.
        if !(k.is_finite() && k >= 0.0) {
            return Err(errors::input(
                py,
                format!("friction_sharpness must be finite and >= 0, got {k}"),
            ));
        }
        o.friction_sharpness = k;
    }
    Ok(o)
}

fn urdf_robot(
    plant: Result<UrdfPlant, RobotError>,
    py: Python<'_>,
) -> PyResult<PyClassInitializer<UrdfRobot>> {
    let plant = plant.map_err(|e| errors::robot(py, &e))?;
    Ok(PyClassInitializer::from(Plant::new(AnyPlant::Urdf(plant))).add_subclass(UrdfRobot))
}

impl UrdfRobot {
    fn model<'a>(slf: &'a PyRef<'_, Self>) -> Option<&'a robot::Model> {
        match &slf.as_super().inner {
            AnyPlant::Urdf(p) => Some(p.model()),
            _ => None,
        }
    }
}

#[pymethods]
impl UrdfRobot {
    /// Loads the URDF file at `path`.
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     The URDF file.
    /// actuated : list of str, optional
    ///     The joints to keep (default: every movable joint not locked).
    /// locked : dict of str to float, optional
    ///     Joints fixed at the given values.
    /// gravity : array_like, shape (3,), optional
    ///     Gravity (m/s^2) in the root frame.
    /// friction_sharpness : float, optional
    ///     k of `tanh(k qdot)` (0 turns the Coulomb term off).
    /// joint_order : {"urdf", "pinocchio"}, default "urdf"
    ///     The file's depth-first order, or Pinocchio's `model.names[1:]`.
    /// accept_indefinite_inertia : bool, default False
    ///     Load links whose rotational inertia is not positive semidefinite, as Pinocchio does,
    ///     with a message in `warnings` (M(q) may then be indefinite).
    ///
    /// Returns
    /// -------
    /// UrdfRobot
    ///     The robot.
    ///
    /// Raises
    /// ------
    /// UrdfError
    ///     The file cannot be read or parsed, or describes an unsupported robot.
    /// InputError
    ///     A bad option (e.g. an unknown `joint_order`).
    #[staticmethod]
    #[pyo3(signature = (path, *, actuated=None, locked=None, gravity=None, friction_sharpness=None, joint_order="urdf", accept_indefinite_inertia=false))]
    #[allow(clippy::too_many_arguments)]
    fn from_file(
        py: Python<'_>,
        path: PathBuf,
        actuated: Option<Vec<String>>,
        locked: Option<BTreeMap<String, f64>>,
        gravity: Option<&Bound<'_, PyAny>>,
        friction_sharpness: Option<&Bound<'_, PyAny>>,
        joint_order: &str,
        accept_indefinite_inertia: bool,
    ) -> PyResult<Py<Self>> {
        let o = options(
            py,
            UrdfKwargs {
                actuated,
                locked,
                gravity,
                friction_sharpness,
                joint_order,
                accept_indefinite_inertia,
            },
        )?;
        let init = urdf_robot(UrdfPlant::from_urdf_file(&path, &o), py)?;
        Py::new(py, init)
    }

    /// Parses URDF text (options as `from_file`).
    ///
    /// Parameters
    /// ----------
    /// xml : str
    ///     The URDF text.
    /// actuated : list of str, optional
    ///     The joints to keep (default: every movable joint not locked).
    /// locked : dict of str to float, optional
    ///     Joints fixed at the given values.
    /// gravity : array_like, shape (3,), optional
    ///     Gravity (m/s^2) in the root frame.
    /// friction_sharpness : float, optional
    ///     k of `tanh(k qdot)` (0 turns the Coulomb term off).
    /// joint_order : {"urdf", "pinocchio"}, default "urdf"
    ///     The file's depth-first order, or Pinocchio's `model.names[1:]`.
    /// accept_indefinite_inertia : bool, default False
    ///     Load links whose rotational inertia is not positive semidefinite, as Pinocchio does,
    ///     with a message in `warnings` (M(q) may then be indefinite).
    ///
    /// Returns
    /// -------
    /// UrdfRobot
    ///     The robot.
    ///
    /// Raises
    /// ------
    /// UrdfError
    ///     The file cannot be read or parsed, or describes an unsupported robot.
    /// InputError
    ///     A bad option (e.g. an unknown `joint_order`).
    #[staticmethod]
    #[pyo3(signature = (xml, *, actuated=None, locked=None, gravity=None, friction_sharpness=None, joint_order="urdf", accept_indefinite_inertia=false))]
    #[allow(clippy::too_many_arguments)]
    fn from_string(
        py: Python<'_>,
        xml: &str,
        actuated: Option<Vec<String>>,
        locked: Option<BTreeMap<String, f64>>,
        gravity: Option<&Bound<'_, PyAny>>,
        friction_sharpness: Option<&Bound<'_, PyAny>>,
        joint_order: &str,
        accept_indefinite_inertia: bool,
    ) -> PyResult<Py<Self>> {
        let o = options(
            py,
            UrdfKwargs {
                actuated,
                locked,
                gravity,
                friction_sharpness,
                joint_order,
                accept_indefinite_inertia,
            },
        )?;
        let init = urdf_robot(UrdfPlant::from_urdf_str(xml, &o), py)?;
        Py::new(py, init)
    }

    /// What the loader accepted but a user should know (e.g. an indefinite link inertia
    /// loaded with `accept_indefinite_inertia=True`), one message each.
    #[getter]
    fn warnings(slf: PyRef<'_, Self>) -> Vec<String> {
        Self::model(&slf)
            .map(|m| m.warnings().to_vec())
            .unwrap_or_default()
    }

    /// The robot's name.
    #[getter]
    fn name(slf: PyRef<'_, Self>) -> String {
        Self::model(&slf)
            .map(|m| m.name().to_string())
            .unwrap_or_default()
    }

    /// The actuated joints, in the order of `q`.
    #[getter]
    fn joint_names(slf: PyRef<'_, Self>) -> Vec<String> {
        Self::model(&slf)
            .map(|m| m.joint_names().to_vec())
            .unwrap_or_default()
    }

    /// The URDF effort limits (N m or N) per joint, None where the URDF gives none.
    #[getter]
    fn effort_limits(slf: PyRef<'_, Self>) -> Vec<Option<f64>> {
        Self::model(&slf)
            .map(|m| m.effort_limits().to_vec())
            .unwrap_or_default()
    }

    /// The URDF velocity limits per joint, None where the URDF gives none.
    #[getter]
    fn velocity_limits(slf: PyRef<'_, Self>) -> Vec<Option<f64>> {
        Self::model(&slf)
            .map(|m| m.velocity_limits().to_vec())
            .unwrap_or_default()
    }

    /// Lower position limits per joint (-inf where unlimited).
    #[getter]
    fn lower_limits<'py>(slf: PyRef<'py, Self>, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::slice_array(py, Self::model(&slf).map_or(&[], |m| m.lower_limits()))
    }

    /// Upper position limits per joint (+inf where unlimited).
    #[getter]
    fn upper_limits<'py>(slf: PyRef<'py, Self>, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        convert::slice_array(py, Self::model(&slf).map_or(&[], |m| m.upper_limits()))
    }

    /// Rigid-body inverse dynamics without friction, `tau = M qddot + C qdot + G` (RNEA).
    ///
    /// Parameters
    /// ----------
    /// q : array_like, shape (dof,)
    ///     Joint positions (rad or m).
    /// qdot : array_like, shape (dof,)
    ///     Joint velocities.
    /// qddot : array_like, shape (dof,)
    ///     Joint accelerations.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray, shape (dof,)
    ///     `tau`, a new array.
    ///
    /// Raises
    /// ------
    /// ShapeError
    ///     An input (or `out`) of the wrong shape.
    /// InputError
    ///     A NaN/inf or non-numeric input, or a result that overflowed.
    fn rnea<'py>(
        slf: PyRef<'py, Self>,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let Some(model) = Self::model(&slf) else {
            return Err(errors::input(py, "not a URDF robot"));
        };
        let n = model.dof();
        let q = fast::vector(py, q, "q", n)?;
        let qdot = fast::vector(py, qdot, "qdot", n)?;
        let qddot = fast::vector(py, qddot, "qddot", n)?;
        slf.as_super().with_workspace(|ws| {
            let AnyWorkspace::Urdf(data) = ws else {
                return Err(errors::input(py, "not a URDF robot"));
            };
            robot::rnea(model, data, &q, &qdot, &qddot).map_err(|e| errors::robot(py, &e))?;
            checked(py, (), data.tau().iter(), "rnea", "tau")?;
            Ok(convert::to_array1(py, data.tau()))
        })
    }
}
