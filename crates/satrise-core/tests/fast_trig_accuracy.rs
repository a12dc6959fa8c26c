//! `satrise_core::math::{sin, cos, sin_cos}` against the platform's (glibc's, under 1 ulp):
//! within 1 ulp on dense grids, near multiples of pi/2 (where the reduction cancels), at the
//! range edge, and the same as the platform's beyond it.
#![allow(clippy::cast_possible_wrap, clippy::float_cmp)]

use satrise_core::math::{cos, sin, sin_cos};

fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 { i64::MIN - i } else { i }
    };
    key(a).abs_diff(key(b))
}

fn check(x: f64, worst: &mut (u64, f64)) {
    let (s, c) = sin_cos(x);
    assert_eq!(
        s.to_bits(),
        sin(x).to_bits(),
        "sin and sin_cos differ at {x}"
    );
    assert_eq!(
        c.to_bits(),
        cos(x).to_bits(),
        "cos and sin_cos differ at {x}"
    );
    let u = ulps(s, x.sin()).max(ulps(c, x.cos()));
    if u > worst.0 {
        *worst = (u, x);
    }
}

#[test]
fn within_one_ulp_on_dense_grids() {
    let mut worst = (0, 0.0);
    for i in 0..1_000_000_i32 {
        check(-8.0 + 16.0 * f64::from(i) / 1e6, &mut worst);
    }
    for i in 0..200_000_i32 {
        check(-1e5 + 2e5 * f64::from(i) / 2e5 + 0.123, &mut worst);
    }
    for k in -1070..20 {
        let x = 2f64.powi(k);
        check(x, &mut worst);
        check(-x * 1.3, &mut worst);
    }
    assert!(worst.0 <= 1, "worst {} ulp at x = {}", worst.0, worst.1);
}

#[test]
fn within_one_ulp_next_to_multiples_of_half_pi() {
    let mut worst = (0, 0.0);
    for k in 1..20_000_i32 {
        let m = f64::from(k) * core::f64::consts::FRAC_PI_2;
        let mut x = m;
        for _ in 0..4 {
            x = f64::from_bits(x.to_bits() - 1);
        }
        for _ in 0..8 {
            check(x, &mut worst);
            check(-x, &mut worst);
            x = f64::from_bits(x.to_bits() + 1);
        }
    }
    assert!(worst.0 <= 1, "worst {} ulp at x = {}", worst.0, worst.1);
}

#[test]
fn beyond_the_range_and_special_values_are_the_platforms() {
    for x in [823_549.656_552_734_4, 1e6, -3e9, 1e300, f64::MAX] {
        assert_eq!(sin(x).to_bits(), x.sin().to_bits());
        assert_eq!(cos(x).to_bits(), x.cos().to_bits());
    }
    let below = 823_549.656_552_734_4_f64;
    let below = f64::from_bits(below.to_bits() - 1);
    assert!(ulps(sin(below), below.sin()) <= 1);
    assert!(sin(f64::NAN).is_nan() && cos(f64::INFINITY).is_nan());
    assert_eq!(sin(-0.0).to_bits(), (-0.0_f64).to_bits());
    assert_eq!(cos(0.0), 1.0);
    assert!(sin_cos(1e-320).0 == 1e-320);
}
