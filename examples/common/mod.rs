//! What the rapier examples share in their text mode (built without the `render` feature):
//! the `--seconds S` flag and the loop that prints one line per simulated second.

use frf::rapier::{BlobSet, FluidPipeline};
use rapier3d::prelude::PhysicsWorld;

/// `--seconds S` (or `--seconds=S`) from the command line, s; `default` when it is absent.
/// An error naming the flag when `S` is missing or not a positive number.
pub fn seconds_arg(default: f64) -> Result<f64, String> {
    let mut args = std::env::args().skip(1);
    let mut seconds = default;
    while let Some(arg) = args.next() {
        let value = match arg.strip_prefix("--seconds") {
            Some("") => args.next(),
            Some(inline) if inline.starts_with('=') => Some(inline[1..].to_string()),
            _ => continue,
        };
        let value = value.ok_or("--seconds needs a value")?;
        seconds = value
            .parse::<f64>()
            .ok()
            .filter(|s| s.is_finite() && *s > 0.0)
            .ok_or_else(|| format!("--seconds: `{value}` is not a positive number of seconds"))?;
    }
    Ok(seconds)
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
