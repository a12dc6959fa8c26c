//! Rigid-body dynamics on a synthetic 7-DoF and 6-DoF arm from URDF: CRBA, RNEA, Coriolis
//! matrix, Mdot, `M + C q' + G` in one pass, and forward dynamics.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use satrise::nalgebra::DVector;
use satrise::sim::robot::synthetic::serial_arm_urdf;
use satrise::sim::robot::{
    Data, Model, ModelOptions, coriolis_matrix_unchecked, crba_unchecked, dynamics_terms_unchecked,
    forward_dynamics_unchecked, mass_matrix_dot_unchecked, rnea_unchecked,
};

fn bench_arm(c: &mut Criterion, dof: usize) {
    let Ok(model) = Model::from_urdf_str(&serial_arm_urdf(dof), &ModelOptions::default()) else {
        unreachable!("the synthetic arm is valid URDF");
    };
    let mut data = Data::new(&model);
    let q = DVector::from_fn(dof, |i, _| 0.3 + 0.1 * i as f64);
    let qd = DVector::from_fn(dof, |i, _| 0.5 - 0.07 * i as f64);
    let qdd = DVector::from_fn(dof, |i, _| -0.2 + 0.05 * i as f64);
    let tau = DVector::from_fn(dof, |i, _| 1.0 + i as f64);
    let mut g = c.benchmark_group(format!("dynamics/{dof}dof"));
    g.bench_function("crba", |b| {
        b.iter(|| crba_unchecked(&model, &mut data, black_box(&q)));
    });
    g.bench_function("rnea", |b| {
        b.iter(|| {
            rnea_unchecked(
                &model,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
            );
        });
    });
    g.bench_function("M_Cqdot_G", |b| {
        b.iter(|| dynamics_terms_unchecked(&model, &mut data, black_box(&q), black_box(&qd)));
    });
    g.bench_function("coriolis_matrix", |b| {
        b.iter(|| coriolis_matrix_unchecked(&model, &mut data, black_box(&q), black_box(&qd)));
    });
    g.bench_function("mass_matrix_dot", |b| {
        b.iter(|| mass_matrix_dot_unchecked(&model, &mut data, black_box(&q), black_box(&qd)));
    });
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            forward_dynamics_unchecked(
                &model,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
                true,
            )
        });
    });
    g.finish();
}

fn dynamics(c: &mut Criterion) {
    bench_arm(c, 7);
    bench_arm(c, 6);
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
