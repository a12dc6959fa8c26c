//! Where a run's samples go: one [`Sink`] trait, and the sinks a user picks between.
//!
//! The engine hands every logged sample (every `decimation`-th one) to a sink, and the
//! monitor's row of the same sample with it; metrics and the monitor's aggregates see every
//! sample whatever the sink. [`MemorySink`] keeps them (today's [`crate::log::Log`] and the
//! monitor's series), [`CsvSink`] streams them through buffered writers (memory independent
//! of the duration), [`NullSink`] drops them (sweeps), [`Thinned`] keeps every k-th sample of
//! another sink (plots of long runs) and [`Tee`] feeds two sinks.

use std::io::{self, Write};

use crate::log::{Log, LogRow, SIGNALS};
use crate::monitor::{MonitorReport, MonitorRow};
use crate::simulate::Storage;

/// Receives a run's logged samples in time order.
pub trait Sink {
    /// Where the samples end up, for the run's [`crate::simulate::Budget`].
    fn storage(&self) -> Storage;

    /// Called once before the first sample: `dof` joints, whether monitor rows follow, and
    /// the number of samples that will be logged (for buffers; a cancelled or failed run
    /// delivers fewer).
    ///
    /// # Errors
    /// An I/O error of the sink (the run then stops with it).
    fn begin(&mut self, dof: usize, monitor: bool, samples: usize) -> io::Result<()>;

    /// One logged sample, with the monitor's row of the same time when the monitor runs.
    ///
    /// # Errors
    /// An I/O error of the sink.
    fn sample(&mut self, row: &LogRow<'_>, monitor: Option<&MonitorRow>) -> io::Result<()>;

    /// Called once after the last sample (also after a failed run, so a file holds what was
    /// simulated).
    ///
    /// # Errors
    /// An I/O error of the sink (flushing).
    fn finish(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl<S: Sink + ?Sized> Sink for Box<S> {
    fn storage(&self) -> Storage {
        (**self).storage()
    }
    fn begin(&mut self, dof: usize, monitor: bool, samples: usize) -> io::Result<()> {
        (**self).begin(dof, monitor, samples)
    }
    fn sample(&mut self, row: &LogRow<'_>, monitor: Option<&MonitorRow>) -> io::Result<()> {
        (**self).sample(row, monitor)
    }
    fn finish(&mut self) -> io::Result<()> {
        (**self).finish()
    }
}

/// Drops every sample: a run that only wants metrics (a sweep).
#[derive(Debug, Clone, Copy, Default)]
pub struct NullSink;

impl Sink for NullSink {
    fn storage(&self) -> Storage {
        Storage::None
    }
    fn begin(&mut self, _dof: usize, _monitor: bool, _samples: usize) -> io::Result<()> {
        Ok(())
    }
    fn sample(&mut self, _row: &LogRow<'_>, _monitor: Option<&MonitorRow>) -> io::Result<()> {
        Ok(())
    }
}

/// The monitor's series at the logged samples.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MonitorSeries {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// `V_L` (31).
    pub v_l: Vec<f64>,
    /// `P` (29).
    pub p: Vec<f64>,
    /// `||Nd||`.
    pub nd_norm: Vec<f64>,
    /// `||Nd'||`.
    pub nd_dot_norm: Vec<f64>,
    /// `V_c` (empty without a certificate).
    pub v_c: Vec<f64>,
    /// `P_kappa` (empty without a certificate).
    pub p_kappa: Vec<f64>,
}

impl MonitorSeries {
    fn push(&mut self, r: &MonitorRow) {
        self.t.push(r.t);
        self.v_l.push(r.v_l);
        self.p.push(r.p);
        self.nd_norm.push(r.nd_norm);
        self.nd_dot_norm.push(r.nd_dot_norm);
        if !r.v_c.is_nan() {
            self.v_c.push(r.v_c);
            self.p_kappa.push(r.p_kappa);
        }
    }

    /// Moves the series into `report`.
    pub fn into_report(self, report: &mut MonitorReport) {
        report.t = self.t;
        report.v_l = self.v_l;
        report.p = self.p;
        report.nd_norm = self.nd_norm;
        report.nd_dot_norm = self.nd_dot_norm;
        report.v_c = self.v_c;
        report.p_kappa = self.p_kappa;
    }
}

/// Keeps every logged sample in memory: the [`Log`] and the monitor's series.
#[derive(Debug, Clone, Default)]
pub struct MemorySink {
    /// The logged signals.
    pub log: Log,
    /// The monitor's series (empty without monitor).
    pub monitor: MonitorSeries,
}

impl Sink for MemorySink {
    fn storage(&self) -> Storage {
        Storage::Memory
    }
    fn begin(&mut self, dof: usize, _monitor: bool, samples: usize) -> io::Result<()> {
        // `samples` passed the run's memory budget before the run began.
        self.log = Log::new(dof, samples);
        self.monitor = MonitorSeries::default();
        Ok(())
    }
    fn sample(&mut self, row: &LogRow<'_>, monitor: Option<&MonitorRow>) -> io::Result<()> {
        self.log.push(row);
        if let Some(m) = monitor {
            self.monitor.push(m);
        }
        Ok(())
    }
}

/// The CSV header of a log with `dof` joints: `t,q_0,..,q_{n-1},qdot_0,...`.
pub fn log_csv_header(dof: usize) -> String {
    use std::fmt::Write as _;
    let mut out = String::from("t");
    for name in SIGNALS {
        for i in 0..dof {
            let _ = write!(out, ",{name}_{i}");
        }
    }
    out.push('\n');
    out
}

/// The monitor CSV's header.
/// `v_c` and `p_kappa` are the certificate's `V_c` and `P_kappa` (`NaN` when no certificate
/// was formed: some joint without one, or satrise built without the `sdp` feature).
pub const MONITOR_CSV_HEADER: &str = "t,v_l,p,nd_norm,nd_dot_norm,v_c,p_kappa\n";

/// Writes one log row as CSV (Rust's shortest round-trip number form, so a reader recovers
/// every value exactly).
///
/// # Errors
/// The writer's error.
pub fn write_log_row(w: &mut dyn Write, row: &LogRow<'_>) -> io::Result<()> {
    write!(w, "{:?}", row.t)?;
    for signal in row.signals() {
        for v in signal {
            write!(w, ",{v:?}")?;
        }
    }
    writeln!(w)
}

/// Writes one monitor row as CSV.
///
/// # Errors
/// The writer's error.
pub fn write_monitor_row(w: &mut dyn Write, r: &MonitorRow) -> io::Result<()> {
    let mut sep = "";
    for v in r.values() {
        write!(w, "{sep}{v:?}")?;
        sep = ",";
    }
    writeln!(w)
}

/// Streams the log (and the monitor's series) as CSV, exactly as [`Log::to_csv`] and
/// [`MonitorReport::to_csv`] would write them, through the given writers (wrap files in a
/// `BufWriter`). Memory does not grow with the run.
pub struct CsvSink<W: Write> {
    log: W,
    monitor: Option<W>,
}

impl<W: Write> CsvSink<W> {
    /// A sink writing the log to `log` and, when the run has a monitor, its series to
    /// `monitor`.
    pub fn new(log: W, monitor: Option<W>) -> Self {
        Self { log, monitor }
    }

    /// The writers back.
    pub fn into_inner(self) -> (W, Option<W>) {
        (self.log, self.monitor)
    }
}

impl<W: Write> Sink for CsvSink<W> {
    fn storage(&self) -> Storage {
        Storage::File
    }
    fn begin(&mut self, dof: usize, _monitor: bool, _samples: usize) -> io::Result<()> {
        self.log.write_all(log_csv_header(dof).as_bytes())?;
        if let Some(m) = self.monitor.as_mut() {
            m.write_all(MONITOR_CSV_HEADER.as_bytes())?;
        }
        Ok(())
    }
    fn sample(&mut self, row: &LogRow<'_>, monitor: Option<&MonitorRow>) -> io::Result<()> {
        write_log_row(&mut self.log, row)?;
        if let (Some(w), Some(r)) = (self.monitor.as_mut(), monitor) {
            write_monitor_row(w, r)?;
        }
        Ok(())
    }
    fn finish(&mut self) -> io::Result<()> {
        self.log.flush()?;
        if let Some(m) = self.monitor.as_mut() {
            m.flush()?;
        }
        Ok(())
    }
}

/// Passes every `every`-th logged sample on to `inner` (the first one included): a bounded
/// copy of a long run, for plots.
pub struct Thinned<S> {
    /// The sink that receives the kept samples.
    pub inner: S,
    every: usize,
    seen: usize,
}

impl<S: Sink> Thinned<S> {
    /// Keeps every `every`-th sample (`every` >= 1; 0 is taken as 1).
    pub fn new(inner: S, every: usize) -> Self {
        Self {
            inner,
            every: every.max(1),
            seen: 0,
        }
    }

    /// The thinning that keeps at most about `max_points` of `samples` logged samples.
    pub fn every_for(samples: usize, max_points: usize) -> usize {
        samples.div_ceil(max_points.max(1)).max(1)
    }
}

impl<S: Sink> Sink for Thinned<S> {
    /// The inner sink's storage when nothing is thinned; otherwise none is counted: a
    /// thinned copy is bounded by construction (see [`Thinned::every_for`]).
    fn storage(&self) -> Storage {
        if self.every == 1 {
            self.inner.storage()
        } else {
            Storage::None
        }
    }
    fn begin(&mut self, dof: usize, monitor: bool, samples: usize) -> io::Result<()> {
        self.seen = 0;
        self.inner.begin(dof, monitor, samples.div_ceil(self.every))
    }
    fn sample(&mut self, row: &LogRow<'_>, monitor: Option<&MonitorRow>) -> io::Result<()> {
        let keep = self.seen % self.every == 0;
        self.seen += 1;
        if keep {
            self.inner.sample(row, monitor)
        } else {
            Ok(())
        }
    }
    fn finish(&mut self) -> io::Result<()> {
        self.inner.finish()
    }
}

/// Feeds every sample to two sinks.
pub struct Tee<A, B>(pub A, pub B);

impl<A: Sink, B: Sink> Sink for Tee<A, B> {
    /// Memory if either keeps the samples in memory, else files if either writes them.
    fn storage(&self) -> Storage {
        match (self.0.storage(), self.1.storage()) {
            (Storage::Memory, _) | (_, Storage::Memory) => Storage::Memory,
            (Storage::File, _) | (_, Storage::File) => Storage::File,
            _ => Storage::None,
        }
    }
    fn begin(&mut self, dof: usize, monitor: bool, samples: usize) -> io::Result<()> {
        self.0.begin(dof, monitor, samples)?;
        self.1.begin(dof, monitor, samples)
    }
    fn sample(&mut self, row: &LogRow<'_>, monitor: Option<&MonitorRow>) -> io::Result<()> {
        self.0.sample(row, monitor)?;
        self.1.sample(row, monitor)
    }
    fn finish(&mut self) -> io::Result<()> {
        let a = self.0.finish();
        let b = self.1.finish();
        a.and(b)
    }
}
