//! Scene helpers shared by the rapier tests.

use frf::rapier::{BlobHandle, BlobSet, FluidBlobBuilder, FluidPipeline};
use frf::{FluidParams, RestShape};
use rapier3d::prelude::*;
use std::sync::Arc;

pub const G: f32 = 9.81;

/// The seed's 201-point cap.
pub fn seed_cap() -> Arc<RestShape> {
    Arc::new(RestShape::cap(1.0, 0.5, 7, 201).unwrap())
}

/// A world with a heightfield terrain of height `f(x, z)` over `size` metres.
pub fn world_with_terrain(size: f32, f: impl Fn(f32, f32) -> f32) -> PhysicsWorld {
    let mut world = PhysicsWorld::default();
    let hf = frf::terrain::heightfield_from_fn(size, size, 129, 129, f).unwrap();
    world.insert_collider(ColliderBuilder::new(SharedShape::new(hf)), None);
    world
}

/// A world with flat ground (a fixed box whose top is y = 0).
pub fn flat_world() -> PhysicsWorld {
    let mut world = PhysicsWorld::default();
    world.insert_collider(
        ColliderBuilder::cuboid(30.0, 1.0, 30.0).translation(Vector::new(0.0, -1.0, 0.0)),
        None,
    );
    world
}

/// A blob of the seed cap spawned at `at` with velocity `v`.
pub fn spawn(
    blobs: &mut BlobSet,
    world: &mut PhysicsWorld,
    params: FluidParams,
    at: Vector,
    v: Vector,
) -> BlobHandle {
    blobs
        .insert(
            FluidBlobBuilder::new(seed_cap())
                .params(params)
                .translation(at)
                .linvel(v),
            world,
        )
        .expect("a valid blob")
}

/// Steps `n` times.
pub fn run(fluid: &mut FluidPipeline, world: &mut PhysicsWorld, blobs: &mut BlobSet, n: usize) {
    for _ in 0..n {
        fluid.step(world, blobs);
        assert_finite(blobs, world);
    }
}

/// Nothing non-finite anywhere: blobs' points, velocities and surfaces, and every body.
pub fn assert_finite(blobs: &BlobSet, world: &PhysicsWorld) {
    for (h, b) in blobs.iter() {
        if let Some(s) = b.sliding() {
            for v in s
                .control_points()
                .iter()
                .chain(s.velocities())
                .chain(s.surface_vertices())
            {
                assert!(v.is_finite(), "blob {h:?}: {v:?}");
            }
            assert!(s.volume().is_finite());
        }
    }
    for (_, rb) in world.bodies.iter() {
        assert!(rb.translation().is_finite() && rb.linvel().is_finite());
    }
}

/// The glue of the pool scenes: density, kg/m^3, and viscosity, Pa s.
pub const GLUE_DENSITY: f32 = 1200.0;
pub const GLUE_VISCOSITY: f32 = 2000.0;

/// A glue pool (2 m radius, 0.8 m deep, 400 points; no repulsion: it keeps its shape) on the
/// ground, settled for half a second.
pub fn glue_pool(world: &mut PhysicsWorld, viscosity: f32) -> BlobSet {
    let mut blobs = BlobSet::new();
    let rest = Arc::new(frf::RestShape::cap(2.0, 0.8, 10, 400).unwrap());
    let p = FluidParams {
        max_repulsion: 0.0,
        density: GLUE_DENSITY,
        viscosity,
        ..FluidParams::default()
    };
    blobs
        .insert(
            FluidBlobBuilder::new(rest)
                .params(p)
                .translation(Vector::new(0.0, 0.01, 0.0)),
            world,
        )
        .unwrap();
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, world, &mut blobs, 30);
    blobs
}

/// A flat pool: a square grid of `n` x `n` vertices, `2 half` m on a side, whose rim is at
/// y = 0 and whose inside is at `depth` m (a mesa), so every triangle not touching the rim is
/// flat at the pool's depth.
pub fn mesa(half: f32, depth: f32, n: usize) -> Arc<RestShape> {
    let mut pos = Vec::new();
    for i in 0..n {
        for k in 0..n {
            let rim = i == 0 || k == 0 || i == n - 1 || k == n - 1;
            let s = |c: usize| -half + 2.0 * half * c as f32 / (n - 1) as f32;
            pos.push(Vector::new(s(i), if rim { 0.0 } else { depth }, s(k)));
        }
    }
    let mut tris = Vec::new();
    for i in 0..n - 1 {
        for k in 0..n - 1 {
            let v = |a: usize, b: usize| (a * n + b) as u32;
            tris.push([v(i, k), v(i + 1, k), v(i + 1, k + 1)]);
            tris.push([v(i, k), v(i + 1, k + 1), v(i, k + 1)]);
        }
    }
    Arc::new(RestShape::from_mesh(&pos, &tris, None).unwrap())
}
