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
