//! One controller update at n = 2, 6, 7 in f32 and f64, for both laws, with and without the
//! SPD check of M. Goal (issue 2 / 6): n = 7, f64 under 150 ns; n = 2 under 40 ns.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use satrise::nalgebra::{Const, RealField, SMatrix, SVector};
use satrise::{Gains, Law, Sample, SatRise};

fn inputs<T: RealField + Copy, const N: usize>() -> [SVector<T, N>; 4] {
    let f =
        |k: usize, i: usize| -> T { nalgebra_convert(0.1 * ((k * 7 + i * 3) % 11) as f64 - 0.5) };
    [
        SVector::from_fn(|i, _| f(0, i)),
        SVector::from_fn(|i, _| f(1, i)),
        SVector::from_fn(|i, _| f(2, i)),
        SVector::from_fn(|i, _| f(3, i)),
    ]
}

fn nalgebra_convert<T: RealField + Copy>(x: f64) -> T {
    satrise::nalgebra::convert(x)
}

fn bench_one<T: RealField + Copy, const N: usize>(c: &mut Criterion, ty: &str) {
    let [q, q_dot, qd, qd_dot] = inputs::<T, N>();
    let a = SMatrix::<T, N, N>::from_fn(|i, j| nalgebra_convert(0.05 * ((i + 2 * j) % 5) as f64));
    let m = a * a.transpose() + SMatrix::<T, N, N>::identity();
    let m_dot = (a + a.transpose()) * nalgebra_convert::<T>(0.1);
    let sample = Sample {
        q: &q,
        q_dot: &q_dot,
        qd: &qd,
        qd_dot: &qd_dot,
        m: &m,
        m_dot: &m_dot,
    };
    let dt: T = nalgebra_convert(1e-3);
    let mut group = c.benchmark_group(format!("controller_update/{ty}/n={N}"));
    for (law, name) in [(Law::Derived, "derived"), (Law::AsPrinted, "printed")] {
        let gains = Gains::<T, Const<N>>::uniform(
            nalgebra_convert(2.0),
            nalgebra_convert(1.0),
            nalgebra_convert(20.0),
            nalgebra_convert(30.0),
            nalgebra_convert(20.0),
            nalgebra_convert(1.0),
        )
        .unwrap_or_else(|e| unreachable!("{e}"));
        let mut ctrl = SatRise::new(gains, law);
        group.bench_function(BenchmarkId::new("checked", name), |b| {
            b.iter(|| {
                let out = ctrl.update(black_box(&sample), black_box(dt));
                black_box(out.ok().and_then(|s| s.u.iter().next().copied()))
            });
        });
        group.bench_function(BenchmarkId::new("unchecked", name), |b| {
            b.iter(|| {
                let out = ctrl.update_unchecked(black_box(&sample), black_box(dt));
                black_box(out.ok().and_then(|s| s.u.iter().next().copied()))
            });
        });
    }
    group.finish();
}

fn controller(c: &mut Criterion) {
    bench_one::<f64, 2>(c, "f64");
    bench_one::<f64, 6>(c, "f64");
    bench_one::<f64, 7>(c, "f64");
    bench_one::<f32, 2>(c, "f32");
    bench_one::<f32, 6>(c, "f32");
    bench_one::<f32, 7>(c, "f32");
}

criterion_group!(benches, controller);
criterion_main!(benches);
