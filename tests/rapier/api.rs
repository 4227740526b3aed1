//! The API a rapier user expects (issue 15, item 5): stepping rapier's separate sets gives the
//! `PhysicsWorld` run's bits; a running blob's parameters change through validation, with a
//! typed error naming the parameter and nothing changed on error; removing colliders the
//! fluid touches mid-run is safe.

use crate::common::*;
use frf::rapier::{
    BlobHandle, BlobSet, FluidBlobBuilder, FluidPipeline, Phase, RapierSets, SetParamsError,
};
use frf::{BlobError, FluidParams};
use rapier3d::prelude::*;

/// Everything a scene is: control points, velocities, SV and every body's pose, as bits.
fn bits(blobs: &BlobSet, bodies: &RigidBodySet) -> Vec<u32> {
    let mut out = Vec::new();
    for (_, b) in blobs.iter() {
        if let Some(s) = b.sliding() {
            for v in s
                .control_points()
                .iter()
                .chain(s.velocities())
                .chain(s.surface_vertices())
            {
                out.extend(v.to_array().map(f32::to_bits));
            }
        }
    }
    for (_, rb) in bodies.iter() {
        out.extend(rb.translation().to_array().map(f32::to_bits));
        out.extend(rb.linvel().to_array().map(f32::to_bits));
    }
    out
}

fn slope(x: f32, z: f32) -> f32 {
    -0.3 * x + 0.1 * (0.5 * z).sin()
}

/// The scene of the sets test: a heightfield, a crate, three blobs thrown in.
fn populate(bodies: &mut RigidBodySet, colliders: &mut ColliderSet, blobs: &mut BlobSet) {
    let hf = frf::terrain::heightfield_from_fn(40.0, 40.0, 129, 129, slope).unwrap();
    colliders.insert(ColliderBuilder::new(SharedShape::new(hf)));
    let body = bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(2.0, 0.0, 0.3)));
    colliders.insert_with_parent(
        ColliderBuilder::cuboid(0.3, 0.3, 0.3).density(400.0),
        body,
        bodies,
    );
    for k in 0..3 {
        let b = FluidBlobBuilder::new(seed_cap())
            .translation(Vector::new(
                -3.0 + 2.0 * k as f32,
                3.0 + k as f32,
                0.2 * k as f32,
            ))
            .linvel(Vector::new(1.0, 0.0, 0.1));
        blobs.insert_with_sets(b, bodies, colliders).unwrap();
    }
}

/// The same scene stepped 240 times through `PhysicsWorld` and through rapier's separate
/// sets (`step_with_sets`) ends with the same bits: flight, landing, sliding and the crate.
#[test]
fn separate_sets_step_to_the_physics_worlds_bits() {
    let mut world = PhysicsWorld::default();
    let mut blobs_w = BlobSet::new();
    populate(&mut world.bodies, &mut world.colliders, &mut blobs_w);
    let mut fluid_w = FluidPipeline::new();
    for _ in 0..240 {
        fluid_w.step(&mut world, &mut blobs_w);
    }

    let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
    let mut blobs = BlobSet::new();
    populate(&mut bodies, &mut colliders, &mut blobs);
    let params = IntegrationParameters::default();
    let (mut pipeline, mut islands) = (PhysicsPipeline::new(), IslandManager::new());
    let (mut broad, mut narrow) = (DefaultBroadPhase::default(), NarrowPhase::new());
    let (mut joints, mut multibody) = (ImpulseJointSet::new(), MultibodyJointSet::new());
    let (mut soft, mut ccd) = (SoftBodySet::new(), CCDSolver::new());
    let mut fluid = FluidPipeline::new();
    for _ in 0..240 {
        let sets = RapierSets {
            gravity: Vector::new(0.0, -9.81, 0.0),
            integration_parameters: &params,
            physics_pipeline: &mut pipeline,
            islands: &mut islands,
            broad_phase: &mut broad,
            narrow_phase: &mut narrow,
            bodies: &mut bodies,
            colliders: &mut colliders,
            impulse_joints: &mut joints,
            multibody_joints: &mut multibody,
            soft_bodies: &mut soft,
            ccd_solver: &mut ccd,
        };
        fluid.step_with_sets(sets, &mut blobs, &(), &(), &());
    }
    assert!(blobs.iter().all(|(_, b)| b.phase() == Phase::Sliding));
    let (a, b) = (bits(&blobs_w, &world.bodies), bits(&blobs, &bodies));
    assert!(a.len() > 3 * 201 * 9);
    assert!(a == b, "the sets' run differs from the world's");
    // And the queries see the same fluid.
    let p = blobs.iter().next().unwrap().1.sliding().unwrap().centroid();
    assert_eq!(
        fluid
            .queries()
            .intersect_point(&blobs, p)
            .map(|f| f.depth.to_bits()),
        fluid_w
            .queries()
            .intersect_point(&blobs_w, p)
            .map(|f| f.depth.to_bits())
    );
}

/// Two blobs sliding down a 17-degree slope side by side; one is made 20 times as viscous
/// while it runs. The film law's speed is `rho g sin(theta) h^2 / (3 mu)`, so it must slow
/// (its centroid covers less than half the other's distance over the next second). Bad
/// parameters are refused with the parameter named, and the blob is untouched: the same
/// parameters, the same bits, still stepping like its twin.
#[test]
fn a_running_blobs_parameters_change_through_validation() {
    let mut world = world_with_terrain(60.0, |x, _| -0.3 * x);
    let mut blobs = BlobSet::new();
    let p = FluidParams {
        sleep_speed: 0.0,
        ..FluidParams::preset(frf::Material::GoldenSyrup)
    };
    let a = spawn(
        &mut blobs,
        &mut world,
        p.clone(),
        Vector::new(-5.0, 2.0, -3.0),
        Vector::ZERO,
    );
    let b = spawn(
        &mut blobs,
        &mut world,
        p.clone(),
        Vector::new(-5.0, 2.0, 3.0),
        Vector::ZERO,
    );
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 60);
    let before: Vec<u32> = state_bits(&blobs, b);
    // Refused: a negative viscosity, a model change, a dead handle.
    let bad = FluidParams {
        viscosity: -1.0,
        ..p.clone()
    };
    match blobs.set_params(b, bad, &mut world.colliders) {
        Err(SetParamsError::Blob(BlobError::Param(e))) => {
            assert!(e.to_string().contains("viscosity"), "{e}")
        }
        other => panic!("{other:?}"),
    }
    let other_model = FluidParams {
        model: frf::params::ModelKind::Paper,
        ..p.clone()
    };
    let e = blobs
        .set_params(b, other_model, &mut world.colliders)
        .unwrap_err();
    assert!(e.to_string().contains("model"), "{e}");
    let dead = BlobHandle::from_raw_parts(99, 0);
    assert_eq!(
        blobs.set_params(dead, p.clone(), &mut world.colliders),
        Err(SetParamsError::NoBlob(dead))
    );
    assert_eq!(blobs[b].params(), &p);
    assert_eq!(state_bits(&blobs, b), before, "nothing changed on error");
    // Accepted: 20 times the viscosity.
    let thick = FluidParams {
        viscosity: 20.0 * p.viscosity,
        ..p.clone()
    };
    blobs
        .set_params(b, thick.clone(), &mut world.colliders)
        .unwrap();
    assert_eq!(blobs[b].params(), &thick);
    assert_eq!(blobs[b].sliding().unwrap().params(), &thick);
    let x0 = [a, b].map(|h| blobs[h].sliding().unwrap().centroid().x);
    run(&mut fluid, &mut world, &mut blobs, 60);
    let dx = [a, b].map(|h| blobs[h].sliding().unwrap().centroid().x);
    let (da, db) = (dx[0] - x0[0], dx[1] - x0[1]);
    assert!(da > 0.05, "the runny one flows: {da}");
    assert!(db < 0.5 * da, "the thick one slowed: {db} vs {da}");
}

fn state_bits(blobs: &BlobSet, h: BlobHandle) -> Vec<u32> {
    let s = blobs[h].sliding().unwrap();
    s.control_points()
        .iter()
        .chain(s.velocities())
        .flat_map(|v| v.to_array().map(f32::to_bits))
        .collect()
}

/// A flying blob's new density gives its body the new mass (density x rest volume).
#[test]
fn a_flying_blobs_new_density_is_its_bodys_mass() {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let h = spawn(
        &mut blobs,
        &mut world,
        FluidParams::default(),
        Vector::new(0.0, 8.0, 0.0),
        Vector::ZERO,
    );
    let p = FluidParams {
        density: 3000.0,
        ..FluidParams::default()
    };
    blobs.set_params(h, p, &mut world.colliders).unwrap();
    let mut fluid = FluidPipeline::new();
    fluid.step(&mut world, &mut blobs);
    let mass = world.bodies[blobs[h].body().unwrap()].mass();
    let expected = 3000.0 * blobs[h].rest().volume();
    assert!((mass / expected - 1.0).abs() < 1e-4, "{mass} vs {expected}");
}

/// Colliders the fluid touches, removed mid-run: a crate floating in a blob (its body and
/// collider), a watched sensor in it, and the box the blob rests on (it falls to the floor
/// 2 m below). Every step stays finite, the forces and contacts go, and the blob lands on the
/// floor.
#[test]
fn removing_colliders_the_fluid_touches_is_safe() {
    let mut world = PhysicsWorld::default();
    world.insert_collider(
        ColliderBuilder::cuboid(30.0, 1.0, 30.0).translation(Vector::new(0.0, -3.0, 0.0)),
        None,
    );
    let table = world.insert_collider(
        ColliderBuilder::cuboid(5.0, 1.0, 5.0).translation(Vector::new(0.0, -1.0, 0.0)),
        None,
    );
    let mut blobs = BlobSet::new();
    spawn(
        &mut blobs,
        &mut world,
        FluidParams::default(),
        Vector::new(0.0, 0.01, 0.0),
        Vector::ZERO,
    );
    let body =
        world.insert_body(RigidBodyBuilder::dynamic().translation(Vector::new(0.3, 0.5, 0.0)));
    let crate_ = world.insert_collider(
        ColliderBuilder::cuboid(0.2, 0.2, 0.2).density(500.0),
        Some(body),
    );
    let sensor = world.insert_collider(
        ColliderBuilder::cuboid(0.3, 1.0, 0.3)
            .sensor(true)
            .translation(Vector::new(-0.5, 0.5, 0.0)),
        None,
    );
    let mut fluid = FluidPipeline::new();
    fluid.watch(sensor);
    fluid.watch(crate_);
    run(&mut fluid, &mut world, &mut blobs, 20);
    assert!(!fluid.prop_forces().is_empty(), "the crate is in the fluid");
    assert_eq!(fluid.contacts().len(), 2);
    world.remove_body_with_colliders(body, true);
    world.remove_collider(sensor);
    run(&mut fluid, &mut world, &mut blobs, 5);
    assert!(fluid.prop_forces().is_empty());
    assert!(fluid.watched().is_empty());
    world.remove_collider(table);
    run(&mut fluid, &mut world, &mut blobs, 180);
    let s = blobs.iter().next().unwrap().1.sliding().unwrap();
    let lowest = s
        .control_points()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    assert!(
        (lowest + 2.0).abs() < 0.05,
        "on the floor at y = -2: {lowest}"
    );
}
