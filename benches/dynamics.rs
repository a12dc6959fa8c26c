//! Rigid-body dynamics on a synthetic 7-DoF and 6-DoF arm from URDF: CRBA, RNEA, Coriolis
//! matrix, Mdot, `M + C q' + G` in one pass, and forward dynamics; and forward dynamics by
//! CRBA + Cholesky against the articulated-body algorithm on chains of 2 to 100 joints, where
//! the crossover is (`UrdfPlant` switches at `ABA_MIN_DOF`).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use satrise::nalgebra::DVector;
use satrise::sim::robot::synthetic::{serial_arm_urdf, uniform_chain_urdf};
use satrise::sim::robot::{
    Data, Model, ModelOptions, aba_unchecked, coriolis_matrix_unchecked, crba_unchecked,
    dynamics_terms_unchecked, forward_dynamics_unchecked, mass_matrix_dot_unchecked,
    rnea_unchecked,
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
    g.bench_function("aba", |b| {
        b.iter(|| {
            aba_unchecked(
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

/// Forward dynamics by CRBA + Cholesky and by ABA on uniform chains of growing length.
fn bench_crossover(c: &mut Criterion) {
    let mut g = c.benchmark_group("forward_dynamics_crossover");
    g.warm_up_time(std::time::Duration::from_millis(300));
    g.measurement_time(std::time::Duration::from_secs(1));
    for dof in [2, 3, 4, 5, 6, 7, 8, 10, 12, 16, 24, 32, 64, 100] {
        let Ok(model) = Model::from_urdf_str(&uniform_chain_urdf(dof), &ModelOptions::default())
        else {
            unreachable!("the synthetic chain is valid URDF");
        };
        let mut data = Data::new(&model);
        let q = DVector::from_fn(dof, |i, _| 0.3 + 0.1 * i as f64);
        let qd = DVector::from_fn(dof, |i, _| 0.5 - 0.07 * i as f64);
        let tau = DVector::from_fn(dof, |i, _| 1.0 + i as f64);
        g.bench_with_input(BenchmarkId::new("crba_cholesky", dof), &dof, |b, _| {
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
        g.bench_with_input(BenchmarkId::new("aba", dof), &dof, |b, _| {
            b.iter(|| {
                aba_unchecked(
                    &model,
                    &mut data,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                    true,
                )
            });
        });
    }
    g.finish();
}

fn dynamics(c: &mut Criterion) {
    bench_arm(c, 7);
    bench_arm(c, 6);
    bench_crossover(c);
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
