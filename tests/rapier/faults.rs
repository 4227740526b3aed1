//! Faults of the rapier layer that once went silent: a blob that could never land, one spawned
//! under the ground, a ground swapped under a sleeping blob, a blob falling for ever.

use crate::common::*;
use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline, InsertError, Phase, WorldBound};
use frf::{BlobError, FluidParams};
use rapier3d::prelude::*;

/// Once inserted it failed to land every frame with a log warning, stayed a rigid body and
/// could fall through the ground: invalid parameters and non-finite velocities are refused
/// at insertion, naming the parameter, and nothing is added to the set or to the world.
#[test]
fn invalid_blob_is_refused_at_insert_not_left_flying() {
    let mut world = flat_world();
    let (bodies, colliders) = (world.bodies.len(), world.colliders.len());
    let mut blobs = BlobSet::new();
    let bad = FluidParams {
        volume_scale_min: 2.0,
        ..FluidParams::default()
    };
    let err = blobs
        .insert(
            FluidBlobBuilder::new(seed_cap())
                .params(bad)
                .translation(Vector::new(0.0, 2.0, 0.0)),
            &mut world,
        )
        .unwrap_err();
    match &err {
        InsertError::Blob(BlobError::Param(p)) => assert_eq!(p.key, "volume_scale_min"),
        other => panic!("not a parameter error: {other:?}"),
    }
    assert!(err.to_string().contains("volume_scale_min"), "{err}");
    let err = blobs
        .insert(
            FluidBlobBuilder::new(seed_cap()).linvel(Vector::new(f32::NAN, 0.0, 0.0)),
            &mut world,
        )
        .unwrap_err();
    assert!(
        matches!(
            err,
            InsertError::NonFinite {
                field: "linvel",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(blobs.is_empty());
    assert_eq!(
        (world.bodies.len(), world.colliders.len()),
        (bodies, colliders),
        "nothing half-added"
    );
}

/// Every control point of a landed blob stands on the terrain `f` (within 2 cm) and the
/// centroid is within its thickness above it.
fn assert_on_terrain(blob: &frf::Blob, f: impl Fn(f32, f32) -> f32) {
    for p in blob.control_points() {
        let ground = f(p.x, p.z);
        assert!((p.y - ground).abs() < 0.02, "point {p:?}, ground {ground}");
    }
    let c = blob.centroid();
    assert!(
        c.y > f(c.x, c.z) && c.y < f(c.x, c.z) + 0.5,
        "centroid {c:?}"
    );
}

/// Inserted with its body 3 m below a heightfield's surface, it fell through it (y = -123 m
/// after 5 s) and never became fluid. Now it is raised onto the surface at insertion and lands
/// there: after 5 s it slides on the terrain. Likewise one given inside a thick box ground.
#[test]
fn spawned_under_the_ground_lands_on_its_surface() {
    let f = |x: f32, z: f32| 0.3 * (0.4 * x).sin() + 0.2 * (0.3 * z).cos();
    let mut world = world_with_terrain(40.0, f);
    let mut blobs = BlobSet::new();
    let p = FluidParams::default();
    let h = spawn(
        &mut blobs,
        &mut world,
        p.clone(),
        Vector::new(1.0, -3.0, 0.5),
        Vector::ZERO,
    );
    let body = blobs[h].body().unwrap();
    assert!(world.bodies[body].translation().y > f(1.0, 0.5) - 0.01);
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 300);
    assert_eq!(blobs[h].phase(), Phase::Sliding, "it never became fluid");
    assert_on_terrain(blobs[h].sliding().unwrap(), f);

    // Inside a 2 m thick box whose top is y = 0.
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let h = spawn(
        &mut blobs,
        &mut world,
        p,
        Vector::new(0.0, -1.2, 0.0),
        Vector::ZERO,
    );
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 300);
    assert_eq!(blobs[h].phase(), Phase::Sliding);
    assert_on_terrain(blobs[h].sliding().unwrap(), |_, _| 0.0);
}

/// A sleeping blob kept a ground that was swapped within one frame (a collider removed and
/// another added: the count unchanged) and hovered 2 m up until `ground_changed()` was called
/// by hand. The step now sees the swap itself: the blob wakes and falls onto the new ground.
/// Moving the ground by hand (`set_translation`) is seen the same way.
#[test]
fn a_sleeping_blob_wakes_when_its_ground_is_swapped_in_one_frame() {
    let slab = |top: f32| {
        ColliderBuilder::cuboid(10.0, 0.5, 10.0).translation(Vector::new(0.0, top - 0.5, 0.0))
    };
    let mut world = PhysicsWorld::default();
    let high = world.insert_collider(slab(2.0), None);
    let mut blobs = BlobSet::new();
    let h = spawn(
        &mut blobs,
        &mut world,
        FluidParams::default(),
        Vector::new(0.0, 2.5, 0.0),
        Vector::ZERO,
    );
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 90);
    let blob = blobs.get_mut(h).unwrap().sliding_mut().expect("landed");
    blob.sleep();
    assert!(blob.centroid().y > 2.0);
    run(&mut fluid, &mut world, &mut blobs, 5);
    assert!(blobs[h].sliding().unwrap().is_asleep());
    // The swap, in one frame.
    let count = world.colliders.len();
    world.remove_collider(high);
    let low = world.insert_collider(slab(0.0), None);
    assert_eq!(world.colliders.len(), count);
    run(&mut fluid, &mut world, &mut blobs, 120);
    let s = blobs[h].sliding().unwrap();
    let lowest = s
        .control_points()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    assert!(lowest.abs() < 0.02, "hovering: lowest point at {lowest} m");
    assert!(s.centroid().y < 0.5, "centroid {:?}", s.centroid());

    // Asleep again, then the ground is lowered by 1 m by hand.
    blobs.get_mut(h).unwrap().sliding_mut().unwrap().sleep();
    run(&mut fluid, &mut world, &mut blobs, 5);
    world.colliders[low].set_translation(Vector::new(0.0, -1.5, 0.0));
    run(&mut fluid, &mut world, &mut blobs, 120);
    let s = blobs[h].sliding().unwrap();
    let lowest = s
        .control_points()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    assert!((lowest + 1.0).abs() < 0.02, "lowest point at {lowest} m");
}

/// A blob that ran off the terrain fell for ever, never removed or flagged. Now it leaves the
/// set once wholly below the world bound (50 m under the lowest ground by default, settable),
/// is reported with where and when, and its rigid body leaves the world. A sliding blob that
/// runs off a platform's edge leaves the same way, once wholly below a bound set by hand.
#[test]
fn a_blob_that_runs_off_the_terrain_leaves_the_world() {
    // A 4 m platform whose top is y = 0 (its box's bottom y = -1), and a blob thrown past it.
    let platform = || {
        let mut world = PhysicsWorld::default();
        world.insert_collider(
            ColliderBuilder::cuboid(2.0, 0.5, 2.0).translation(Vector::new(0.0, -0.5, 0.0)),
            None,
        );
        world
    };
    let mut world = platform();
    let mut blobs = BlobSet::new();
    let h = spawn(
        &mut blobs,
        &mut world,
        FluidParams::default(),
        Vector::new(8.0, 2.0, 0.0),
        Vector::ZERO,
    );
    let mut fluid = FluidPipeline::new();
    let mut left = Vec::new();
    for _ in 0..60 * 5 {
        fluid.step(&mut world, &mut blobs);
        left.extend(fluid.take_left_world());
    }
    assert!(blobs.is_empty() && world.bodies.is_empty());
    assert_eq!(left.len(), 1);
    let gone = &left[0];
    assert_eq!(gone.handle, h);
    assert_eq!(gone.blob.phase(), Phase::Flying);
    // Its top crossed y = -51 m: its centre a little below, after sqrt(2 * 53 / g) = 3.3 s.
    assert!(
        gone.position.y < -51.0 && gone.position.y > -53.0,
        "{:?}",
        gone.position
    );
    assert!((gone.time - 3.3).abs() < 0.15, "left at {} s", gone.time);

    // Sliding off the edge of a platform tilted 30 degrees towards +x, with nothing below it,
    // the bound set at y = -10 m.
    let tilt = 30f32.to_radians();
    let mut world = PhysicsWorld::default();
    world.insert_collider(
        ColliderBuilder::cuboid(3.0, 0.5, 3.0).rotation(Vector::new(0.0, 0.0, -tilt)),
        None,
    );
    let mut blobs = BlobSet::new();
    blobs.world_bound = WorldBound::Floor(-10.0);
    let h = spawn(
        &mut blobs,
        &mut world,
        FluidParams::default(),
        Vector::new(0.5, 1.0, 0.0),
        Vector::ZERO,
    );
    let mut fluid = FluidPipeline::new();
    let mut landed = false;
    let mut left = Vec::new();
    for _ in 0..60 * 12 {
        fluid.step(&mut world, &mut blobs);
        landed |= blobs.get(h).is_some_and(|b| b.phase() == Phase::Sliding);
        left.extend(fluid.take_left_world());
    }
    assert!(landed, "it slid first");
    assert_eq!(left.len(), 1, "it left the world");
    assert_eq!(left[0].blob.phase(), Phase::Sliding);
    assert!(left[0].position.y < -10.0);
    assert!(blobs.is_empty());
}
