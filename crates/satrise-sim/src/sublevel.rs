//! The certified sublevel set of a quadratic certificate on the scalar loop: the largest
//! level `c*` such that `V_c' < 0` on `{0 < z'Xz <= c*}`.
//!
//! Take one joint of constant inertia `m` with `Vm = 0`, `G = 0`, `F = 0`, under the
//! `derived` law with the model known. From (7)-(11), with `t1 = tanh(e1)`,
//! `c1 = sech^2(e1)`, `t2 = tanh(e2)`, `c2 = sech^2(e2)`, `s = Tanh(ef)`:
//!
//! ```text
//! e1' = e2 - a1 t1 - s
//! s'  = -g1 e2 + t1 - g2 s                                            (9)
//! e2' = r - a2 t2 - a3 e2                                             (8)
//! S/m = a1 c1 e1' - g2 s + a2 t2 + a3 e2 + t1                         (11), Sd = m qd''
//! m r' = S' + Nd - u' - m g1 e2'                                      (10), R' = Nd (19)
//! u'  = g1 (m (a2 t2 + a3 e2 + a1 c1 e2 + g2 e2) + beta sgn(e2))      derived (15)
//! ```
//!
//! so `r' = f_r(z) + (Nd - beta g1 sgn(e2)) / m` with
//! `f_r = S'/m - g1 (a2 t2 + a3 e2 + a1 c1 e2 + g2 e2) - g1 e2'`,
//! `S'/m = -2 a1 c1 t1 e1'^2 + a1 c1 (e2' - a1 c1 e1' - s') - g2 s' + (a2 c2 + a3) e2' + c1 e1'`
//! (the `g1 e2` terms of `S'` cancel against `u'`, as in (17)-(18)). [`scalar_field`] is
//! `z' = f(z)`, `z = (e1, e2, s, r)`, with `Nd` and `beta` dropped; its Jacobian at 0 is
//! [`satrise_core::linearisation`].
//!
//! For `V_c = z'Xz + kappa P`, `kappa = 2 X[r,r] / m`, with `X[e1,r] = X[s,r] = 0` and
//! `X[e2,r] >= 0`, the `r` part of `2 (Xz)_r (Nd - beta g1 sgn(e2)) / m` cancels against
//! `kappa P'` (29), and the `e2` part is `2 X[e2,r] (e2 Nd - beta g1 |e2|) / m <= 0` once
//! `beta g1 >= |Nd|` (implied by (26)). Hence `V_c' <= 2 (Xz)' f(z)` whatever `Nd`, and
//! `V_c' < 0` on `{V_c <= c*}` minus the origin for
//! `c* = inf { z'Xz : z != 0, (Xz)' f(z) >= 0 }` (`P >= 0` gives `z'Xz <= V_c`).
//!
//! [`certified_level`] estimates `c*` by a search: on 2,048 directions `z = rho L^-T u`
//! (`X = L L'`, `u` on the unit sphere, so `z'Xz = rho^2`) it finds the first `rho` where
//! `(Xz)' f(z) >= 0`, then refines the worst direction locally. A search over directions can
//! miss a worse one, so the result is an estimate from above of the exact `c*`. For general
//! plants (configuration-dependent `M`, `Vm`, `G`, `F`, several joints) it is an indication.

use core::f64::consts::TAU;

use nalgebra::{Matrix4, Vector4};
use satrise_core::math::{sech2_from_tanh, tanh};

/// The gains of one joint: `alpha1, alpha2, alpha3`, that joint's `gamma1`, `gamma2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointGains {
    /// alpha1 (7).
    pub alpha1: f64,
    /// alpha2 (8).
    pub alpha2: f64,
    /// alpha3 (8).
    pub alpha3: f64,
    /// The joint's gamma1 (9), (14).
    pub gamma1: f64,
    /// gamma2 (9).
    pub gamma2: f64,
}

/// `z' = f(z)` of the scalar loop in `z = (e1, e2, s, r)` with `Nd` and `beta` dropped (see
/// the [module docs](self)); independent of the inertia.
///
/// # Example
/// ```
/// use nalgebra::Vector4;
/// use satrise_core::linearisation;
/// use satrise_sim::sublevel::{JointGains, scalar_field};
/// let g = JointGains { alpha1: 2.0, alpha2: 1.0, alpha3: 12.0, gamma1: 20.0, gamma2: 12.0 };
/// let z = Vector4::new(1e-7, -2e-7, 3e-7, 1e-7);
/// let lin = linearisation(2.0, 1.0, 12.0, 20.0, 12.0) * z;
/// assert!((scalar_field(&g, &z) - lin).norm() < 1e-9 * lin.norm());
/// ```
pub fn scalar_field(g: &JointGains, z: &Vector4<f64>) -> Vector4<f64> {
    let JointGains {
        alpha1: a1,
        alpha2: a2,
        alpha3: a3,
        gamma1: g1,
        gamma2: g2,
    } = *g;
    let (e1, e2, s, r) = (z.x, z.y, z.z, z.w);
    let t1 = tanh(e1);
    let c1 = sech2_from_tanh(t1);
    let t2 = tanh(e2);
    let c2 = sech2_from_tanh(t2);
    let e1d = e2 - a1 * t1 - s;
    let sd = -g1 * e2 + t1 - g2 * s;
    let e2d = r - a2 * t2 - a3 * e2;
    let s_dot = -2.0 * a1 * c1 * t1 * e1d * e1d + a1 * c1 * (e2d - a1 * c1 * e1d - sd) - g2 * sd
        + (a2 * c2 + a3) * e2d
        + c1 * e1d;
    let rd = s_dot - g1 * (a2 * t2 + a3 * e2 + a1 * c1 * e2 + g2 * e2) - g1 * e2d;
    Vector4::new(e1d, e2d, sd, rd)
}

/// `(Xz)' f(z)`: half the part of `V_c'` that does not depend on `Nd` and `beta`.
fn half_rate(x: &Matrix4<f64>, g: &JointGains, z: &Vector4<f64>) -> f64 {
    (x * z).dot(&scalar_field(g, z))
}

/// The `k`-th point of the Halton sequence in base `b`.
fn halton(mut k: u32, b: u32) -> f64 {
    let (mut f, mut v) = (1.0, 0.0);
    while k > 0 {
        f /= f64::from(b);
        v += f * f64::from(k % b);
        k /= b;
    }
    v
}

/// A point on the unit 3-sphere from three numbers in `[0, 1]` (Hopf coordinates; uniform
/// for uniform inputs).
fn sphere(p: [f64; 3]) -> Vector4<f64> {
    let [a, b, c] = p;
    let a = a.clamp(0.0, 1.0);
    let (s, co) = ((1.0 - a).sqrt(), a.sqrt());
    Vector4::new(
        s * (TAU * b).sin(),
        s * (TAU * b).cos(),
        co * (TAU * c).sin(),
        co * (TAU * c).cos(),
    )
}

/// The largest `rho` searched: levels above `RHO_MAX^2` are reported as `RHO_MAX^2`.
///
/// Why a cap, and why this one: `X` is scaled so that its smallest eigenvalue is 1, so
/// `z'Xz <= 1e6` contains every `z` with `|z| <= 1e3`, errors of a thousand rad (or rad/s)
/// that no run reaches; a level at the cap means "no point where `V_c'` stops decreasing was
/// found within that ball", and is reported as the cap rather than as infinite. (Capping at
/// the level whose ellipsoid stays in `|s| <= 1`, `1 / (X^-1)[s,s]`, is tighter but excludes
/// states: `{z'Xz <= c}` may leave `|s| <= 1` and still be a certified region of the states
/// inside it, so it was not taken.)
const RHO_MAX: f64 = 1e3;

/// The first `rho < limit` along the unit direction `w` (in `z`) where `(Xz)' f(z) >= 0`,
/// or `limit`.
fn first_root(x: &Matrix4<f64>, g: &JointGains, w: &Vector4<f64>, limit: f64) -> f64 {
    let at = |rho: f64| half_rate(x, g, &(w * rho));
    let mut lo = 1e-6;
    if at(lo) >= 0.0 {
        return 0.0;
    }
    while lo < limit {
        let hi = (lo * 1.1).min(limit);
        if at(hi) >= 0.0 {
            let (mut a, mut b) = (lo, hi);
            for _ in 0..50 {
                let m = 0.5 * (a + b);
                if at(m) >= 0.0 {
                    b = m;
                } else {
                    a = m;
                }
            }
            return a;
        }
        lo = hi;
    }
    limit
}

/// An estimate of the largest level `c*` with `V_c' < 0` on `{0 < V_c <= c*}` for the scalar
/// loop (see the [module docs](self)): `0` when `X` is not positive definite or `V_c'` is not
/// negative near the origin, at most `1e6` (the search's range).
///
/// # Example
/// ```
/// use nalgebra::{Matrix4, Vector4};
/// use satrise_sim::sublevel::{JointGains, certified_level, scalar_field};
/// let g = JointGains { alpha1: 1.0, alpha2: 1.0, alpha3: 1.0, gamma1: 10.0, gamma2: 2.0 };
/// // Not a certificate (the (s, r) coupling of A is large): no level.
/// assert_eq!(certified_level(&Matrix4::identity(), &g), 0.0);
/// ```
pub fn certified_level(x: &Matrix4<f64>, g: &JointGains) -> f64 {
    let Some(chol) = x.cholesky() else {
        return 0.0;
    };
    let Some(l_inv_t) = chol.l().transpose().try_inverse() else {
        return 0.0;
    };
    let dir = |p: [f64; 3]| l_inv_t * sphere(p);
    let mut best = RHO_MAX;
    let mut best_p = [0.5; 3];
    for k in 1..=2048 {
        let p = [halton(k, 2), halton(k, 3), halton(k, 5)];
        let rho = first_root(x, g, &dir(p), best);
        if rho < best {
            best = rho;
            best_p = p;
        }
        if best == 0.0 {
            return 0.0;
        }
    }
    // Pattern search around the worst direction.
    let mut step = 1.0 / 64.0;
    while step > 1e-7 {
        let mut improved = false;
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                let mut p = best_p;
                if let Some(v) = p.get_mut(axis) {
                    *v += sign * step;
                }
                let rho = first_root(x, g, &dir(p), best);
                if rho < best {
                    best = rho;
                    best_p = p;
                    improved = true;
                }
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    best * best
}
