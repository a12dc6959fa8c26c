//! Issue #14's acceptance point "the designer's gains pass Hurwitz and have a certificate on
//! every shipped scenario": for every `scenarios/*.toml`,
//!
//! - the designer's default mode (`satrise gains --scenario FILE`,
//!   `satrise_core::design_gains`) returns gains whose conditions (25)-(26) hold and whose
//!   linearisation is Hurwitz on every joint (without the `sdp` feature too);
//! - with the `sdp` feature, the default mode requires a certificate
//!   (`certificate::design_certified`: the default choice when it has one on every joint, else
//!   the max-decay choice) and returns gains with a RISE-type certificate on every joint, and
//!   so does the max-decay mode (`satrise gains --scenario FILE --max-decay`,
//!   `certificate::design_max_decay`), with a per-joint alpha3;
//! - `satrise gains --scenario default.toml` (bounds estimated from the scenario) prints a
//!   certificate for both joints of the default scenario.
//!
//! The bounds `m_lower`, `zeta_Nd1`, `zeta_Nd2` enter only beta (26) and gamma_a (23), neither
//! of which enters the linearisation ([`satrise_core::hurwitz`]) nor the certificate, so the
//! library tests use fixed bounds rather than the estimate of `satrise gains --scenario` (the
//! CLI test uses the estimate).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use nalgebra::DVector;
use satrise_core::{Bounds, DesignSpec, design_gains, hurwitz_check};
#[cfg(feature = "sdp")]
use satrise_sim::certificate::{certify, certify_gains, design_certified, design_max_decay};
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

fn spec() -> DesignSpec<f64> {
    DesignSpec::new(Bounds {
        m_lower: 0.1,
        zeta_nd1: 5.0,
        zeta_nd2: 20.0,
    })
}

#[test]
fn default_designer_passes_hurwitz_on_every_joint_of_every_shipped_scenario() {
    for (name, g1) in shipped() {
        let d = design_gains(g1.clone(), &spec()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(d.report.all_hold_and_hurwitz(), "{name}");
        let g = &d.gains;
        for (i, ((&a3, &gi), &g2)) in g
            .alpha3()
            .iter()
            .zip(g1.iter())
            .zip(g.gamma2().iter())
            .enumerate()
        {
            assert!(
                hurwitz_check(i, g.alpha1(), g.alpha2(), a3, gi, g2).holds(),
                "{name} joint {i}"
            );
        }
    }
}

#[cfg(feature = "sdp")]
#[test]
fn default_designer_certifies_every_joint_of_every_shipped_scenario() {
    let mut replaced = 0;
    for (name, g1) in shipped() {
        let d = design_certified(&g1, &spec()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let c = &d.certified;
        let g = &c.design.gains;
        assert!(c.design.report.all_hold_and_hurwitz(), "{name}");
        assert_eq!(c.certificates.len(), g1.len(), "{name}");
        for (i, ((&a3, &gi), &g2)) in g
            .alpha3()
            .iter()
            .zip(g1.iter())
            .zip(g.gamma2().iter())
            .enumerate()
        {
            assert!(
                hurwitz_check(i, g.alpha1(), g.alpha2(), a3, gi, g2).holds(),
                "{name} joint {i}"
            );
            let cert = certify(g.alpha1(), g.alpha2(), a3, gi, g2)
                .unwrap_or_else(|e| panic!("{name} joint {i}: {e}"));
            assert!(cert.sigma > 0.0, "{name} joint {i}");
        }
        // The default choice is kept exactly when it has a certificate on every joint.
        let default = design_gains(g1.clone(), &spec()).unwrap();
        let default_certified = certify_gains(&default.gains).iter().all(Result::is_ok);
        assert_eq!(d.replaced.is_none(), default_certified, "{name}");
        if default_certified {
            assert_eq!(c.design.gains, default.gains, "{name}");
        } else {
            replaced += 1;
            let why = d.replaced.as_deref().unwrap_or_default();
            assert!(why.contains("joint") && why.contains("max-decay"), "{why}");
        }
        println!(
            "{name}: default choice {}, certified sigma (min over joints) = {:.4} /s",
            d.replaced.as_deref().unwrap_or("kept"),
            c.sigma
        );
    }
    println!("default choice replaced on {replaced} scenario(s)");
}

#[cfg(feature = "sdp")]
#[test]
fn gains_cli_certifies_both_joints_of_the_default_scenario() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/default.toml");
    let mut out = Vec::new();
    let mut err = Vec::new();
    let args = ["gains", "--scenario", path].map(String::from);
    let code = satrise_sim::cli::main_with(args, &mut out, &mut err);
    let (out, err) = (
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    );
    assert_eq!(code, 0, "{err}");
    for joint in ["joint 0", "joint 1"] {
        assert!(
            out.contains(&format!("  {joint}: certified decay rate sigma")),
            "{out}"
        );
    }
    assert!(out.contains("Hurwitz: yes"), "{out}");
    println!("{out}");
    // --no-certificate: the core designer's gains, Hurwitz, joint 1 without a certificate.
    let mut out = Vec::new();
    let args = ["gains", "--scenario", path, "--no-certificate"].map(String::from);
    assert_eq!(
        satrise_sim::cli::main_with(args, &mut out, &mut Vec::new()),
        0
    );
    let out = String::from_utf8(out).unwrap();
    assert!(
        out.contains("alpha1 = 2\n") && out.contains("Hurwitz: yes"),
        "{out}"
    );
    assert!(out.contains("  joint 1: no RISE-type certificate"), "{out}");
}

#[cfg(feature = "sdp")]
#[test]
fn max_decay_designer_certifies_every_joint_of_every_shipped_scenario() {
    for (name, g1) in shipped() {
        let c = design_max_decay(&g1, &spec()).unwrap_or_else(|e| panic!("{name}: {e}"));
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

#[cfg(feature = "sdp")]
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
