//! The ring sampling's planar shortcut through rapier's query pipeline
//! (`QuerySurface::planar_below`): it answers only where one ground collider can meet the
//! rays over the disc, by the same rule focused or not, and its promise holds ray by ray; a
//! sliding run with it stays within rounding of the run with every ray cast.

use crate::common::*;
use frf::rapier::QuerySurface;
use frf::{BlobBuilder, FluidParams, FrfPipeline, Real, SlidingSurface, SurfaceHit};
use rapier3d::prelude::*;

/// The ground filter `FluidPipeline` uses by default: fixed, solid colliders.
fn ground_filter() -> QueryFilter<'static> {
    QueryFilter {
        flags: QueryFilterFlags::EXCLUDE_SENSORS | QueryFilterFlags::ONLY_FIXED,
        ..QueryFilter::default()
    }
}

fn bumpy(x: f32, z: f32) -> f32 {
    0.4 * (0.9 * x).sin() + 0.25 * (1.3 * z).cos() + 0.05 * x
}

/// A world with these fixed colliders, its broad phase filled.
fn world_of(colliders: Vec<ColliderBuilder>) -> PhysicsWorld {
    let mut world = PhysicsWorld::default();
    for c in colliders {
        world.insert_collider(c, None);
    }
    world.step();
    world
}

fn surface(world: &PhysicsWorld) -> QuerySurface<'_> {
    let qp = world.broad_phase.as_query_pipeline(
        world.narrow_phase.query_dispatcher(),
        &world.bodies,
        &world.colliders,
        ground_filter(),
    );
    QuerySurface::new(qp, None, 0)
}

/// Any surface with the shortcut off: it answers only `cast_down`, so every ring is cast.
struct Casting<'a>(&'a QuerySurface<'a>);

impl SlidingSurface for Casting<'_> {
    fn cast_down(&self, origin: Vector, max_dist: Real) -> Option<SurfaceHit> {
        self.0.cast_down(origin, max_dist)
    }
}

/// From 3000 origins 1 m over each ground: the focused surface and the plain one give the
/// same answer, to the bit (one rule for both); where they answer, 40 rays from within the
/// 0.1 m disc hit the given plane, heights within 1e-5 m and normals within 1e-5; and they
/// answer at hundreds of origins on a heightfield of 0.5 m cells, a bumpy mesh of 1 m
/// cells, a flat box and a box tilted 30 degrees and turned. Returns how many answered.
fn check(world: &PhysicsWorld, name: &str, height: impl Fn(f32, f32) -> f32) -> usize {
    let plain = surface(world);
    let mut focused = surface(world);
    focused.focus(Vector::new(-5.0, -20.0, -5.0), Vector::new(5.0, 20.0, 5.0));
    let (len, radius) = (11.0, 0.1);
    let mut planar = 0;
    for k in 0..3000u32 {
        let fx = ((k as f32) * 0.618_034).fract();
        let fz = ((k as f32) * 0.754_878).fract();
        let (x, z) = (-3.8 + 7.6 * fx, -3.8 + 7.6 * fz);
        // 1 m over the ground, where there is ground.
        let ground = plain.cast_down(Vector::new(x, 30.0, z), 60.0);
        let y = ground.map_or(height(x, z), |h| h.point.y);
        let origin = Vector::new(x, y + 1.0, z);
        let a = focused.planar_below(origin, len, radius);
        let b = plain.planar_below(origin, len, radius);
        assert_eq!(a, b, "{name} {origin:?}: focused and plain differ");
        let Some(c) = a else {
            continue;
        };
        planar += 1;
        assert_eq!(
            Some(c),
            plain.cast_down(origin, len),
            "{name}: not the cast hit"
        );
        for m in 0..40 {
            let t = m as f32 * 2.4;
            let r = radius * ((m as f32 + 0.5) / 40.0).sqrt();
            let o = origin + Vector::new(r * t.cos(), 0.0, r * t.sin());
            let hit = plain.cast_down(o, len).expect("a ray over the plane hits");
            let n = c.normal;
            let y = c.point.y - (n.x * (o.x - c.point.x) + n.z * (o.z - c.point.z)) / n.y;
            assert!(
                (hit.point.y - y).abs() < 1e-5,
                "{name} {o:?}: {hit:?} vs y {y}"
            );
            assert!(
                (hit.normal - n).length() < 1e-5,
                "{name} {o:?}: {hit:?} vs {n:?}"
            );
        }
    }
    eprintln!("planar: {name}: {planar} of 3000 origins");
    planar
}

/// See [`check`].
#[test]
fn planar_answers_are_the_same_focused_or_not_and_hold_ray_by_ray() {
    let hf = frf::terrain::heightfield_from_fn(8.0, 8.0, 17, 17, bumpy).unwrap();
    let n = 9;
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
    let hf_world = world_of(vec![ColliderBuilder::new(SharedShape::new(hf))]);
    // The heightfield's own triangles (17 samples over 8 m) are not `bumpy` between samples:
    // the origin's height only needs to be roughly over the ground.
    assert!(check(&hf_world, "heightfield", bumpy) > 200);
    let mesh_world = world_of(vec![ColliderBuilder::new(SharedShape::new(mesh))]);
    assert!(check(&mesh_world, "trimesh", bumpy) > 100);
    let box_world = world_of(vec![
        ColliderBuilder::cuboid(3.0, 1.0, 3.0).translation(Vector::new(0.3, -1.0, -0.2))
    ]);
    assert!(check(&box_world, "flat box", |_, _| 0.0) > 1500);
    let tilt = frf::math::Rotation::from_rotation_y(0.4)
        * frf::math::Rotation::from_rotation_z(-30f32.to_radians());
    let tilted_world = world_of(vec![ColliderBuilder::cuboid(3.0, 0.5, 3.0)
        .translation(Vector::new(0.0, -0.2, 0.0))
        .rotation(tilt.to_scaled_axis())]);
    assert!(check(&tilted_world, "tilted box", |_, _| 0.0) > 1000);
}

/// Two ground colliders side by side (a heightfield over x < 0.2 m, a box over x > -0.2 m):
/// no answer where the disc's column meets both broad-phase boxes (|x| < 0.3 m), answers on
/// the box away from the seam, and still the same answers focused or not.
#[test]
fn planar_refused_where_two_grounds_meet() {
    let hf = frf::terrain::heightfield_from_fn(4.0, 8.0, 9, 17, bumpy).unwrap();
    let world = world_of(vec![
        ColliderBuilder::new(SharedShape::new(hf)).translation(Vector::new(-1.8, 0.0, 0.0)),
        ColliderBuilder::cuboid(2.0, 1.0, 4.0).translation(Vector::new(1.8, -1.1, 0.0)),
    ]);
    let plain = surface(&world);
    let mut focused = surface(&world);
    focused.focus(Vector::new(-5.0, -20.0, -5.0), Vector::new(5.0, 20.0, 5.0));
    let (mut seam, mut on_box) = (0, 0);
    for k in 0..2000u32 {
        let fx = ((k as f32) * 0.618_034).fract();
        let fz = ((k as f32) * 0.754_878).fract();
        let (x, z) = (-1.0 + 2.0 * fx, -3.5 + 7.0 * fz);
        let origin = Vector::new(x, 2.0, z);
        let a = focused.planar_below(origin, 11.0, 0.1);
        assert_eq!(a, plain.planar_below(origin, 11.0, 0.1), "{origin:?}");
        if x.abs() < 0.3 {
            assert!(a.is_none(), "planar over the seam at {origin:?}");
            seam += 1;
        } else if x > 0.6 && a.is_some() {
            on_box += 1;
        }
    }
    assert!(
        seam > 400 && on_box > 300,
        "{seam} at the seam, {on_box} planar on the box"
    );
}

/// The seed blob dropped from 1 m onto a bumpy 20-degree slope (a heightfield of 0.5 m
/// cells) through a `QuerySurface`, 2 s: every control point ends within 1 mm of the same run
/// with every ray cast, the mean point within 10 um (they differ by the cast ring's
/// rounding only), after sliding over 0.5 m.
#[test]
fn a_run_with_the_planar_shortcut_stays_the_cast_run() {
    let tan = 20f32.to_radians().tan();
    let slope = move |x: f32, z: f32| -tan * x + 0.1 * (0.7 * z).sin();
    let field = frf::terrain::heightfield_from_fn(40.0, 40.0, 81, 81, slope).unwrap();
    let world = world_of(vec![ColliderBuilder::new(SharedShape::new(field))]);
    let ground = surface(&world);
    let mut fast = BlobBuilder::new(seed_cap())
        .params(FluidParams::default())
        .position(Vector::new(-3.0, slope(-3.0, 0.2) + 1.0, 0.2))
        .build(&ground)
        .expect("blob builds");
    let mut cast = fast.clone();
    let start = fast.mean_point();
    let (mut pf, mut pc) = (FrfPipeline::new(), FrfPipeline::new());
    let gravity = Vector::new(0.0, -G, 0.0);
    for _ in 0..120 {
        pf.step(&mut fast, &ground, gravity, 1.0 / 60.0);
        pc.step(&mut cast, &Casting(&ground), gravity, 1.0 / 60.0);
    }
    let travel = (fast.mean_point() - start).length();
    let worst = fast
        .control_points()
        .iter()
        .zip(cast.control_points())
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f32::max);
    let mean = (fast.mean_point() - cast.mean_point()).length();
    eprintln!("planar: run: travel {travel:.3} m, points apart {worst:.2e} m, mean {mean:.2e} m");
    assert!(travel > 0.5, "the blob slid {travel} m");
    assert!(worst < 1e-3, "a point {worst} m off the cast run");
    assert!(mean < 1e-5, "mean point {mean} m off the cast run");
}
