//! Each equation of the law against values computed by hand (an independent scalar
//! implementation, numbers pasted below) for n = 2 with per-joint and uniform gamma1.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss,
    clippy::indexing_slicing,
    clippy::too_many_lines
)]

use nalgebra::{Matrix2, U2, Vector2};
use satrise_core::{Gains, Law, Sample, SatRise, State};

const TOL: f64 = 1e-12;

fn close(a: &Vector2<f64>, b: [f64; 2], what: &str) {
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x - y).abs() < TOL * (1.0 + y.abs()),
            "{what}: got {a:?}, want {b:?}"
        );
    }
}

struct Fixture {
    q: Vector2<f64>,
    q_dot: Vector2<f64>,
    qd: Vector2<f64>,
    qd_dot: Vector2<f64>,
    m: Matrix2<f64>,
    m_dot: Matrix2<f64>,
}

impl Fixture {
    fn new() -> Self {
        Self {
            q: Vector2::new(0.1, -0.2),
            q_dot: Vector2::new(0.3, 0.05),
            qd: Vector2::new(0.4, 0.1),
            qd_dot: Vector2::new(-0.2, 0.25),
            m: Matrix2::new(2.0, 0.3, 0.3, 0.5),
            m_dot: Matrix2::new(0.1, -0.05, -0.05, 0.02),
        }
    }
    fn sample(&self) -> Sample<'_, f64, U2> {
        Sample {
            q: &self.q,
            q_dot: &self.q_dot,
            qd: &self.qd,
            qd_dot: &self.qd_dot,
            m: &self.m,
            m_dot: &self.m_dot,
        }
    }
}

fn controller(gamma1: Vector2<f64>, law: Law) -> SatRise<f64, U2> {
    let gains = Gains::new(2.0, 0.5, 3.0, gamma1, 4.0, 0.7).unwrap();
    let mut c = SatRise::new(gains, law);
    c.set_state(&State {
        w: Vector2::new(0.2, -0.1),
        s: Vector2::new(0.05, -0.3),
    })
    .unwrap();
    c
}

#[test]
fn derived_law_with_per_joint_gamma1_matches_hand_values() {
    let f = Fixture::new();
    let mut c = controller(Vector2::new(10.0, 5.0), Law::Derived);
    let out = c.update(&f.sample(), 0.01).unwrap().clone();
    close(&out.e1, [0.3, 0.3], "e1 (6)");
    close(&out.e1_dot, [-0.5, 0.2], "e1'");
    close(
        &out.e2,
        [0.132_625_224_903_181_8, 0.482_625_224_903_181_77],
        "e2 (7)",
    );
    close(
        &out.h_inertial,
        [3.146_969_896_604_773_4, 2.985_168_525_016_098],
        "M term of h",
    );
    close(
        &out.h_damping,
        [-0.001_196_891_867_738_637_7, 0.003_610_017_992_254_547],
        "Mdot term",
    );
    close(&out.h_sign, [0.7, 0.7], "beta sgn(e2)");
    close(&out.h_direct, [0.0, 0.0], "direct term");
    close(
        &out.h,
        [3.845_773_004_737_035, 3.688_778_543_008_352],
        "h (15, derived)",
    );
    close(
        &out.s_dot,
        [-1.234_939_636_580_227_2, -0.921_813_512_064_318],
        "s' (9)",
    );
    close(
        &c.state().w,
        [0.238_457_730_047_370_36, -0.063_112_214_569_916_47],
        "w update",
    );
    close(
        &c.state().s,
        [0.037_650_603_634_197_73, -0.309_218_135_120_643_17],
        "s update",
    );
    close(
        &out.u,
        [2.384_577_300_473_704, -0.315_561_072_849_582_35],
        "u = gamma1 w (14)",
    );
}

#[test]
fn derived_law_with_uniform_gamma1_is_the_scalar_formula() {
    let f = Fixture::new();
    let mut c = controller(Vector2::new(10.0, 10.0), Law::Derived);
    let out = c.update(&f.sample(), 0.01).unwrap();
    close(
        &out.h_inertial,
        [3.819_852_607_385_432_6, 2.614_055_447_142_481],
        "M (...)",
    );
    close(
        &out.h_damping,
        [0.010_868_738_754_840_908, -0.003_021_243_252_904_546],
        "-Mdot e2",
    );
}

#[test]
fn printed_law_matches_hand_values() {
    let f = Fixture::new();
    let mut c = controller(Vector2::new(10.0, 5.0), Law::AsPrinted);
    let out = c.update(&f.sample(), 0.01).unwrap();
    close(
        &out.h_direct,
        [-0.242_740_490_758_942_38, -0.883_336_364_037_582_8],
        "-a1 Sech2 e2",
    );
    close(
        &out.h,
        [3.537_498_964_652_171_7, 1.913_207_510_605_519],
        "h (15, printed)",
    );
}

#[test]
fn logged_v_and_ef_invert_the_state() {
    let f = Fixture::new();
    let mut c = controller(Vector2::new(10.0, 5.0), Law::Derived);
    c.update(&f.sample(), 0.01).unwrap();
    for (v, w) in c.v().iter().zip(c.state().w.iter()) {
        assert!((v.tanh() - w).abs() < 1e-15);
    }
    for (ef, s) in c.ef().iter().zip(c.state().s.iter()) {
        assert!((ef.tanh() - s).abs() < 1e-15);
    }
}

#[test]
fn sign_term_is_zero_when_e2_is_zero() {
    // e2 = e1' + a1 Tanh(e1) + s = 0 at q = qd, q' = qd', s = 0: sgn(0) = 0.
    let gains = Gains::<f64, U2>::uniform(2.0, 0.5, 3.0, 10.0, 4.0, 0.7).unwrap();
    let mut c = SatRise::new(gains, Law::Derived);
    let z = Vector2::zeros();
    let m = Matrix2::identity();
    let s = Sample {
        q: &z,
        q_dot: &z,
        qd: &z,
        qd_dot: &z,
        m: &m,
        m_dot: &Matrix2::zeros(),
    };
    let out = c.update(&s, 0.01).unwrap();
    assert_eq!(out.h_sign, Vector2::zeros());
    assert_eq!(out.u, Vector2::zeros());
}
