//! The run's error figure (two e1 panels and a log |e1| panel, legends right of the data) with
//! plotters, to compare with `satrise run`'s `error.svg` (see `crates/satrise-sim/src/plot.rs`).
//! Usage: plotters-trial LOG_CSV OUT_SVG

use plotters::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, log, out] = args.as_slice() else {
        return Err("usage: plotters-trial LOG_CSV OUT_SVG".into());
    };
    let text = std::fs::read_to_string(log)?;
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().ok_or("empty log")?.split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).ok_or(format!("no column {n}"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect())
        .collect();
    let t: Vec<f64> = rows.iter().map(|r| r[col("t").unwrap_or(0)]).collect();
    let mut e = Vec::new();
    for i in 0..2 {
        let c = col(&format!("e1_{i}"))?;
        e.push(rows.iter().map(|r| r[c]).collect::<Vec<f64>>());
    }
    let t_end = t.last().copied().unwrap_or(1.0);

    let root = SVGBackend::new(out, (900, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled("tracking error e1 = qd - q", ("sans-serif", 20))?;
    let (plots, legend_col) = root.split_horizontally(780);
    let panels = plots.split_evenly((3, 1));
    let legends = legend_col.split_evenly((3, 1));
    let colors = [RGBColor(0x1f, 0x77, 0xb4), RGBColor(0xff, 0x7f, 0x0e)];
    for i in 0..2 {
        let (lo, hi) = e[i].iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let pad = 0.05 * (hi - lo);
        let mut chart = ChartBuilder::on(&panels[i])
            .margin(8)
            .x_label_area_size(20)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .y_desc(format!("e1_{} (rad)", i + 1))
            .light_line_style(WHITE)
            .x_label_formatter(&|_| String::new())
            .y_label_formatter(&|v| format!("{v:.1}"))
            .draw()?;
        chart.draw_series(LineSeries::new(
            t.iter().copied().zip(e[i].iter().copied()),
            colors[i].stroke_width(1),
        ))?;
        chart.draw_series(LineSeries::new([(0.0, 0.0), (t_end, 0.0)], RGBColor(128, 128, 128)))?;
        legends[i].draw(&PathElement::new([(5, 20), (30, 20)], colors[i].stroke_width(2)))?;
        legends[i].draw(&Text::new(format!("e1_{}", i + 1), (35, 13), ("sans-serif", 13)))?;
    }
    let mut chart = ChartBuilder::on(&panels[2])
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, (1e-8f64..1.0f64).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc("|e1| (rad, log)")
        .light_line_style(WHITE)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .x_label_formatter(&|v| format!("{v}"))
        .draw()?;
    for (i, color) in colors.iter().enumerate() {
        let y = 20 + 18 * i32::try_from(i)?;
        chart.draw_series(LineSeries::new(
            t.iter().copied().zip(e[i].iter().map(|x| x.abs().max(1e-8))),
            color.stroke_width(1),
        ))?;
        legends[2].draw(&PathElement::new([(5, y), (30, y)], color.stroke_width(2)))?;
        legends[2].draw(&Text::new(format!("|e1_{}|", i + 1), (35, y - 7), ("sans-serif", 13)))?;
    }
    root.present()?;
    Ok(())
}
