//! A tiny, dependency-free SVG line-plot writer for simulation results.
//!
//! One [`Figure`] holds stacked subplots on a shared time axis; each subplot has named line
//! series, optional dashed horizontal bound lines (e.g. the torque limit `+-gamma1` of the
//! paper's eq. (14)), axis ticks with numbers and a legend. Non-finite samples break a line
//! (they are skipped, never plotted or used for axis ranges); empty series and empty subplots
//! are drawn as empty axes. Very long series are decimated per pixel column (first, min, max,
//! last), which keeps files small without hiding spikes. Legends sit in a column right of the
//! panels, never over the data. A subplot can have a logarithmic y axis
//! ([`Figure::log_subplot`], for `|e1|` down to its steady state) and can keep an outlying
//! series (a diverging baseline) from setting its range ([`Figure::clip_outliers`]).
//!
//! Kept hand-written after a side-by-side with plotters 0.3.7 (SVG backend, `ttf` off, so no
//! font system is needed; it builds). `scripts/plotters-trial` draws the run's error figure
//! (two e1 panels, a log |e1| panel, legends right of the data) with plotters; its
//! `Cargo.toml` has the commands, and both figures were rendered to PNG with `rsvg-convert`
//! and looked at. On the default run (20 001 samples), what looked worse with plotters:
//! - plotters' backend coordinates are whole pixels, so the fast e1 transient is drawn as a
//!   staircase, where this writer's polylines keep sub-pixel coordinates;
//! - its default labels on the log axis read `9.999999999e-6` and ran into the axis title,
//!   and a fixed format repeats labels (`-0.2` twice, `-0.0`): readable ticks need the
//!   tick-decimal logic of `ticks`/`tick_label` here anyway;
//! - each stacked panel has its own label areas (x labels repeated unless blanked, uneven
//!   gaps), and legends outside the data had to be placed by hand in a split-off column, as
//!   here;
//! - no decimation: 689 953 bytes against 151 360 for this writer's `error.svg` (per-pixel
//!   first/min/max/last keeps every spike).
//!
//! Code: the trial is 81 lines for one figure without decimation, outlier clipping or
//! adaptive ticks; this module is 594 non-blank, non-comment lines before its tests for every
//! figure (run, comparison, robustness) with all of those. Rebuilding on plotters would keep
//! most of that logic and add four crates, for figures that looked worse, so it stays.
//!
//! # Example
//! ```no_run
//! use satrise_sim::plot::Figure;
//! let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
//! let u: Vec<f64> = t.iter().map(|t| (5.0 * t).sin()).collect();
//! Figure::new("torque")
//!     .subplot("u_1 [N m]")
//!     .line("u_1", &t, &u)
//!     .symmetric_bound("+-gamma1", 1.0)
//!     .write_svg("torque.svg")?;
//! # Ok::<(), std::io::Error>(())
//! ```

use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// Line colours, cycled per subplot (matplotlib's "tab10").
const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];
/// Colour of dashed bound lines.
const BOUND_COLOR: &str = "#444444";
const MARGIN_LEFT: f64 = 75.0;
const MARGIN_RIGHT: f64 = 20.0;
const TITLE_HEIGHT: f64 = 36.0;
const BOTTOM_HEIGHT: f64 = 48.0;
const PANEL_GAP: f64 = 14.0;

#[derive(Debug, Clone, PartialEq)]
struct Series {
    name: String,
    t: Vec<f64>,
    y: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
struct BoundLine {
    name: String,
    values: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Default)]
struct Subplot {
    ylabel: String,
    series: Vec<Series>,
    bounds: Vec<BoundLine>,
    /// A log10 y axis (non-positive samples break the line).
    log: bool,
    /// Series whose peak |y| exceeds this many times the median peak do not set the range.
    clip_ratio: Option<f64>,
}

/// The legend column's width for the longest entry of `subplots` (0 without entries).
fn legend_width(subplots: &[Subplot]) -> f64 {
    let longest = subplots
        .iter()
        .flat_map(|s| {
            s.series
                .iter()
                .map(|x| x.name.chars().count())
                .chain(s.bounds.iter().map(|b| b.name.chars().count()))
        })
        .max();
    longest.map_or(0.0, |l| 64.0 + 7.5 * l as f64)
}

impl Subplot {
    /// The subplot as drawn: log10 of the values on a log axis; outlying series (see
    /// `clip_ratio`) marked `(clipped)` and left out of the range (`in_range` false).
    fn for_display(&self) -> (Self, Vec<bool>) {
        let mut shown = self.clone();
        if self.log {
            for s in &mut shown.series {
                for y in &mut s.y {
                    *y = if *y > 0.0 { y.log10() } else { f64::NAN };
                }
            }
            for b in &mut shown.bounds {
                for v in &mut b.values {
                    *v = if *v > 0.0 { v.log10() } else { f64::NAN };
                }
            }
        }
        let mut in_range = vec![true; shown.series.len()];
        if let Some(ratio) = self.clip_ratio {
            let peaks: Vec<f64> = shown
                .series
                .iter()
                .map(|s| {
                    s.y.iter()
                        .filter(|v| v.is_finite())
                        .fold(0.0_f64, |m, v| m.max(v.abs()))
                })
                .collect();
            let mut sorted: Vec<f64> = peaks.iter().copied().filter(|p| *p > 0.0).collect();
            sorted.sort_by(f64::total_cmp);
            if let Some(&median) = sorted.get(sorted.len().saturating_sub(1) / 2) {
                for ((s, keep), peak) in shown.series.iter_mut().zip(&mut in_range).zip(&peaks) {
                    let finite = s.y.iter().all(|v| v.is_finite());
                    if *peak > ratio * median || !finite {
                        *keep = false;
                        s.name.push_str(" (clipped)");
                    }
                }
            }
        }
        (shown, in_range)
    }
}

/// A figure of vertically stacked subplots sharing the time axis; build it with the chained
/// methods, then [`Figure::to_svg`] or [`Figure::write_svg`].
///
/// Series and bounds go into the most recently added subplot (one is created on demand).
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    title: String,
    xlabel: String,
    width: f64,
    subplot_height: f64,
    subplots: Vec<Subplot>,
}

/// Escapes the XML special characters of `s`.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// `(min, max)` of the finite values, or `None`.
fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Widens a degenerate or missing range so that it can be drawn.
fn usable_range(r: Option<(f64, f64)>, pad_fraction: f64) -> (f64, f64) {
    match r {
        None => (0.0, 1.0),
        Some((lo, hi)) if hi - lo <= f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) => {
            let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            (lo - pad, hi + pad)
        }
        Some((lo, hi)) => {
            let pad = pad_fraction * (hi - lo);
            (lo - pad, hi + pad)
        }
    }
}

/// Tick positions for `[lo, hi]`: a "nice" step (1, 2 or 5 times a power of ten) giving
/// about `target` ticks, and the number of decimals to print them with.
fn ticks(lo: f64, hi: f64, target: f64) -> (Vec<f64>, usize) {
    let raw = (hi - lo) / target;
    if !(raw > 0.0 && raw.is_finite()) {
        return (vec![lo], 0);
    }
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let step = mag
        * if f < 1.5 {
            1.0
        } else if f < 3.0 {
            2.0
        } else if f < 7.0 {
            5.0
        } else {
            10.0
        };
    let first = (lo / step).ceil();
    let last = (hi / step).floor();
    let count = last - first;
    let mut out = Vec::new();
    if (0.0..100.0).contains(&count) {
        let mut k = first;
        while k <= last {
            out.push(k * step);
            k += 1.0;
        }
    }
    let decimals = (-step.log10().floor()).max(0.0);
    // The value is a small non-negative integer here (step > 1e-300 so log10 > -300).
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let decimals = decimals.min(12.0) as usize;
    (out, decimals)
}

/// Formats a tick label, avoiding `-0` and switching to exponent notation for extremes.
fn tick_label(v: f64, decimals: usize) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e6).contains(&a) {
        return format!("{v:.2e}");
    }
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// Affine map from data to pixels for one panel.
#[derive(Debug, Clone, Copy)]
struct Frame {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
    tmin: f64,
    tmax: f64,
    ymin: f64,
    ymax: f64,
}

impl Frame {
    fn px(&self, t: f64) -> f64 {
        self.x0 + (t - self.tmin) / (self.tmax - self.tmin) * self.w
    }
    fn py(&self, y: f64) -> f64 {
        self.y0 + self.h - (y - self.ymin) / (self.ymax - self.ymin) * self.h
    }
}

/// Appends `<polyline>` elements for the finite runs of `(t, y)`, decimating each pixel
/// column to its first, min, max and last points.
fn write_polylines(svg: &mut String, frame: &Frame, t: &[f64], y: &[f64], color: &str) {
    let mut run: Vec<(f64, f64)> = Vec::new();
    let flush = |svg: &mut String, run: &mut Vec<(f64, f64)>| {
        if !run.is_empty() {
            let pts = run.iter().fold(String::new(), |mut acc, (x, y)| {
                let _ = write!(acc, "{x:.2},{y:.2} ");
                acc
            });
            let _ = writeln!(
                svg,
                r#"<polyline fill="none" stroke="{color}" stroke-width="1.5" stroke-linejoin="round" points="{}"/>"#,
                pts.trim_end()
            );
            run.clear();
        }
    };
    let mut col: Option<Column> = None;
    for (&ti, &yi) in t.iter().zip(y.iter()) {
        if !(ti.is_finite() && yi.is_finite()) {
            if let Some(c) = col.take() {
                c.push_to(&mut run);
            }
            flush(svg, &mut run);
            continue;
        }
        let p = (frame.px(ti), frame.py(yi));
        #[allow(clippy::cast_possible_truncation)] // pixel columns are small and finite
        let index = p.0.floor() as i64;
        match &mut col {
            Some(c) if c.index == index => c.add(p),
            _ => {
                if let Some(prev) = col.replace(Column::new(index, p)) {
                    prev.push_to(&mut run);
                }
            }
        }
    }
    if let Some(c) = col.take() {
        c.push_to(&mut run);
    }
    flush(svg, &mut run);
}

/// The points of one series falling into one pixel column (pixel coordinates).
#[derive(Debug, Clone, Copy)]
struct Column {
    index: i64,
    first: (f64, f64),
    /// Lowest on screen (largest pixel y).
    lowest: (f64, f64),
    /// Highest on screen (smallest pixel y).
    highest: (f64, f64),
    last: (f64, f64),
}

impl Column {
    fn new(index: i64, p: (f64, f64)) -> Self {
        Self {
            index,
            first: p,
            lowest: p,
            highest: p,
            last: p,
        }
    }

    fn add(&mut self, p: (f64, f64)) {
        if p.1 > self.lowest.1 {
            self.lowest = p;
        }
        if p.1 < self.highest.1 {
            self.highest = p;
        }
        self.last = p;
    }

    /// Appends first, extremes and last to `run`, skipping repeats. The order of the two
    /// extremes inside one pixel column does not change the drawn envelope.
    fn push_to(self, run: &mut Vec<(f64, f64)>) {
        for p in [self.first, self.lowest, self.highest, self.last] {
            if run.last() != Some(&p) {
                run.push(p);
            }
        }
    }
}

impl Figure {
    /// An empty figure with a title (shown on top), 900 px wide, 240 px per subplot.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            xlabel: "t [s]".to_owned(),
            width: 900.0,
            subplot_height: 240.0,
            subplots: Vec::new(),
        }
    }

    /// Sets the shared x-axis label (default `t [s]`).
    #[must_use]
    pub fn xlabel(mut self, label: impl Into<String>) -> Self {
        self.xlabel = label.into();
        self
    }

    /// Sets the figure width and the height of each subplot in px (each clamped to >= 100).
    #[must_use]
    pub fn size(mut self, width: f64, subplot_height: f64) -> Self {
        self.width = if width.is_finite() {
            width.max(200.0)
        } else {
            900.0
        };
        self.subplot_height = if subplot_height.is_finite() {
            subplot_height.max(100.0)
        } else {
            240.0
        };
        self
    }

    /// Starts a new subplot below the previous ones, with y-axis label `ylabel`.
    #[must_use]
    pub fn subplot(mut self, ylabel: impl Into<String>) -> Self {
        self.subplots.push(Subplot {
            ylabel: ylabel.into(),
            ..Subplot::default()
        });
        self
    }

    /// Starts a new subplot whose y axis is logarithmic (decades; samples <= 0 break the
    /// line), e.g. `|e1|` to see the steady-state error under the transient.
    #[must_use]
    pub fn log_subplot(mut self, ylabel: impl Into<String>) -> Self {
        self.subplots.push(Subplot {
            ylabel: ylabel.into(),
            log: true,
            ..Subplot::default()
        });
        self
    }

    /// In the current subplot, a series whose peak `|y|` exceeds `ratio` times the median
    /// peak of its series (or that has a NaN or infinity) does not set the y range: it is
    /// clipped at the panel's edge and its legend entry says `(clipped)`. A diverging
    /// baseline then leaves the others readable.
    #[must_use]
    pub fn clip_outliers(mut self, ratio: f64) -> Self {
        self.with_current(|s| s.clip_ratio = Some(ratio));
        self
    }

    /// Applies `f` to the most recent subplot, creating one if there is none.
    fn with_current(&mut self, f: impl FnOnce(&mut Subplot)) {
        if let Some(sub) = self.subplots.last_mut() {
            f(sub);
        } else {
            let mut sub = Subplot::default();
            f(&mut sub);
            self.subplots.push(sub);
        }
    }

    /// Adds the series `name` with samples `y` at times `t` (s) to the current subplot.
    /// Extra samples of the longer slice are ignored; non-finite samples break the line.
    #[must_use]
    pub fn line(mut self, name: impl Into<String>, t: &[f64], y: &[f64]) -> Self {
        let n = t.len().min(y.len());
        let series = Series {
            name: name.into(),
            t: t.iter().take(n).copied().collect(),
            y: y.iter().take(n).copied().collect(),
        };
        self.with_current(|s| s.series.push(series));
        self
    }

    /// Adds a dashed horizontal line at `y` named `name` to the current subplot.
    #[must_use]
    pub fn hline(mut self, name: impl Into<String>, y: f64) -> Self {
        let b = BoundLine {
            name: name.into(),
            values: vec![y],
        };
        self.with_current(|s| s.bounds.push(b));
        self
    }

    /// Adds dashed horizontal lines at `+bound` and `-bound` (one legend entry), e.g. the
    /// torque limit `+-gamma1` of eq. (14).
    #[must_use]
    pub fn symmetric_bound(mut self, name: impl Into<String>, bound: f64) -> Self {
        let b = BoundLine {
            name: name.into(),
            values: vec![bound, -bound],
        };
        self.with_current(|s| s.bounds.push(b));
        self
    }

    /// Number of subplots.
    pub fn subplot_count(&self) -> usize {
        self.subplots.len()
    }

    /// The figure as an SVG document.
    pub fn to_svg(&self) -> String {
        let width = self.width;
        let n_panels = self.subplots.len().max(1);
        let height = TITLE_HEIGHT + n_panels as f64 * self.subplot_height + BOTTOM_HEIGHT;
        let (tmin, tmax) = usable_range(
            finite_range(
                self.subplots
                    .iter()
                    .flat_map(|s| s.series.iter().flat_map(|ser| ser.t.iter().copied())),
            ),
            0.0,
        );
        let (xticks, xdec) = ticks(tmin, tmax, 8.0);
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="24" text-anchor="middle" font-size="16" font-weight="bold">{}</text>"#,
            width / 2.0,
            escape(&self.title)
        );
        let empty = Subplot::default();
        let panels: Vec<&Subplot> = if self.subplots.is_empty() {
            vec![&empty]
        } else {
            self.subplots.iter().collect()
        };
        let legend = legend_width(&self.subplots);
        for (k, raw) in panels.iter().enumerate() {
            let top = TITLE_HEIGHT + k as f64 * self.subplot_height;
            let (sub, in_range) = raw.for_display();
            let sub = &sub;
            let (mut ymin, mut ymax) = usable_range(
                finite_range(
                    sub.series
                        .iter()
                        .zip(&in_range)
                        .filter(|(_, keep)| **keep)
                        .flat_map(|(s, _)| {
                            s.t.iter()
                                .zip(s.y.iter())
                                .filter(|(t, _)| t.is_finite())
                                .map(|(_, &y)| y)
                        })
                        .chain(sub.bounds.iter().flat_map(|b| b.values.iter().copied())),
                ),
                if sub.log { 0.0 } else { 0.05 },
            );
            if sub.log {
                // Whole decades.
                ymin = ymin.floor();
                ymax = ymax.ceil().max(ymin + 1.0);
            }
            let frame = Frame {
                x0: MARGIN_LEFT,
                y0: top + PANEL_GAP / 2.0,
                w: width - MARGIN_LEFT - MARGIN_RIGHT - legend,
                h: self.subplot_height - PANEL_GAP,
                tmin,
                tmax,
                ymin,
                ymax,
            };
            write_panel(
                &mut svg,
                &frame,
                sub,
                k,
                &xticks,
                xdec,
                k + 1 == panels.len(),
            );
        }
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            MARGIN_LEFT + (width - MARGIN_LEFT - MARGIN_RIGHT - legend) / 2.0,
            height - 10.0,
            escape(&self.xlabel)
        );
        svg.push_str("</svg>\n");
        svg
    }

    /// Writes [`Figure::to_svg`] to `path`.
    ///
    /// # Errors
    /// Any I/O error from creating or writing the file.
    pub fn write_svg(&self, path: impl AsRef<Path>) -> io::Result<()> {
        std::fs::write(path, self.to_svg())
    }
}

/// Draws one subplot: grid, ticks, axes, bounds, series, legend.
fn write_panel(
    svg: &mut String,
    frame: &Frame,
    sub: &Subplot,
    index: usize,
    xticks: &[f64],
    xdec: usize,
    bottom: bool,
) {
    let f = *frame;
    let (x1, y1) = (f.x0 + f.w, f.y0 + f.h);
    let _ = writeln!(svg, r#"<g class="subplot" id="subplot{index}">"#);
    let _ = writeln!(
        svg,
        r#"<clipPath id="clip{index}"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}"/></clipPath>"#,
        f.x0, f.y0, f.w, f.h
    );
    // Grid and ticks (on a log axis: decades, at most 8 labelled).
    let (yticks, ydec) = if sub.log {
        let decades = (f.ymax - f.ymin).round().max(1.0);
        let every = (decades / 8.0).ceil().max(1.0);
        let mut v = Vec::new();
        let mut k = f.ymin;
        while k <= f.ymax + 1e-9 {
            v.push(k);
            k += every;
        }
        (v, 0)
    } else {
        ticks(f.ymin, f.ymax, (f.h / 40.0).clamp(2.0, 8.0))
    };
    for &v in &yticks {
        let y = f.py(v);
        let label = if sub.log {
            format!("1e{v:.0}")
        } else {
            tick_label(v, ydec)
        };
        let _ = writeln!(
            svg,
            r##"<line x1="{:.2}" y1="{y:.2}" x2="{x1:.2}" y2="{y:.2}" stroke="#e0e0e0"/><text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"##,
            f.x0,
            f.x0 - 6.0,
            y + 4.0,
            label
        );
    }
    for &v in xticks {
        let x = f.px(v);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{y1:.2}" stroke="#e0e0e0"/>"##,
            f.y0
        );
        if bottom {
            let _ = writeln!(
                svg,
                r#"<text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
                y1 + 16.0,
                tick_label(v, xdec)
            );
        }
    }
    let _ = writeln!(
        svg,
        r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="black"/>"#,
        f.x0, f.y0, f.w, f.h
    );
    let cy = f.y0 + f.h / 2.0;
    let _ = writeln!(
        svg,
        r#"<text x="16" y="{cy:.2}" text-anchor="middle" transform="rotate(-90 16 {cy:.2})">{}</text>"#,
        escape(&sub.ylabel)
    );
    // Data, clipped to the panel.
    let _ = writeln!(svg, r#"<g clip-path="url(#clip{index})">"#);
    for b in &sub.bounds {
        for &v in b.values.iter().filter(|v| v.is_finite()) {
            let y = f.py(v);
            let _ = writeln!(
                svg,
                r#"<line x1="{:.2}" y1="{y:.2}" x2="{x1:.2}" y2="{y:.2}" stroke="{BOUND_COLOR}" stroke-width="1.2" stroke-dasharray="6 4"/>"#,
                f.x0
            );
        }
    }
    for (s, color) in sub.series.iter().zip(PALETTE.iter().cycle()) {
        write_polylines(svg, frame, &s.t, &s.y, color);
    }
    svg.push_str("</g>\n");
    write_legend(svg, frame, sub);
    svg.push_str("</g>\n");
}

/// Draws the legend of one subplot right of its panel, off the data.
fn write_legend(svg: &mut String, frame: &Frame, sub: &Subplot) {
    let x1 = frame.x0 + frame.w;
    let entries: Vec<(&str, &str, bool)> = sub
        .series
        .iter()
        .zip(PALETTE.iter().cycle())
        .map(|(s, c)| (s.name.as_str(), *c, false))
        .chain(
            sub.bounds
                .iter()
                .map(|b| (b.name.as_str(), BOUND_COLOR, true)),
        )
        .collect();
    if !entries.is_empty() {
        let longest = entries
            .iter()
            .map(|(n, _, _)| n.chars().count())
            .max()
            .unwrap_or(0);
        let lw = 44.0 + 7.5 * longest as f64;
        let lh = 6.0 + 16.0 * entries.len() as f64;
        let lx = x1 + 10.0;
        let ly = frame.y0;
        let _ = writeln!(
            svg,
            r##"<g class="legend"><rect x="{lx:.2}" y="{ly:.2}" width="{lw:.2}" height="{lh:.2}" fill="white" fill-opacity="0.85" stroke="#999999"/>"##
        );
        for (i, (name, color, dashed)) in entries.iter().enumerate() {
            let ey = ly + 14.0 + 16.0 * i as f64;
            let dash = if *dashed {
                r#" stroke-dasharray="6 4""#
            } else {
                ""
            };
            let _ = writeln!(
                svg,
                r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{color}" stroke-width="2"{dash}/><text x="{:.2}" y="{:.2}">{}</text>"#,
                lx + 6.0,
                ey - 4.0,
                lx + 28.0,
                ey - 4.0,
                lx + 34.0,
                ey,
                escape(name)
            );
        }
        svg.push_str("</g>\n");
    }
}

#[cfg(test)]
mod tests {
    use super::{tick_label, ticks, usable_range};

    #[test]
    fn ticks_are_nice_and_inside() {
        let (t, dec) = ticks(0.0, 10.0, 5.0);
        assert_eq!(t, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(dec, 0);
        let (t, dec) = ticks(-0.013, 0.021, 5.0);
        assert!(t.iter().all(|v| (-0.013..=0.021).contains(v)));
        assert_eq!(dec, 3);
        assert_eq!(tick_label(-0.0, 2), "0.00");
        assert_eq!(tick_label(1.5e-7, 2), "1.50e-7");
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(usable_range(None, 0.05), (0.0, 1.0));
        assert_eq!(usable_range(Some((0.0, 0.0)), 0.05), (-1.0, 1.0));
        let (lo, hi) = usable_range(Some((2.0, 2.0)), 0.05);
        assert!(lo < 2.0 && hi > 2.0);
    }
}
