//! Several lava blobs dropped at once onto a hilly heightfield: each flies as a rapier rigid
//! body, lands, hands off to the FRF model and slides down into the valleys. The valleys of
//! summed waves are not level, so at 20 s the blobs still creep along them (0.25 to 2 m/s
//! at their fastest points): this demo shows landing and sliding, not coming to rest.
//!
//! `cargo run --release --example drop_blobs [-- --seconds S]` prints one line per simulated
//! second (phase, centroid, speed of each blob) for S s (default 20). With the `render`
//! feature it opens a window instead (`frf::render::app`), or renders headless frames:
//!
//! ```text
//! cargo run --release --features render --example drop_blobs [-- --headless --frames N --out DIR]
//! ```
//!
//! `--seconds S` works there too: the window closes (or the headless frames stop) after S s
//! of simulated time.

mod common;

use frf::rapier::{BlobSet, FluidBlobBuilder};
use frf::terrain::{ParametricHeightmap, WaveCombine};
use frf::{FluidParams, RestShape};
use rapier3d::prelude::*;
use std::sync::Arc;

/// The whole demo for a headless run with no `--frames`: 20 s in 80 frames.
#[cfg(feature = "render")]
const DEMO: frf::render::Demo = frf::render::Demo {
    seconds: 20.0,
    frames: 80,
};

const ABOUT: &str = "\
Six lava blobs thrown onto rolling hills: each flies, lands and slides into the valleys.";

/// The scene: rolling hills (the paper's parametric heightmap, waves summed) and six blobs
/// above them, thrown in different directions, their parameters changed by the `--set`
/// pairs `sets`.
fn scene(sets: &[(String, String)]) -> Result<(PhysicsWorld, BlobSet), String> {
    let mut world = PhysicsWorld::default();
    let hills = ParametricHeightmap {
        size_x: 60.0,
        size_z: 60.0,
        samples_x: 129,
        samples_z: 129,
        amplitude_x: 2.0,
        frequency_x: 0.25,
        phase_x: 0.0,
        amplitude_z: 1.5,
        frequency_z: 0.2,
        phase_z: 1.0,
        offset: 0.0,
        combine: WaveCombine::Sum,
    };
    let hf = hills.build().expect("valid heightmap");
    world.insert_collider(
        ColliderBuilder::new(SharedShape::new(hf)).friction(0.8),
        None,
    );
    let rest = Arc::new(RestShape::cap(1.0, 0.5, 7, 201).expect("a cap"));
    let mut blobs = BlobSet::new();
    for k in 0..6 {
        let a = k as f32 * std::f32::consts::TAU / 6.0;
        let at = Vector::new(6.0 * a.cos(), 8.0 + k as f32, 6.0 * a.sin());
        let throw = Vector::new(-1.5 * a.sin(), 2.0, 1.5 * a.cos());
        let mut params = FluidParams {
            adhesion: 0.88 + 0.02 * k as f32,
            ..FluidParams::default()
        };
        common::set_params(&mut params, sets)?;
        blobs
            .insert(
                FluidBlobBuilder::new(rest.clone())
                    .params(params)
                    .translation(at)
                    .linvel(throw)
                    .angvel(Vector::new(0.0, 0.5, 0.3)),
                &mut world,
            )
            .map_err(|e| e.to_string())?;
    }
    Ok((world, blobs))
}

/// The window: one fluid view per blob, the hills drawn from their heightfield collider.
#[cfg(feature = "render")]
fn main() {
    // First, before any thread: lavapipe's memory grows with every frame (docs/TESTING.md).
    frf::render::headless::avoid_lavapipe();
    common::init_log();
    if let Err(e) = windowed() {
        eprintln!("drop_blobs: {e}");
        std::process::exit(1);
    }
}

#[cfg(feature = "render")]
fn windowed() -> Result<(), String> {
    use frf::render::app::{self, RapierSim};
    use frf::render::kiss3d::prelude::Vec3;
    use frf::render::{block_on, headless::USAGE, RenderArgs, SceneSetup};
    use std::path::Path;
    let args = RenderArgs::parse(std::env::args().skip(1))?;
    if args.help {
        println!("drop_blobs [options]\n{ABOUT}\n{USAGE}");
        return Ok(());
    }
    args.no_positional()?;
    let (world, blobs) = scene(&args.sets)?;
    let mut sim = RapierSim::new(world, blobs);
    let mut setup = SceneSetup::with_assets(&Path::new(env!("CARGO_MANIFEST_DIR")).join("Data"));
    setup.camera_position = Vec3::new(26.0, 20.0, 26.0);
    setup.camera_target = Vec3::new(0.0, 1.0, 0.0);
    setup.follow_distance = 30.0;
    setup.demo = DEMO;
    let run = block_on(app::run(&args, "drop_blobs", &setup, &mut sim, &[]))
        .map_err(|e| e.to_string())?;
    if let Some(written) = run.written {
        println!(
            "drop_blobs: {:.1} s simulated in {} frames; wrote {written}",
            run.time, run.frames
        );
    }
    Ok(())
}

/// The text: one line per simulated second.
#[cfg(not(feature = "render"))]
fn main() {
    use frf::rapier::Phase;
    let (seconds, (mut world, mut blobs)) = common::text_args("drop_blobs", ABOUT, 20.0)
        .and_then(|args| Ok((args.seconds, scene(&args.sets)?)))
        .unwrap_or_else(|e| {
            eprintln!("drop_blobs: {e}");
            std::process::exit(1);
        });
    common::print_each_second(&mut world, &mut blobs, seconds, |_, world, blobs| {
        let mut line = String::new();
        for (_, b) in blobs.iter() {
            match (b.phase(), b.sliding(), b.body()) {
                (Phase::Sliding, Some(s), _) => {
                    let c = s.centroid();
                    line += &format!(
                        "| slide ({:6.2},{:5.2},{:6.2}) {:4.2} m/s ",
                        c.x,
                        c.y,
                        c.z,
                        s.max_speed()
                    );
                }
                (_, _, Some(body)) => {
                    let p = world.bodies[body].translation();
                    line += &format!("| fly   ({:6.2},{:5.2},{:6.2}) ", p.x, p.y, p.z);
                }
                _ => {}
            }
        }
        line
    });
}
