//! The paper's third scene: being caught and sinking in a huge vat of glue.
//!
//! A vat of glue (4 m across, 0.8 m deep, 2000 Pa s, 1200 kg/m^3) lies on the floor; an 80 kg
//! character (a capsule 1.5 m tall, 0.15 m in radius) steps off its rim onto the glue and sinks,
//! as fast as the drag balance `(m g - rho g V - F_y) / (6 pi mu R)` lets it, then tries to
//! walk out with a 400 N drive. Moved by rapier's `KinematicCharacterController` through the
//! motion `frf::rapier::CharacterFluid::slowed` gives. Prints what it feels twice a second.
//!
//! `cargo run --example glue_vat` (no render feature needed).

use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline};
use frf::{FluidParams, RestShape};
use rapier3d::control::KinematicCharacterController;
use rapier3d::prelude::*;
use std::sync::Arc;

const MASS: f32 = 80.0;
const DRIVE: f32 = 400.0;
const RADIUS: f32 = 0.15;
const HALF_HEIGHT: f32 = 0.6;

fn main() {
    let mut world = PhysicsWorld::default();
    world.insert_collider(
        ColliderBuilder::cuboid(30.0, 1.0, 30.0).translation(Vector::new(0.0, -1.0, 0.0)),
        None,
    );
    let glue = FluidParams {
        max_repulsion: 0.0,
        density: 1200.0,
        viscosity: 2000.0,
        ..FluidParams::default()
    };
    let rest = Arc::new(RestShape::cap(2.0, 0.8, 10, 400).expect("the vat's shape"));
    let mut blobs = BlobSet::new();
    let vat = FluidBlobBuilder::new(rest)
        .params(glue)
        .translation(Vector::new(0.0, 0.01, 0.0));
    blobs.insert(vat, &mut world).expect("a valid vat");
    let mut fluid = FluidPipeline::new();
    for _ in 0..30 {
        fluid.step(&mut world, &mut blobs);
    }
    let surface = fluid
        .queries()
        .intersect_point(&blobs, Vector::new(0.0, 0.01, 0.0))
        .map_or(0.8, |p| p.surface);
    println!("glue surface at {surface:.3} m; the character steps onto it");
    println!("| t s | depth m | displaced m^3 | velocity m/s (x, y) | phase |");
    println!("|---|---|---|---|---|");
    let controller = KinematicCharacterController::default();
    let dt = world.integration_parameters.dt;
    let mut bottom = Vector::new(0.0, surface + 0.01, 0.0);
    let mut vy = 0.0f32;
    for n in 1..=(14.0 / dt) as usize {
        fluid.step(&mut world, &mut blobs);
        let t = n as f32 * dt;
        // Sinking for 8 s, then walking out towards +x.
        let walking = t > 8.0;
        vy -= 9.81 * dt;
        let wanted = Vector::new(if walking { 1.5 } else { 0.0 }, vy, 0.0);
        let co = ColliderBuilder::capsule_y(HALF_HEIGHT, RADIUS)
            .translation(bottom + Vector::new(0.0, HALF_HEIGHT + RADIUS, 0.0))
            .build();
        let feel = blobs.character_fluid(&co);
        let v = feel.map_or(wanted, |f| f.slowed(wanted, MASS, DRIVE, world.gravity));
        let qp = world.broad_phase.as_query_pipeline(
            world.narrow_phase.query_dispatcher(),
            &world.bodies,
            &world.colliders,
            QueryFilter::default(),
        );
        let moved = controller.move_shape(dt, &qp, co.shape(), co.position(), v * dt, |_| {});
        bottom += moved.translation;
        vy = if moved.grounded {
            0.0
        } else {
            moved.translation.y / dt
        };
        if n % 30 == 0 {
            let (depth, volume) = feel.map_or((0.0, 0.0), |f| (f.depth, f.volume));
            let speed = moved.translation / dt;
            println!(
                "| {t:.1} | {depth:.3} | {volume:.4} | ({:.3}, {:.3}) | {} |",
                speed.x,
                speed.y,
                if feel.is_none() {
                    "out of the glue"
                } else if walking {
                    "wading out"
                } else {
                    "sinking"
                }
            );
        }
    }
    println!(
        "the character ends at x = {:.2} m (the vat's rim is at 2 m)",
        bottom.x
    );
}
