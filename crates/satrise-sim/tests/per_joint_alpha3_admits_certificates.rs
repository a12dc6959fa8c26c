//! With the default scenario's torque limits (30 and 8 N m), a per-joint `alpha3` (the
//! derivation in docs/lyapunov.md, "Per-joint conditions") admits gains that satisfy (25)
//! joint by joint, pass Routh-Hurwitz and have a certificate on both joints, while the shared
//! `alpha3` of `satrise_core::Gains` needs `4 gamma2 (alpha3 - 1/2) > 30^2` and
//! `alpha1 + alpha2 + alpha3 < 8` at once. Feature `sdp`.
#![cfg(feature = "sdp")]
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use satrise_core::hurwitz_check;
use satrise_sim::certificate::certify;

#[test]
fn per_joint_alpha3_certifies_both_joints_of_the_default_limits() {
    let (a1, a2, g2) = (0.8, 0.1, 15.0);
    for (g1, a3) in [(30.0, 20.0), (8.0, 3.0)] {
        // (25) for this joint with some zeta_i: 4 gamma2 (alpha3_i - 1/2) > gamma1_i^2.
        assert!(4.0 * g2 * (a3 - 0.5) > g1 * g1);
        assert!(hurwitz_check(0, a1, a2, a3, g1, g2).holds());
        let c = certify(a1, a2, a3, g1, g2).unwrap();
        println!(
            "gamma1 = {g1}, alpha3 = {a3}: certified decay rate {:.4} /s",
            c.sigma
        );
        assert!(c.sigma > 0.1);
    }
    // A shared alpha3 satisfying (25) for gamma1 = 30 with this gamma2 is >= 15.5, so
    // alpha1 + alpha2 + alpha3 > 8 and the light joint has no certificate.
    let shared = 0.5 + 30.0 * 30.0 / (4.0 * g2);
    assert!(certify(a1, a2, shared * 1.01, 8.0, g2).is_err());
}
