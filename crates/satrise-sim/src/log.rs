//! The signals of a run, sample by sample, stored flat (row-major: sample, then joint).

/// One logged sample, borrowed from the simulator's buffers (each slice has one entry per
/// joint).
pub struct LogRow<'a> {
    /// Time in s.
    pub t: f64,
    /// True positions.
    pub q: &'a [f64],
    /// True velocities.
    pub qdot: &'a [f64],
    /// Desired positions.
    pub qd: &'a [f64],
    /// Desired velocities.
    pub qd_dot: &'a [f64],
    /// True tracking error `qd - q`.
    pub e1: &'a [f64],
    /// The controller's filtered error `e2` (from its measurements).
    pub e2: &'a [f64],
    /// Torque applied to the plant (after any actuator clamp).
    pub u: &'a [f64],
    /// Torque the controller commanded.
    pub u_commanded: &'a [f64],
    /// Controller state `w = Tanh(v)`.
    pub w: &'a [f64],
    /// Controller state `s = Tanh(ef)`.
    pub s: &'a [f64],
}

impl LogRow<'_> {
    /// The per-joint signals in [`SIGNALS`] order.
    pub fn signals(&self) -> [&[f64]; 10] {
        [
            self.q,
            self.qdot,
            self.qd,
            self.qd_dot,
            self.e1,
            self.e2,
            self.u,
            self.u_commanded,
            self.w,
            self.s,
        ]
    }
}

/// Every logged signal of a run. Each signal is a flat vector of `len() * dof()` values,
/// sample-major: joint `i` of sample `k` is at `k * dof + i`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Log {
    /// Number of joints.
    pub dof: usize,
    /// Sample times in s.
    pub t: Vec<f64>,
    /// True positions `q` (rad).
    pub q: Vec<f64>,
    /// True velocities `q'` (rad/s).
    pub qdot: Vec<f64>,
    /// Desired positions `qd`.
    pub qd: Vec<f64>,
    /// Desired velocities `qd'`.
    pub qd_dot: Vec<f64>,
    /// Tracking error `e1 = qd - q` (6), from the true state.
    pub e1: Vec<f64>,
    /// Filtered error `e2` (7) as the controller computed it.
    pub e2: Vec<f64>,
    /// Applied torque `u` (N m).
    pub u: Vec<f64>,
    /// Commanded torque (equal to `u` unless an actuator clamp acted).
    pub u_commanded: Vec<f64>,
    /// Controller state `w = Tanh(v)`.
    pub w: Vec<f64>,
    /// Controller state `s = Tanh(ef)`.
    pub s: Vec<f64>,
}

/// The names of the per-joint signals, in CSV column order.
pub const SIGNALS: [&str; 10] = [
    "q",
    "qdot",
    "qd",
    "qd_dot",
    "e1",
    "e2",
    "u",
    "u_commanded",
    "w",
    "s",
];

impl Log {
    /// An empty log for `dof` joints with room for `capacity` samples.
    pub fn new(dof: usize, capacity: usize) -> Self {
        let v = || Vec::with_capacity(capacity * dof);
        Self {
            dof,
            t: Vec::with_capacity(capacity),
            q: v(),
            qdot: v(),
            qd: v(),
            qd_dot: v(),
            e1: v(),
            e2: v(),
            u: v(),
            u_commanded: v(),
            w: v(),
            s: v(),
        }
    }

    /// Appends one sample.
    pub fn push(&mut self, row: &LogRow<'_>) {
        self.t.push(row.t);
        let [q, qdot, qd, qd_dot, e1, e2, u, u_commanded, w, s] = row.signals();
        self.q.extend_from_slice(q);
        self.qdot.extend_from_slice(qdot);
        self.qd.extend_from_slice(qd);
        self.qd_dot.extend_from_slice(qd_dot);
        self.e1.extend_from_slice(e1);
        self.e2.extend_from_slice(e2);
        self.u.extend_from_slice(u);
        self.u_commanded.extend_from_slice(u_commanded);
        self.w.extend_from_slice(w);
        self.s.extend_from_slice(s);
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the log has no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// A signal by name (one of [`SIGNALS`]).
    pub fn signal(&self, name: &str) -> Option<&[f64]> {
        Some(match name {
            "q" => &self.q,
            "qdot" => &self.qdot,
            "qd" => &self.qd,
            "qd_dot" => &self.qd_dot,
            "e1" => &self.e1,
            "e2" => &self.e2,
            "u" => &self.u,
            "u_commanded" => &self.u_commanded,
            "w" => &self.w,
            "s" => &self.s,
            _ => return None,
        })
    }

    /// Joint `joint` of a flat signal, as a new vector over samples.
    pub fn joint(&self, signal: &[f64], joint: usize) -> Vec<f64> {
        signal
            .iter()
            .skip(joint)
            .step_by(self.dof.max(1))
            .copied()
            .collect()
    }

    /// The log as CSV: a header `t,q_0,..,q_{n-1},qdot_0,...` then one row per sample,
    /// numbers in Rust's shortest round-trip form (so a reader recovers them exactly). For a
    /// long run, stream instead with [`crate::sink::CsvSink`] or [`Log::write_csv`].
    pub fn to_csv(&self) -> String {
        let mut out = Vec::new();
        // Writing to a Vec cannot fail.
        let _ = self.write_csv(&mut out);
        String::from_utf8(out).unwrap_or_default()
    }

    /// Writes [`Log::to_csv`] to `w` row by row.
    ///
    /// # Errors
    /// The writer's error.
    pub fn write_csv(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        w.write_all(crate::sink::log_csv_header(self.dof).as_bytes())?;
        for (k, t) in self.t.iter().enumerate() {
            write!(w, "{t:?}")?;
            for name in SIGNALS {
                let sig = self.signal(name).unwrap_or(&[]);
                for v in sig.iter().skip(k * self.dof).take(self.dof) {
                    write!(w, ",{v:?}")?;
                }
            }
            writeln!(w)?;
        }
        Ok(())
    }
}
