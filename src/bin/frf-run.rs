//! The headless runner: loads `Data/config.txt` or a `.scene` file, runs it for a simulated
//! time and prints one JSON line of metrics per report interval on standard output.
//!
//! ```text
//! frf-run [FILE] [--duration S] [--dt S] [--interval S] [--set KEY=VALUE]... [--seed]
//!         [--obj-at T1,T2,... --obj-dir DIR] [--no-wall-times] [--threads N] [-v | -vv]
//! ```
//!
//! What it guarantees:
//!
//! - Exit codes: 0 when the run finished, and also when the reader of standard output closed
//!   it early (`frf-run ... | head`: the reader has what it wanted, so a `set -o pipefail`
//!   script stays green); 1 when a file, a parameter or an output failed (a full disk
//!   included); 2 for bad arguments. It never panics.
//! - Errors: one line on standard error, `frf-run: ` then the file, flag or output at fault and
//!   what is wrong (for bad arguments, the usage text follows). Nothing else goes to standard
//!   error unless asked (`-v`, `-vv`, `FRF_LOG`).
//! - Determinism: with `--no-wall-times` the output is a function of the arguments and the
//!   files alone, byte for byte, run after run; with `--threads N` (the `parallel` feature) it
//!   is the serial run's, byte for byte, for every N.
//! - Bounds: `--dt` in [1e-5, 1] s and `--interval` at least 1e-4 s (the same for the file's
//!   values), so that a run's step and line counts stay finite and meaningful.

use frf::io::report::Metrics;
use frf::io::scene::Scene;
use frf::{FrfPipeline, Real};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: frf-run [FILE] [options]

FILE                 Data/config.txt (default) or a .scene file
--duration S         simulated time to run, s (default: the file's, else 10)
--dt S               frame step, s, in [1e-5, 1] (default: the file's, else 1/60)
--interval S         report every S simulated seconds, at least 1e-4 (default: the file's,
                     else 0.5)
--set KEY=VALUE      set a fluid parameter (repeatable), e.g. --set adhesion=0.95
--seed               the paper's model whole (before any --set)
--obj-at T1,T2,...   write the visible surface SV as OBJ at these times, s
--obj-dir DIR        where those OBJ files go (default: .)
--no-wall-times      leave the wall times (step_us) out: the output is then the same bytes
                     on every run of the same arguments and files
--threads N          step on N threads (the `parallel` feature); the output is the serial
                     run's
-v, -vv              diagnostics on standard error (info, debug); also FRF_LOG=warn|info|debug
--params             print every fluid parameter (unit, range, default, effect) and exit
-h, --help           this text

Output: one JSON object per line: t, volume, volume_ratio, centroid, footprint_radius,
footprint_xz [min_x, min_z, max_x, max_z], height, max_speed, kinetic_energy, step_us
(mean wall time per step over the interval; absent with --no-wall-times), steps, frozen.

Exit codes: 0 done (also when the reader closes the output early, as `| head` does),
1 a file, parameter or output failed (message on standard error), 2 bad arguments.";

/// The frame step's bounds, s: below 1e-5 a simulated second is over 100 000 steps (and the
/// f32 positions no longer move by a step's worth); above 1 s a frame is no game's frame.
const DT_RANGE: (Real, Real) = (1e-5, 1.0);
/// The smallest report interval, s: at most 10 000 lines per simulated second.
const MIN_INTERVAL: Real = 1e-4;
/// The most threads `--threads` takes.
const MAX_THREADS: usize = 1024;

/// Why the runner stops early.
enum Fail {
    /// Bad arguments (exit 2, the usage follows).
    Usage(String),
    /// A file, a parameter or an output failed (exit 1).
    Run(String),
    /// The reader closed standard output: stop quietly.
    ClosedPipe,
}

impl From<String> for Fail {
    fn from(e: String) -> Self {
        Fail::Run(e)
    }
}

/// Diagnostics to standard error, ignoring a closed stderr (`eprintln!` would panic).
struct StderrLog(log::LevelFilter);

impl log::Log for StderrLog {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= self.0
    }
    fn log(&self, r: &log::Record) {
        if self.enabled(r.metadata()) {
            let _ = writeln!(std::io::stderr(), "[{}] {}", r.level(), r.args());
        }
    }
    fn flush(&self) {}
}

/// What `--help` and `--params` ask for instead of a run.
enum Asked {
    Run(Box<Args>),
    Help,
    Params,
}

struct Args {
    file: PathBuf,
    duration: Option<Real>,
    dt: Option<Real>,
    interval: Option<Real>,
    sets: Vec<(String, String)>,
    seed: bool,
    obj_at: Vec<f64>,
    obj_dir: PathBuf,
    verbosity: u8,
    wall_times: bool,
    threads: Option<usize>,
}

/// Every long flag, for "did you mean".
const FLAGS: &[&str] = &[
    "duration",
    "dt",
    "interval",
    "set",
    "seed",
    "obj-at",
    "obj-dir",
    "no-wall-times",
    "threads",
    "params",
    "help",
];

/// The flag `name` was likely meant to be: the nearest by edit distance, if near.
fn did_you_mean(name: &str) -> Option<&'static str> {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for (j, cb) in b.iter().enumerate() {
                let cur = row[j + 1];
                row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
                prev = cur;
            }
        }
        row[b.len()]
    }
    FLAGS
        .iter()
        .map(|f| (distance(name, f), *f))
        .filter(|(d, f)| *d <= 2.max(f.len() / 4))
        .min()
        .map(|(_, f)| f)
}

/// A flag's number: finite, positive.
fn number(flag: &str, v: std::ffi::OsString) -> Result<Real, String> {
    let s = v.to_string_lossy();
    s.parse::<Real>()
        .ok()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or(format!("--{flag} {s}: expected a positive number"))
}

fn parse_args(args: impl IntoIterator<Item = std::ffi::OsString>) -> Result<Asked, String> {
    use lexopt::prelude::*;
    let mut a = Args {
        file: PathBuf::from("Data/config.txt"),
        duration: None,
        dt: None,
        interval: None,
        sets: Vec::new(),
        seed: false,
        obj_at: Vec::new(),
        obj_dir: PathBuf::from("."),
        verbosity: 0,
        wall_times: true,
        threads: None,
    };
    let mut file = None;
    let mut p = lexopt::Parser::from_args(args);
    let err = |e: lexopt::Error| e.to_string();
    while let Some(arg) = p.next().map_err(err)? {
        match arg {
            Short('h') | Long("help") => return Ok(Asked::Help),
            Long("params") => return Ok(Asked::Params),
            Long("duration") => a.duration = Some(number("duration", p.value().map_err(err)?)?),
            Long("dt") => a.dt = Some(number("dt", p.value().map_err(err)?)?),
            Long("interval") => a.interval = Some(number("interval", p.value().map_err(err)?)?),
            Long("seed") => a.seed = true,
            Long("no-wall-times") => a.wall_times = false,
            Long("set") => {
                let kv = p.value().map_err(err)?.string().map_err(err)?;
                let (k, v) = kv
                    .split_once('=')
                    .ok_or(format!("--set {kv}: expected KEY=VALUE"))?;
                a.sets.push((k.trim().to_string(), v.trim().to_string()));
            }
            Long("obj-at") => {
                let v = p.value().map_err(err)?.string().map_err(err)?;
                for t in v.split(',') {
                    a.obj_at.push(
                        t.trim()
                            .parse::<f64>()
                            .ok()
                            .filter(|x| x.is_finite() && *x >= 0.0)
                            .ok_or(format!("--obj-at {t}: expected a time >= 0"))?,
                    );
                }
                a.obj_at.sort_by(f64::total_cmp);
            }
            Long("obj-dir") => a.obj_dir = p.value().map_err(err)?.into(),
            Long("threads") => {
                let v = p.value().map_err(err)?.string().map_err(err)?;
                a.threads = Some(
                    v.parse::<usize>()
                        .ok()
                        .filter(|n| (1..=MAX_THREADS).contains(n))
                        .ok_or(format!(
                            "--threads {v}: expected a whole number in [1, {MAX_THREADS}]"
                        ))?,
                );
            }
            Short('v') => a.verbosity = (a.verbosity + 1).min(2),
            Value(v) if file.is_none() => file = Some(PathBuf::from(v)),
            Long(name) => {
                let hint =
                    did_you_mean(name).map_or(String::new(), |f| format!(" (did you mean --{f}?)"));
                return Err(format!("unknown option --{name}{hint}"));
            }
            _ => return Err(err(arg.unexpected())),
        }
    }
    if let Some(f) = file {
        a.file = f;
    }
    Ok(Asked::Run(Box::new(a)))
}

/// The run's duration, step and report interval, the step and the interval checked against
/// the runner's bounds: out of them is an argument error (exit 2) for a flag's value, a run
/// error (exit 1) for the file's.
fn timing(a: &Args, scene: &Scene) -> Result<(f64, Real, f64), Fail> {
    let fail = |flag: &str, given: bool, what: String| {
        if given {
            Fail::Usage(format!("--{flag} {what}"))
        } else {
            Fail::Run(format!("{}: its {flag} {what}", a.file.display()))
        }
    };
    let dt = a.dt.unwrap_or(scene.dt);
    if !(DT_RANGE.0..=DT_RANGE.1).contains(&dt) {
        let what = format!("{dt} s: outside [{}, {}] s", DT_RANGE.0, DT_RANGE.1);
        return Err(fail("dt", a.dt.is_some(), what));
    }
    let interval = a.interval.unwrap_or(scene.report_interval);
    if !interval.is_finite() || interval < MIN_INTERVAL {
        let what = format!("{interval} s: below {MIN_INTERVAL} s");
        return Err(fail("interval", a.interval.is_some(), what));
    }
    let duration = a.duration.unwrap_or(scene.duration) as f64;
    Ok((duration, dt, interval as f64))
}

/// One metrics line, with or without the wall time.
fn line(m: &Metrics, wall_times: bool) -> String {
    let json = m.to_json();
    if wall_times {
        return json;
    }
    // The library writes `"step_us":<number>,` between two other fields.
    match json.find("\"step_us\":") {
        Some(at) => {
            let end = json[at..].find(',').map_or(json.len(), |k| at + k + 1);
            format!("{}{}", &json[..at], &json[end..])
        }
        None => json,
    }
}

/// Writes one line to standard output: a closed pipe stops the run quietly, any other error
/// (a full disk) stops it with a message.
fn emit(out: &mut impl Write, text: &str) -> Result<(), Fail> {
    writeln!(out, "{text}").map_err(|e| match e.kind() {
        std::io::ErrorKind::BrokenPipe => Fail::ClosedPipe,
        _ => Fail::Run(format!("standard output: {e}")),
    })
}

/// How a frame is stepped: serially, or in a rayon pool (`--threads`).
enum Stepper {
    Serial,
    #[cfg(feature = "parallel")]
    Pool(rayon::ThreadPool),
}

impl Stepper {
    fn new(threads: Option<usize>) -> Result<Self, Fail> {
        match threads {
            None => Ok(Stepper::Serial),
            #[cfg(feature = "parallel")]
            Some(n) => rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map(Stepper::Pool)
                .map_err(|e| Fail::Run(format!("--threads {n}: {e}"))),
            #[cfg(not(feature = "parallel"))]
            Some(_) => Err(Fail::Usage(
                "--threads needs the `parallel` feature (cargo run --features parallel --bin \
                 frf-run)"
                    .into(),
            )),
        }
    }

    fn step(&self, pipe: &mut FrfPipeline, blob: &mut frf::Blob, scene: &Scene, dt: Real) {
        let gravity = scene.gravity_vector();
        match self {
            Stepper::Serial => {
                pipe.step(blob, &scene.surface, gravity, dt);
            }
            #[cfg(feature = "parallel")]
            Stepper::Pool(pool) => pool.install(|| {
                pipe.step_parallel(blob, &scene.surface, gravity, dt);
            }),
        }
    }
}

fn run(a: &Args) -> Result<(), Fail> {
    let stepper = Stepper::new(a.threads)?;
    let mut scene = Scene::load(&a.file).map_err(|e| e.to_string())?;
    if a.seed {
        scene.params = frf::FluidParams::seed();
    }
    for (k, v) in &a.sets {
        scene.params.set(k, v).map_err(|e| format!("--set: {e}"))?;
    }
    scene.params.validate().map_err(|e| format!("--set: {e}"))?;
    let (duration, dt, interval) = timing(a, &scene)?;
    // The run's last frame ends at `total_steps * dt`: an OBJ asked for later would never be
    // written, so it is refused before anything runs rather than skipped without a word.
    let end = (duration / dt as f64).round() * dt as f64;
    if let Some(late) = a.obj_at.iter().find(|t| **t > end + 1e-9) {
        return Err(Fail::Usage(format!(
            "--obj-at {late}: past the run's end at {end} s, it would never be written \
             (raise --duration or drop that time)"
        )));
    }
    let mut blob = scene
        .blob()
        .map_err(|e| format!("{}: {e}", a.file.display()))?;
    log::info!(
        "{}: {} control points, rest volume {:.4} m^3, d0 {:.4} m, stable dt {:.2e} s",
        a.file.display(),
        blob.len(),
        blob.rest().volume(),
        blob.zero_repulsion_distance(),
        blob.stable_dt()
    );
    if !a.obj_at.is_empty() {
        std::fs::create_dir_all(&a.obj_dir).map_err(|e| format!("{}: {e}", a.obj_dir.display()))?;
    }
    let mut pipeline = FrfPipeline::new();
    let mut next_obj = 0;
    let write_due = |blob: &frf::Blob, next_obj: &mut usize| -> Result<(), String> {
        while *next_obj < a.obj_at.len() && a.obj_at[*next_obj] <= blob.time() + 1e-9 {
            let path = a
                .obj_dir
                .join(format!("sv_t{:08.3}.obj", a.obj_at[*next_obj]));
            write_sv(blob, &path)?;
            log::info!("wrote {}", path.display());
            *next_obj += 1;
        }
        Ok(())
    };
    let mut out = std::io::stdout().lock();
    emit(&mut out, &line(&Metrics::of(&blob, 0.0, 0), a.wall_times))?;
    write_due(&blob, &mut next_obj)?;
    let mut next_report = interval;
    let (mut wall, mut steps) = (0.0f64, 0u64);
    let total_steps = (duration / dt as f64).round() as u64;
    for k in 0..total_steps {
        let t = Instant::now();
        stepper.step(&mut pipeline, &mut blob, &scene, dt);
        wall += t.elapsed().as_secs_f64() * 1e6;
        steps += 1;
        log::debug!("step {k}: {:?}", pipeline.stats());
        write_due(&blob, &mut next_obj)?;
        if blob.time() + 1e-9 >= next_report || k + 1 == total_steps {
            let m = Metrics::of(&blob, wall / steps as f64, steps);
            emit(&mut out, &line(&m, a.wall_times))?;
            (wall, steps) = (0.0, 0);
            // At most duration / interval turns over the run: the interval's bound keeps it
            // small against the steps.
            while next_report <= blob.time() + 1e-9 {
                next_report += interval;
            }
        }
    }
    out.flush()
        .map_err(|e| Fail::Run(format!("standard output: {e}")))
}

fn write_sv(blob: &frf::Blob, path: &Path) -> Result<(), String> {
    frf::io::obj::write_obj(
        path,
        "sv",
        blob.surface_vertices(),
        blob.rest().surface_uvs(),
        blob.triangles(),
    )
    .map_err(|e| e.to_string())
}

/// What `--params` prints: the fluid parameters' table, then the bounds on everything else a
/// scene, config or terrain file sets.
fn params_text() -> String {
    format!(
        "Fluid parameters:\n\n{}\nFile bounds (scene, config and terrain files):\n\n{}",
        frf::FluidParams::markdown_table(),
        frf::io::bounds::markdown_table()
    )
}

/// Prints to standard output for `--help` and `--params`, quietly on a closed pipe.
fn print_or_quit(text: &str) -> ExitCode {
    match emit(&mut std::io::stdout().lock(), text.trim_end_matches('\n')) {
        Ok(()) | Err(Fail::ClosedPipe) => ExitCode::SUCCESS,
        Err(_) => ExitCode::from(1),
    }
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args_os().skip(1)) {
        Ok(Asked::Run(a)) => a,
        Ok(Asked::Help) => return print_or_quit(USAGE),
        Ok(Asked::Params) => return print_or_quit(&params_text()),
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "frf-run: {e}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    let level = match (args.verbosity, std::env::var("FRF_LOG").ok().as_deref()) {
        (2, _) | (_, Some("debug")) => log::LevelFilter::Debug,
        (1, _) | (_, Some("info")) => log::LevelFilter::Info,
        (_, Some("warn")) => log::LevelFilter::Warn,
        _ => log::LevelFilter::Off,
    };
    let logger: &'static StderrLog = Box::leak(Box::new(StderrLog(level)));
    if log::set_logger(logger).is_ok() {
        log::set_max_level(level);
    }
    match run(&args) {
        Ok(()) | Err(Fail::ClosedPipe) => ExitCode::SUCCESS,
        Err(Fail::Usage(e)) => {
            let _ = writeln!(std::io::stderr(), "frf-run: {e}\n\n{USAGE}");
            ExitCode::from(2)
        }
        Err(Fail::Run(e)) => {
            let _ = writeln!(std::io::stderr(), "frf-run: {e}");
            ExitCode::from(1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--params` shows the fluid parameters' table and every file bound's row, with its
    /// range.
    #[test]
    fn params_show_the_fluid_parameters_and_the_file_bounds() {
        let text = params_text();
        assert!(text.contains(&frf::FluidParams::markdown_table()));
        for b in frf::io::bounds::FILE_BOUNDS {
            let row = format!("| {} | {} | {} |", b.keys, b.unit, b.range);
            assert!(text.contains(&row), "{row} missing");
        }
        assert!(text.contains("100000"), "the blob's point bound");
    }
}
