//! Lava flowing into boxes, and balls dropped into glue: rigid props and the fluid, both ways.
//!
//! - Down a 20-degree slope, a lava blob meets a light crate (it is pushed) and, beside it, a
//!   heavy block (it holds the flow back).
//! - Into a glue pool, a steel ball (it sinks slowly, at Stokes' speed) and a wooden one (it
//!   floats, weighed by the glue it displaces).
//!
//! `cargo run --release --example props [-- --seconds S]` prints one line per simulated second
//! for S s (default 12). With the `render` feature it opens a window instead
//! (`frf::render::app`: the crates and balls follow their rigid bodies), or renders headless
//! frames:
//!
//! ```text
//! cargo run --release --features render --example props [-- --headless --frames N --out DIR]
//! ```
//!
//! `--seconds S` works there too: the window closes (or the headless frames stop) after S s
//! of simulated time. With no display it renders the whole demo (12 s) as
//! `frames/props.gif` and six stills. `--set KEY=VALUE` changes a fluid parameter of both
//! blobs; `--help` lists the flags.

mod common;

use frf::rapier::{BlobSet, FluidBlobBuilder};
use frf::{FluidParams, RestShape};
use rapier3d::prelude::*;
use std::sync::Arc;

struct Props {
    light_crate: RigidBodyHandle,
    heavy_block: RigidBodyHandle,
    steel: RigidBodyHandle,
    wood: RigidBodyHandle,
}

/// The whole demo for a headless run with no `--frames`: the lava down the ramp into the
/// props and the balls in the glue, 12 s in 72 frames.
#[cfg(feature = "render")]
const DEMO: frf::render::Demo = frf::render::Demo {
    seconds: 12.0,
    frames: 72,
};

const ABOUT: &str = "\
Lava down a ramp into a light crate (pushed) and a heavy block (it holds the flow back); a
steel ball (it sinks) and a wooden one (it floats) in a glue pool.";

/// The scene, every blob's parameters changed by the `--set` pairs `sets`.
fn scene(sets: &[(String, String)]) -> Result<(PhysicsWorld, BlobSet, Props), String> {
    let mut world = PhysicsWorld::default();
    // Flat ground (y = 0), and a 20-degree ramp at x < 0 coming down onto it.
    world.insert_collider(
        ColliderBuilder::cuboid(40.0, 1.0, 40.0)
            .translation(Vector::new(0.0, -1.0, 0.0))
            .friction(0.8),
        None,
    );
    let angle = 20f32.to_radians();
    world.insert_collider(
        ColliderBuilder::cuboid(10.0, 0.5, 4.0)
            .rotation(Vector::new(0.0, 0.0, -angle))
            .translation(Vector::new(-9.4, 10.0 * angle.sin() - 0.5, -6.0))
            .friction(0.8),
        None,
    );
    // On the ramp: a 10 kg crate and a 20 t block, side by side across the fall line.
    let on_ramp = |x: f32, z: f32, half: f32| {
        let n = Vector::new(angle.sin(), angle.cos(), 0.0);
        Vector::new(x, -angle.tan() * x, z) + n * (half + 0.01)
    };
    let boxy = |world: &mut PhysicsWorld, at: Vector, half: f32, mass: f32| {
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(at)
                .rotation(Vector::new(0.0, 0.0, -angle)),
        );
        world.insert_collider(
            ColliderBuilder::cuboid(half, half, half)
                .mass(mass)
                .friction(0.8),
            Some(body),
        );
        body
    };
    let light_crate = boxy(&mut world, on_ramp(-4.0, -6.8, 0.4), 0.4, 10.0);
    let heavy_block = boxy(&mut world, on_ramp(-4.0, -5.2, 0.4), 0.4, 2.0e4);
    let rest = Arc::new(RestShape::cap(1.0, 0.5, 7, 201).expect("a cap"));
    let mut blobs = BlobSet::new();
    let mut lava = FluidParams::default();
    common::set_params(&mut lava, sets)?;
    blobs
        .insert(
            FluidBlobBuilder::new(rest)
                .params(lava)
                .translation(Vector::new(-8.5, 4.0, -6.0))
                .linvel(Vector::new(1.0, 0.0, 0.0)),
            &mut world,
        )
        .map_err(|e| e.to_string())?;
    // The glue pool at x = 8 and the two balls above it.
    let mut glue = FluidParams {
        density: 1200.0,
        viscosity: 2000.0,
        max_repulsion: 0.0,
        ..FluidParams::default()
    };
    common::set_params(&mut glue, sets)?;
    let pool = Arc::new(RestShape::cap(2.5, 0.9, 10, 500).expect("a cap"));
    blobs
        .insert(
            FluidBlobBuilder::new(pool)
                .params(glue)
                .translation(Vector::new(8.0, 0.02, 6.0)),
            &mut world,
        )
        .expect("a valid blob");
    let ball = |world: &mut PhysicsWorld, at: Vector, density: f32| {
        let body = world.insert_body(RigidBodyBuilder::dynamic().translation(at));
        world.insert_collider(ColliderBuilder::ball(0.2).density(density), Some(body));
        body
    };
    let steel = ball(&mut world, Vector::new(7.4, 1.4, 6.0), 7800.0);
    let wood = ball(&mut world, Vector::new(8.6, 1.4, 6.0), 500.0);
    Ok((
        world,
        blobs,
        Props {
            light_crate,
            heavy_block,
            steel,
            wood,
        },
    ))
}

/// The window: the ground and the ramp from their colliders, the lava (textured) and the glue
/// pool (plain amber), the crates and the balls.
#[cfg(feature = "render")]
fn main() {
    // First, before any thread: lavapipe's memory grows with every frame (docs/TESTING.md).
    frf::render::headless::avoid_lavapipe();
    common::init_log();
    if let Err(e) = windowed() {
        eprintln!("props: {e}");
        std::process::exit(1);
    }
}

#[cfg(feature = "render")]
fn windowed() -> Result<(), String> {
    use frf::render::app::{self, Look, RapierSim};
    use frf::render::kiss3d::prelude::Vec3;
    use frf::render::{block_on, headless::USAGE, Color, RenderArgs, SceneSetup};
    use std::path::Path;
    let args = RenderArgs::parse(std::env::args().skip(1))?;
    if args.help {
        println!("props [options]\n{ABOUT}\n{USAGE}");
        return Ok(());
    }
    args.no_positional()?;
    let (world, blobs, props) = scene(&args.sets)?;
    // The blobs in insertion order: the lava, then the glue pool.
    let glue = blobs.iter().nth(1).map(|(h, _)| h).expect("two blobs");
    let looks = [
        Look::Blob(glue, Color::new(0.3, 0.17, 0.03, 1.0)),
        Look::Body(props.light_crate, Color::new(0.7, 0.5, 0.3, 1.0)),
        Look::Body(props.heavy_block, Color::new(0.3, 0.3, 0.33, 1.0)),
        Look::Body(props.steel, Color::new(0.75, 0.78, 0.82, 1.0)),
        Look::Body(props.wood, Color::new(0.8, 0.6, 0.35, 1.0)),
    ];
    let mut sim = RapierSim::new(world, blobs);
    let mut setup = SceneSetup::with_assets(&Path::new(env!("CARGO_MANIFEST_DIR")).join("Data"));
    setup.camera_position = Vec3::new(4.0, 14.0, 22.0);
    setup.camera_target = Vec3::new(0.0, 0.5, 0.0);
    setup.follow_distance = 17.0;
    setup.demo = DEMO;
    let run =
        block_on(app::run(&args, "props", &setup, &mut sim, &looks)).map_err(|e| e.to_string())?;
    if let Some(written) = run.written {
        println!(
            "props: {:.1} s simulated in {} frames; wrote {written}",
            run.time, run.frames
        );
    }
    Ok(())
}

/// The text: one line per simulated second.
#[cfg(not(feature = "render"))]
fn main() {
    let (seconds, (mut world, mut blobs, props)) = common::text_args("props", ABOUT, 12.0)
        .and_then(|args| Ok((args.seconds, scene(&args.sets)?)))
        .unwrap_or_else(|e| {
            eprintln!("props: {e}");
            std::process::exit(1);
        });
    let start = |b: RigidBodyHandle, w: &PhysicsWorld| w.bodies[b].translation();
    let (crate0, block0) = (
        start(props.light_crate, &world),
        start(props.heavy_block, &world),
    );
    common::print_each_second(&mut world, &mut blobs, seconds, |_, world, _| {
        let p = |b: RigidBodyHandle| world.bodies[b].translation();
        let v = |b: RigidBodyHandle| world.bodies[b].linvel();
        format!(
            "crate moved {:5.2} m  block moved {:5.3} m  steel y {:4.2} ({:5.2} m/s)  wood y {:4.2}",
            (p(props.light_crate) - crate0).length(),
            (p(props.heavy_block) - block0).length(),
            p(props.steel).y,
            v(props.steel).y,
            p(props.wood).y,
        )
    });
}
