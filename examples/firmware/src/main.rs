//! The saturated RISE controller in a bare-metal control loop: two joints, `f32`, fixed-size
//! storage (`SSatRise<f32, 2>`), no heap, no panics (a refused sample faults the controller,
//! which then commands zero torque until it is reset).
//!
//! The "hardware" is four `static` cells read and written with volatile accesses, standing in
//! for an encoder interface and a motor driver; a real board replaces `read_state` and
//! `write_torque` and calls `control_step` from its timer interrupt at 1 kHz.
#![no_std]
#![no_main]

use core::panic::PanicInfo;
use core::ptr::{addr_of, addr_of_mut};

use cortex_m_rt::entry;
use nalgebra::{Matrix2, Vector2};
use satrise_core::{Gains, Law, SSatRise, Sample, SatRise};

/// Control period, s (1 kHz).
const DT: f32 = 1e-3;

/// Stand-ins for the peripherals: measured q, q' and the commanded torque.
static mut MEASURED: [f32; 4] = [0.5, -0.5, 0.0, 0.0];
static mut TORQUE: [f32; 2] = [0.0; 2];

fn read_state() -> (Vector2<f32>, Vector2<f32>) {
    // SAFETY: single-threaded example; a board reads its encoders here.
    let m = unsafe { core::ptr::read_volatile(addr_of!(MEASURED)) };
    (Vector2::new(m[0], m[1]), Vector2::new(m[2], m[3]))
}

fn write_torque(u: &Vector2<f32>) {
    // SAFETY: as above; a board writes its motor driver's set-points here.
    unsafe { core::ptr::write_volatile(addr_of_mut!(TORQUE), [u[0], u[1]]) };
}

/// The two-link arm's inertia `M(q)` and `Mdot(q, q')` (p1, p2, p3 of the default scenario).
fn inertia(q: &Vector2<f32>, qdot: &Vector2<f32>) -> (Matrix2<f32>, Matrix2<f32>) {
    let (p1, p2, p3) = (3.473_f32, 0.196_f32, 0.242_f32);
    let c2 = libm::cosf(q[1]);
    let s2 = libm::sinf(q[1]);
    let m12 = p2 + p3 * c2;
    let m = Matrix2::new(p1 + 2.0 * p3 * c2, m12, m12, p2);
    let d = -p3 * s2 * qdot[1];
    let m_dot = Matrix2::new(2.0 * d, d, d, 0.0);
    (m, m_dot)
}

/// The reference: hold the origin (a real task streams qd, qd' here).
fn reference(_k: u32) -> (Vector2<f32>, Vector2<f32>) {
    (Vector2::zeros(), Vector2::zeros())
}

/// One control period: measure, update, command. Zero torque if the controller refused the
/// sample (it is then faulted; `reset` re-arms it).
fn control_step(ctrl: &mut SSatRise<f32, 2>, k: u32) {
    let (q, q_dot) = read_state();
    let (qd, qd_dot) = reference(k);
    let (m, m_dot) = inertia(&q, &q_dot);
    let sample = Sample {
        q: &q,
        q_dot: &q_dot,
        qd: &qd,
        qd_dot: &qd_dot,
        m: &m,
        m_dot: &m_dot,
    };
    match ctrl.update(&sample, DT) {
        Ok(signals) => write_torque(&signals.u),
        Err(_) => write_torque(&Vector2::zeros()),
    }
}

#[entry]
fn main() -> ! {
    // |u_1| <= 30 N m, |u_2| <= 8 N m whatever happens.
    let Ok(gains) = Gains::new(6.0_f32, 1.0, 40.0, Vector2::new(30.0, 8.0), 40.0, 26.0) else {
        loop {}
    };
    let mut ctrl: SSatRise<f32, 2> = SatRise::new(gains, Law::Derived);
    let mut k: u32 = 0;
    loop {
        control_step(&mut ctrl, k);
        k = k.wrapping_add(1);
        wait_for_tick();
    }
}

/// Where a board waits for its timer interrupt (`wfi`); a spin hint here.
fn wait_for_tick() {
    core::hint::spin_loop();
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    // Unreachable in practice: satrise-core does not panic. Hold the motors at zero.
    write_torque(&Vector2::zeros());
    loop {}
}
