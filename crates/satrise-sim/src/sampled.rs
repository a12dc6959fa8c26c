//! Sampled (tabulated) joint references: a table of times and values, from a scenario's
//! arrays, a NumPy array passed in a Python scenario dict, a CSV file or a `.npy` file,
//! interpolated by a natural cubic spline.
//!
//! The spline is C2 (value, `qd'` and `qd''` continuous; `qd'''` is constant on each interval
//! and jumps at the samples, `qd''''` is zero between them): what the loop needs (`qd`,
//! `qd'`, `qd''` enter `e1`, `e1'` and the desired dynamics), while Assumption 3 asks for
//! `qd''''` bounded, which a C2 interpolant meets only between samples, so the `Nd'` bound
//! (`zeta_Nd2` of (26)) and the monitor's `P` (29) see `qd''''` as 0 there. "Natural": the
//! second derivative is 0 at the first and last sample.
//!
//! Why written here: the Rust spline crates that fit (`cubic-splines`, last released 2021;
//! the natural splines inside `peroxide` or `numeris`, large libraries for one tridiagonal
//! solve) either are unmaintained or bring a whole numerics stack for 40 lines, and none
//! returns the third derivative the trajectory interface reports.
//!
//! A table must cover the run: the first time at or before 0, the last at or after
//! `simulation.duration` (refused otherwise, naming the key). Times must increase strictly,
//! values be finite, and there must be at least [`MIN_SAMPLES`] samples. Outside the table
//! (only reached by rounding at the very ends) the end intervals' cubics continue.

use std::path::Path;

use crate::trajectory::Derivatives;

/// The fewest samples a table may have (a natural cubic through 3 points is the smallest one
/// with a non-trivial second derivative).
pub const MIN_SAMPLES: usize = 3;

/// Why a table was refused; the message names what is wrong, the caller adds the key.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct TableError(pub String);

/// A natural cubic spline through `(t_i, y_i)`, with its second derivatives at the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    t: Vec<f64>,
    y: Vec<f64>,
    /// `S''(t_i)`.
    m: Vec<f64>,
}

/// Checks a table: lengths, count, finiteness, strictly increasing times.
///
/// # Errors
/// [`TableError`] saying what is wrong (with the index of the first bad sample).
pub fn check_table(times: &[f64], values: &[f64]) -> Result<(), TableError> {
    if times.len() != values.len() {
        return Err(TableError(format!(
            "{} times but {} values",
            times.len(),
            values.len()
        )));
    }
    if times.len() < MIN_SAMPLES {
        return Err(TableError(format!(
            "has {} samples, at least {MIN_SAMPLES} are needed",
            times.len()
        )));
    }
    if let Some(i) = times.iter().position(|t| !t.is_finite()) {
        return Err(TableError(format!("time {i} is not finite")));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(TableError(format!("value {i} is not finite")));
    }
    if let Some(i) = times.windows(2).position(|w| w.first() >= w.get(1)) {
        return Err(TableError(format!(
            "times must increase strictly: time {} ({}) is not after time {i} ({})",
            i + 1,
            times.get(i + 1).copied().unwrap_or(f64::NAN),
            times.get(i).copied().unwrap_or(f64::NAN)
        )));
    }
    Ok(())
}

/// Checks that a (valid) table covers `[0, duration]`.
///
/// # Errors
/// [`TableError`] naming the uncovered end.
pub fn check_covers(times: &[f64], duration: f64) -> Result<(), TableError> {
    let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
        return Err(TableError("is empty".into()));
    };
    if first > 0.0 {
        return Err(TableError(format!(
            "starts at t = {first} s, after the run's start t = 0"
        )));
    }
    if duration.is_finite() && last < duration {
        return Err(TableError(format!(
            "ends at t = {last} s, before simulation.duration = {duration} s (a table is not extrapolated)"
        )));
    }
    Ok(())
}

impl CubicSpline {
    /// The natural cubic spline through the table.
    ///
    /// # Errors
    /// [`TableError`] from [`check_table`].
    #[allow(
        clippy::indexing_slicing,
        reason = "every index is below n = times.len() = values.len() >= 3, checked first"
    )]
    pub fn new(times: &[f64], values: &[f64]) -> Result<Self, TableError> {
        check_table(times, values)?;
        let n = times.len();
        let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        // Interior equations i = 1..n-1 (Thomas algorithm; the system is strictly diagonally
        // dominant, so no pivoting is needed):
        // h_{i-1} m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_i m_{i+1}
        //     = 6 ((y_{i+1} - y_i) / h_i - (y_i - y_{i-1}) / h_{i-1}),  m_0 = m_{n-1} = 0.
        let mut m = vec![0.0; n];
        let inner = n - 2;
        let mut c_prime = vec![0.0; inner];
        let mut d_prime = vec![0.0; inner];
        for k in 0..inner {
            let i = k + 1;
            let (a, b, c) = (h[i - 1], 2.0 * (h[i - 1] + h[i]), h[i]);
            let d =
                6.0 * ((values[i + 1] - values[i]) / h[i] - (values[i] - values[i - 1]) / h[i - 1]);
            let (cp, dp) = if k == 0 {
                (c / b, d / b)
            } else {
                let denom = b - a * c_prime[k - 1];
                (c / denom, (d - a * d_prime[k - 1]) / denom)
            };
            c_prime[k] = cp;
            d_prime[k] = dp;
        }
        for k in (0..inner).rev() {
            let next = if k + 1 < inner { m[k + 2] } else { 0.0 };
            m[k + 1] = d_prime[k] - c_prime[k] * next;
        }
        Ok(Self {
            t: times.to_vec(),
            y: values.to_vec(),
            m,
        })
    }

    /// The sample times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// Value and derivatives at `t` (`qd'''` of the interval, `qd'''' = 0`).
    #[allow(
        clippy::indexing_slicing,
        reason = "k + 1 <= n - 1 by the clamp, n >= 3 by construction"
    )]
    pub fn derivatives(&self, t: f64) -> Derivatives {
        let n = self.t.len();
        // The interval [t_k, t_{k+1}] holding t (the end intervals beyond the table).
        let k = self.t.partition_point(|&x| x <= t).clamp(1, n - 1) - 1;
        let (t0, t1) = (self.t[k], self.t[k + 1]);
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let (m0, m1) = (self.m[k], self.m[k + 1]);
        let h = t1 - t0;
        let (a, b) = (t1 - t, t - t0);
        let (c0, c1) = (y0 / h - m0 * h / 6.0, y1 / h - m1 * h / 6.0);
        [
            (m0 * a * a * a + m1 * b * b * b) / (6.0 * h) + c0 * a + c1 * b,
            (m1 * b * b - m0 * a * a) / (2.0 * h) - c0 + c1,
            (m0 * a + m1 * b) / h,
            (m1 - m0) / h,
            0.0,
        ]
    }
}

/// Reads a table from a file: `.csv` (columns separated by commas, or whitespace; `#`
/// comments and one header line allowed) or `.npy` (a 2-D little-endian `f8` array, C or
/// Fortran order). Column 0 holds the times, `column` the values.
///
/// # Errors
/// [`TableError`] naming the file and what is wrong with it.
#[allow(
    clippy::indexing_slicing,
    reason = "data has rows * cols entries and column < cols, checked"
)]
pub fn read_table(path: &Path, column: usize) -> Result<(Vec<f64>, Vec<f64>), TableError> {
    let shown = path.display();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let (rows, cols, data) = match ext.as_deref() {
        Some("csv") => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| TableError(format!("cannot read {shown}: {e}")))?;
            read_csv(&text).map_err(|e| TableError(format!("{shown}: {e}")))?
        }
        Some("npy") => {
            let bytes =
                std::fs::read(path).map_err(|e| TableError(format!("cannot read {shown}: {e}")))?;
            read_npy(&bytes).map_err(|e| TableError(format!("{shown}: {e}")))?
        }
        _ => {
            return Err(TableError(format!(
                "{shown}: unknown file type (expected .csv or .npy)"
            )));
        }
    };
    if column == 0 || column >= cols {
        return Err(TableError(format!(
            "{shown}: has {cols} columns (times in column 0), no value column {column}"
        )));
    }
    let times = (0..rows).map(|r| data[r * cols]).collect();
    let values = (0..rows).map(|r| data[r * cols + column]).collect();
    Ok((times, values))
}

/// `(rows, columns, row-major data)` of a CSV table of numbers.
fn read_csv(text: &str) -> Result<(usize, usize, Vec<f64>), String> {
    let mut data = Vec::new();
    let mut cols = 0;
    let mut rows = 0;
    for (line_no, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        let parsed: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        let Ok(parsed) = parsed else {
            if rows == 0 && data.is_empty() && cols == 0 {
                // One header line of column names.
                cols = usize::MAX;
                continue;
            }
            return Err(format!("line {}: not a row of numbers", line_no + 1));
        };
        if cols == 0 || cols == usize::MAX {
            cols = parsed.len();
        } else if parsed.len() != cols {
            return Err(format!(
                "line {}: {} columns, the first row has {cols}",
                line_no + 1,
                parsed.len()
            ));
        }
        data.extend(parsed);
        rows += 1;
    }
    if rows == 0 {
        return Err("no rows of numbers".into());
    }
    Ok((rows, cols, data))
}

/// `(rows, columns, row-major data)` of a 2-D `<f8` `.npy` array (a 1-D array is refused:
/// it has no time column). Written here for the same reason as the writer of
/// [`crate::npy`]: the format is a preamble and a Python-literal header
/// (<https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html>), and this
/// reads only the one dtype the tables use.
#[allow(
    clippy::indexing_slicing,
    reason = "fixed-size byte slices from get(), raw has count = rows * cols entries"
)]
fn read_npy(bytes: &[u8]) -> Result<(usize, usize, Vec<f64>), String> {
    let bad = |m: &str| Err(format!("not a .npy table: {m}"));
    if bytes.get(..6) != Some(b"\x93NUMPY".as_slice()) {
        return bad("no .npy magic string");
    }
    let major = bytes.get(6).copied().unwrap_or(0);
    let (len, start): (Option<usize>, usize) = match major {
        1 => (
            bytes
                .get(8..10)
                .map(|b| usize::from(u16::from_le_bytes([b[0], b[1]]))),
            10,
        ),
        2 | 3 => (
            bytes
                .get(8..12)
                .and_then(|b| usize::try_from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])).ok()),
            12,
        ),
        _ => (None, 0),
    };
    let Some(len) = len else {
        return bad("unknown format version or truncated header");
    };
    let Some(header) = bytes
        .get(start..start.saturating_add(len))
        .and_then(|h| std::str::from_utf8(h).ok())
    else {
        return bad("truncated header");
    };
    let compact: String = header.chars().filter(|c| !c.is_whitespace()).collect();
    if !(compact.contains("'descr':'<f8'") || compact.contains("\"descr\":\"<f8\"")) {
        return Err("the array's dtype must be float64 ('<f8')".into());
    }
    let fortran = compact.contains("'fortran_order':True");
    let shape = compact
        .split("'shape':(")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .ok_or_else(|| "not a .npy table: no shape in the header".to_string())?;
    let dims: Result<Vec<usize>, _> = shape
        .split(',')
        .filter(|s| !s.is_empty())
        .map(str::parse::<usize>)
        .collect();
    let Ok(dims) = dims else {
        return bad("unreadable shape");
    };
    let [rows, cols] = dims[..] else {
        return Err(format!(
            "the array has {} dimensions, a table needs 2 (rows of time, value columns)",
            dims.len()
        ));
    };
    let count = rows
        .checked_mul(cols)
        .ok_or_else(|| "not a .npy table: shape too large".to_string())?;
    let body = bytes.get(start + len..).unwrap_or(&[]);
    if body.len() / 8 < count {
        return bad("fewer data bytes than the shape says");
    }
    let raw: Vec<f64> = body
        .chunks_exact(8)
        .take(count)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect();
    let data = if fortran {
        (0..count)
            .map(|i| raw[(i % cols) * rows + i / cols])
            .collect()
    } else {
        raw
    };
    Ok((rows, cols, data))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::indexing_slicing, reason = "tests")]
    use super::*;

    fn samples(f: impl Fn(f64) -> f64, dt: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let y = t.iter().map(|&x| f(x)).collect();
        (t, y)
    }

    #[test]
    fn interpolates_the_samples_and_is_c2() {
        let t = [0.0, 0.3, 1.0, 1.2, 2.5];
        let y = [0.1, -0.4, 0.8, 0.2, 0.0];
        let s = CubicSpline::new(&t, &y).unwrap();
        for (ti, yi) in t.iter().zip(y) {
            assert!((s.derivatives(*ti)[0] - yi).abs() < 1e-14);
        }
        // Natural ends.
        assert!(s.derivatives(0.0)[2].abs() < 1e-12);
        assert!(s.derivatives(2.5)[2].abs() < 1e-12);
        // Value, first and second derivatives continuous across the interior samples.
        for &ti in &t[1..4] {
            let (l, r) = (s.derivatives(ti - 1e-12), s.derivatives(ti + 1e-12));
            for k in 0..3 {
                assert!((l[k] - r[k]).abs() < 1e-9, "t = {ti}, order {k}");
            }
        }
    }

    #[test]
    fn converges_to_a_smooth_function_with_its_derivatives() {
        let (t, y) = samples(|x| (2.0 * x).sin(), 0.01, 501);
        let s = CubicSpline::new(&t, &y).unwrap();
        let x = 2.345;
        let d = s.derivatives(x);
        assert!((d[0] - (2.0 * x).sin()).abs() < 1e-8);
        assert!((d[1] - 2.0 * (2.0 * x).cos()).abs() < 1e-4);
        assert!((d[2] + 4.0 * (2.0 * x).sin()).abs() < 1e-3);
    }

    #[test]
    fn refuses_bad_tables() {
        let e = |t: &[f64], y: &[f64]| CubicSpline::new(t, y).unwrap_err().0;
        assert!(e(&[0.0, 1.0], &[0.0, 1.0]).contains("at least 3"));
        assert!(e(&[0.0, 1.0, 1.0], &[0.0, 1.0, 2.0]).contains("increase strictly"));
        assert!(e(&[0.0, 2.0, 1.0], &[0.0, 1.0, 2.0]).contains("time 2"));
        assert!(e(&[0.0, 1.0, 2.0], &[0.0, f64::NAN, 2.0]).contains("value 1"));
        assert!(e(&[0.0, f64::INFINITY, 2.0], &[0.0, 1.0, 2.0]).contains("time 1"));
        assert!(e(&[0.0, 1.0, 2.0], &[0.0, 1.0]).contains("3 times but 2 values"));
        assert!(
            check_covers(&[0.0, 1.0, 2.0], 2.5)
                .unwrap_err()
                .0
                .contains("ends at")
        );
        assert!(
            check_covers(&[0.1, 1.0, 2.0], 1.0)
                .unwrap_err()
                .0
                .contains("starts at")
        );
        check_covers(&[-1.0, 1.0, 2.0], 2.0).unwrap();
    }

    #[test]
    fn reads_csv_with_a_header_and_comments() {
        let (r, c, d) =
            read_csv("# made by hand\nt, q1, q2\n0, 1, 2\n0.5 3 4\n\n1.0,5,6\n").unwrap();
        assert_eq!((r, c), (3, 3));
        assert_eq!(d, vec![0.0, 1.0, 2.0, 0.5, 3.0, 4.0, 1.0, 5.0, 6.0]);
        assert!(read_csv("0,1\n0.5\n").unwrap_err().contains("line 2"));
        assert!(read_csv("t,q\nx,y\n").unwrap_err().contains("line 2"));
        assert!(read_csv("").unwrap_err().contains("no rows"));
    }

    fn npy(header: &str, data: &[f64]) -> Vec<u8> {
        let mut h = header.to_string();
        while (10 + h.len() + 1) % 64 != 0 {
            h.push(' ');
        }
        h.push('\n');
        let mut out = b"\x93NUMPY\x01\x00".to_vec();
        out.extend(u16::try_from(h.len()).unwrap().to_le_bytes());
        out.extend(h.bytes());
        for x in data {
            out.extend(x.to_le_bytes());
        }
        out
    }

    #[test]
    fn reads_npy_in_both_orders_and_refuses_other_arrays() {
        let c = npy(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), }",
            &[0.0, 1.0, 0.5, 2.0, 1.0, 3.0],
        );
        assert_eq!(
            read_npy(&c).unwrap(),
            (3, 2, vec![0.0, 1.0, 0.5, 2.0, 1.0, 3.0])
        );
        let f = npy(
            "{'descr': '<f8', 'fortran_order': True, 'shape': (3, 2), }",
            &[0.0, 0.5, 1.0, 1.0, 2.0, 3.0],
        );
        assert_eq!(
            read_npy(&f).unwrap(),
            (3, 2, vec![0.0, 1.0, 0.5, 2.0, 1.0, 3.0])
        );
        let i4 = npy(
            "{'descr': '<i4', 'fortran_order': False, 'shape': (3, 2), }",
            &[],
        );
        assert!(read_npy(&i4).unwrap_err().contains("float64"));
        let one_d = npy(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }",
            &[0.0; 3],
        );
        assert!(read_npy(&one_d).unwrap_err().contains("1 dimensions"));
        let short = npy(
            "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), }",
            &[0.0],
        );
        assert!(read_npy(&short).unwrap_err().contains("fewer data bytes"));
        assert!(read_npy(b"PK\x03\x04").unwrap_err().contains("magic"));
    }
}
