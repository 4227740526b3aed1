//! What the rapier examples share: a logger printing the library's messages on stderr,
//! `--set KEY=VALUE` on their blobs' parameters (with "did you mean" for a typo) and, in their
//! text mode (built without the `render` feature), the command
//! line and the loop that prints one line per simulated second.

// Each example uses a part: the windowed ones `--set` only, the text ones everything.
#![allow(dead_code)]

use frf::rapier::{BlobSet, FluidPipeline};
use frf::FluidParams;
use rapier3d::prelude::PhysicsWorld;

/// Prints the library's `log` records on stderr: `frf`'s notices (`info`: e.g. "no display:
/// rendering headless into frames"), warnings and errors. The stack below is left out: wgpu
/// logs, even as errors, the backends it tried and gave up on (no Vulkan driver, no EGL
/// display) while it finds one that works.
struct StderrLog;

impl log::Log for StderrLog {
    fn enabled(&self, meta: &log::Metadata) -> bool {
        meta.target().starts_with("frf") && meta.level() <= log::Level::Info
    }

    fn log(&self, record: &log::Record) {
        if !self.enabled(record.metadata()) {
            return;
        }
        match record.level() {
            log::Level::Info => eprintln!("{}", record.args()),
            log::Level::Warn => eprintln!("warning: {}", record.args()),
            _ => eprintln!("error: {}", record.args()),
        }
    }

    fn flush(&self) {}
}

/// Installs [`StderrLog`] (once; a second call does nothing).
pub fn init_log() {
    static LOG: StderrLog = StderrLog;
    if log::set_logger(&LOG).is_ok() {
        log::set_max_level(log::LevelFilter::Info);
    }
}

/// Applies the `--set KEY=VALUE` pairs to `params` in order, then checks the whole: an error
/// names the pair, and an unknown key gets the closest known one ("did you mean").
pub fn set_params(params: &mut FluidParams, sets: &[(String, String)]) -> Result<(), String> {
    let mut next = params.clone();
    for (key, value) in sets {
        if !FluidParams::is_key(key) {
            let keys: Vec<&str> = frf::params::PARAM_SPECS.iter().map(|s| s.key).collect();
            let hint = frf::io::config::suggest(key, &keys)
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            return Err(format!(
                "--set {key}={value}: unknown parameter `{key}`{hint}"
            ));
        }
        next.set(key, value)
            .map_err(|e| format!("--set {key}={value}: {e}"))?;
    }
    next.validate().map_err(|e| format!("--set: {e}"))?;
    *params = next;
    Ok(())
}

/// The text mode's command line: `--seconds S`, `--set KEY=VALUE`..., `--help`.
#[derive(Debug, Clone, PartialEq)]
pub struct TextArgs {
    /// Simulated seconds to run.
    pub seconds: f64,
    /// The `--set` pairs, in order.
    pub sets: Vec<(String, String)>,
}

/// The text mode's flags, for `--help`.
pub const TEXT_USAGE: &str = "\
  --seconds S           simulated seconds to run (default DEFAULT)
  --set KEY=VALUE       a fluid parameter of the blobs, e.g. --set adhesion=0.95 (repeatable)
  -h, --help            this help
(built without the `render` feature: one line per simulated second; with it, a window or
headless frames: cargo run --release --features render --example NAME -- --help)";

/// Reads the text mode's command line; `--help` prints `about` and the flags and exits. An
/// unknown flag, a positional argument or a bad value is an error naming it.
pub fn text_args(name: &str, about: &str, default_seconds: f64) -> Result<TextArgs, String> {
    use lexopt::prelude::*;
    let mut parser = lexopt::Parser::from_env();
    let mut args = TextArgs {
        seconds: default_seconds,
        sets: Vec::new(),
    };
    while let Some(arg) = parser.next().map_err(|e| e.to_string())? {
        match arg {
            Long("seconds") => {
                let v = parser.value().map_err(|_| "--seconds needs a value")?;
                let v = v.to_string_lossy();
                args.seconds = v
                    .parse::<f64>()
                    .ok()
                    .filter(|s| s.is_finite() && *s > 0.0)
                    .ok_or_else(|| {
                        format!("--seconds: `{v}` is not a positive number of seconds")
                    })?;
            }
            Long("set") => {
                let v = parser.value().map_err(|_| "--set needs KEY=VALUE")?;
                let v = v.to_string_lossy();
                let (k, val) = v
                    .split_once('=')
                    .ok_or_else(|| format!("--set `{v}`: expected KEY=VALUE"))?;
                args.sets
                    .push((k.trim().to_string(), val.trim().to_string()));
            }
            Long("help") | Short('h') => {
                let usage = TEXT_USAGE
                    .replace("DEFAULT", &default_seconds.to_string())
                    .replace("NAME", name);
                println!("{name} [options]\n{about}\n{usage}");
                std::process::exit(0);
            }
            Value(v) => {
                return Err(format!(
                    "unexpected argument `{}`; see --help",
                    v.to_string_lossy()
                ))
            }
            other => {
                let flag = match other {
                    Long(f) => format!("--{f}"),
                    Short(c) => format!("-{c}"),
                    Value(_) => unreachable!("handled above"),
                };
                let known = ["seconds", "set", "help"];
                let hint = frf::io::config::suggest(flag.trim_start_matches('-'), &known)
                    .map(|s| format!(" (did you mean `--{s}`?)"))
                    .unwrap_or_default();
                return Err(format!("unknown flag `{flag}`{hint}; see --help"));
            }
        }
    }
    Ok(args)
}

/// Steps `world` and `blobs` with a fresh [`FluidPipeline`] for `seconds` s of simulated
/// time, printing after each simulated second the time, `line(pipeline, world, blobs)` and
/// the FRF stages' wall time of the last step.
pub fn print_each_second(
    world: &mut PhysicsWorld,
    blobs: &mut BlobSet,
    seconds: f64,
    mut line: impl FnMut(&FluidPipeline, &PhysicsWorld, &BlobSet) -> String,
) {
    let mut fluid = FluidPipeline::new();
    let steps_per_second = (1.0 / world.integration_parameters.dt).round() as usize;
    let steps = (seconds * steps_per_second as f64).round() as usize;
    for step in 1..=steps {
        fluid.step(world, blobs);
        if step % steps_per_second == 0 || step == steps {
            println!(
                "t={:5.1}s  {}  frf {:.0} us",
                fluid.time(),
                line(&fluid, world, blobs),
                fluid.frf_time_us()
            );
        }
    }
}
