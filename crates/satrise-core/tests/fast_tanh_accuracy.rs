//! `satrise_core::math::tanh` against the standard `tanh`: at most 2 ulp in f64 (against
//! glibc's, itself under 1 ulp) and in f32 (against f64's rounded to f32), inside `[-1, 1]`
//! for every input, odd, and monotone where it matters for the loop.
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_possible_wrap,
    clippy::float_cmp
)]

use satrise_core::math::tanh;

/// Distance in units in the last place, through the order-preserving integer key of a float.
fn ulps64(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let i = x.to_bits() as i64;
        if i < 0 { i64::MIN - i } else { i }
    };
    key(a).abs_diff(key(b))
}

fn ulps32(a: f32, b: f32) -> u32 {
    let key = |x: f32| {
        let i = x.to_bits() as i32;
        if i < 0 { i32::MIN - i } else { i }
    };
    key(a).abs_diff(key(b))
}

#[test]
fn f64_within_two_ulps_on_a_dense_grid_and_at_the_edges() {
    let mut worst = (0, 0.0);
    // 2e6 points over [-20, 20], then every power of two's neighbourhood down to 1e-300.
    for i in 0..2_000_000_i32 {
        let x = -20.0 + 40.0 * f64::from(i) / 2e6;
        let u = ulps64(tanh(x), x.tanh());
        if u > worst.0 {
            worst = (u, x);
        }
    }
    for k in -996..5 {
        let x = 2f64.powi(k);
        for y in [x, -x, x * 1.1, -x * 0.9] {
            let u = ulps64(tanh(y), y.tanh());
            if u > worst.0 {
                worst = (u, y);
            }
        }
    }
    assert!(worst.0 <= 2, "worst {} ulp at x = {}", worst.0, worst.1);
}

#[test]
fn f32_within_two_ulps_of_the_rounded_f64_value() {
    let mut worst = (0, 0.0_f32);
    // Every 37th f32 bit pattern of [0, 12] and its negative.
    let top = 12.0_f32.to_bits();
    let mut bits = 0_u32;
    while bits <= top {
        let x = f32::from_bits(bits);
        for y in [x, -x] {
            let want = f64::from(y).tanh() as f32;
            let u = ulps32(tanh(y), want);
            if u > worst.0 {
                worst = (u, y);
            }
        }
        bits += 37;
    }
    assert!(worst.0 <= 2, "worst {} ulp at x = {}", worst.0, worst.1);
}

#[test]
fn bounded_odd_and_total() {
    for x in [
        0.3,
        0.625,
        1.0,
        5.0,
        19.0,
        30.0,
        400.0,
        1e308,
        f64::INFINITY,
    ] {
        let t = tanh(x);
        assert!((0.0..=1.0).contains(&t), "tanh({x}) = {t}");
        assert_eq!(tanh(-x), -t, "odd at {x}");
    }
    for x in [0.3_f32, 9.0, 1e38, f32::INFINITY] {
        let t = tanh(x);
        assert!((0.0..=1.0).contains(&t));
        assert_eq!(tanh(-x), -t);
    }
    assert!(tanh(f64::NAN).is_nan());
    assert!(tanh(f32::NAN).is_nan());
    assert!(tanh(-0.0_f64).is_sign_negative());
    // Monotone across the branch point (the loop's sgn and Tanh terms rely on it).
    let below = f64::from_bits(0.625_f64.to_bits() - 1);
    assert!(tanh(below) <= tanh(0.625));
}
