//! The headless runner: loads `Data/config.txt` or a `.scene` file, runs it for a simulated
//! time and prints one JSON line of metrics per report interval on standard output.
//!
//! ```text
//! frf-run [FILE] [--duration S] [--dt S] [--interval S] [--set KEY=VALUE]... [--seed]
//!         [--obj-at T1,T2,... --obj-dir DIR] [-v | -vv]
//! ```

use frf::io::report::Metrics;
use frf::io::scene::Scene;
use frf::{FrfPipeline, Real};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: frf-run [FILE] [options]

FILE                 Data/config.txt (default) or a .scene file
--duration S         simulated time to run, s (default: the file's, else 10)
--dt S               frame step, s (default: the file's, else 1/60)
--interval S         report every S simulated seconds (default: the file's, else 0.5)
--set KEY=VALUE      set a fluid parameter (repeatable), e.g. --set adhesion=0.95
--seed               the paper's model whole (before any --set)
--obj-at T1,T2,...   write the visible surface SV as OBJ at these times, s
--obj-dir DIR        where those OBJ files go (default: .)
-v, -vv              diagnostics on standard error (info, debug); also FRF_LOG=warn|info|debug
--params             print every fluid parameter (unit, range, default, effect) and exit
-h, --help           this text

Output: one JSON object per line: t, volume, volume_ratio, centroid, footprint_radius,
footprint_xz [min_x, min_z, max_x, max_z], height, max_speed, kinetic_energy, step_us
(mean wall time per step over the interval), steps, frozen.";

struct StderrLog(log::LevelFilter);

impl log::Log for StderrLog {
    fn enabled(&self, m: &log::Metadata) -> bool {
        m.level() <= self.0
    }
    fn log(&self, r: &log::Record) {
        if self.enabled(r.metadata()) {
            eprintln!("[{}] {}", r.level(), r.args());
        }
    }
    fn flush(&self) {}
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
}

fn number(flag: &str, v: Option<String>) -> Result<Real, String> {
    let v = v.ok_or(format!("{flag} needs a value"))?;
    v.parse::<Real>()
        .ok()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or(format!("{flag} {v}: expected a positive number"))
}

fn parse_args() -> Result<Args, String> {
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
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-h" | "--help" => return Err(String::new()),
            "--params" => return Err("--params".into()),
            "--duration" => a.duration = Some(number(&arg, it.next())?),
            "--dt" => a.dt = Some(number(&arg, it.next())?),
            "--interval" => a.interval = Some(number(&arg, it.next())?),
            "--seed" => a.seed = true,
            "--set" => {
                let kv = it.next().ok_or("--set needs KEY=VALUE")?;
                let (k, v) = kv
                    .split_once('=')
                    .ok_or(format!("--set {kv}: expected KEY=VALUE"))?;
                a.sets.push((k.trim().to_string(), v.trim().to_string()));
            }
            "--obj-at" => {
                let v = it.next().ok_or("--obj-at needs times")?;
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
            "--obj-dir" => a.obj_dir = PathBuf::from(it.next().ok_or("--obj-dir needs a folder")?),
            "-v" => a.verbosity = a.verbosity.max(1),
            "-vv" => a.verbosity = 2,
            s if s.starts_with('-') => return Err(format!("unknown option {s}")),
            s => a.file = PathBuf::from(s),
        }
    }
    Ok(a)
}

fn run(a: Args) -> Result<(), String> {
    let mut scene = Scene::load(&a.file).map_err(|e| e.to_string())?;
    if a.seed {
        scene.params = frf::FluidParams::seed();
    }
    for (k, v) in &a.sets {
        scene.params.set(k, v).map_err(|e| format!("--set: {e}"))?;
    }
    scene.params.validate().map_err(|e| format!("--set: {e}"))?;
    let duration = a.duration.unwrap_or(scene.duration) as f64;
    let dt = a.dt.unwrap_or(scene.dt);
    let interval = a.interval.unwrap_or(scene.report_interval) as f64;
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
    let gravity = scene.gravity_vector();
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
    println!("{}", Metrics::of(&blob, 0.0, 0).to_json());
    write_due(&blob, &mut next_obj)?;
    let mut next_report = interval;
    let (mut wall, mut steps) = (0.0f64, 0u64);
    let total_steps = (duration / dt as f64).round() as u64;
    for k in 0..total_steps {
        let t = Instant::now();
        pipeline.step(&mut blob, &scene.surface, gravity, dt);
        wall += t.elapsed().as_secs_f64() * 1e6;
        steps += 1;
        log::debug!("step {k}: {:?}", pipeline.stats());
        write_due(&blob, &mut next_obj)?;
        if blob.time() + 1e-9 >= next_report || k + 1 == total_steps {
            println!(
                "{}",
                Metrics::of(&blob, wall / steps as f64, steps).to_json()
            );
            (wall, steps) = (0.0, 0);
            while next_report <= blob.time() + 1e-9 {
                next_report += interval;
            }
        }
    }
    Ok(())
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

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) if e.is_empty() => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) if e == "--params" => {
            print!("{}", frf::FluidParams::markdown_table());
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("frf-run: {e}\n\n{USAGE}");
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
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("frf-run: {e}");
            ExitCode::from(1)
        }
    }
}
