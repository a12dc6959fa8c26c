//! A hand-written two-link planar arm (the RISE literature's direct-drive arm, no gravity,
//! viscous friction) integrated with RK4, for closed-loop tests of the core alone.
#![allow(dead_code, clippy::indexing_slicing, clippy::many_single_char_names)]

use nalgebra::{Matrix2, Vector2, Vector4};

pub const P1: f64 = 3.473;
pub const P2: f64 = 0.196;
pub const P3: f64 = 0.242;
pub const FD: [f64; 2] = [5.3, 1.1];

pub fn mass(q: &Vector2<f64>) -> Matrix2<f64> {
    let c2 = q[1].cos();
    Matrix2::new(P1 + 2.0 * P3 * c2, P2 + P3 * c2, P2 + P3 * c2, P2)
}

pub fn mass_dot(q: &Vector2<f64>, qd: &Vector2<f64>) -> Matrix2<f64> {
    let s2 = q[1].sin();
    let a = -P3 * s2 * qd[1];
    Matrix2::new(2.0 * a, a, a, 0.0)
}

pub fn coriolis(q: &Vector2<f64>, qd: &Vector2<f64>) -> Matrix2<f64> {
    let s2 = q[1].sin();
    Matrix2::new(
        -P3 * s2 * qd[1],
        -P3 * s2 * (qd[0] + qd[1]),
        P3 * s2 * qd[0],
        0.0,
    )
}

/// Smooth bounded disturbance d(t) (C-infinity).
pub fn disturbance(t: f64) -> Vector2<f64> {
    Vector2::new(0.5 * (2.0 * t).sin() + 0.3, 0.2 * (3.0 * t).cos())
}

/// Plant state x = [q; q'] derivative under torque u.
pub fn plant_rhs(t: f64, x: &Vector4<f64>, u: &Vector2<f64>) -> Vector4<f64> {
    let q = Vector2::new(x[0], x[1]);
    let qd = Vector2::new(x[2], x[3]);
    let m = mass(&q);
    let f = Vector2::new(FD[0] * qd[0], FD[1] * qd[1]);
    let rhs = u - coriolis(&q, &qd) * qd - f - disturbance(t);
    let qdd = m.cholesky().map_or(Vector2::zeros(), |c| c.solve(&rhs));
    Vector4::new(qd[0], qd[1], qdd[0], qdd[1])
}

/// One RK4 step of the plant with `u` held.
pub fn rk4(t: f64, x: &Vector4<f64>, u: &Vector2<f64>, h: f64) -> Vector4<f64> {
    let k1 = plant_rhs(t, x, u);
    let k2 = plant_rhs(t + h / 2.0, &(x + k1 * (h / 2.0)), u);
    let k3 = plant_rhs(t + h / 2.0, &(x + k2 * (h / 2.0)), u);
    let k4 = plant_rhs(t + h, &(x + k3 * h), u);
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// Smooth-start sinusoid `a sin(t) (1 - exp(-0.3 t^3))` and its first derivative.
pub fn desired(t: f64) -> (Vector2<f64>, Vector2<f64>) {
    let amp = Vector2::new(0.7, 1.2);
    let g = 1.0 - (-0.3 * t.powi(3)).exp();
    let gd = 0.9 * t * t * (-0.3 * t.powi(3)).exp();
    let s = t.sin();
    let c = t.cos();
    (amp * (s * g), amp * (c * g + s * gd))
}

/// The second derivative of [`desired`]: `a (-sin(t) g + 2 cos(t) g' + sin(t) g'')` with
/// `g = 1 - exp(-0.3 t^3)`, `g' = 0.9 t^2 exp(-0.3 t^3)`, `g'' = (1.8 t - 0.81 t^4) exp(-0.3 t^3)`.
pub fn desired_acc(t: f64) -> Vector2<f64> {
    let amp = Vector2::new(0.7, 1.2);
    let e = (-0.3 * t.powi(3)).exp();
    let g = 1.0 - e;
    let gd = 0.9 * t * t * e;
    let gdd = (1.8 * t - 0.81 * t.powi(4)) * e;
    let s = t.sin();
    let c = t.cos();
    amp * (-s * g + 2.0 * c * gd + s * gdd)
}

/// The plant's viscous friction `F(q') = diag(FD) q'`.
pub fn friction(qd: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(FD[0] * qd[0], FD[1] * qd[1])
}

/// The model's bias torque `n(q, q') = Vm(q, q') q' + F(q')` (the arm has no gravity).
pub fn bias(q: &Vector2<f64>, qd: &Vector2<f64>) -> Vector2<f64> {
    coriolis(q, qd) * qd + friction(qd)
}

/// The model's inverse dynamics `M(q) q'' + Vm(q, q') q' + F(q')` (no disturbance).
pub fn inverse_dynamics(q: &Vector2<f64>, qd: &Vector2<f64>, qdd: &Vector2<f64>) -> Vector2<f64> {
    mass(q) * qdd + bias(q, qd)
}
