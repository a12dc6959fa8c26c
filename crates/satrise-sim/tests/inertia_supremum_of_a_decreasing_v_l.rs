//! The largest inertia at which some gains satisfying (25) make the paper's `V_L` (31)
//! decrease near the origin (`satrise_sim::lyapunov::origin_rate <= 0`), from the full 4x4
//! quadratic form `Q`, not its `(s, r)` minor (which gives 0.619). Run with `--nocapture` to
//! print it:
//!
//! ```text
//! cargo test -p satrise-sim --test inertia_supremum_of_a_decreasing_v_l -- --nocapture
//! ```
//!
//! (25) holds with some zeta iff `alpha1 > 1/2`, `alpha2 > 0` and `4 gamma2 (alpha3 - 1/2) >
//! gamma1^2`, parametrised here as `alpha1 = 1/2 + e^x0`, `alpha2 = e^x1`, `gamma1 = e^x3`,
//! `gamma2 = e^x4`, `alpha3 = 1/2 + gamma1^2 (1 + e^x2) / (4 gamma2)`. For given gains the
//! inertias with `Q <= 0` form an interval (`Q` is affine in `m`); its upper end is maximised
//! over the gains by Nelder-Mead from two starts. The search converges to the boundary of
//! (25) (`alpha1 -> 1/2`, `alpha2 -> 0`, `4 gamma2 (alpha3 - 1/2) -> gamma1^2`), so the
//! supremum is not attained; a gain set strictly inside (25) is checked just below it.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use satrise_sim::lyapunov::origin_rate;

fn gains(x: &[f64; 5]) -> [f64; 5] {
    let (a1, a2, g1, g2) = (0.5 + x[0].exp(), x[1].exp(), x[3].exp(), x[4].exp());
    let a3 = 0.5 + g1 * g1 * (1.0 + x[2].exp()) / (4.0 * g2);
    [a1, a2, a3, g1, g2]
}

fn rate(g: &[f64; 5], m: f64) -> f64 {
    origin_rate(g[0], g[1], g[2], g[3], g[4], m)
}

/// The largest inertia with `origin_rate <= 0` for gains `g` (0 when none on the grid).
fn m_max(g: &[f64; 5]) -> f64 {
    let grid: Vec<f64> = (0..=50)
        .map(|k| 10f64.powf(-5.0 + 6.0 * f64::from(k) / 50.0))
        .collect();
    let Some(k) = grid.iter().rposition(|&m| rate(g, m) <= 0.0) else {
        return 0.0;
    };
    let (mut lo, mut hi) = (grid[k], grid.get(k + 1).copied().unwrap_or(grid[k] * 2.0));
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if rate(g, mid) <= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Nelder-Mead minimisation of `f` from `x0`.
fn nelder_mead(f: &dyn Fn(&[f64; 5]) -> f64, x0: [f64; 5], iterations: usize) -> ([f64; 5], f64) {
    let mut pts: Vec<[f64; 5]> = (0..=5)
        .map(|i| {
            let mut p = x0;
            if i > 0 {
                p[i - 1] += 0.5;
            }
            p
        })
        .collect();
    let mut vals: Vec<f64> = pts.iter().map(f).collect();
    let lerp = |a: &[f64; 5], b: &[f64; 5], t: f64| -> [f64; 5] {
        core::array::from_fn(|i| a[i] + t * (b[i] - a[i]))
    };
    for _ in 0..iterations {
        let mut order: Vec<usize> = (0..=5).collect();
        order.sort_by(|&i, &j| vals[i].total_cmp(&vals[j]));
        pts = order.iter().map(|&i| pts[i]).collect();
        vals = order.iter().map(|&i| vals[i]).collect();
        let c: [f64; 5] =
            core::array::from_fn(|i| pts[..5].iter().map(|p| p[i]).sum::<f64>() / 5.0);
        let worst = pts[5];
        let xr = lerp(&c, &worst, -1.0);
        let fr = f(&xr);
        if fr < vals[0] {
            let xe = lerp(&c, &worst, -2.0);
            let fe = f(&xe);
            (pts[5], vals[5]) = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < vals[4] {
            (pts[5], vals[5]) = (xr, fr);
        } else {
            let xc = lerp(&c, &worst, 0.5);
            let fc = f(&xc);
            if fc < vals[5] {
                (pts[5], vals[5]) = (xc, fc);
            } else {
                let best = pts[0];
                for k in 1..=5 {
                    pts[k] = lerp(&best, &pts[k], 0.5);
                    vals[k] = f(&pts[k]);
                }
            }
        }
    }
    let k = (0..=5)
        .min_by(|&i, &j| vals[i].total_cmp(&vals[j]))
        .unwrap();
    (pts[k], vals[k])
}

#[test]
fn the_supremum_from_the_full_form_is_0_1564() {
    // Starts: about the light joint's gains (2, 0.01, 8, 15, 8.5), and another.
    let starts = [
        [
            1.5f64.ln(),
            0.01f64.ln(),
            0.133f64.ln(),
            15f64.ln(),
            8.5f64.ln(),
        ],
        [-1.0, -4.0, -1.0, 2.0, 1.5],
    ];
    let objective = |x: &[f64; 5]| -m_max(&gains(x));
    let mut best = (0.0, [0.0; 5]);
    for x0 in starts {
        if m_max(&gains(&x0)) == 0.0 {
            continue;
        }
        let (x, v) = nelder_mead(&objective, x0, 700);
        println!("from {x0:?}: m_max = {:.6} at {:?}", -v, gains(&x));
        if -v > best.0 {
            best = (-v, x);
        }
    }
    let (sup, x) = best;
    let g = gains(&x);
    println!(
        "supremum of the inertia at which V_L can decrease near the origin under (25): \
         {sup:.4} kg m^2 (gains {g:?})"
    );
    assert!((sup - 0.1564).abs() < 5e-4, "{sup}");
    // At the boundary of (25).
    assert!(g[0] - 0.5 < 1e-3 && g[1] < 1e-3, "{g:?}");
    // Below the (s, r) minor's 0.619, the bound the docs gave before.
    assert!(sup < 0.619);
    // A gain set strictly inside (25) attains 0.156 (4 gamma2 (alpha3 - 1/2) > gamma1^2).
    let (a1, a2, g1, g2) = (0.5001, 1e-6, 3.821, 1.9371);
    let a3 = 0.5 + g1 * g1 / (4.0 * g2) * (1.0 + 1e-5);
    assert!(origin_rate(a1, a2, a3, g1, g2, 0.156) < 0.0);
    // And the search's optimum does not decrease at m = 0.158.
    assert!(rate(&g, 0.158) > 0.0);
}
