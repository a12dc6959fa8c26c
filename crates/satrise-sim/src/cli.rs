//! The `satrise` command line: `satrise run [SCENARIO.toml] [--out DIR]` and `satrise gains`.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use clap::{Args, Parser, Subcommand};
use nalgebra::{DVector, Dyn};
use satrise_core::{Bounds, ConditionReport, DesignSpec, Gains, check_conditions};

use crate::npy::NpySink;
use crate::plant::Plant as _;
use crate::plot::Figure;
use crate::scenario::{Scenario, ScenarioError};
use crate::simulate::{Budget, RunControl, SimResult, Storage};
use crate::sink::{CsvSink, MemorySink, Sink, Tee, Thinned};

/// Saturated RISE control: simulate, check and design gains.
#[derive(Debug, Parser)]
#[command(name = "satrise", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario (the embedded default without a file); print a summary, write
    /// `log.csv`, `monitor.csv` (V_L and P), `metrics.json` (the metrics and the monitor's
    /// verdicts), `scenario.toml` (the scenario as run: `satrise run DIR/scenario.toml`
    /// reproduces it) and SVG plots.
    Run {
        /// A scenario TOML file (default: the embedded default scenario).
        scenario: Option<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Format of the log and the monitor's series: `csv` (log.csv, monitor.csv) or `npy`
        /// (log.npy, monitor.npy: NumPy structured arrays with the CSV's columns as fields,
        /// bit-exact, for `np.load`).
        #[arg(long, value_enum, default_value_t = LogFormat::Csv)]
        format: LogFormat,
        /// Print the default scenario's TOML and exit.
        #[arg(long)]
        print_default: bool,
    },
    /// Run the scenario's controller and its `[[baselines]]` on the same scenario; print a
    /// table of measured metrics, write `compare.md`, `compare.csv` and `compare.svg`. With
    /// `--tune BUDGET`, every controller is first tuned with the same budget, cost and seed
    /// (as `satrise tune`), the tuned gains are printed and written to `compare.md` and
    /// `tuned.toml`, and the tuned controllers are compared.
    Compare {
        /// A scenario TOML file (default: the embedded default scenario).
        scenario: Option<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Tune every controller first with this many simulations each (at least 3).
        #[arg(long, value_name = "BUDGET")]
        tune: Option<usize>,
        /// With --tune: weight of the torque smoothness term of the cost (rad s).
        #[arg(long, default_value_t = 1e-6, requires = "tune")]
        weight: f64,
        /// With --tune: the optimiser's seed (the same for every controller).
        #[arg(long, default_value_t = 1, requires = "tune")]
        seed: u64,
    },
    /// Check the paper's conditions (23)-(26) for given gains, or design gains.
    Gains(GainsArgs),
    /// Run the scenario's controller over its `[uncertainty]` set (payload and inertia-scale
    /// ranges of the plant) in satrise's own simulator; print the worst case and the
    /// tolerated range, write `robustness.csv` and `robustness.svg`. Exit code 1 when a case
    /// fails.
    Robustness {
        /// A scenario TOML file with an `[uncertainty]` table.
        scenario: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Choose the controller's model (nominal, upper or scaled M) and gains (the
        /// scenario's, or designed for the bounds over the whole set) so that the whole set
        /// passes, verified by the robustness run; write `designed.toml`.
        #[arg(long)]
        design: bool,
    },
    /// Tune gains on a scenario by CMA-ES with a fixed budget of simulations, minimising
    /// RMS e1 + weight * mean_i(torque variation_i / limit_i); print the best values and
    /// write the tuned scenario.
    Tune(TuneArgs),
}

/// Arguments of `satrise tune`.
#[derive(Debug, Args)]
pub struct TuneArgs {
    /// A scenario TOML file (default: the embedded default scenario).
    pub scenario: Option<PathBuf>,
    /// A parameter to tune, `key=lower:upper` with a dotted scenario key (repeatable), e.g.
    /// `controller.beta=1:60`; searched in log space from the scenario's value.
    #[arg(long = "param", required = true)]
    pub params: Vec<String>,
    /// Simulations allowed, the scenario's own values included.
    #[arg(long, default_value_t = 60)]
    pub budget: usize,
    /// Weight of the torque smoothness term (rad s).
    #[arg(long, default_value_t = 1e-6)]
    pub weight: f64,
    /// The optimiser's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output directory (the tuned scenario goes to `tuned.toml`).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

/// How `satrise run` writes the log and the monitor's series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LogFormat {
    /// Comma-separated text, every value in Rust's shortest round-trip form.
    Csv,
    /// NumPy `.npy` structured arrays (see [`crate::npy`]).
    Npy,
}

/// Arguments of `satrise gains`. Negative numbers parse as values (`--m-lower -0.1`), so
/// that the checks below reject them by name instead of clap calling them flags.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
#[allow(clippy::struct_excessive_bools)] // clap flags: each is one independent switch
pub struct GainsArgs {
    /// Estimate m_lower, zeta_Nd1 and zeta_Nd2 from this scenario's plant, trajectory and
    /// disturbance (m_lower over q0 +- 1 rad and the trajectory's range), and take gamma1
    /// from its controller unless --gamma1 is given.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Safety factor on the estimated bounds (with --scenario), finite and >= 1.
    #[arg(long, default_value_t = 1.2)]
    pub safety: f64,
    /// With --scenario on a URDF robot: take gamma1 from the URDF's effort limits (the
    /// actuators' ratings) instead of the scenario's controller.
    #[arg(long)]
    pub effort_limits: bool,
    /// Torque limits gamma1 per joint, comma-separated (N m).
    #[arg(long, value_delimiter = ',')]
    pub gamma1: Vec<f64>,
    /// Lower bound of M's eigenvalues, m_lower.
    #[arg(long)]
    pub m_lower: Option<f64>,
    /// Bound zeta_Nd1 on ||Nd||.
    #[arg(long)]
    pub zeta_nd1: Option<f64>,
    /// Bound zeta_Nd2 on ||Nd'||.
    #[arg(long)]
    pub zeta_nd2: Option<f64>,
    /// zeta (default: chosen by the designer, or the middle of the admissible interval).
    #[arg(long)]
    pub zeta: Option<f64>,
    /// alpha1 (fixed; required with --check).
    #[arg(long)]
    pub alpha1: Option<f64>,
    /// alpha2.
    #[arg(long)]
    pub alpha2: Option<f64>,
    /// alpha3: one number, or one per joint comma-separated (with --check; the designer takes
    /// one fixed number or chooses one per joint).
    #[arg(long, value_delimiter = ',')]
    pub alpha3: Vec<f64>,
    /// gamma2: one number, or one per joint comma-separated (with --check; the designer takes
    /// one fixed number or chooses one).
    #[arg(long, value_delimiter = ',')]
    pub gamma2: Vec<f64>,
    /// beta.
    #[arg(long)]
    pub beta: Option<f64>,
    /// Only check the given gains (all of alpha1..beta required) instead of designing.
    #[arg(long)]
    pub check: bool,
    /// Design for the largest certified decay rate of the SDP certificate (feature `sdp`):
    /// a search over zeta, alpha1 and alpha2 (those not given).
    #[arg(long)]
    pub max_decay: bool,
    /// Return the core designer's gains (Routh-Hurwitz on every joint) without requiring a
    /// certificate (with the `sdp` feature the default mode requires one).
    #[arg(long, conflicts_with = "max_decay")]
    pub no_certificate: bool,
    /// Designer margin (> 1).
    #[arg(long, default_value_t = 1.5)]
    pub margin: f64,
    /// Control period T in s for the sampled limit cycle's torque ripple (default: the
    /// scenario's `simulation.period` with --scenario, else 0.001).
    #[arg(long)]
    pub period: Option<f64>,
    /// Design for at most this torque ripple, N m peak to peak on every joint at the period
    /// (beta lowered to it within (26), or an error saying the budget cannot be met).
    #[arg(long)]
    pub ripple_budget: Option<f64>,
}

/// Runs the CLI on `args` (without the program name), writing to `out`/`err`; returns the
/// exit code.
pub fn main_with<I: IntoIterator<Item = String>>(
    args: I,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    main_with_cancel(args, out, err, None)
}

/// [`main_with`] whose runs stop (exit code 1, "cancelled") when `cancel` is set: how
/// `python -m satrise` honours Ctrl-C.
pub fn main_with_cancel<I: IntoIterator<Item = String>>(
    args: I,
    out: &mut dyn Write,
    err: &mut dyn Write,
    cancel: Option<&AtomicBool>,
) -> i32 {
    let cli = match Cli::try_parse_from(std::iter::once("satrise".to_string()).chain(args)) {
        Ok(c) => c,
        // --help and --version are "errors" that go to stdout with exit 0, as clap's own
        // `parse` does; usage errors go to stderr with exit 2.
        Err(e) if e.use_stderr() => {
            let _ = write!(err, "{e}");
            return 2;
        }
        Err(e) => {
            let _ = write!(out, "{e}");
            return 0;
        }
    };
    let result = match cli.command {
        Command::Run {
            scenario,
            out: dir,
            format,
            print_default,
        } => {
            if print_default {
                let _ = write!(out, "{}", crate::scenario::DEFAULT_SCENARIO);
                return 0;
            }
            run(scenario.as_deref(), &dir, format, out, err, cancel)
        }
        Command::Compare {
            scenario,
            out: dir,
            tune,
            weight,
            seed,
        } => {
            let tune = tune.map(|budget| crate::compare_tune::CompareTuneSpec {
                budget,
                weight,
                seed,
            });
            compare_cmd(scenario.as_deref(), &dir, tune.as_ref(), out, cancel)
        }
        Command::Gains(a) => gains(&a, out),
        Command::Tune(a) => tune_cmd(&a, out, cancel),
        Command::Robustness {
            scenario,
            out: dir,
            design,
        } => robustness_cmd(&scenario, &dir, design, out, cancel),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            1
        }
    }
}

/// A progress bar on stderr (indicatif: bar, percentage, elapsed time and ETA), drawn only
/// when stderr is a terminal (indicatif hides it otherwise); `f` is the fraction done.
fn progress_bar() -> impl FnMut(f64) {
    const STEPS: u64 = 1000;
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(STEPS),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "[{bar:30}] {percent:>3}% {elapsed_precise} (ETA {eta})",
    ) {
        bar.set_style(style.progress_chars("#>-"));
    }
    move |f: f64| {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let pos = (f.clamp(0.0, 1.0) * STEPS as f64).round() as u64;
        bar.set_position(pos);
        if pos >= STEPS {
            bar.finish();
        }
    }
}

fn load(path: Option<&Path>) -> Result<(Scenario, PathBuf, String), String> {
    Ok(match path {
        Some(p) => (
            Scenario::from_file(p).map_err(|e| e.to_string())?,
            p.parent().map(Path::to_path_buf).unwrap_or_default(),
            p.display().to_string(),
        ),
        None => (
            Scenario::default_scenario().map_err(|e| e.to_string())?,
            PathBuf::from("."),
            "default (embedded)".to_string(),
        ),
    })
}

fn compare_cmd(
    path: Option<&Path>,
    dir: &Path,
    tune: Option<&crate::compare_tune::CompareTuneSpec>,
    out: &mut dyn Write,
    cancel: Option<&AtomicBool>,
) -> Result<(), String> {
    let (scenario, base, name) = load(path)?;
    // Checked before any tuning, so that a bad scenario costs no run.
    let builds = crate::compare::build_all(&scenario, &base).map_err(|e| e.to_string())?;
    // The output is opened before the runs, so that a bad --out costs no run.
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let md = dir.join("compare.md");
    let mut md_file = create_file(&md)?;
    let (builds, tuned) = match tune {
        None => (builds, None),
        Some(spec) => {
            let (value, _, _) = load_value(path)?;
            let t = tune_all_with_progress(&value, spec, &base, cancel)?;
            let tuned_path = dir.join("tuned.toml");
            let text = toml::to_string(&t.scenario).map_err(|e| e.to_string())?;
            std::fs::write(&tuned_path, text)
                .map_err(|e| format!("cannot write {}: {e}", tuned_path.display()))?;
            let tuned_scenario: Scenario = t
                .scenario
                .clone()
                .try_into()
                .map_err(|e: toml::de::Error| format!("the tuned scenario: {}", e.message()))?;
            let builds =
                crate::compare::build_all(&tuned_scenario, &base).map_err(|e| e.to_string())?;
            (builds, Some((t, tuned_path)))
        }
    };
    let rows =
        crate::compare::run_all_with(builds, cancel, &mut |_| {}).map_err(|e| e.to_string())?;
    let mut table = crate::compare::table(&rows);
    if let (Some((t, _)), Some(spec)) = (&tuned, tune) {
        let names: Vec<String> = rows.iter().map(|r| r.name.clone()).collect();
        table = format!(
            "{table}\n{}",
            crate::compare_tune::tuned_table(t, spec, &names)
        );
    }
    write!(md_file, "Scenario: {name}\n\n{table}")
        .and_then(|()| md_file.flush())
        .map_err(|e| format!("cannot write {}: {e}", md.display()))?;
    let csv = dir.join("compare.csv");
    std::fs::write(&csv, crate::compare::csv(&rows))
        .map_err(|e| format!("cannot write {}: {e}", csv.display()))?;
    let svg = dir.join("compare.svg");
    crate::compare::write_overlay(&rows, &svg)
        .map_err(|e| format!("cannot write {}: {e}", svg.display()))?;
    let _ = writeln!(out, "scenario: {name}\n\n{table}");
    let _ = writeln!(
        out,
        "wrote {}\nwrote {}\nwrote {}",
        md.display(),
        csv.display(),
        svg.display()
    );
    if let Some((_, p)) = &tuned {
        let _ = writeln!(out, "wrote {}", p.display());
    }
    Ok(())
}

/// [`crate::compare_tune::tune_all`] with the progress bar (simulations over all
/// controllers).
fn tune_all_with_progress(
    value: &toml::Value,
    spec: &crate::compare_tune::CompareTuneSpec,
    base: &Path,
    cancel: Option<&AtomicBool>,
) -> Result<crate::compare_tune::TunedScenario, String> {
    let total = crate::compare_tune::total_budget(value, spec).map_err(|e| e.to_string())?;
    let bar = std::sync::Mutex::new(progress_bar());
    let report = |done: usize| {
        if let Ok(mut b) = bar.lock() {
            b(done as f64 / total.max(1) as f64);
        }
    };
    let r = crate::compare_tune::tune_all(value, spec, base, cancel, &report);
    report(total);
    r.map_err(|e| e.to_string())
}

/// `satrise robustness` ([`crate::robustness`]).
fn robustness_cmd(
    path: &Path,
    dir: &Path,
    design: bool,
    out: &mut dyn Write,
    cancel: Option<&AtomicBool>,
) -> Result<(), String> {
    use crate::robustness as rb;
    let (scenario, base, name) = load(Some(path))?;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut bar = progress_bar();
    let report = if design {
        let d = rb::design(&scenario, &base, cancel, &mut bar).map_err(|e| e.to_string())?;
        let _ = writeln!(out, "scenario: {name}");
        if let Some(b) = &d.set_bounds {
            let _ = writeln!(
                out,
                "bounds over the set (safety {}): m_lower = {:.4}, zeta_Nd1 = {:.3}, zeta_Nd2 = {:.3}",
                crate::admissible::SAFETY,
                b.m_lower,
                b.zeta_nd1,
                b.zeta_nd2
            );
        }
        match (&d.set_gains, &d.gains_error) {
            (Some(g), _) => {
                let _ = writeln!(
                    out,
                    "gains designed for the set: alpha1 = {}, alpha2 = {}, alpha3 = {:?}, gamma2 = {}, beta = {}",
                    g.alpha1(),
                    g.alpha2(),
                    g.alpha3().as_slice(),
                    g.gamma2(),
                    g.beta()
                );
            }
            (None, Some(e)) => {
                let _ = writeln!(out, "no gains designed for the set: {e}");
            }
            (None, None) => {}
        }
        for (what, r) in &d.tried {
            let passed = r.cases.iter().filter(|c| c.passed).count();
            let _ = writeln!(out, "{what}: {passed} of {} cases pass", r.cases.len());
        }
        match (&d.scenario, &d.chosen) {
            (Some(s), Some(what)) => {
                let p = dir.join("designed.toml");
                std::fs::write(&p, s.to_toml().map_err(|e| e.to_string())?)
                    .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
                let _ = writeln!(out, "chosen: {what}\nwrote {}", p.display());
            }
            _ => {
                let _ = writeln!(
                    out,
                    "{}",
                    d.impossible.as_deref().unwrap_or("no candidate passes")
                );
            }
        }
        d.tried
            .last()
            .map(|(_, r)| r.clone())
            .ok_or("no candidate was tried")?
    } else {
        let _ = writeln!(out, "scenario: {name}");
        rb::robustness(&scenario, &base, cancel, &mut bar).map_err(|e| e.to_string())?
    };
    let csv = dir.join("robustness.csv");
    std::fs::write(&csv, rb::table_csv(&report))
        .map_err(|e| format!("cannot write {}: {e}", csv.display()))?;
    let svg = dir.join("robustness.svg");
    rb::write_plot(&report, &svg).map_err(|e| format!("cannot write {}: {e}", svg.display()))?;
    let _ = write!(out, "{}", rb::summary(&report));
    let _ = writeln!(out, "wrote {}\nwrote {}", csv.display(), svg.display());
    if report.all_pass() {
        Ok(())
    } else {
        Err(format!(
            "the robustness report fails: {} of {} cases fail",
            report.cases.iter().filter(|c| !c.passed).count(),
            report.cases.len()
        ))
    }
}

/// Plots of a long run show at most this many samples (the CSV keeps every logged one).
const PLOT_POINTS: usize = 20_000;

fn create_file(path: &Path) -> Result<std::io::BufWriter<std::fs::File>, String> {
    std::fs::File::create(path)
        .map(|f| std::io::BufWriter::with_capacity(1 << 16, f))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A scenario file's (or the default scenario's) TOML value, the directory its paths are
/// relative to, and its name.
fn load_value(path: Option<&Path>) -> Result<(toml::Value, PathBuf, String), String> {
    let (text, base, name) = match path {
        Some(p) => (
            std::fs::read_to_string(p)
                .map_err(|e| format!("cannot read scenario {}: {e}", p.display()))?,
            p.parent().map(Path::to_path_buf).unwrap_or_default(),
            p.display().to_string(),
        ),
        None => (
            crate::scenario::DEFAULT_SCENARIO.to_string(),
            PathBuf::from("."),
            "default (embedded)".to_string(),
        ),
    };
    let value = toml::Value::Table(
        text.parse::<toml::Table>()
            .map_err(|e| format!("invalid scenario {name}: {e}"))?,
    );
    Ok((value, base, name))
}

/// `satrise tune` ([`crate::tune`]).
fn tune_cmd(a: &TuneArgs, out: &mut dyn Write, cancel: Option<&AtomicBool>) -> Result<(), String> {
    let params = a
        .params
        .iter()
        .map(|p| crate::tune::TuneParam::parse(p))
        .collect::<Result<Vec<_>, _>>()?;
    let (value, base, name) = load_value(a.scenario.as_deref())?;
    std::fs::create_dir_all(&a.out)
        .map_err(|e| format!("cannot create {}: {e}", a.out.display()))?;
    let tuned_path = a.out.join("tuned.toml");
    let mut file = create_file(&tuned_path)?;
    let spec = crate::tune::TuneSpec {
        params,
        budget: a.budget,
        weight: a.weight,
        seed: a.seed,
    };
    let bar = std::sync::Mutex::new(progress_bar());
    let report = |done: usize| {
        if let Ok(mut b) = bar.lock() {
            b(done as f64 / a.budget.max(1) as f64);
        }
    };
    let r = crate::tune::tune_with(&value, &spec, &base, cancel, &report);
    report(a.budget);
    let r = r.map_err(|e| e.to_string())?;
    let _ = writeln!(
        out,
        "scenario: {name}\ncost = rms_e1 + {} * mean(torque variation / limit)\n\
         initial cost {:.6e}, tuned {:.6e} after {} simulations (seed {})",
        a.weight, r.initial_cost, r.cost, r.evaluations, a.seed
    );
    if r.rejected > 0 {
        let _ = writeln!(
            out,
            "{} candidates rejected unsimulated: their gains fail (23)-(26) or the Hurwitz test",
            r.rejected
        );
    }
    for (key, x) in &r.best {
        let _ = writeln!(out, "{key} = {x}");
    }
    let toml_text = toml::to_string(&r.scenario).map_err(|e| e.to_string())?;
    file.write_all(toml_text.as_bytes())
        .and_then(|()| file.flush())
        .map_err(|e| format!("cannot write {}: {e}", tuned_path.display()))?;
    let _ = writeln!(out, "wrote {}", tuned_path.display());
    Ok(())
}

/// `satrise run`: the log and the monitor's series are streamed to CSV while the run goes
/// (memory independent of the duration); the plots come from a thinned copy.
fn run(
    path: Option<&Path>,
    dir: &Path,
    format: LogFormat,
    out: &mut dyn Write,
    err: &mut dyn Write,
    cancel: Option<&AtomicBool>,
) -> Result<(), String> {
    let (scenario, base, name) = load(path)?;
    let mut built = scenario
        .build(&base)
        .map_err(|e: ScenarioError| e.to_string())?;
    for w in built.warnings() {
        let _ = writeln!(err, "warning: {w}");
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let resolved = write_resolved(&scenario, &base, dir)?;
    let ext = match format {
        LogFormat::Csv => "csv",
        LogFormat::Npy => "npy",
    };
    let csv = dir.join(format!("log.{ext}"));
    let mon_csv = dir.join(format!("monitor.{ext}"));
    let monitor =
        built.options.monitor && built.external.is_none() && built.controller.satrise().is_some();
    let log_file = create_file(&csv)?;
    let monitor_file = if monitor {
        Some(create_file(&mon_csv)?)
    } else {
        None
    };
    let file_sink: Box<dyn Sink> = match format {
        LogFormat::Csv => Box::new(CsvSink::new(log_file, monitor_file)),
        LogFormat::Npy => Box::new(NpySink::new(log_file, monitor_file)),
    };
    let mut sink = Tee(
        file_sink,
        Thinned::new(
            MemorySink::default(),
            Thinned::<MemorySink>::every_for(built_logged(&built), PLOT_POINTS),
        ),
    );
    let started = std::time::Instant::now();
    let mut bar = progress_bar();
    // The run is the first 95 % of the bar, writing the plots the rest.
    let mut run_progress = |f: f64| bar(0.95 * f);
    let report = built
        .run_into(
            &mut sink,
            &mut RunControl {
                cancel,
                ..RunControl::new(&mut run_progress)
            },
        )
        .map_err(|e| e.to_string())?;
    let wall = started.elapsed().as_secs_f64();
    let _ = writeln!(err, "simulated {} s in {wall:.3} s", built.options.duration);
    let result = SimResult::from_parts(report, sink.1.inner);
    let mut written = vec![resolved, csv];
    if monitor {
        written.push(mon_csv);
    }
    let json = dir.join("metrics.json");
    std::fs::write(
        &json,
        format!("{:#}\n", crate::run_files::metrics_json(&name, &result)),
    )
    .map_err(|e| format!("cannot write {}: {e}", json.display()))?;
    written.push(json);
    let plots = write_plots(&result, dir)?;
    bar(1.0);
    let _ = write!(out, "{}", summary(&name, &result));
    // The conditions above assume the paper's Assumptions 1-4; say which one the scenario
    // breaks by construction (a model mismatch breaks Assumption 4).
    for failure in crate::assumptions::failing_assumptions(&built) {
        let _ = writeln!(out, "{failure}");
    }
    for p in written {
        let _ = writeln!(out, "wrote {}", p.display());
    }
    for p in plots {
        let _ = writeln!(out, "wrote {}", p.display());
    }
    Ok(())
}

/// Writes `scenario.toml` in `dir`: the scenario with its paths made absolute, so that
/// `satrise run DIR/scenario.toml` runs it again from anywhere.
fn write_resolved(scenario: &Scenario, base: &Path, dir: &Path) -> Result<PathBuf, String> {
    let base = if base.as_os_str().is_empty() {
        Path::new(".")
    } else {
        base
    };
    let base =
        std::path::absolute(base).map_err(|e| format!("cannot resolve {}: {e}", base.display()))?;
    let text = scenario
        .resolved(&base)
        .to_toml()
        .map_err(|e| e.to_string())?;
    let p = dir.join("scenario.toml");
    std::fs::write(&p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    Ok(p)
}

/// The number of samples a built scenario will log (0 when its options are invalid: the run
/// then reports why).
fn built_logged(built: &crate::scenario::Built) -> usize {
    Budget::default()
        .plan(&built.options, built.plant.dof(), Storage::None)
        .map_or(0, |p| p.logged)
}

/// The summary's label for the share of samples near the bound, with the threshold used.
fn near_saturation_label(m: &crate::metrics::Metrics) -> String {
    format!(
        "time near saturation (>= {}%)",
        100.0 * m.saturation_threshold
    )
}

/// The summary table of a run.
#[allow(clippy::too_many_lines)]
pub fn summary(name: &str, r: &SimResult) -> String {
    let m = &r.metrics;
    let mut s = String::new();
    let _ = writeln!(s, "scenario: {name}");
    let _ = writeln!(s, "{:<40} {:>14}", "metric", "value");
    let _ = writeln!(
        s,
        "{:<40} {:>14.3e}",
        format!("RMS ||e1|| from t = {:.2} s (rad)", m.window_start),
        m.rms_e1
    );
    let _ = writeln!(
        s,
        "{:<40} {:>14}",
        "  RMS e1_i per joint (rad)",
        m.rms_e1_joint
            .iter()
            .map(|x| format!("{x:.3e}"))
            .collect::<Vec<_>>()
            .join(" / ")
    );
    let _ = writeln!(
        s,
        "{:<40} {:>14.3e}",
        "max |e1_i| in that window (rad)", m.max_e1
    );
    let _ = writeln!(
        s,
        "{:<40} {:>14.3e}",
        "max |e1_i| over the run (rad)", m.max_e1_overall
    );
    for (i, (u, l)) in m.max_u.iter().zip(m.limit.iter()).enumerate() {
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            format!("max |u_{i}| / gamma1_{i} (N m)"),
            format!("{u:.3} / {l:.3}")
        );
    }
    let _ = writeln!(
        s,
        "{:<40} {:>13.2}%",
        near_saturation_label(m),
        100.0 * m.saturation_share
    );
    let last = m
        .last_saturated
        .map_or("never".into(), |t| format!("{t:.3}"));
    let _ = writeln!(s, "{:<40} {:>14}", "last near-saturated sample (s)", last);
    let _ = writeln!(
        s,
        "{:<40} {:>14.3}",
        "control energy sum |u|^2 dt", m.control_energy
    );
    let _ = writeln!(s, "{:<40} {:>14}", "bound violations", m.bound_violations);
    let joints = |v: &[f64], scale: f64, unit: &str| {
        let parts: Vec<String> = v.iter().map(|x| format!("{:.3}", scale * x)).collect();
        format!("{} {unit}", parts.join(" / "))
    };
    let _ = writeln!(
        s,
        "torque smoothness per joint from t = {:.2} s: variation {}, RMS du/dt {}, \
         power above {} Hz {}",
        m.window_start,
        joints(&m.torque_variation, 1.0, "N m/s"),
        joints(&m.torque_rate_rms, 1.0, "N m/s"),
        m.smoothness_cutoff,
        joints(&m.torque_high_share, 100.0, "%")
    );
    if let Some(mon) = &r.monitor {
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            "Lyapunov monitor: P >= 0",
            yes_no(mon.p_nonnegative)
        );
        let _ = writeln!(s, "{:<40} {:>14.3e}", "  min P", mon.p_min.0);
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            "  V_L non-increasing (off the clamp)",
            yes_no(mon.v_non_increasing)
        );
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            "  samples at the clamp (|w_i| = 1)",
            format!(
                "{} ({} V_L rises)",
                mon.clamped_samples, mon.v_increases_clamped
            )
        );
        if let Some(t) = mon.first_v_increase {
            let _ = writeln!(
                s,
                "{:<40} {:>14}",
                "  V_L increases (steps, first at s)",
                format!("{} @ {t:.3}", mon.v_increases)
            );
        }
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            "  V_L'/V_L near e = 0, worst (1/s)",
            format!("{:+.3e}", mon.origin_rate)
        );
        if mon.origin_rate > 0.0 {
            let _ = writeln!(
                s,
                "    > 0: V_L can rise near the origin on M's range [{:.3}, {:.3}] (docs/lyapunov.md)",
                mon.measured_bounds.m_lower, mon.m_upper
            );
        }
        let b = &mon.measured_bounds;
        let _ = writeln!(
            s,
            "{:<40} {:>14}",
            "  measured m_lower, zeta_Nd1, zeta_Nd2",
            format!("{:.3}, {:.3}, {:.3}", b.m_lower, b.zeta_nd1, b.zeta_nd2)
        );
        s.push_str(&mon.certificate_lines());
        if let Some(c) = &mon.conditions {
            s.push_str(&conditions_table(c, mon.zeta));
        }
    }
    s
}

fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "NO" }
}

/// The conditions as a table.
pub fn conditions_table(c: &ConditionReport<f64>, zeta: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "  conditions with zeta = {zeta:.4}:");
    for ch in &c.checks {
        let _ = writeln!(
            s,
            "    {:<46} {:>5}  lhs {:>11.4} rhs {:>11.4}",
            ch.condition.text(),
            if ch.holds() { "holds" } else { "FAILS" },
            ch.lhs,
            ch.rhs
        );
    }
    let _ = writeln!(
        s,
        "    lambda (24) = {:.4}, gamma_a = {:.4}, gamma_b = {:.4}",
        c.lambda, c.gamma_a, c.gamma_b
    );
    let h = &c.hurwitz;
    let _ = writeln!(
        s,
        "  linearisation at the origin (not implied by (25)-(26)), worst joint {} (gamma1 = {:.4}):",
        h.joint, h.gamma1
    );
    for ch in &h.checks {
        let _ = writeln!(
            s,
            "    {:<46} {:>5}  lhs {:>11.4e} rhs {:>11.4e}",
            ch.condition.text(),
            if ch.holds() { "holds" } else { "FAILS" },
            ch.lhs,
            ch.rhs
        );
    }
    let _ = writeln!(
        s,
        "    Hurwitz: {}{}",
        yes_no(h.holds()),
        if h.holds() {
            ""
        } else {
            "\n    (of the linearisation with beta sgn(e2) dropped: not asymptotically stable, \
             whatever (25)-(26) say;\n     tracking seen in a run comes from the sampled \
             beta sgn(e2) term's limit cycle;\n     `satrise gains` designs gains that pass)"
        }
    );
    if !c.uniform_gamma1 {
        let _ = writeln!(
            s,
            "    (per-joint gamma1: conservative extremes, outside the paper's proof)"
        );
    }
    s
}

fn write_plots(r: &SimResult, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let log = &r.log;
    let n = log.dof;
    let mut written = vec![];
    let mut save = |fig: Figure, name: &str| -> Result<(), String> {
        let p = dir.join(name);
        fig.write_svg(&p)
            .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
        written.push(p);
        Ok(())
    };
    // Joints numbered from 1, as in the paper.
    let mut tracking = Figure::new("Tracking: q and qd").xlabel("t (s)");
    let mut error = Figure::new("Tracking error e1 = qd - q").xlabel("t (s)");
    let mut torque = Figure::new("Torque u with its bound gamma1").xlabel("t (s)");
    for i in 0..n {
        let j = i + 1;
        tracking = tracking
            .subplot(format!("joint {j} (rad)"))
            .line(format!("q_{j}"), &log.t, &log.joint(&log.q, i))
            .line(format!("qd_{j}"), &log.t, &log.joint(&log.qd, i));
        error = error.subplot(format!("e1_{j} (rad)")).line(
            format!("e1_{j}"),
            &log.t,
            &log.joint(&log.e1, i),
        );
        let bound = r.metrics.limit.get(i).copied().unwrap_or(0.0);
        torque = torque
            .subplot(format!("u_{j} (N m)"))
            .line(format!("u_{j}"), &log.t, &log.joint(&log.u, i))
            .symmetric_bound(format!("+-gamma1_{j}"), bound);
    }
    // |e1| on a log axis: the steady-state error (1e-4 rad and below) under the transient.
    error = error.log_subplot("|e1| (rad, log)");
    for i in 0..n {
        let abs: Vec<f64> = log.joint(&log.e1, i).iter().map(|e| e.abs()).collect();
        error = error.line(format!("|e1_{}|", i + 1), &log.t, &abs);
    }
    save(tracking, "tracking.svg")?;
    save(error, "error.svg")?;
    save(torque, "torque.svg")?;
    if let Some(mon) = &r.monitor {
        // V_L (31) and P (29) sum terms of different units (rad, rad/s, N m s): their values
        // are in SI units, the sum has none.
        let fig = Figure::new("Lyapunov monitor: V_L (eq. 31) and P (eq. 29)")
            .xlabel("t (s)")
            .subplot("V_L (SI values, mixed units)")
            .line("V_L, Lyapunov function", &mon.t, &mon.v_l)
            .subplot("P (SI values, mixed units)")
            .line("P, must stay >= 0", &mon.t, &mon.p)
            .hline("0", 0.0);
        save(fig, "lyapunov.svg")?;
    }
    Ok(written)
}

/// Bounds and torque limits from a scenario: `m_lower` over the box spanned by `q0 +- 1` rad
/// and the desired trajectory's samples, zeta_Nd1/2 along the trajectory and disturbance.
fn scenario_bounds(
    path: &Path,
    safety: f64,
    effort_limits: bool,
) -> Result<(Bounds<f64>, Option<DVector<f64>>), String> {
    let scenario = if effort_limits {
        // gamma1 comes from the URDF: the scenario needs no `[controller]` table.
        crate::robustness::without_controller(path).map_err(|e| e.to_string())?
    } else {
        Scenario::from_file(path).map_err(|e| e.to_string())?
    };
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let built = scenario.build(&base).map_err(|e| e.to_string())?;
    let bounds = crate::admissible::scenario_bounds(&built, safety)
        .ok_or("cannot sample M(q) over the scenario's region")?;
    let gamma1 = if effort_limits {
        let crate::any_plant::AnyPlant::Urdf(robot) = &built.plant else {
            return Err("--effort-limits needs a URDF plant".into());
        };
        let limits = robot.model().effort_limits();
        let names = robot.model().joint_names();
        let mut g = DVector::zeros(limits.len());
        for ((gi, limit), name) in g.iter_mut().zip(limits).zip(names) {
            *gi = limit.ok_or_else(|| format!("joint {name} has no effort limit in the URDF"))?;
        }
        Some(g)
    } else {
        built
            .controller
            .satrise()
            .map(|c| c.gains().gamma1().clone())
    };
    Ok((bounds, gamma1))
}

/// `--safety` finite and `>= 1` (`max(1.0)` in [`scenario_bounds`] would turn a NaN, 0 or
/// -1 into 1 silently).
fn check_safety(safety: f64) -> Result<(), String> {
    if safety.is_finite() && safety >= 1.0 {
        Ok(())
    } else {
        Err(format!("--safety must be finite and >= 1, got {safety}"))
    }
}

fn gains(a: &GainsArgs, out: &mut dyn Write) -> Result<(), String> {
    check_safety(a.safety)?;
    let (estimated, scenario_gamma1) = match &a.scenario {
        Some(p) => {
            let (b, g) = scenario_bounds(p, a.safety, a.effort_limits)?;
            let _ = writeln!(
                out,
                "estimated from {} (safety {}): m_lower = {:.4}, zeta_Nd1 = {:.3}, zeta_Nd2 = {:.3}",
                p.display(),
                a.safety,
                b.m_lower,
                b.zeta_nd1,
                b.zeta_nd2
            );
            (Some(b), g)
        }
        None => (None, None),
    };
    let period = gains_period(a)?;
    let gamma1 = if a.gamma1.is_empty() {
        scenario_gamma1.ok_or("--gamma1 is required (or --scenario with a satrise controller)")?
    } else {
        DVector::from_vec(a.gamma1.clone())
    };
    let pick = |given: Option<f64>, est: Option<f64>, name: &str| {
        given
            .or(est)
            .ok_or_else(|| format!("--{name} is required (or --scenario)"))
    };
    let bounds = Bounds {
        m_lower: pick(a.m_lower, estimated.map(|b| b.m_lower), "m-lower")?,
        zeta_nd1: pick(a.zeta_nd1, estimated.map(|b| b.zeta_nd1), "zeta-nd1")?,
        zeta_nd2: pick(a.zeta_nd2, estimated.map(|b| b.zeta_nd2), "zeta-nd2")?,
    };
    if a.check {
        let g = check_gains_arg(a, gamma1)?;
        let zeta = a.zeta.unwrap_or_else(|| {
            // (25) per joint: zeta^2 < 4 (alpha3_i - 1/2) / gamma1_i^2 on every joint.
            let upper = g
                .alpha3()
                .iter()
                .zip(g.gamma1().iter())
                .map(|(&a3, &g1)| 4.0 * (a3 - 0.5) / (g1 * g1))
                .fold(f64::INFINITY, f64::min);
            if upper > 0.0 {
                // and zeta^2 > 1 / gamma2_i on every joint: the smallest gamma2 binds.
                (upper / g.gamma2_min()).sqrt().sqrt()
            } else {
                (2.0 / g.gamma1_max()).sqrt()
            }
        });
        let r = check_conditions(&g, &bounds, zeta, 0.5).map_err(|e| e.to_string())?;
        let _ = write!(out, "{}", conditions_table(&r, zeta));
        let _ = write!(out, "{}", origin_rate_line(&g, bounds.m_lower));
        let _ = write!(out, "{}", ripple_line(&g, period));
        let _ = write!(out, "{}", certificate_lines(&g));
        let _ = writeln!(out, "all conditions hold: {}", yes_no(r.all_hold()));
        let _ = writeln!(out, "linearisation Hurwitz: {}", yes_no(r.is_hurwitz()));
        return match (r.all_hold(), r.is_hurwitz()) {
            (true, true) => Ok(()),
            (false, _) => Err("some conditions fail".into()),
            (true, false) => Err(format!(
                "(25)-(26) hold but the linearisation of joint {} is not Hurwitz",
                r.hurwitz.joint
            )),
        };
    }
    let fixed_alpha3 = designer_alpha3(a)?;
    let spec = DesignSpec {
        zeta: a.zeta,
        margin: a.margin,
        alpha1: a.alpha1,
        alpha2: a.alpha2,
        alpha3: fixed_alpha3,
        gamma2: designer_gamma2(a)?,
        beta: a.beta,
        ripple: a.ripple_budget.map(|b| (b, period)),
        ..DesignSpec::new(bounds)
    };
    let d = if a.max_decay {
        max_decay_design(&gamma1, &spec, out)?
    } else if a.no_certificate {
        satrise_core::design_gains(gamma1.clone(), &spec).map_err(|e| e.to_string())?
    } else {
        default_design(&gamma1, &spec, out)?
    };
    let g = &d.gains;
    let _ = writeln!(
        out,
        "alpha1 = {}\nalpha2 = {}\nalpha3 = {}\ngamma1 = {:?}\ngamma2 = {}\nbeta = {}",
        g.alpha1(),
        g.alpha2(),
        alpha3_toml(g),
        g.gamma1().as_slice(),
        gamma2_toml(g),
        g.beta()
    );
    let _ = write!(out, "{}", conditions_table(&d.report, d.zeta));
    let _ = write!(out, "{}", origin_rate_line(g, bounds.m_lower));
    let _ = write!(out, "{}", ripple_line(g, period));
    let _ = write!(out, "{}", certificate_lines(g));
    Ok(())
}

/// The gains of `satrise gains --check`: every gain required, `--alpha3` one number or one per
/// joint.
fn check_gains_arg(a: &GainsArgs, gamma1: DVector<f64>) -> Result<Gains<f64, Dyn>, String> {
    let need = |v: Option<f64>, name: &str| v.ok_or_else(|| format!("--check needs --{name}"));
    let (alpha1, alpha2) = (need(a.alpha1, "alpha1")?, need(a.alpha2, "alpha2")?);
    let alpha3 = match a.alpha3.as_slice() {
        [] => return Err("--check needs --alpha3".into()),
        [x] => DVector::from_element(gamma1.len(), *x),
        xs => DVector::from_column_slice(xs),
    };
    let gamma2 = match a.gamma2.as_slice() {
        [] => return Err("--check needs --gamma2".into()),
        [x] => DVector::from_element(gamma1.len(), *x),
        xs => DVector::from_column_slice(xs),
    };
    Gains::<f64, Dyn>::new(
        alpha1,
        alpha2,
        alpha3.iter().copied().fold(f64::INFINITY, f64::min),
        gamma1,
        gamma2.iter().copied().fold(f64::INFINITY, f64::min),
        need(a.beta, "beta")?,
    )
    .and_then(|g| g.with_alpha3(alpha3))
    .and_then(|g| g.with_gamma2(gamma2))
    .map_err(|e| e.to_string())
}

/// The designer's fixed alpha3: none, or one number (a list is for `--check`).
fn designer_alpha3(a: &GainsArgs) -> Result<Option<f64>, String> {
    match a.alpha3.as_slice() {
        [] => Ok(None),
        [x] => Ok(Some(*x)),
        _ => Err(
            "--alpha3: the designer takes one fixed alpha3 (or none, to choose one per joint); \
                 a list is for --check"
                .into(),
        ),
    }
}

/// The designer's fixed gamma2: none, or one number (a list is for `--check`).
fn designer_gamma2(a: &GainsArgs) -> Result<Option<f64>, String> {
    match a.gamma2.as_slice() {
        [] => Ok(None),
        [x] => Ok(Some(*x)),
        _ => Err(
            "--gamma2: the designer takes one fixed gamma2 (or none, to choose one); a list is \
             for --check"
                .into(),
        ),
    }
}

/// gamma2 as a scenario file writes it: one number when every joint has the same, else a list.
#[allow(clippy::float_cmp)] // exactly equal: one value broadcast
fn gamma2_toml(g: &Gains<f64, Dyn>) -> String {
    if g.gamma2_min() == g.gamma2_max() {
        format!("{}", g.gamma2_min())
    } else {
        format!("{:?}", g.gamma2().as_slice())
    }
}

/// alpha3 as a scenario file writes it: one number when every joint has the same, else a list.
#[allow(clippy::float_cmp)] // exactly equal: one value broadcast
fn alpha3_toml(g: &Gains<f64, Dyn>) -> String {
    if g.alpha3_min() == g.alpha3_max() {
        format!("{}", g.alpha3_min())
    } else {
        format!("{:?}", g.alpha3().as_slice())
    }
}

/// `gains --max-decay`: the designer mode of `satrise_sim::certificate::design_max_decay`.
#[cfg(feature = "sdp")]
fn max_decay_design(
    gamma1: &DVector<f64>,
    spec: &DesignSpec<f64>,
    out: &mut dyn Write,
) -> Result<satrise_core::Design<f64, Dyn>, String> {
    let c = crate::certificate::design_max_decay(gamma1, spec)?;
    let _ = writeln!(
        out,
        "largest certified decay rate found: sigma = {:.4e} /s",
        c.sigma
    );
    Ok(c.design)
}

/// `gains` without `--max-decay`: with the `sdp` feature, only gains with a certificate on
/// every joint (`satrise_sim::certificate::design_certified`, which falls back to the
/// max-decay choice and says so).
#[cfg(feature = "sdp")]
fn default_design(
    gamma1: &DVector<f64>,
    spec: &DesignSpec<f64>,
    out: &mut dyn Write,
) -> Result<satrise_core::Design<f64, Dyn>, String> {
    let d = crate::certificate::design_certified(gamma1, spec)?;
    if let Some(why) = &d.replaced {
        let _ = writeln!(out, "{why}");
    }
    Ok(d.certified.design)
}

/// Without the `sdp` feature: the designer's gains (Hurwitz on every joint), uncertified.
#[cfg(not(feature = "sdp"))]
fn default_design(
    gamma1: &DVector<f64>,
    spec: &DesignSpec<f64>,
    _: &mut dyn Write,
) -> Result<satrise_core::Design<f64, Dyn>, String> {
    satrise_core::design_gains(gamma1.clone(), spec).map_err(|e| e.to_string())
}

/// Without the `sdp` feature there is no certificate to maximise.
#[cfg(not(feature = "sdp"))]
fn max_decay_design(
    _: &DVector<f64>,
    _: &DesignSpec<f64>,
    _: &mut dyn Write,
) -> Result<satrise_core::Design<f64, Dyn>, String> {
    Err("--max-decay needs satrise built with the `sdp` feature".into())
}

/// The SDP certificate of each joint (`satrise_sim::certificate`), one line each.
#[cfg(feature = "sdp")]
fn certificate_lines(g: &Gains<f64, Dyn>) -> String {
    let mut s = String::from("certificate V_c = z'Xz + kappa P (SDP, per joint):\n");
    for (i, c) in crate::certificate::certify_gains(g).iter().enumerate() {
        let _ = match c {
            Ok(c) => writeln!(
                s,
                "  joint {i}: certified decay rate sigma = {:.4e} /s (structure-free supremum {:.4e} /s)",
                c.sigma, c.sigma_unstructured
            ),
            Err(e) => writeln!(s, "  joint {i}: {e}"),
        };
    }
    s
}

/// Without the `sdp` feature there is no solver for the certificate.
#[cfg(not(feature = "sdp"))]
fn certificate_lines(_: &Gains<f64, Dyn>) -> String {
    "certificate V_c: not computed (build with the `sdp` feature)\n".into()
}

/// The local analysis of `V_L` (`satrise_sim::lyapunov`) for gains at inertia `m_lower`.
/// The control period of `gains`: `--period`, the scenario's, or 1 ms; finite and > 0.
fn gains_period(a: &GainsArgs) -> Result<f64, String> {
    let period = match (a.period, &a.scenario) {
        (Some(t), _) => t,
        (None, Some(p)) if a.effort_limits => {
            crate::robustness::without_controller(p)
                .map_err(|e| e.to_string())?
                .simulation
                .period
        }
        (None, Some(p)) => {
            crate::scenario::Scenario::from_file(p)
                .map_err(|e| e.to_string())?
                .simulation
                .period
        }
        (None, None) => 1e-3,
    };
    if period.is_finite() && period > 0.0 {
        Ok(period)
    } else {
        Err(format!("--period must be finite and > 0, got {period}"))
    }
}

/// The sampled limit cycle's size ([`satrise_core::ripple`]).
fn ripple_line(g: &Gains<f64, Dyn>, period: f64) -> String {
    let ripple = satrise_core::torque_ripple(g, period);
    let rate = satrise_core::torque_variation_rate(g);
    format!(
        "sampled at T = {period} s: torque ripple gamma1_i beta T = {:.4?} N m peak to peak, \
         total variation gamma1_i beta = {:.1?} N m/s (the limit cycle of beta sgn(e2))\n",
        ripple.as_slice(),
        rate.as_slice()
    )
}

fn origin_rate_line(g: &Gains<f64, Dyn>, m_lower: f64) -> String {
    let rate = crate::lyapunov::origin_rate_of(g, m_lower);
    let verdict = if rate > 0.0 {
        "V_L can rise near the origin whatever beta (docs/lyapunov.md)"
    } else {
        "V_L decreases near the origin on a joint of this inertia"
    };
    format!(
        "V_L'/V_L near e = 0 on a constant-inertia joint of m_lower = {m_lower:.4}: {rate:+.3e} /s\n  {verdict}\n"
    )
}
