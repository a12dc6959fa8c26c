//! Issue #14's acceptance point "the designer's gains pass Hurwitz and have a certificate on
//! every shipped scenario": for every `scenarios/*.toml`, the designer's max-decay mode
//! (`satrise gains --scenario FILE --max-decay`, `certificate::design_max_decay`) returns gains
//! with a per-joint alpha3 whose linearisation is Hurwitz on every joint, whose conditions
//! (25)-(26) hold, and which have a RISE-type certificate on every joint. Feature `sdp`.
//!
//! The bounds `m_lower`, `zeta_Nd1`, `zeta_Nd2` enter only beta (26) and gamma_a (23), neither
//! of which enters the linearisation ([`satrise_core::hurwitz`]) nor the certificate, so the
//! test uses fixed bounds rather than the run-based estimate of `satrise gains --scenario`
//! (`satrise gains --scenario FILE --max-decay` estimates them by a run and prints the same
//! certificates).
#![cfg(feature = "sdp")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use nalgebra::DVector;
use satrise_core::{Bounds, DesignSpec, hurwitz_check};
use satrise_sim::certificate::{certify, certify_gains, design_max_decay};
use satrise_sim::scenario::{PerJoint, Scenario};

fn shipped() -> Vec<(String, DVector<f64>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut out = vec![];
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let s = Scenario::from_file(&path).unwrap();
        // Every shipped scenario lists one torque bound per joint.
        let PerJoint::Each(g1) = s.controller.gamma1.clone().expect("a satrise controller") else {
            panic!("{}: gamma1 is one number", path.display());
        };
        let g1 = DVector::from_vec(g1);
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        out.push((name, g1));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(out.len() >= 7, "{out:?}");
    out
}

#[test]
fn max_decay_designer_certifies_every_joint_of_every_shipped_scenario() {
    let spec = DesignSpec::new(Bounds {
        m_lower: 0.1,
        zeta_nd1: 5.0,
        zeta_nd2: 20.0,
    });
    for (name, g1) in shipped() {
        let c = design_max_decay(&g1, &spec).unwrap_or_else(|e| panic!("{name}: {e}"));
        let g = &c.design.gains;
        assert!(c.design.report.all_hold_and_hurwitz(), "{name}");
        for (i, (&a3, &gi)) in g.alpha3().iter().zip(g1.iter()).enumerate() {
            assert!(
                hurwitz_check(i, g.alpha1(), g.alpha2(), a3, gi, g.gamma2()[i]).holds(),
                "{name} joint {i}"
            );
            let cert = certify(g.alpha1(), g.alpha2(), a3, gi, g.gamma2()[i])
                .unwrap_or_else(|e| panic!("{name} joint {i}: {e}"));
            assert!(cert.sigma > 0.0);
        }
        assert_eq!(certify_gains(g).len(), g1.len());
        println!(
            "{name}: gamma1 = {:?}, alpha1 = {:.4}, alpha2 = {:.4}, alpha3 = {:?}, gamma2 = {:.4}, \
             certified sigma (min over joints) = {:.4} /s, per joint {:?}",
            g1.as_slice(),
            g.alpha1(),
            g.alpha2(),
            g.alpha3()
                .iter()
                .map(|x| format!("{x:.4}"))
                .collect::<Vec<_>>(),
            g.gamma2_max(),
            c.sigma,
            c.certificates
                .iter()
                .map(|c| format!("{:.4}", c.sigma))
                .collect::<Vec<_>>(),
        );
    }
}

#[test]
fn per_joint_alpha3_is_what_certifies_the_default_limits() {
    // With one alpha3 for every joint the max-decay search finds no certificate on the light
    // joint of the default limits (30, 8 N m); per joint it does (the test above).
    let spec = DesignSpec {
        per_joint_alpha3: false,
        ..DesignSpec::new(Bounds {
            m_lower: 0.1,
            zeta_nd1: 5.0,
            zeta_nd2: 20.0,
        })
    };
    let err = design_max_decay(&DVector::from_vec(vec![30.0, 8.0]), &spec).unwrap_err();
    assert!(err.contains("certificate"), "{err}");
}
