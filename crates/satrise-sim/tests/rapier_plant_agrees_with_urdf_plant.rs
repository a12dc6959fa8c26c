//! The rapier plant (an independent engine: `f32`, reduced-coordinate multibody, symplectic
//! Euler with 4 substeps per step) agrees with our `UrdfPlant` integrated by RK4 at the same
//! 1 kHz rate on short free swings, and equal-and-opposite joint torques do what they say.
//!
//! Tolerances (measured values are in each test's doc comment): the reference is RK4 at 1 ms,
//! whose own error is far below `1e-9` rad over these runs, so the gap is rapier's. Its
//! integrator is first order with an effective step of `h = dt / 4 = 0.25 ms`: over a swing
//! of `T` seconds with accelerations of order `a` its position error is of order `a h T`,
//! about `1e-3` rad for the pendulum (`a ~ 10 rad/s^2`, `T = 1 s`) and a few `1e-3` for the
//! Panda's light distal joints (`a ~ 20-40 rad/s^2`, `T = 0.5 s`). That this is the source
//! is checked: with 16 substeps the gap shrinks 4 times. `f32` rounding sets a floor near
//! `5e-4` rad on the Panda's last joint (seen with 64 substeps). The bounds leave a factor
//! of 2-4 over the measured gaps (rapier is deterministic, so they do not flicker).

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::float_cmp,
    reason = "tests fail loudly; gravity is compared exactly on purpose"
)]

mod robot_support;

use nalgebra::DVector;
use satrise_sim::external::{ExternalPlant, ExternalPlantError};
use satrise_sim::integrator::{PlantRhs, Rk4};
use satrise_sim::plant::Plant;
use satrise_sim::rapier_plant::{RapierPlant, RapierPlantError};
use satrise_sim::robot::{Model, ModelOptions, RobotError, UrdfPlant};

/// A frictionless 3D double pendulum: the shoulder swings about `y`, the elbow about a tilted
/// axis, inertias with products, links hanging from a massless base.
const PENDULUM: &str = r#"<robot name="double_pendulum">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.05 0 -0.3" rpy="0.1 0.2 0"/><mass value="1.5"/>
    <inertia ixx="0.05" ixy="0.002" ixz="0" iyy="0.045" iyz="0.001" izz="0.006"/></inertial></link>
  <link name="lower"><inertial><origin xyz="0 0.02 -0.25"/><mass value="0.8"/>
    <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.018" iyz="0" izz="0.003"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 1" rpy="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-6" upper="6" effort="50" velocity="10"/></joint>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="lower"/>
    <origin xyz="0 0 -0.6" rpy="0.2 0 0"/><axis xyz="0.3 1 0.1"/></joint>
</robot>"#;

/// A cart (prismatic along a tilted rail) carrying a pole: checks the force pair of
/// prismatic joints.
const CART_POLE: &str = r#"<robot name="cart_pole">
  <link name="rail"/>
  <link name="cart"><inertial><origin xyz="0.02 0 0.01"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="pole"><inertial><origin xyz="0 0 -0.4"/><mass value="0.5"/>
    <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.001"/></inertial></link>
  <joint name="slide" type="prismatic"><parent link="rail"/><child link="cart"/>
    <origin xyz="0 0 0.5" rpy="0 0.4 0"/><axis xyz="1 0 0"/>
    <limit lower="-50" upper="50" effort="100" velocity="10"/></joint>
  <joint name="hinge" type="continuous"><parent link="cart"/><child link="pole"/>
    <origin xyz="0.1 0 0" rpy="0 -0.4 0"/><axis xyz="0 1 0"/></joint>
</robot>"#;

const DT: f64 = 1e-3;

/// `q(t_k)` for `k = 1..=steps` under RK4 at `DT`, torques `tau(q, q')` held over each step.
fn swing_ours(
    plant: &UrdfPlant,
    q0: &DVector<f64>,
    qdot0: &DVector<f64>,
    steps: usize,
    mut tau: impl FnMut(&DVector<f64>, &DVector<f64>) -> DVector<f64>,
) -> Vec<DVector<f64>> {
    let n = plant.dof();
    let mut rhs = PlantRhs::new(plant);
    let mut rk4 = Rk4::new(2 * n);
    let mut x = DVector::zeros(2 * n);
    x.rows_mut(0, n).copy_from(q0);
    x.rows_mut(n, n).copy_from(qdot0);
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let u = tau(&x.rows(0, n).clone_owned(), &x.rows(n, n).clone_owned());
        rk4.step(
            |t, x, dx| rhs.eval(plant, t, x, &u, dx),
            k as f64 * DT,
            DT,
            &mut x,
        )
        .expect("M(q) is SPD along the swing");
        out.push(x.rows(0, n).clone_owned());
    }
    out
}

/// `q(t_k)` for `k = 1..=steps` of the rapier plant, one engine step per `DT`.
fn swing_rapier(
    plant: &mut RapierPlant,
    q0: &DVector<f64>,
    qdot0: &DVector<f64>,
    steps: usize,
    mut tau: impl FnMut(&DVector<f64>, &DVector<f64>) -> DVector<f64>,
) -> Vec<DVector<f64>> {
    let n = plant.dof();
    plant.reset(q0, qdot0).expect("valid initial state");
    let (mut q, mut v) = (DVector::zeros(n), DVector::zeros(n));
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        plant.state(&mut q, &mut v);
        let u = tau(&q, &v);
        plant.step(&u, DT).expect("finite torques, dt > 0");
        plant.state(&mut q, &mut v);
        out.push(q.clone());
    }
    out
}

/// `max_k max_i |a_k[i] - b_k[i]|`.
fn max_gap(a: &[DVector<f64>], b: &[DVector<f64>]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).amax())
        .fold(0.0, f64::max)
}

/// `max_k max_i |a_k[i] - q0[i]|`.
fn max_travel(a: &[DVector<f64>], q0: &DVector<f64>) -> f64 {
    a.iter().map(|x| (x - q0).amax()).fold(0.0, f64::max)
}

fn free_swing_gap(
    ours: &UrdfPlant,
    rapier: &mut RapierPlant,
    q0: &DVector<f64>,
    qdot0: &DVector<f64>,
    steps: usize,
) -> (f64, f64) {
    let n = ours.dof();
    let zero = move |_: &DVector<f64>, _: &DVector<f64>| DVector::zeros(n);
    let reference = swing_ours(ours, q0, qdot0, steps, zero);
    let engine = swing_rapier(rapier, q0, qdot0, steps, zero);
    (max_gap(&reference, &engine), max_travel(&reference, q0))
}

/// Double pendulum, 1 s free swing from `q0 = (0.9, -1.2)`, `q0' = (0.5, -1)`, `u = 0`:
/// measured max |q_rapier - q_rk4| = 1.41e-3 rad over a swing of 2.17 rad; bound 3e-3.
#[test]
fn double_pendulum_free_swing_agrees() {
    let options = ModelOptions::default();
    let ours = UrdfPlant::from_urdf_str(PENDULUM, &options).expect("valid URDF");
    let mut rapier = RapierPlant::from_urdf_str(PENDULUM, &options).expect("valid URDF");
    assert_eq!(rapier.joint_names(), ours.model().joint_names());
    assert_eq!(rapier.dof(), 2);
    assert_eq!(rapier.gravity(), [0.0, 0.0, -9.81_f32]);
    assert_eq!(rapier.substeps(), 4);
    let q0 = DVector::from_vec(vec![0.9, -1.2]);
    let qdot0 = DVector::from_vec(vec![0.5, -1.0]);
    let (gap, travel) = free_swing_gap(&ours, &mut rapier, &q0, &qdot0, 1000);
    eprintln!("double pendulum: max gap {gap:.3e} rad over a travel of {travel:.3} rad");
    assert!(travel > 1.0, "the swing must be non-trivial ({travel})");
    assert!(gap < 3e-3, "rapier vs RK4: max |dq| = {gap:e} rad");
}

/// The gap is rapier's first-order integration error, not a modelling difference: with 16
/// substeps instead of 4 it shrinks 4 times (measured 1.41e-3 -> 3.5e-4 rad on the double
/// pendulum's 1 s swing; asserted: by more than 2.5 times).
#[test]
fn gap_shrinks_with_rapier_substeps() {
    let options = ModelOptions::default();
    let ours = UrdfPlant::from_urdf_str(PENDULUM, &options).expect("valid URDF");
    let mut rapier = RapierPlant::from_urdf_str(PENDULUM, &options).expect("valid URDF");
    let q0 = DVector::from_vec(vec![0.9, -1.2]);
    let qdot0 = DVector::from_vec(vec![0.5, -1.0]);
    let (coarse, _) = free_swing_gap(&ours, &mut rapier, &q0, &qdot0, 1000);
    rapier.set_substeps(16).expect("16 > 0");
    let (fine, _) = free_swing_gap(&ours, &mut rapier, &q0, &qdot0, 1000);
    eprintln!("substeps 4: {coarse:.3e}, 16: {fine:.3e}");
    assert!(fine * 2.5 < coarse, "4 substeps: {coarse:e}, 16: {fine:e}");
}

/// Cart-pole on a tilted rail, 1 s free motion from `q0 = (0.1 m, 0.7 rad)`: measured
/// max gap 4.9e-4 (m or rad) over a travel of 2.1; bound 2e-3.
#[test]
fn cart_pole_free_motion_agrees() {
    let options = ModelOptions::default();
    let ours = UrdfPlant::from_urdf_str(CART_POLE, &options).expect("valid URDF");
    let mut rapier = RapierPlant::from_urdf_str(CART_POLE, &options).expect("valid URDF");
    let q0 = DVector::from_vec(vec![0.1, 0.7]);
    let qdot0 = DVector::from_vec(vec![0.2, 0.0]);
    let (gap, travel) = free_swing_gap(&ours, &mut rapier, &q0, &qdot0, 1000);
    eprintln!("cart-pole: max gap {gap:.3e} over a travel of {travel:.3}");
    assert!(travel > 0.5, "the motion must be non-trivial ({travel})");
    assert!(gap < 2e-3, "rapier vs RK4: max |dq| = {gap:e}");
}

/// A torque profile `tau(q, q')` through both engines: the equal-and-opposite torques and
/// forces produce the same motion as generalized forces in our plant over 0.8 s. Measured gap
/// 8.8e-4 (pendulum), 1.1e-3 (cart-pole); bound 3e-3.
#[test]
fn joint_torques_and_forces_act_as_generalized_forces() {
    for urdf in [PENDULUM, CART_POLE] {
        let options = ModelOptions::default();
        let ours = UrdfPlant::from_urdf_str(urdf, &options).expect("valid URDF");
        let mut rapier = RapierPlant::from_urdf_str(urdf, &options).expect("valid URDF");
        let q0 = DVector::from_vec(vec![0.3, -0.2]);
        let qdot0 = DVector::zeros(2);
        let law = |q: &DVector<f64>, v: &DVector<f64>| {
            DVector::from_vec(vec![
                4.0 - 6.0 * q[0] - 0.5 * v[0],
                -1.5 + 2.0 * q[1].sin() - 0.3 * v[1],
            ])
        };
        let reference = swing_ours(&ours, &q0, &qdot0, 800, law);
        let engine = swing_rapier(&mut rapier, &q0, &qdot0, 800, law);
        let gap = max_gap(&reference, &engine);
        let travel = max_travel(&reference, &q0);
        eprintln!("driven: max gap {gap:.3e} over a travel of {travel:.3}");
        assert!(travel > 0.3, "the motion must be non-trivial ({travel})");
        assert!(gap < 3e-3, "driven: max |dq| = {gap:e}");
    }
}

/// The Panda of example-robot-data, fingers locked, with the URDF `<dynamics>` removed (rapier
/// ignores them, our plant would apply the viscous term).
fn panda() -> (urdf_rs::Robot, ModelOptions) {
    let arm = robot_support::ARMS
        .iter()
        .find(|a| a.name == "panda")
        .expect("the Panda is listed");
    let path = robot_support::robots_dir().join(arm.path);
    let mut robot = urdf_rs::read_file(&path)
        .unwrap_or_else(|e| panic!("cannot parse {}: {e}", path.display()));
    for joint in &mut robot.joints {
        joint.dynamics = None;
    }
    (
        robot,
        ModelOptions::locking(arm.locked.iter().map(|j| (*j, 0.0))),
    )
}

/// A Panda pose from which the free fall stays 0.35 rad inside every joint limit for 0.5 s
/// (the arm's light distal links swing fast: most poses reach a limit within 0.3 s).
fn panda_q0() -> DVector<f64> {
    DVector::from_vec(vec![0.3, 0.1, 0.5, -0.8, 0.4, 1.0, 0.6])
}

/// Panda, 0.5 s free fall from `panda_q0`, `u = 0`: measured max |q_rapier - q_rk4| =
/// 2.47e-3 rad (joint 4; the others 2e-4..1.9e-3) over a travel of 1.13 rad; bound 5e-3.
/// With 16 substeps it is 6.2e-4 (first order; bound 1.5e-3); with 64 it levels off at
/// 5e-4, on the light joint 7, the `f32` floor. The reference stays inside the joint limits
/// (asserted), so rapier's limit constraints stay inactive.
#[test]
fn panda_free_fall_agrees() {
    let (robot, options) = panda();
    let model = Model::from_urdf_robot(&robot, &options).expect("valid Panda");
    let ours = UrdfPlant::new(model.clone());
    let mut rapier = RapierPlant::from_urdf_robot(&robot, &options).expect("valid Panda");
    assert_eq!(rapier.joint_names(), model.joint_names());
    assert_eq!(rapier.dof(), 7);
    let q0 = panda_q0();
    let qdot0 = DVector::zeros(7);
    let n = ours.dof();
    let zero = move |_: &DVector<f64>, _: &DVector<f64>| DVector::zeros(n);
    let reference = swing_ours(&ours, &q0, &qdot0, 500, zero);
    for q in &reference {
        for (i, qi) in q.iter().enumerate() {
            assert!(
                model.lower_limits()[i] + 0.02 < *qi && *qi < model.upper_limits()[i] - 0.02,
                "the reference reaches the limit of joint {i}: {qi}"
            );
        }
    }
    let engine = swing_rapier(&mut rapier, &q0, &qdot0, 500, zero);
    let gap = max_gap(&reference, &engine);
    let travel = max_travel(&reference, &q0);
    eprintln!("panda free fall: max gap {gap:.3e} rad over a travel of {travel:.3} rad");
    assert!(travel > 0.3, "the fall must be non-trivial ({travel})");
    assert!(gap < 5e-3, "rapier vs RK4: max |dq| = {gap:e} rad");
    rapier.set_substeps(16).expect("16 > 0");
    let fine = swing_rapier(&mut rapier, &q0, &qdot0, 500, zero);
    let fine_gap = max_gap(&reference, &fine);
    eprintln!("panda free fall, 16 substeps: max gap {fine_gap:.3e} rad");
    assert!(
        fine_gap < 1.5e-3,
        "16 substeps: max |dq| = {fine_gap:e} rad"
    );
}

/// Gravity compensation `u = G(q)` from our plant (evaluated at rapier's `q` each step),
/// applied through rapier's equal-and-opposite torques, holds the Panda still. Measured
/// max |q(t) - q0| over 0.5 s: 4.8e-8 rad from a "ready"-like pose, 3.3e-5 rad from
/// `panda_q0` (2.4e-8 there with 16 substeps); bound 1e-4 rad, against 1.1 rad of free fall.
#[test]
fn gravity_compensation_holds_the_panda_still() {
    let (robot, options) = panda();
    let ours = UrdfPlant::new(Model::from_urdf_robot(&robot, &options).expect("valid Panda"));
    let mut rapier = RapierPlant::from_urdf_robot(&robot, &options).expect("valid Panda");
    let n = ours.dof();
    let ready = DVector::from_vec(vec![0.3, -0.5, -0.2, -2.0, 0.4, 1.8, 0.6]);
    for q0 in [ready, panda_q0()] {
        let mut ws = ours.workspace();
        let compensate = |q: &DVector<f64>, _: &DVector<f64>| {
            let mut g = DVector::zeros(n);
            ours.gravity(&mut ws, q, &mut g);
            g
        };
        let engine = swing_rapier(&mut rapier, &q0, &DVector::zeros(n), 500, compensate);
        let drift = max_travel(&engine, &q0);
        eprintln!("panda under gravity compensation: max drift {drift:.3e} rad over 0.5 s");
        assert!(drift < 1e-4, "drift {drift:e} rad from {q0:?}");
    }
}

#[test]
fn bad_inputs_give_typed_errors() {
    let options = ModelOptions::default();
    let mut rapier = RapierPlant::from_urdf_str(PENDULUM, &options).expect("valid URDF");
    let q0 = DVector::from_vec(vec![0.4, 0.1]);
    rapier.reset(&q0, &DVector::zeros(2)).expect("valid state");

    assert_eq!(
        rapier.step(&DVector::zeros(3), DT),
        Err(ExternalPlantError::DimensionMismatch {
            what: "tau",
            expected: 2,
            got: 3
        })
    );
    assert!(matches!(
        rapier.step(&DVector::from_vec(vec![f64::NAN, 0.0]), DT),
        Err(ExternalPlantError::Invalid(_))
    ));
    assert!(matches!(
        rapier.step(&DVector::from_vec(vec![0.0, f64::INFINITY]), DT),
        Err(ExternalPlantError::Invalid(_))
    ));
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e-300] {
        assert!(
            matches!(
                rapier.step(&DVector::zeros(2), dt),
                Err(ExternalPlantError::Invalid(_))
            ),
            "dt = {dt}"
        );
    }
    assert_eq!(
        rapier.reset(&DVector::zeros(1), &DVector::zeros(2)),
        Err(ExternalPlantError::DimensionMismatch {
            what: "q0",
            expected: 2,
            got: 1
        })
    );
    assert_eq!(
        rapier.reset(&DVector::zeros(2), &DVector::zeros(4)),
        Err(ExternalPlantError::DimensionMismatch {
            what: "qdot0",
            expected: 2,
            got: 4
        })
    );
    assert!(matches!(
        rapier.reset(&DVector::zeros(2), &DVector::from_vec(vec![0.0, f64::NAN])),
        Err(ExternalPlantError::Invalid(_))
    ));
    assert!(matches!(
        rapier.set_substeps(0),
        Err(ExternalPlantError::Invalid(_))
    ));

    // Rejected calls leave the state alone.
    let (mut q, mut v) = (DVector::zeros(2), DVector::zeros(2));
    rapier.state(&mut q, &mut v);
    assert!((q - &q0).amax() < 1e-6 && v.amax() == 0.0);

    // Wrong-length outputs are resized rather than panicking.
    let (mut q, mut v) = (DVector::zeros(0), DVector::zeros(5));
    rapier.state(&mut q, &mut v);
    assert_eq!((q.len(), v.len()), (2, 2));
}

#[test]
fn bad_urdfs_and_options_give_typed_errors() {
    assert!(matches!(
        RapierPlant::from_urdf_str("<robot", &ModelOptions::default()),
        Err(RapierPlantError::Model(RobotError::Xml { .. }))
    ));
    assert!(matches!(
        RapierPlant::from_urdf_str(PENDULUM, &ModelOptions::actuating(["nowhere"])),
        Err(RapierPlantError::Model(RobotError::UnknownJoint { .. }))
    ));
    assert!(matches!(
        RapierPlant::from_urdf_file("/nonexistent/robot.urdf", &ModelOptions::default()),
        Err(RapierPlantError::Model(RobotError::FileNotFound { .. }))
    ));
    assert!(matches!(
        RapierPlant::from_urdf_str(
            PENDULUM,
            &ModelOptions::locking([("shoulder", 0.0), ("elbow", 0.0)])
        ),
        Err(RapierPlantError::Model(RobotError::NoActuatedJoint))
    ));
}

/// A locked joint is held at its value: lock the elbow at 0.7 and the remaining pendulum
/// matches our 1-DoF reduced model (measured gap 4.8e-4 rad over 1 s; bound 2e-3).
#[test]
fn locked_joint_is_held_at_its_value() {
    let options = ModelOptions::locking([("elbow", 0.7)]);
    let ours = UrdfPlant::from_urdf_str(PENDULUM, &options).expect("valid URDF");
    let mut rapier = RapierPlant::from_urdf_str(PENDULUM, &options).expect("valid URDF");
    assert_eq!(rapier.joint_names(), ["shoulder".to_owned()]);
    let q0 = DVector::from_vec(vec![1.0]);
    let (gap, travel) = free_swing_gap(&ours, &mut rapier, &q0, &DVector::zeros(1), 1000);
    eprintln!("locked elbow: max gap {gap:.3e} rad over a travel of {travel:.3} rad");
    assert!(travel > 1.0);
    assert!(gap < 2e-3, "max |dq| = {gap:e}");
}
