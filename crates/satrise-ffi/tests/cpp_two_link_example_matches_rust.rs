//! The C++17 example `cpp/two_link_1khz.cpp`, compiled with g++ against the staticlib and
//! run: its torques equal the Rust controller's on the same inputs bit for bit (f64 and
//! f32), the bound holds, it tracks, and a bad sample faults it with zero effort.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::float_cmp // exact equality is what these tests pin
)]

mod support;

use satrise_core::nalgebra::{Matrix2, Vector2};
use satrise_core::{Gains, Law, Mode, Sample, SatRise};

const GAMMA1: [f64; 2] = [30.0, 8.0];
const DT: f64 = 1e-3;

/// One line of the example's log.
struct Row {
    t: f64,
    q: [f64; 2],
    q_dot: [f64; 2],
    qd: [f64; 2],
    qd_dot: [f64; 2],
    m: [f64; 4],
    m_dot: [f64; 4],
    u: [f64; 2],
    u32: [f32; 2],
}

fn parse(line: &str) -> Row {
    let v: Vec<f64> = line
        .split_whitespace()
        .map(|x| {
            x.parse()
                .unwrap_or_else(|e| panic!("{x:?} in {line:?}: {e}"))
        })
        .collect();
    assert_eq!(v.len(), 21, "{line:?}");
    let a2 = |i: usize| [v[i], v[i + 1]];
    let a4 = |i: usize| [v[i], v[i + 1], v[i + 2], v[i + 3]];
    // The f32 torques were printed with %.9g, which parses back to the same float.
    let f32_of = |i: usize| -> f32 {
        let s = line.split_whitespace().nth(i).unwrap_or_default();
        s.parse().unwrap_or_else(|e| panic!("{s:?}: {e}"))
    };
    Row {
        t: v[0],
        q: a2(1),
        q_dot: a2(3),
        qd: a2(5),
        qd_dot: a2(7),
        m: a4(9),
        m_dot: a4(13),
        u: a2(17),
        u32: [f32_of(19), f32_of(20)],
    }
}

fn row_major<T: satrise_core::nalgebra::RealField + Copy>(m: [T; 4]) -> Matrix2<T> {
    // Matrix2::new takes its entries row by row, as the log stores them.
    Matrix2::new(m[0], m[1], m[2], m[3])
}

#[test]
fn cpp_two_link_loop_equals_the_rust_controller_bit_for_bit() {
    let Some(cxx) = support::cxx() else { return };
    let exe = support::build(&cxx, "two_link_1khz", "two_link_1khz");
    let log = exe.with_extension("log");
    let stdout = support::run(&exe, &[log.as_os_str()]);
    println!("{stdout}");
    let text = std::fs::read_to_string(&log).unwrap_or_else(|e| panic!("{}: {e}", log.display()));
    let rows: Vec<Row> = text.lines().map(parse).collect();
    assert_eq!(rows.len(), 10_000, "10 s at 1 kHz");

    let gains = Gains::new(
        6.0,
        1.0,
        40.0,
        Vector2::new(GAMMA1[0], GAMMA1[1]),
        40.0,
        26.0,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut rust64 = SatRise::new(gains, Law::Derived);
    let gains32 = Gains::new(6.0_f32, 1.0, 40.0, Vector2::new(30.0, 8.0), 40.0, 26.0)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut rust32 = SatRise::new(gains32, Law::Derived);
    let (mut late_error, mut saturated) = (0.0_f64, 0_usize);
    for (k, r) in rows.iter().enumerate() {
        assert!((r.t - k as f64 * DT).abs() < 1e-12);
        let v = |a: [f64; 2]| Vector2::new(a[0], a[1]);
        let (q, q_dot, qd, qd_dot) = (v(r.q), v(r.q_dot), v(r.qd), v(r.qd_dot));
        let (m, m_dot) = (row_major(r.m), row_major(r.m_dot));
        let sample = Sample {
            q: &q,
            q_dot: &q_dot,
            qd: &qd,
            qd_dot: &qd_dot,
            m: &m,
            m_dot: &m_dot,
        };
        let u = rust64
            .update(&sample, DT)
            .unwrap_or_else(|e| panic!("step {k}: {e}"))
            .u;
        for i in 0..2 {
            assert_eq!(
                u[i].to_bits(),
                r.u[i].to_bits(),
                "step {k} joint {i}: Rust {} C++ {}",
                u[i],
                r.u[i]
            );
            assert!(r.u[i].abs() <= GAMMA1[i], "step {k}: |u| > gamma1");
            if r.u[i].abs() == GAMMA1[i] {
                saturated += 1;
            }
        }

        // f32: the same inputs rounded to float, as the example does.
        let f = |a: [f64; 2]| Vector2::new(a[0] as f32, a[1] as f32);
        let (q, q_dot, qd, qd_dot) = (f(r.q), f(r.q_dot), f(r.qd), f(r.qd_dot));
        let (m, m_dot) = (
            row_major(r.m.map(|x| x as f32)),
            row_major(r.m_dot.map(|x| x as f32)),
        );
        let sample = Sample {
            q: &q,
            q_dot: &q_dot,
            qd: &qd,
            qd_dot: &qd_dot,
            m: &m,
            m_dot: &m_dot,
        };
        let u = rust32
            .update(&sample, DT as f32)
            .unwrap_or_else(|e| panic!("f32 step {k}: {e}"))
            .u;
        for i in 0..2 {
            assert_eq!(u[i].to_bits(), r.u32[i].to_bits(), "f32 step {k} joint {i}");
        }
        if r.t >= 8.0 {
            for i in 0..2 {
                late_error = late_error.max((r.qd[i] - r.q[i]).abs());
            }
        }
    }
    assert_eq!(rust64.mode(), Mode::Running);
    // It tracks: the error of the default scenario's task falls below 1 mrad after 8 s.
    assert!(late_error < 1e-3, "max |e1| over t >= 8 s = {late_error}");
    // The transient starts 0.5 rad off, so the bound is reached (and held).
    assert!(saturated > 0, "the bound was never reached: a weak test");
    assert!(stdout.contains("steps 10000 dt 0.001 errors 0"), "{stdout}");
    assert!(stdout.contains("bound holds: yes"), "{stdout}");
}

#[test]
fn cpp_example_bad_sample_faults_with_zero_effort_until_reset() {
    let Some(cxx) = support::cxx() else { return };
    // Its own binary name: the tests of this file run in parallel.
    let exe = support::build(&cxx, "two_link_1khz", "two_link_1khz_faults");
    let stdout = support::run(&exe, &[]);
    let line = |prefix: &str| {
        stdout
            .lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no line {prefix:?} in\n{stdout}"))
            .to_owned()
    };
    // SATRISE_STATUS_NON_FINITE = 3, SATRISE_ARG_Q = 1, SATRISE_MODE_FAULTED = 2.
    assert_eq!(
        line("nan sample:"),
        "nan sample: return ERROR status 3 (an input contains a non-finite value (NaN or \
         infinity)) which 1 effort 0 0 mode 2"
    );
    assert_eq!(
        line("fault:"),
        "fault: status 3 message \"input q contains a non-finite value (NaN or infinity)\""
    );
    // SATRISE_STATUS_FAULTED = 8; SATRISE_MODE_IDLE = 0.
    assert_eq!(
        line("next sample while faulted:"),
        "next sample while faulted: status 8 effort 0 0"
    );
    assert_eq!(line("after on_activate:"), "after on_activate: mode 0");
}
