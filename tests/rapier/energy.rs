//! Energy in the prop coupling: a closed scene of fluid and props, nothing driving them, never
//! gains mechanical energy; a ball that sinks to the floor of a pool stays there.

use crate::common::*;
use frf::rapier::{BlobSet, FluidPipeline};
use rapier3d::prelude::*;

/// The fluid's mechanical energy: its points' kinetic energy by the mass each stands for, and
/// its potential energy at its centroid (y = 0 the datum), J.
fn fluid_energy(blobs: &BlobSet) -> f32 {
    blobs
        .iter()
        .filter_map(|(_, b)| b.sliding().map(|s| (b.mass(), s)))
        .map(|(m, s)| {
            let ke: f32 = (0..s.len())
                .map(|i| 0.5 * s.point_mass(i) * s.velocities()[i].length_squared())
                .sum();
            ke + m * G * s.centroid().y
        })
        .sum()
}

/// A prop's mechanical energy, with the potential of the fluid it displaces (buoyancy's
/// potential, `-density g V y`, for a prop wholly under the surface), J.
fn prop_energy(rb: &RigidBody, displaced_mass: f32) -> f32 {
    let w = rb.angvel();
    let inertia = rb.mass_properties().local_mprops.principal_inertia();
    0.5 * rb.mass() * rb.linvel().length_squared()
        + 0.5 * (inertia * w * w).element_sum()
        + (rb.mass() - displaced_mass) * G * rb.center_of_mass().y
}

/// A steel ball (7800 kg/m^3, R = 0.15 m) let go inside a 0.8 m deep glue pool sinks to its
/// floor. It arrived and was kicked up: a 58 rad/s spin, 5.4 m/s, four times the energy it
/// came with. Now: the ball's energy (with its buoyancy's potential: it stays wholly under
/// the surface) never rises above its start by more than 1 % of the scene's initial energy,
/// nor does the scene's total; once on the floor it stays there (its centre within 2 cm of
/// R) and does not spin up.
/// The top of a pool's surface, m.
fn pool_top(blobs: &BlobSet) -> f32 {
    let (_, b) = blobs.iter().next().unwrap();
    let s = b.sliding().unwrap();
    s.surface_vertices()
        .iter()
        .map(|v| v.y)
        .fold(f32::MIN, f32::max)
}

#[test]
fn a_ball_sinking_to_the_pool_floor_stays_on_it_and_gains_no_energy() {
    let mut world = flat_world();
    let blobs = glue_pool(&mut world, GLUE_VISCOSITY);
    sink_to_the_floor("the paper's pool", world, blobs, 0.15, 8.0);
    // A runnier glue (88 Pa s): the ball sinks at Re ~ 10 and arrives at about 1.5 m/s.
    let mut world = flat_world();
    let blobs = glue_pool(&mut world, 88.0);
    sink_to_the_floor("a runny pool", world, blobs, 0.15, 4.0);
}

/// A steel ball of radius `r` let go wholly under the pool's surface, followed for `seconds`.
fn sink_to_the_floor(
    scene: &str,
    mut world: PhysicsWorld,
    mut blobs: BlobSet,
    r: f32,
    seconds: f32,
) {
    let top = pool_top(&blobs);
    let ball = world.insert_body(RigidBodyBuilder::dynamic().translation(Vector::new(
        0.1,
        top - r - 0.1,
        0.05,
    )));
    world.insert_collider(ColliderBuilder::ball(r).density(7800.0), Some(ball));
    let displaced = GLUE_DENSITY * 4.0 / 3.0 * std::f32::consts::PI * r * r * r;
    let mut fluid = FluidPipeline::new();
    let e_ball0 = prop_energy(&world.bodies[ball], displaced);
    let e0 = fluid_energy(&blobs) + e_ball0;
    let (mut on_floor_at, mut worst_rise, mut worst_ball, mut max_spin) = (None, 0f32, 0f32, 0f32);
    let mut max_after = 0f32;
    for step in 0..(60.0 * seconds) as usize {
        fluid.step(&mut world, &mut blobs);
        assert_finite(&blobs, &world);
        let rb = &world.bodies[ball];
        let e_ball = prop_energy(rb, displaced);
        worst_ball = worst_ball.max(e_ball - e_ball0);
        worst_rise = worst_rise.max(fluid_energy(&blobs) + e_ball - e0);
        let y = rb.center_of_mass().y;
        if on_floor_at.is_none() && y < r + 0.01 {
            on_floor_at = Some(step);
        }
        if on_floor_at.is_some() {
            max_after = max_after.max(y);
            max_spin = max_spin.max(rb.angvel().length());
        }
        if step % 30 == 0 {
            eprintln!(
                "energy: {scene}: t {:.2} y {y:.3} v {:?} w {:.2} ball {:.1} J total rise {:.1} J of {e0:.0}",
                step as f32 / 60.0,
                rb.linvel(),
                rb.angvel().length(),
                e_ball - e_ball0,
                fluid_energy(&blobs) + e_ball - e0
            );
        }
    }
    assert!(on_floor_at.is_some(), "{scene}: the ball reached the floor");
    assert!(
        max_after < r + 0.02,
        "{scene}: kicked up to y = {max_after} m"
    );
    assert!(
        max_spin < 1.0,
        "{scene}: spun up to {max_spin} rad/s on the floor"
    );
    assert!(
        worst_ball < 0.01 * e0,
        "{scene}: the ball gained {worst_ball} J (scene {e0} J)"
    );
    assert!(
        worst_rise < 0.01 * e0,
        "{scene}: the scene gained {worst_rise} J of {e0} J"
    );
}
