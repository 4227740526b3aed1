//! Fluid on moving bodies (issue 15, item 4, in part): with `GroundFilter::moving_bodies`, a
//! blob that lands on a dynamic crate weighs on it.

use crate::common::*;
use frf::rapier::{BlobSet, FluidPipeline, GroundFilter, Phase};
use frf::FluidParams;
use rapier3d::prelude::*;

/// A blob landed on a dynamic crate (4 x 0.5 x 4 m, 800 kg) resting on the floor: once it has
/// settled, the floor's contact with the crate carries the crate's weight plus the blob's
/// (`(m_crate + m_blob) g`, the normal impulses over the step) within 2 %; without the blob's
/// the force would be off by its mass, over half of the total.
#[test]
fn a_crate_carrying_fluid_presses_on_the_floor_with_both_weights() {
    let mut world = PhysicsWorld::default();
    let floor = world.insert_collider(
        ColliderBuilder::cuboid(30.0, 1.0, 30.0).translation(Vector::new(0.0, -1.0, 0.0)),
        None,
    );
    let body =
        world.insert_body(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.25, 0.0)));
    let crate_ = world.insert_collider(
        ColliderBuilder::cuboid(2.0, 0.25, 2.0)
            .density(100.0)
            .friction(1.0),
        Some(body),
    );
    let mut blobs = BlobSet::new();
    let h = spawn(
        &mut blobs,
        &mut world,
        FluidParams::default(),
        Vector::new(0.0, 0.6, 0.0),
        Vector::ZERO,
    );
    let mut fluid = FluidPipeline::new();
    fluid.ground = GroundFilter {
        groups: None,
        moving_bodies: true,
    };
    run(&mut fluid, &mut world, &mut blobs, 240);
    assert_eq!(blobs[h].phase(), Phase::Sliding);
    let dt = world.integration_parameters.dt;
    let pair = world
        .narrow_phase
        .contact_pair(crate_, floor)
        .expect("the crate on the floor");
    let impulse: f32 = pair
        .manifolds()
        .iter()
        .flat_map(|m| m.points.iter())
        .map(|p| p.data.impulse)
        .sum();
    let (m_crate, m_blob) = (world.bodies[body].mass(), blobs[h].mass());
    assert!(m_blob > m_crate, "{m_blob} kg of fluid on {m_crate} kg");
    let expected = (m_crate + m_blob) * G;
    let force = impulse / dt;
    assert!(
        (force / expected - 1.0).abs() < 0.02,
        "{force} N vs {expected} N"
    );
}
