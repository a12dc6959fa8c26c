//! The SVG figures are readable: legends right of the panels (off the data), a log axis for
//! `|e1|` in decades, a diverging series clipped instead of flattening the others, joints
//! numbered from 1 and the monitor's panels labelled by name and units, not only equation
//! numbers.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use satrise_sim::cli::main_with;
use satrise_sim::plot::Figure;

/// The `x` of every `<text ...>` whose content is `label`.
fn text_x(svg: &str, label: &str) -> Vec<f64> {
    svg.lines()
        .flat_map(|l| l.split("<text ").skip(1))
        .filter(|t| t.split('>').nth(1).is_some_and(|c| c.starts_with(label)))
        .filter_map(|t| {
            let rest = t.split("x=\"").nth(1)?;
            rest.split('"').next()?.parse().ok()
        })
        .collect()
}

/// The right edge of the first panel's frame (`<rect x w>` with `fill="none"`).
fn panel_right(svg: &str) -> f64 {
    let line = svg
        .lines()
        .find(|l| l.starts_with("<rect") && l.contains(r#"fill="none" stroke="black""#))
        .expect("a panel frame");
    let attr = |name: &str| -> f64 {
        line.split(&format!("{name}=\""))
            .nth(1)
            .and_then(|r| r.split('"').next())
            .and_then(|v| v.parse().ok())
            .expect("attribute")
    };
    attr("x") + attr("width")
}

#[test]
fn legends_sit_right_of_the_panels() {
    let t: Vec<f64> = (0..200).map(|k| f64::from(k) * 0.01).collect();
    let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    let svg = Figure::new("f")
        .subplot("y")
        .line("a long series name", &t, &y)
        .to_svg();
    let right = panel_right(&svg);
    let xs = text_x(&svg, "a long series name");
    assert_eq!(xs.len(), 1);
    assert!(
        xs[0] > right,
        "legend at x = {} inside the panel (right edge {right})",
        xs[0]
    );
}

#[test]
fn log_axis_shows_decades_down_to_the_steady_state() {
    let t: Vec<f64> = (0..1000).map(|k| f64::from(k) * 0.01).collect();
    let e: Vec<f64> = t.iter().map(|t| 0.5 * (-1.5 * t).exp() + 1e-5).collect();
    let svg = Figure::new("f")
        .log_subplot("|e1| (rad)")
        .line("|e1_1|", &t, &e)
        .to_svg();
    for decade in ["1e-5", "1e-3", "1e0"] {
        assert!(svg.contains(&format!(">{decade}<")), "no tick {decade}");
    }
    // Non-positive samples break the line instead of failing.
    let zeros = vec![0.0; t.len()];
    let svg = Figure::new("f")
        .log_subplot("y")
        .line("z", &t, &zeros)
        .to_svg();
    assert!(svg.trim_end().ends_with("</svg>"));
}

#[test]
fn a_diverging_series_is_clipped_not_flattening_the_others() {
    let t: Vec<f64> = (0..500).map(|k| f64::from(k) * 0.01).collect();
    let good: Vec<f64> = t.iter().map(|t| 0.1 * t.sin()).collect();
    let other: Vec<f64> = t.iter().map(|t| 0.05 * t.cos()).collect();
    let bad: Vec<f64> = t.iter().map(|t| 1e6 * t.exp()).collect();
    let svg = Figure::new("f")
        .subplot("e1")
        .line("satrise", &t, &good)
        .line("pd", &t, &other)
        .line("rise", &t, &bad)
        .clip_outliers(10.0)
        .to_svg();
    assert!(svg.contains("rise (clipped)"));
    assert!(!svg.contains("satrise (clipped)"));
    // The axis is the good series' (ticks within +-0.2), not the diverging one's.
    assert!(
        svg.contains(">0.10<"),
        "the axis does not show the readable curves"
    );
    assert!(
        !svg.contains("e+"),
        "exponent ticks: the range is the outlier's"
    );
}

#[test]
fn run_plots_number_joints_from_one_and_name_the_monitor() {
    let dir = std::env::temp_dir().join(format!("satrise-plots-{}", std::process::id()));
    let mut out = Vec::new();
    let mut err = Vec::new();
    let code = main_with(
        ["run", "--out", dir.to_str().unwrap()].map(ToString::to_string),
        &mut out,
        &mut err,
    );
    assert_eq!(code, 0, "{}", String::from_utf8_lossy(&err));
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let tracking = read("tracking.svg");
    assert!(tracking.contains(">q_1<") && tracking.contains(">qd_2<"));
    assert!(!tracking.contains("q_0") && !tracking.contains("joint 0"));
    let error = read("error.svg");
    assert!(error.contains("|e1| (rad, log)") && error.contains(">|e1_2|<"));
    let torque = read("torque.svg");
    assert!(torque.contains("+-gamma1_1") && !torque.contains("gamma1_0"));
    let lyapunov = read("lyapunov.svg");
    assert!(lyapunov.contains("V_L (SI values, mixed units)"));
    assert!(lyapunov.contains("P (SI values, mixed units)"));
    std::fs::remove_dir_all(&dir).ok();
}
