//! Focused ground queries: a `QuerySurface` focused on a region casts each downward ray on the
//! one ground collider it can meet, in that collider's frame, instead of through rapier's query
//! pipeline. Its answers must be the pipeline's, to the bit, on every kind of ground, and where
//! several colliders share the region; and a sliding run through `frf::rapier` must not change.

use crate::common::*;
use frf::rapier::{BlobSet, FluidPipeline, QuerySurface};
use frf::{FluidParams, SlidingSurface};
use rapier3d::prelude::*;

/// The ground filter `FluidPipeline` uses by default: fixed, solid colliders.
fn ground_filter() -> QueryFilter<'static> {
    QueryFilter {
        flags: QueryFilterFlags::EXCLUDE_SENSORS | QueryFilterFlags::ONLY_FIXED,
        ..QueryFilter::default()
    }
}

/// A world with these fixed colliders, a dynamic ball above them (which the ground filter must
/// leave out) and its broad phase filled.
fn world_of(colliders: Vec<ColliderBuilder>) -> PhysicsWorld {
    let mut world = PhysicsWorld::default();
    for c in colliders {
        world.insert_collider(c, None);
    }
    let ball =
        world.insert_body(RigidBodyBuilder::dynamic().translation(Vector::new(0.5, 1.5, 0.5)));
    world.insert_collider(ColliderBuilder::ball(0.6), Some(ball));
    world.step();
    world
}

/// Casts from a spread of origins (above, on and below the ground, beyond its edges, grazing
/// it with short reaches) through the focused surface and through the pipeline; every answer
/// must be equal. Returns (hits, misses).
fn compare(world: &PhysicsWorld, half: f32, grounds: usize) -> (usize, usize) {
    let qp = || {
        world.broad_phase.as_query_pipeline(
            world.narrow_phase.query_dispatcher(),
            &world.bodies,
            &world.colliders,
            ground_filter(),
        )
    };
    let plain = QuerySurface::new(qp(), None, 0);
    let mut focused = QuerySurface::new(qp(), None, 0);
    let reach = Vector::new(half + 1.0, 20.0, half + 1.0);
    focused.focus(-reach, reach);
    assert_eq!(focused.focused_grounds(), Some(grounds));
    let (mut hits, mut misses) = (0, 0);
    for k in 0..4000u32 {
        let fx = ((k as f32) * 0.618_034).fract();
        let fz = ((k as f32) * 0.754_878).fract();
        let x = (2.0 * fx - 1.0) * (half + 0.5);
        let z = (2.0 * fz - 1.0) * (half + 0.5);
        let y = [4.0, 1.0, 0.2, -0.1, -0.6, 2.5][k as usize % 6];
        let max_dist = [11.0, 2.0, 0.3, 0.05][(k as usize / 6) % 4];
        let origin = Vector::new(x, y, z);
        let a = focused.cast_down(origin, max_dist);
        let b = plain.cast_down(origin, max_dist);
        assert_eq!(a, b, "from {origin:?} over {max_dist} m");
        match a {
            Some(_) => hits += 1,
            None => misses += 1,
        }
    }
    (hits, misses)
}

fn bumpy(x: f32, z: f32) -> f32 {
    0.4 * (0.9 * x).sin() + 0.25 * (1.3 * z).cos() + 0.05 * x
}

/// On a bumpy heightfield (one cell removed), a box lying flat, a box tilted 30 degrees and
/// turned about the vertical, a bumpy triangle mesh and a half-space, the focused rays hit
/// exactly where the pipeline's do, with exactly its normals, and miss where it misses.
#[test]
fn focused_rays_hit_what_the_pipeline_hits_on_every_ground_shape() {
    let mut hf = frf::terrain::heightfield_from_fn(8.0, 8.0, 33, 33, bumpy).unwrap();
    hf.set_cell_status(10, 12, HeightFieldCellStatus::CELL_REMOVED);
    let n = 25;
    let mut vertices = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (x, z) = (
                -4.0 + 8.0 * j as f32 / (n - 1) as f32,
                -4.0 + 8.0 * i as f32 / (n - 1) as f32,
            );
            vertices.push(Vector::new(x, bumpy(x, z), z));
        }
    }
    let mut triangles = Vec::new();
    for i in 0..n as u32 - 1 {
        for j in 0..n as u32 - 1 {
            let a = i * n as u32 + j;
            triangles.push([a, a + n as u32, a + 1]);
            triangles.push([a + 1, a + n as u32, a + n as u32 + 1]);
        }
    }
    let mesh = frf::terrain::trimesh(vertices, triangles).unwrap();
    let tilt = frf::math::Rotation::from_rotation_y(0.4)
        * frf::math::Rotation::from_rotation_z(-30f32.to_radians());
    let grounds: Vec<(&str, ColliderBuilder)> = vec![
        ("heightfield", ColliderBuilder::new(SharedShape::new(hf))),
        (
            "flat box",
            ColliderBuilder::cuboid(3.0, 1.0, 3.0).translation(Vector::new(0.3, -1.0, -0.2)),
        ),
        (
            "tilted box",
            ColliderBuilder::cuboid(3.0, 0.5, 3.0)
                .translation(Vector::new(0.0, -0.2, 0.0))
                .rotation(tilt.to_scaled_axis()),
        ),
        ("trimesh", ColliderBuilder::new(SharedShape::new(mesh))),
        (
            "half-space",
            ColliderBuilder::new(SharedShape::halfspace(
                Vector::new(0.1, 1.0, 0.0).normalize(),
            )),
        ),
    ];
    for (name, ground) in grounds {
        let world = world_of(vec![ground]);
        let (hits, misses) = compare(&world, 4.0, 1);
        eprintln!("focus: {name}: {hits} hits, {misses} misses, all the pipeline's");
        assert!(hits > 700, "{name}: {hits} hits");
        if name != "half-space" {
            assert!(misses > 300, "{name}: {misses} misses");
        }
    }
}

/// Two ground colliders in one region (a box beside a heightfield, overlapping at the seam):
/// a ray that can meet both goes through the pipeline, one that can meet only one is cast on
/// it, and every answer is still the pipeline's.
#[test]
fn focused_rays_over_two_grounds_fall_back_where_both_can_be_hit() {
    let hf = frf::terrain::heightfield_from_fn(4.0, 8.0, 17, 33, bumpy).unwrap();
    let world = world_of(vec![
        ColliderBuilder::new(SharedShape::new(hf)).translation(Vector::new(-1.8, 0.0, 0.0)),
        ColliderBuilder::cuboid(2.0, 1.0, 4.0).translation(Vector::new(1.8, -1.1, 0.0)),
    ]);
    let (hits, misses) = compare(&world, 4.0, 2);
    assert!(hits > 1000 && misses > 300, "{hits} hits, {misses} misses");
}

/// The final state of a blob dropped on a bumpy slope, on the same slope with a light crate
/// in its path (an obstacle it pushes), and on a flat box (the trade report's salva scene), all
/// with ring sampling: focused and through the pipeline, bitwise the same control points,
/// velocities and SV vertices (and crate position) after 2.5 s of falling, landing and sliding.
#[test]
fn a_focused_sliding_run_is_bitwise_the_pipelines() {
    let angle = 20f32.to_radians();
    for scene in ["slope", "slope and crate", "flat box"] {
        let state = |focus: bool| {
            let mut world = match scene {
                "flat box" => flat_world(),
                _ => world_with_terrain(40.0, move |x, z| -angle.tan() * x + 0.1 * (0.7 * z).sin()),
            };
            let crate_body = (scene == "slope and crate").then(|| {
                let body = world.insert_body(
                    RigidBodyBuilder::dynamic().translation(Vector::new(-1.0, 0.7, 0.2)),
                );
                world.insert_collider(
                    ColliderBuilder::cuboid(0.3, 0.3, 0.3).density(50.0),
                    Some(body),
                );
                body
            });
            let mut blobs = BlobSet::new();
            let h = spawn(
                &mut blobs,
                &mut world,
                FluidParams::default(),
                Vector::new(-3.0, 2.5, 0.2),
                Vector::new(0.5, 0.0, 0.0),
            );
            let mut fluid = FluidPipeline::new();
            fluid.focus_ground = focus;
            let mut pushed = false;
            for _ in 0..150 {
                fluid.step(&mut world, &mut blobs);
                assert_finite(&blobs, &world);
                pushed |= fluid.prop_forces().iter().any(|f| f.push != Vector::ZERO);
            }
            let s = blobs.get(h).unwrap().sliding().expect("landed");
            let travel = s.centroid().x + 3.0;
            let at = crate_body.map(|b| world.bodies[b].translation());
            let bits: Vec<u32> = s
                .control_points()
                .iter()
                .chain(s.velocities())
                .chain(s.surface_vertices())
                .chain(at.as_ref())
                .flat_map(|v| v.to_array())
                .map(f32::to_bits)
                .collect();
            (bits, travel, pushed)
        };
        let (focused, travel, pushed) = state(true);
        let (plain, _, _) = state(false);
        eprintln!(
            "focus: {scene}: travelled {travel:.3} m, pushed a crate: {pushed}, {} numbers compared",
            focused.len()
        );
        if scene != "flat box" {
            assert!(travel > 0.5, "the blob slid {travel} m");
        }
        assert_eq!(pushed, scene == "slope and crate", "{scene}");
        assert!(focused == plain, "{scene}: the focused run differs");
    }
}
