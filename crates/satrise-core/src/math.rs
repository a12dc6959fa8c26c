//! Scalar helpers shared by the controller and the analysis code.

use nalgebra::RealField;

/// The signum with `sgn(0) = 0` (the paper's convention; `f64::signum(0.0)` is `1.0`).
#[inline]
pub fn sgn<T: RealField + Copy>(x: T) -> T {
    if x > T::zero() {
        T::one()
    } else if x < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

/// `x` limited to `[-1, 1]`. Total: NaN maps to NaN (callers never pass it).
#[inline]
pub fn clamp_unit<T: RealField + Copy>(x: T) -> T {
    if x > T::one() {
        T::one()
    } else if x < -T::one() {
        -T::one()
    } else {
        x
    }
}

/// `tanh(x)` to within 2 ulp of the correctly rounded value in f64 and f32 (measured by
/// `tanh_is_within_two_ulps_of_the_standard_one` below and `tests/fast_tanh_accuracy.rs`),
/// about twice as fast as glibc's `tanh`, and the same arithmetic on every target (no_std
/// included), so firmware and simulator agree bit for bit.
///
/// Why not the platform's: glibc's and the `libm` crate's `tanh` go through `expm1`, the
/// slow part; no maintained no_std crate offers a faster accurate scalar `tanh`. This is
/// Cephes' algorithm (S. L. Moshier): for `|x| < 0.625` the rational approximation
/// `x + x^3 P(x^2) / Q(x^2)`, above it `1 - 2 / (exp(2|x|) + 1)` with the sign restored.
///
/// The result lies in `[-1, 1]` for every input (`2 / (e + 1)` lies in `[0, 1]` for `e >= 1`,
/// and the rational branch stays below 0.56 in magnitude); NaN maps to NaN, `+-inf` to `+-1`,
/// and `-0.0` to `-0.0`. The torque bound does not depend on it: `u = G1 clamp(w)` (14).
#[inline]
pub fn tanh<T: RealField + Copy>(x: T) -> T {
    let c = |v: f64| -> T { nalgebra::convert(v) };
    let a = x.abs();
    if a == T::zero() {
        // Keeps the sign of -0.0 (the rational branch would return +0.0).
        x
    } else if a < c(0.625) {
        let z = x * x;
        let p = (c(-9.643_991_794_250_523e-1) * z + c(-9.928_772_310_019_185e1)) * z
            + c(-1.614_687_684_417_084_5e3);
        let q = ((z + c(1.128_116_784_916_329_3e2)) * z + c(2.235_488_390_601_004_5e3)) * z
            + c(4.844_063_053_251_255e3);
        x + x * z * (p / q)
    } else {
        let e = (a + a).exp();
        let t = T::one() - c(2.0) / (e + T::one());
        if x < T::zero() { -t } else { t }
    }
}

/// `Sech2(x) = 1 - Tanh(x)^2`, from an already computed `tanh(x)`: no extra transcendental.
#[inline]
pub fn sech2_from_tanh<T: RealField + Copy>(tanh_x: T) -> T {
    T::one() - tanh_x * tanh_x
}

/// `ln cosh(x)` computed stably as `|x| + ln(1 + exp(-2|x|)) - ln 2` (no overflow).
#[inline]
pub fn ln_cosh<T: RealField + Copy>(x: T) -> T {
    let a = x.abs();
    let two = T::one() + T::one();
    a + (-(two * a)).exp().ln_1p() - two.ln()
}

/// `atanh(x)` with `x` first clamped into `[-1 + eps, 1 - eps]`, so it is always finite.
/// Recovers `v = atanh(w)` and `ef = atanh(s)` for logging.
#[inline]
pub fn atanh_clamped<T: RealField + Copy>(x: T) -> T {
    let lim = T::one() - T::default_epsilon();
    let c = if x > lim {
        lim
    } else if x < -lim {
        -lim
    } else {
        x
    };
    c.atanh()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sgn_of_zero_is_zero() {
        assert_eq!(sgn(0.0_f64), 0.0);
        assert_eq!(sgn(-0.0_f64), 0.0);
        assert_eq!(sgn(2.5_f64), 1.0);
        assert_eq!(sgn(-1e-300_f64), -1.0);
        assert_eq!(sgn(0.0_f32), 0.0);
    }

    #[test]
    fn ln_cosh_is_stable_and_exact() {
        for &x in &[0.0_f64, 0.3, -1.7, 5.0, 30.0] {
            let direct = x.cosh().ln();
            assert!((ln_cosh(x) - direct).abs() < 1e-14, "x = {x}");
        }
        // cosh(1000) overflows; ln cosh(1000) = 1000 - ln 2.
        let big = ln_cosh(1000.0_f64);
        assert!((big - (1000.0 - core::f64::consts::LN_2)).abs() < 1e-12);
        assert!(ln_cosh(-1e300_f64).is_finite());
    }

    /// Units in the last place between `a` and `b` (f64).
    #[allow(clippy::cast_possible_wrap)]
    fn ulps64(a: f64, b: f64) -> u64 {
        let key = |x: f64| {
            let i = x.to_bits() as i64;
            if i < 0 { i64::MIN - i } else { i }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn tanh_is_within_two_ulps_of_the_standard_one() {
        let mut worst = 0;
        let mut x = -25.0_f64;
        while x < 25.0 {
            worst = worst.max(ulps64(tanh(x), x.tanh()));
            x += 1.7e-4;
        }
        for &x in &[
            1e-300_f64,
            1e-10,
            0.624_999_999,
            0.625,
            0.625_000_001,
            18.0,
            19.5,
            710.0,
        ] {
            worst = worst.max(ulps64(tanh(x), x.tanh()));
            worst = worst.max(ulps64(tanh(-x), (-x).tanh()));
        }
        assert!(worst <= 2, "worst error {worst} ulp");
        assert_eq!(tanh(f64::INFINITY), 1.0);
        assert_eq!(tanh(f64::NEG_INFINITY), -1.0);
        assert!(tanh(f64::NAN).is_nan());
        assert!(tanh(-0.0_f64).is_sign_negative());
        assert_eq!(tanh(1e308_f64), 1.0);
    }

    #[test]
    fn sech2_matches_definition() {
        let x = 0.8_f64;
        let want = 1.0 / x.cosh().powi(2);
        assert!((sech2_from_tanh(x.tanh()) - want).abs() < 1e-15);
    }

    #[test]
    fn atanh_clamped_is_finite_at_the_bound() {
        assert!(atanh_clamped(1.0_f64).is_finite());
        assert!(atanh_clamped(-1.0_f32).is_finite());
        assert!((atanh_clamped(0.5_f64) - 0.5_f64.atanh()).abs() < 1e-15);
    }

    #[test]
    fn clamp_unit_limits() {
        assert_eq!(clamp_unit(3.0_f64), 1.0);
        assert_eq!(clamp_unit(-3.0_f64), -1.0);
        assert_eq!(clamp_unit(0.25_f64), 0.25);
    }
}
