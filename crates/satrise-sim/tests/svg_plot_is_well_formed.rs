//! The SVG writer produces a well-formed document naming every series, survives non-finite
//! samples and empty series, and decimates long series.

use satrise_sim::plot::Figure;

/// Checks that every `<tag` has a matching close (self-closing or `</tag>`), a cheap
/// well-formedness test for the subset of SVG the writer emits.
fn tags_balance(svg: &str) -> bool {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let Some(end) = rest[start..].find('>') else {
            return false;
        };
        let tag = &rest[start + 1..start + end];
        rest = &rest[start + end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            if stack.pop().as_deref() != Some(name.trim()) {
                return false;
            }
        } else if !tag.ends_with('/') {
            let name = tag.split_whitespace().next().unwrap_or("");
            stack.push(name.to_owned());
        }
    }
    stack.is_empty()
}

#[test]
fn svg_plot_is_well_formed_and_names_its_series() {
    let t: Vec<f64> = (0..500).map(|k| f64::from(k) * 0.01).collect();
    let y1: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    let y2: Vec<f64> = t.iter().map(|t| 0.5 * (2.0 * t).cos()).collect();
    let u: Vec<f64> = t.iter().map(|t| 3.0 * (t * 4.0).sin().tanh()).collect();
    let fig = Figure::new("tracking <e1> & torque")
        .subplot("e1 [rad]")
        .line("e1_1", &t, &y1)
        .line("e1_2", &t, &y2)
        .subplot("u [N m]")
        .line("u_1", &t, &u)
        .symmetric_bound("+-gamma1", 3.5)
        .hline("zero", 0.0);
    let svg = fig.to_svg();
    assert!(svg.starts_with("<svg"), "{}", &svg[..50]);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(tags_balance(&svg));
    for name in [
        "e1_1", "e1_2", "u_1", "+-gamma1", "zero", "e1 [rad]", "u [N m]", "t [s]",
    ] {
        assert!(svg.contains(name), "missing {name}");
    }
    assert!(svg.contains("tracking &lt;e1&gt; &amp; torque"));
    assert!(svg.contains("stroke-dasharray"));
    assert_eq!(svg.matches(r#"class="subplot""#).count(), 2);
    assert_eq!(fig.subplot_count(), 2);

    let dir = std::env::temp_dir().join(format!("satrise-plot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("fig.svg");
    fig.write_svg(&path).expect("write");
    assert_eq!(std::fs::read_to_string(&path).expect("read"), svg);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn non_finite_and_empty_series_do_not_crash() {
    let t = [0.0, 1.0, 2.0, 3.0, 4.0, f64::NAN, 6.0];
    let y = [0.0, f64::NAN, 2.0, f64::INFINITY, 1.0, 5.0, -1.0];
    let svg = Figure::new("gaps")
        .line("gappy", &t, &y)
        .line("empty", &[], &[])
        .subplot("all nan")
        .line("nan", &[0.0, 1.0], &[f64::NAN, f64::NAN])
        .hline("nan bound", f64::NAN)
        .subplot("constant")
        .line("flat", &[0.0, 1.0, 2.0], &[2.0, 2.0, 2.0])
        .to_svg();
    assert!(svg.starts_with("<svg"));
    assert!(tags_balance(&svg));
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "non-finite leaked into the SVG"
    );
    for name in ["gappy", "empty", "nan", "flat"] {
        assert!(svg.contains(name));
    }
    // An empty figure is still a document.
    let svg = Figure::new("nothing").to_svg();
    assert!(svg.starts_with("<svg") && tags_balance(&svg));
}

#[test]
fn long_series_are_decimated_per_pixel_column() {
    let n = 200_000;
    let t: Vec<f64> = (0..n).map(|k| f64::from(k) * 1e-4).collect();
    let y: Vec<f64> = t.iter().map(|t| (50.0 * t).sin()).collect();
    let svg = Figure::new("long").line("y", &t, &y).to_svg();
    // 900 px wide: at most 4 points per column, so far fewer than n points.
    let points = svg.matches(',').count();
    assert!(points < 4 * 900, "{points} points written");
    assert!(tags_balance(&svg));
}
