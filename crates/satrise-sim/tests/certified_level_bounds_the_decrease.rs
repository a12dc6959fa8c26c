//! The certified level `c*` of `satrise_sim::sublevel` (feature `sdp`, for the certificate):
//! inside `{z'Xz < c*}` the part of `V_c'` free of `Nd` and `beta` is negative, at the level it
//! vanishes somewhere, and the scalar loop's field linearises to `satrise_core::linearisation`.
#![cfg(feature = "sdp")]
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use nalgebra::{Matrix4, Vector4};
use satrise_core::linearisation;
use satrise_sim::certificate::certify;
use satrise_sim::measurement::NoiseRng;
use satrise_sim::sublevel::{JointGains, certified_level, scalar_field};

fn joint(a1: f64, a2: f64, a3: f64, g1: f64, g2: f64) -> JointGains {
    JointGains {
        alpha1: a1,
        alpha2: a2,
        alpha3: a3,
        gamma1: g1,
        gamma2: g2,
    }
}

/// A point with `z'Xz = level` in a random direction.
fn on_level(rng: &mut NoiseRng, x: &Matrix4<f64>, level: f64) -> Vector4<f64> {
    let u = Vector4::from_fn(|_, _| rng.standard_normal());
    let l_inv_t = x.cholesky().unwrap().l().transpose().try_inverse().unwrap();
    l_inv_t * u.normalize() * level.sqrt()
}

#[test]
fn the_field_linearises_to_a() {
    let mut rng = NoiseRng::new(7);
    for _ in 0..200 {
        let g = [
            0.5 + 5.0 * rng.uniform_open0(),
            5.0 * rng.uniform_open0(),
            0.5 + 20.0 * rng.uniform_open0(),
            50.0 * rng.uniform_open0(),
            50.0 * rng.uniform_open0(),
        ];
        let jg = joint(g[0], g[1], g[2], g[3], g[4]);
        let a = linearisation(g[0], g[1], g[2], g[3], g[4]);
        let z = Vector4::from_fn(|_, _| rng.standard_normal()) * 1e-6;
        let lin = a * z;
        assert!(
            (scalar_field(&jg, &z) - lin).norm() <= 1e-5 * lin.norm(),
            "{g:?}"
        );
    }
}

#[test]
fn v_c_decreases_inside_the_level_and_not_beyond_it() {
    // The designed gains of the 1 kg m^2 joint of certificate_decreases_where_v_l_rises.rs
    // and the default scenario's joint 0 (designer defaults).
    for g in [
        (2.0, 1.0, 23.25, 30.0, 22.5),
        (2.0, 1.0, 12.0, 20.0, 12.0),
        (8.62, 0.001, 40.14, 60.0, 51.41),
    ] {
        let c = certify(g.0, g.1, g.2, g.3, g.4).unwrap();
        let jg = joint(g.0, g.1, g.2, g.3, g.4);
        let level = certified_level(&c.x, &jg);
        println!("{g:?}: sigma {:.4}, c* {level:.4e}", c.sigma);
        assert!(level > 0.0);
        let mut rng = NoiseRng::new(11);
        let rate = |z: &Vector4<f64>| (c.x * z).dot(&scalar_field(&jg, z));
        for _ in 0..20_000 {
            let frac = rng.uniform_open0();
            let z = on_level(&mut rng, &c.x, level * frac * 0.999);
            assert!(
                rate(&z) < 0.0,
                "{g:?}: V_c' >= 0 at z'Xz = {}",
                z.dot(&(c.x * z))
            );
        }
        if level < 1e6 {
            // Just beyond the level, some direction has V_c' >= 0 (the search's worst one
            // is within 1e-6 of it; random directions need not find it, so scan widely).
            let beyond = (0..200_000)
                .map(|_| on_level(&mut rng, &c.x, level * 1.5))
                .any(|z| rate(&z) >= 0.0);
            assert!(beyond, "{g:?}: c* is not tight");
        }
    }
}
