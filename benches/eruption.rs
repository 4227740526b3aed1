//! The eruption benchmark of issue 14 (a bench binary, `harness = false`): a vent of 0.5 m^3/s
//! of basaltic lava in the demo volcano's crater (`Data/config.txt`), stepped by
//! `FrfPipeline::step_flows` at 1/60 s frames for 120 s. Every 10 s of simulated time it prints
//! the control points, the blobs and the mean and largest CPU time per frame over those 10 s
//! (this thread's CPU clock, so other processes on the machine do not count), and at the end
//! judges the target: at most 3 ms per frame at the peak, on one core.
//!
//! `cargo bench --bench eruption` runs it all (release); `-- --seconds S` runs S simulated
//! seconds; `-- --quick` is the CI smoke (2 s, nothing judged).

use frf::flow::{Coarsening, Flows, Vent};
use frf::io::scene::Scene;
use frf::{FrfPipeline, Material, SlidingSurface, Vector};
use std::path::Path;

const TARGET_US: f64 = 3000.0;
const USAGE: &str = "eruption [--quick] [--seconds S]: the issue 14 eruption benchmark";

/// This thread's CPU time so far, ns (`CLOCK_THREAD_CPUTIME_ID`).
fn cpu_ns() -> u64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    if ok {
        t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64
    } else {
        0
    }
}

fn parse_args() -> Result<Option<(bool, f64)>, String> {
    use lexopt::prelude::*;
    let (mut quick, mut seconds) = (false, 120.0);
    let mut p = lexopt::Parser::from_env();
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        match arg {
            Short('h') | Long("help") => return Ok(None),
            Long("quick") => quick = true,
            Long("seconds") => {
                let v: f64 = p
                    .value()
                    .map_err(|e| e.to_string())?
                    .parse()
                    .map_err(|e: lexopt::Error| e.to_string())?;
                if !(v > 0.0 && v <= 3600.0) {
                    return Err(format!("--seconds {v}: from 0 to 3600 s"));
                }
                seconds = v;
            }
            // `cargo bench` passes `--bench` to a bench without the default harness.
            Long("bench") => {}
            _ => return Err(arg.unexpected().to_string()),
        }
    }
    Ok(Some((quick, if quick { 2.0 } else { seconds })))
}

fn main() {
    let (quick, seconds) = match parse_args() {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{USAGE}");
            return;
        }
        Err(e) => {
            eprintln!("eruption: {e}\n\n{USAGE}");
            std::process::exit(2);
        }
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = Scene::from_config(&root.join("Data/config.txt")).expect("Data/config.txt loads");
    let ground = &scene.surface;
    let crater = ground
        .cast_down(Vector::new(0.0, 1000.0, 0.0), 2000.0)
        .expect("the volcano has a crater floor at its axis")
        .point;
    let mut flows = Flows::new().coarsening(Coarsening::POOLS);
    flows
        .add_vent(
            Vent::new(crater, 0.5)
                .material(Material::BasalticLava)
                .radius(2.0),
        )
        .expect("a valid vent");
    let mut pipeline = FrfPipeline::new();
    let dt = 1.0 / 60.0;
    let frames = (seconds * 60.0).round() as usize;
    println!(
        "# eruption: 0.5 m^3/s of basaltic lava at {crater:?}, {seconds} s at 1/60 s ({} build)",
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    println!("| t s | points | blobs | mean us/frame | max us/frame |");
    println!("|---|---|---|---|---|");
    let window = 600;
    let (mut sum, mut most, mut peak) = (0u64, 0u64, 0.0f64);
    for k in 0..frames {
        let t0 = cpu_ns();
        pipeline.step_flows(&mut flows, ground, scene.gravity_vector(), dt);
        let used = cpu_ns().saturating_sub(t0);
        sum += used;
        most = most.max(used);
        let last = k + 1 == frames;
        if (k + 1) % window == 0 || last {
            let n = if (k + 1) % window == 0 {
                window
            } else {
                (k + 1) % window
            };
            let mean = sum as f64 / n as f64 / 1e3;
            peak = peak.max(mean);
            println!(
                "| {:.0} | {} | {} | {mean:.0} | {:.0} |",
                flows.time(),
                flows.point_count(),
                flows.blobs().len(),
                most as f64 / 1e3
            );
            (sum, most) = (0, 0);
        }
    }
    let err = (flows.fluid_volume() / flows.given_volume() - 1.0).abs();
    println!(
        "volume: {:.3} m^3 given, relative error {err:.1e}",
        flows.given_volume()
    );
    assert!(err < 1e-9, "the fluid lost volume");
    if !quick {
        let verdict = if peak <= TARGET_US { "MET" } else { "MISSED" };
        println!(
            "target: at most {TARGET_US:.0} us per frame at the peak (10 s means): {peak:.0} us, \
             {verdict}"
        );
    }
}
