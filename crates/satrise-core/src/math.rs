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
    } else if a > c(22.0) {
        // tanh rounds to +-1 beyond 19.06 (f64) and 9.01 (f32): skip the exp.
        if x < T::zero() { -T::one() } else { T::one() }
    } else {
        let e = (a + a).exp();
        let t = T::one() - c(2.0) / (e + T::one());
        if x < T::zero() { -t } else { t }
    }
}

/// `(sin x, cos x)` in f64, each within 1 ulp of glibc's (measured by
/// `tests/fast_trig_accuracy.rs`), about twice as fast as glibc's `sin` plus `cos` and the same
/// arithmetic on every target. The plants, trajectories and disturbances of the simulator call
/// it several times per RK4 stage.
///
/// Why not the platform's: glibc's `sincos` is accurate but general (it handles every range
/// with one code path of checks); the `libm` crate is slower still. This is fdlibm's method
/// (Sun Microsystems, freely redistributable): Cody-Waite reduction by `pi/2` in three 33-bit
/// parts for `|x| < 2^19 pi/2`, then the degree-13 and degree-14 kernels on `[-pi/4, pi/4]`
/// with the reduction's tail as a correction. Larger `|x|` (and NaN, infinity) go to the
/// platform's `sin`/`cos`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    match reduce_pi_2(x) {
        Some((n, y0, y1)) => {
            let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
            match n & 3 {
                0 => (s, c),
                1 => (c, -s),
                2 => (-s, -c),
                _ => (-c, s),
            }
        }
        None => (libm_sin(x), libm_cos(x)),
    }
}

/// `sin x` in f64, as the first half of [`sin_cos`] (same accuracy and method).
#[inline]
pub fn sin(x: f64) -> f64 {
    match reduce_pi_2(x) {
        Some((n, y0, y1)) => match n & 3 {
            0 => kernel_sin(y0, y1),
            1 => kernel_cos(y0, y1),
            2 => -kernel_sin(y0, y1),
            _ => -kernel_cos(y0, y1),
        },
        None => libm_sin(x),
    }
}

/// `cos x` in f64, as the second half of [`sin_cos`] (same accuracy and method).
#[inline]
pub fn cos(x: f64) -> f64 {
    match reduce_pi_2(x) {
        Some((n, y0, y1)) => match n & 3 {
            0 => kernel_cos(y0, y1),
            1 => -kernel_sin(y0, y1),
            2 => -kernel_cos(y0, y1),
            _ => kernel_sin(y0, y1),
        },
        None => libm_cos(x),
    }
}

/// The platform's `sin` for what [`reduce_pi_2`] does not take (through nalgebra's
/// `RealField`, i.e. std's or the `libm` crate's).
fn libm_sin(x: f64) -> f64 {
    <f64 as nalgebra::ComplexField>::sin(x)
}

/// The platform's `cos`, as [`libm_sin`].
fn libm_cos(x: f64) -> f64 {
    <f64 as nalgebra::ComplexField>::cos(x)
}

/// `x = n pi/2 + y0 + y1` with `|y0 + y1| <= pi/4` (about) and `y1` the tail of `y0`, for
/// `|x| < 2^19 pi/2`; `None` beyond (and for NaN or infinity). fdlibm's `__ieee754_rem_pio2`,
/// medium range: `pi/2` in 33-bit pieces so that `n * piece` is exact, with a second and third
/// piece only when the first subtraction cancels many bits.
#[inline]
#[allow(clippy::cast_possible_truncation, clippy::cast_possible_wrap)]
fn reduce_pi_2(x: f64) -> Option<(i64, f64, f64)> {
    const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.570_796_326_734_125_6; // first 33 bits of pi/2
    const PIO2_1T: f64 = 6.077_100_506_506_192e-11; // pi/2 - PIO2_1
    const PIO2_2: f64 = 6.077_100_506_303_966e-11; // second 33 bits
    const PIO2_2T: f64 = 2.022_266_248_795_950_6e-21; // pi/2 - (PIO2_1 + PIO2_2)
    const PIO2_3: f64 = 2.022_266_248_711_166_5e-21; // third 33 bits
    const PIO2_3T: f64 = 8.478_427_660_368_9e-32; // pi/2 - (PIO2_1 + PIO2_2 + PIO2_3)
    const TO_INT: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52: adding it rounds to an integer
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i64;
    let a = x.abs();
    if a <= core::f64::consts::FRAC_PI_4 {
        return Some((0, x, 0.0));
    }
    if a.is_nan() || a >= 823_549.656_552_734_4 {
        return None;
    }
    let f = (x * INV_PIO2 + TO_INT) - TO_INT;
    let n = f as i64;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let j = exponent(x);
    if j - exponent(y0) > 16 {
        // Cancellation: a second piece, good to 118 bits.
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if j - exponent(y0) > 49 {
            // A third, good to 151 bits.
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    Some((n, y0, y1))
}

/// `sin(x + y)` for `|x| <= pi/4`, `y` the tail of `x` (fdlibm's `__kernel_sin`).
#[inline]
fn kernel_sin(x: f64, y: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_2e-1;
    const S2: f64 = 8.333_333_333_322_49e-3;
    const S3: f64 = -1.984_126_982_985_795e-4;
    const S4: f64 = 2.755_731_370_707_006_8e-6;
    const S5: f64 = -2.505_076_025_340_686_3e-8;
    const S6: f64 = 1.589_690_995_211_55e-10;
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// `cos(x + y)` for `|x| <= pi/4`, `y` the tail of `x` (fdlibm's `__kernel_cos`, in the form
/// of its 2009 revision that needs no case split).
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_66e-2;
    const C2: f64 = -1.388_888_888_887_411e-3;
    const C3: f64 = 2.480_158_728_947_673e-5;
    const C4: f64 = -2.755_731_435_139_066_3e-7;
    const C5: f64 = 2.087_572_321_298_175e-9;
    const C6: f64 = -1.135_964_755_778_819_5e-11;
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// `Sech2(x) = 1 - Tanh(x)^2`, from an already computed `tanh(x)`: no extra transcendental.
#[inline]
pub fn sech2_from_tanh<T: RealField + Copy>(tanh_x: T) -> T {
    T::one() - tanh_x * tanh_x
}

/// `ln cosh(x)`: for `|x| < 1/64` (tracking errors, the monitor's usual case) its Taylor
/// series `x^2/2 - x^4/12 + x^6/45 - 17 x^8/2520 + 31 x^10/14175` (the next term is below
/// 2^-60 of the first), accurate to a few ulp (tested: 1 ulp in f32 against the rounded f64
/// value, 4 ulp in f64 against `ln(1 + 2 sinh^2(x/2))`) and with no transcendental call;
/// above, stably as
/// `|x| + ln(1 + exp(-2|x|)) - ln 2` (no overflow). The second form alone loses relative
/// accuracy for small `|x|` (it subtracts numbers near `ln 2`).
#[inline]
pub fn ln_cosh<T: RealField + Copy>(x: T) -> T {
    let c = |v: f64| -> T { nalgebra::convert(v) };
    let a = x.abs();
    if a < c(0.015_625) {
        let z = x * x;
        let p = c(1.0 / 45.0) + z * (c(-17.0 / 2520.0) + z * c(31.0 / 14175.0));
        z * (c(0.5) + z * (c(-1.0 / 12.0) + z * p))
    } else {
        let two = T::one() + T::one();
        a + (-(two * a)).exp().ln_1p() - two.ln()
    }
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
    #[allow(clippy::cast_possible_truncation, clippy::cast_possible_wrap)]
    fn ln_cosh_series_is_within_a_few_ulps_below_one_sixty_fourth() {
        // Reference: ln cosh x = ln(1 + 2 sinh^2(x/2)), accurate for small x.
        let mut worst = 0;
        let mut x = 1e-300_f64;
        while x < 0.015_625 {
            let s = (0.5 * x).sinh();
            let want = (2.0 * s * s).ln_1p();
            worst = worst
                .max(ulps64(ln_cosh(x), want))
                .max(ulps64(ln_cosh(-x), want));
            x *= 1.001;
        }
        assert!(worst <= 4, "worst {worst} ulp");
        // f32 against the f64 value rounded: the series' own error.
        let key = |v: f32| {
            let i = v.to_bits() as i32;
            if i < 0 { i32::MIN - i } else { i }
        };
        let mut worst32 = 0;
        let mut x = 1e-30_f32;
        while x < 0.015_625 {
            let want = ln_cosh(f64::from(x)) as f32;
            worst32 = worst32.max(key(ln_cosh(x)).abs_diff(key(want)));
            x *= 1.0001;
        }
        assert!(worst32 <= 1, "f32: worst {worst32} ulp");
        // The two forms meet at the switch.
        let below = f64::from_bits(0.015_625_f64.to_bits() - 1);
        let (lo, hi) = (ln_cosh(below), ln_cosh(0.015_625));
        assert!(lo <= hi && (hi - lo) < 1e-15, "{lo} {hi}");
        assert!((ln_cosh(1e-3_f32) - 5e-7).abs() < 1e-12);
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
