//! Logs as NumPy `.npy` files, streamed: [`NpySink`] writes one structured array per file
//! (one named `<f8` field per CSV column, one record per logged sample), so
//! `np.load("log.npy")["q_0"]` is the CSV's `q_0` column, bit for bit, and
//! `pandas.DataFrame(np.load("log.npy"))` has the CSV's columns.
//!
//! Why written here: the format is a 10-byte preamble and a Python-literal header
//! (<https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html>). The Rust crates
//! that write it (`npyz`, `ndarray-npy`) take the record type at compile time or the whole
//! array in memory; our columns depend on the number of joints at run time and the rows
//! stream. The header holds the row count, so it is written first with room to spare and
//! rewritten by [`Sink::finish`] with the count actually delivered (a cancelled or failed run
//! leaves a valid file of what was simulated).

use std::io::{self, Seek, SeekFrom, Write};

use crate::log::LogRow;
use crate::monitor::MonitorRow;
use crate::simulate::Storage;
use crate::sink::{MONITOR_CSV_HEADER, Sink, log_csv_header};

/// One streamed `.npy` file of `f64` records with named fields.
struct NpyFile<W: Write + Seek> {
    out: W,
    fields: Vec<String>,
    rows: u64,
    header_len: usize,
    version2: bool,
}

/// The `.npy` magic string.
const MAGIC: &[u8] = b"\x93NUMPY";

impl<W: Write + Seek> NpyFile<W> {
    fn new(out: W, fields: Vec<String>) -> Self {
        Self {
            out,
            fields,
            rows: 0,
            header_len: 0,
            version2: false,
        }
    }

    /// The header dictionary for `rows` records, not padded.
    fn dict(&self, rows: u64) -> String {
        let descr: Vec<String> = self
            .fields
            .iter()
            .map(|f| format!("('{f}', '<f8')"))
            .collect();
        format!(
            "{{'descr': [{}], 'fortran_order': False, 'shape': ({rows},), }}",
            descr.join(", ")
        )
    }

    /// Writes the preamble and the header for `rows` records, padded to `self.header_len`
    /// (fixed at the first call from the longest possible count, so a rewrite fits).
    fn write_header(&mut self, rows: u64) -> io::Result<()> {
        let dict = self.dict(rows);
        if self.header_len == 0 {
            // Version 1.0 stores the header length in 2 bytes, 2.0 (for thousands of
            // columns) in 4.
            let longest = self.dict(u64::MAX).len() + 1;
            self.version2 = u16::try_from(longest + 64 + 10).is_err();
            let pre = if self.version2 { 12 } else { 10 };
            self.header_len = (pre + longest).div_ceil(64) * 64 - pre;
        }
        let mut header = dict.into_bytes();
        header.resize(self.header_len - 1, b' ');
        header.push(b'\n');
        self.out.write_all(MAGIC)?;
        if self.version2 {
            let len = u32::try_from(self.header_len)
                .map_err(|_| io::Error::other("npy header longer than 4 GiB"))?;
            self.out.write_all(&[2, 0])?;
            self.out.write_all(&len.to_le_bytes())?;
        } else {
            let len = u16::try_from(self.header_len).map_err(|_| io::Error::other("npy header"))?;
            self.out.write_all(&[1, 0])?;
            self.out.write_all(&len.to_le_bytes())?;
        }
        self.out.write_all(&header)
    }

    fn begin(&mut self) -> io::Result<()> {
        self.rows = 0;
        self.header_len = 0;
        self.write_header(0)
    }

    fn record(&mut self, values: impl Iterator<Item = f64>) -> io::Result<()> {
        for v in values {
            self.out.write_all(&v.to_le_bytes())?;
        }
        self.rows += 1;
        Ok(())
    }

    /// Rewrites the header with the delivered row count and flushes.
    fn finish(&mut self) -> io::Result<()> {
        let end = self.out.stream_position()?;
        self.out.seek(SeekFrom::Start(0))?;
        self.write_header(self.rows)?;
        self.out.seek(SeekFrom::Start(end))?;
        self.out.flush()
    }
}

/// The field names of a CSV header line.
fn fields_of(header: &str) -> Vec<String> {
    header.trim_end().split(',').map(str::to_owned).collect()
}

/// Streams the log (and the monitor's series) to `.npy` files with the CSV's columns as
/// named fields; memory does not grow with the run. Wrap files in a `BufWriter` (which
/// implements `Seek`).
///
/// # Example
/// ```
/// use std::io::Cursor;
/// use satrise_sim::npy::NpySink;
/// use satrise_sim::scenario::Scenario;
///
/// let mut scenario = Scenario::default_scenario().unwrap();
/// scenario.simulation.duration = 0.01;
/// let mut built = scenario.build(std::path::Path::new(".")).unwrap();
/// let mut sink = NpySink::new(Cursor::new(Vec::new()), None);
/// built.run_into(&mut sink, &mut satrise_sim::simulate::RunControl::new(&mut |_| {})).unwrap();
/// let (log, _) = sink.into_inner();
/// assert!(log.get_ref().starts_with(b"\x93NUMPY"));
/// ```
pub struct NpySink<W: Write + Seek> {
    log: NpyFile<W>,
    monitor: Option<NpyFile<W>>,
}

impl<W: Write + Seek> NpySink<W> {
    /// A sink writing the log to `log` and, when the run has a monitor, its series to
    /// `monitor`.
    pub fn new(log: W, monitor: Option<W>) -> Self {
        Self {
            log: NpyFile::new(log, Vec::new()),
            monitor: monitor.map(|m| NpyFile::new(m, fields_of(MONITOR_CSV_HEADER))),
        }
    }

    /// The writers back.
    pub fn into_inner(self) -> (W, Option<W>) {
        (self.log.out, self.monitor.map(|m| m.out))
    }
}

impl<W: Write + Seek> Sink for NpySink<W> {
    fn storage(&self) -> Storage {
        Storage::File
    }
    fn begin(&mut self, dof: usize, _monitor: bool, _samples: usize) -> io::Result<()> {
        self.log.fields = fields_of(&log_csv_header(dof));
        self.log.begin()?;
        if let Some(m) = self.monitor.as_mut() {
            m.begin()?;
        }
        Ok(())
    }
    fn sample(&mut self, row: &LogRow<'_>, monitor: Option<&MonitorRow>) -> io::Result<()> {
        let signals = row.signals();
        self.log
            .record(std::iter::once(row.t).chain(signals.iter().flat_map(|s| s.iter().copied())))?;
        if let (Some(f), Some(r)) = (self.monitor.as_mut(), monitor) {
            f.record(r.values().into_iter())?;
        }
        Ok(())
    }
    fn finish(&mut self) -> io::Result<()> {
        let a = self.log.finish();
        let b = self.monitor.as_mut().map_or(Ok(()), NpyFile::finish);
        a.and(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    #[test]
    fn header_is_aligned_and_rewritten_in_place() {
        let mut f = NpyFile::new(Cursor::new(Vec::new()), fields_of("t,a,b\n"));
        f.begin().ok();
        let start = f.out.get_ref().len();
        assert_eq!(start % 64, 0);
        f.record([1.0, 2.0, 3.0].into_iter()).ok();
        f.record([4.0, 5.0, 6.0].into_iter()).ok();
        f.finish().ok();
        let bytes = f.out.into_inner();
        assert_eq!(bytes.len(), start + 48);
        let header = String::from_utf8_lossy(bytes.get(10..start).unwrap_or_default());
        assert!(header.starts_with(
            "{'descr': [('t', '<f8'), ('a', '<f8'), ('b', '<f8')], 'fortran_order': False, \
             'shape': (2,), }"
        ));
        assert!(header.ends_with('\n'));
        assert_eq!(
            bytes.get(8..10),
            Some(&(u16::try_from(start - 10).unwrap_or(0)).to_le_bytes()[..])
        );
    }
}
