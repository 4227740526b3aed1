//! Characters in the fluid (issue 15, item 3): a capsule moved by rapier's
//! `KinematicCharacterController` through the motion `CharacterFluid::slowed` gives sinks into
//! a glue pool at the viscous-drag balance, walks slower the deeper and more viscous the
//! fluid, and wades out of 5 cm of lava.
//!
//! The references use the capsule's immersed volume in closed form (radius r, cylinder half
//! height a, bottom d under the surface): `pi d^2 (3 r - d) / 3` for `d <= r`, and
//! `2/3 pi r^3 + pi r^2 (d - r)` above; the drag is `6 pi mu R` with R the radius of the
//! sphere of that volume, the yield force `14 pi R^2 tau_y` (Beris et al. 1985), the sinking
//! speed `(m g - rho g V - F_y) / (6 pi mu R)` and the walking speed `(F - F_y) / (6 pi mu R)`
//! (see `frf::rapier::CharacterFluid`).

use crate::common::*;
use frf::rapier::{BlobSet, CharacterFluid, FluidBlobBuilder, FluidPipeline};
use frf::{FluidParams, Material};
use rapier3d::control::KinematicCharacterController;
use rapier3d::prelude::*;
use std::f32::consts::PI;

const RADIUS: f32 = 0.15;
const HALF_HEIGHT: f32 = 0.6;
const MASS: f32 = 80.0;
/// The force a walker pushes with, N.
const DRIVE: f32 = 400.0;

fn capsule_at(bottom: Vector) -> Collider {
    ColliderBuilder::capsule_y(HALF_HEIGHT, RADIUS)
        .translation(bottom + Vector::new(0.0, HALF_HEIGHT + RADIUS, 0.0))
        .build()
}

/// The capsule's volume below `d` m over its bottom, m^3.
fn immersed_volume(d: f32) -> f32 {
    let d = d.clamp(0.0, 2.0 * (RADIUS + HALF_HEIGHT));
    if d <= RADIUS {
        PI * d * d * (3.0 * RADIUS - d) / 3.0
    } else {
        2.0 / 3.0 * PI * RADIUS.powi(3) + PI * RADIUS * RADIUS * (d - RADIUS)
    }
}

fn sphere_radius(v: f32) -> f32 {
    (3.0 * v / (4.0 * PI)).cbrt()
}

/// One step of the character: the controller moves the capsule by the slowed velocity.
fn move_character(
    world: &PhysicsWorld,
    blobs: &BlobSet,
    bottom: &mut Vector,
    wanted: Vector,
) -> (Vector, Option<CharacterFluid>) {
    let dt = world.integration_parameters.dt;
    let co = capsule_at(*bottom);
    let fluid = blobs.character_fluid(&co);
    let v = fluid.map_or(wanted, |f| f.slowed(wanted, MASS, DRIVE, world.gravity));
    let qp = world.broad_phase.as_query_pipeline(
        world.narrow_phase.query_dispatcher(),
        &world.bodies,
        &world.colliders,
        QueryFilter::default(),
    );
    let moved = KinematicCharacterController::default().move_shape(
        dt,
        &qp,
        co.shape(),
        co.position(),
        v * dt,
        |_| {},
    );
    *bottom += moved.translation;
    (moved.translation / dt, fluid)
}

/// Dropped into a glue pool (0.8 m deep, 2000 Pa s, 1200 kg/m^3), an 80 kg capsule sinks at
/// the drag balance `(m g - rho g V(d)) / (6 pi mu R(d))` at every depth d from 0.15 m to
/// 0.6 m (within 15 %), ever slower as the glue buoys it up, and stops on the floor.
#[test]
fn a_character_sinks_into_glue_at_the_drag_balance() {
    let mut world = flat_world();
    let mut blobs = glue_pool(&mut world, GLUE_VISCOSITY);
    let mut fluid = FluidPipeline::new();
    fluid.step(&mut world, &mut blobs);
    let surface = fluid
        .queries()
        .intersect_point(&blobs, Vector::new(0.0, 0.01, 0.0))
        .unwrap()
        .surface;
    let mut bottom = Vector::new(0.0, surface + 0.01, 0.0);
    let (mut vy, mut checked, mut last_speed) = (0.0f32, 0, f32::MAX);
    for _ in 0..900 {
        fluid.step(&mut world, &mut blobs);
        vy -= G * world.integration_parameters.dt;
        let (v, _) = move_character(&world, &blobs, &mut bottom, Vector::new(0.0, vy, 0.0));
        vy = v.y;
        let d = surface - bottom.y;
        if (0.15..=0.6).contains(&d) {
            let vol = immersed_volume(d);
            let rate = 6.0 * PI * GLUE_VISCOSITY * sphere_radius(vol);
            let expected = (MASS * G - GLUE_DENSITY * G * vol) / rate;
            let speed = -v.y;
            assert!(
                (speed / expected - 1.0).abs() < 0.15,
                "at depth {d:.3} m: {speed:.4} m/s vs the balance's {expected:.4}"
            );
            assert!(speed <= last_speed * 1.02, "slowing as it sinks");
            last_speed = speed;
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked} steps between 0.15 and 0.6 m deep");
    assert!(
        bottom.y.abs() < 0.05,
        "on the floor under the glue: {}",
        bottom.y
    );
}

/// Standing on the floor in flat pools of basaltic lava (2600 kg/m^3, 1000 Pa s, 100 Pa) 5 cm
/// and 30 cm deep, and of lava twice as viscous, a walker wanting 1.5 m/s with a 400 N drive
/// walks at `(F - F_y) / (6 pi mu R)` for the capsule's immersed volume (within 15 %): slower
/// in the deeper pool, half as fast in the twice as viscous one (within 1 %).
#[test]
fn walking_speed_falls_with_depth_and_viscosity() {
    let speed_in = |depth: f32, viscosity: f32| {
        let mut world = flat_world();
        let mut blobs = BlobSet::new();
        let p = FluidParams {
            max_repulsion: 0.0,
            viscosity,
            ..FluidParams::preset(Material::BasalticLava)
        };
        let b = FluidBlobBuilder::new(mesa(3.0, depth, 25))
            .params(p)
            .translation(Vector::new(0.0, 0.002, 0.0));
        blobs.insert(b, &mut world).unwrap();
        let mut fluid = FluidPipeline::new();
        run(&mut fluid, &mut world, &mut blobs, 4);
        // The controller keeps its offset (1 % of the capsule's height) over the floor.
        let mut bottom = Vector::new(-0.3, 0.015, 0.2);
        let mut v = Vector::ZERO;
        for _ in 0..10 {
            v = move_character(&world, &blobs, &mut bottom, Vector::new(1.5, -0.5, 0.0)).0;
        }
        let f = blobs
            .character_fluid(&capsule_at(bottom))
            .expect("in the lava");
        (v.x, f, depth - bottom.y)
    };
    let lava = Material::BasalticLava.properties();
    let mut speeds = Vec::new();
    for depth in [0.05f32, 0.3] {
        let (v, f, d) = speed_in(depth, lava.viscosity);
        // The 8 x 8 samples miss the capsule's lowest point by a few mm.
        assert!((f.depth - d).abs() < 0.004, "{} vs {d}", f.depth);
        let vol = immersed_volume(d);
        let r = sphere_radius(vol);
        let expected =
            (DRIVE - 14.0 * PI * r * r * lava.yield_stress) / (6.0 * PI * lava.viscosity * r);
        assert!(
            (v / expected - 1.0).abs() < 0.15,
            "{depth} m: {v} vs {expected}"
        );
        speeds.push(v);
    }
    assert!(speeds[1] < 0.8 * speeds[0], "deeper is slower: {speeds:?}");
    let (thick, _, _) = speed_in(0.3, 2.0 * lava.viscosity);
    assert!(
        (thick / speeds[1] - 0.5).abs() < 0.01,
        "{thick} vs {}",
        speeds[1]
    );
}

/// In 5 cm of lava, 1 m from the edge of the pool, a walker heading out leaves the lava
/// within 10 s (and faster than 0.1 m/s all the way).
#[test]
fn a_character_wades_out_of_5_cm_of_lava() {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let p = FluidParams {
        max_repulsion: 0.0,
        ..FluidParams::preset(Material::BasalticLava)
    };
    let b = FluidBlobBuilder::new(mesa(2.0, 0.05, 25))
        .params(p)
        .translation(Vector::new(0.0, 0.002, 0.0));
    blobs.insert(b, &mut world).unwrap();
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 4);
    let mut bottom = Vector::new(1.0, 0.015, 0.0);
    let mut out_at = None;
    for n in 0..600 {
        fluid.step(&mut world, &mut blobs);
        // On the flat floor: walking only.
        let (v, f) = move_character(&world, &blobs, &mut bottom, Vector::new(1.5, 0.0, 0.0));
        if f.is_none() {
            out_at = Some(n);
            break;
        }
        assert!(v.x > 0.1, "step {n}: stuck at {v:?}");
    }
    let n = out_at.expect("out of the lava within 10 s");
    assert!(
        bottom.x > 1.9,
        "it walked out over the edge: {bottom:?} at step {n}"
    );
}
