//! Queries on the fluid (issue 15, item 1): a point's blob, depth and velocity against states
//! the test sets, a ray's hit on a flat pool against the ray-plane closed form, box volumes
//! against area x depth, and the index's answers against a scan of every triangle over
//! generated points.

use crate::common::*;
use frf::rapier::{BlobHandle, BlobSet, FluidBlobBuilder, FluidPipeline, Phase};
use frf::{FluidParams, RestShape};

use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::prelude::*;
use std::sync::Arc;

/// Half the pool's side, m, and its depth at rest, m.
const HALF: f32 = 2.0;
const DEPTH: f32 = 0.4;
/// Grid vertices per side of the pool's mesh.
const N: usize = 17;

fn pool_shape() -> Arc<RestShape> {
    mesa(HALF, DEPTH, N)
}

/// Glue that keeps its shape (no repulsion, very viscous).
fn still_glue() -> FluidParams {
    FluidParams {
        max_repulsion: 0.0,
        density: GLUE_DENSITY,
        viscosity: 1.0e6,
        ..FluidParams::default()
    }
}

/// Pools centred at `centres` on flat ground, landed and stepped a few times.
fn pools(centres: &[Vector]) -> (PhysicsWorld, BlobSet, FluidPipeline, Vec<BlobHandle>) {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let handles = centres
        .iter()
        .map(|c| {
            let b = FluidBlobBuilder::new(pool_shape())
                .params(still_glue())
                .translation(*c + Vector::new(0.0, 0.005, 0.0));
            blobs.insert(b, &mut world).unwrap()
        })
        .collect();
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 6);
    (world, blobs, fluid, handles)
}

/// The pool's top height and bottom height over its flat inside (checked flat first), m.
fn pool_levels(blobs: &BlobSet, h: BlobHandle) -> (f32, f32) {
    let s = blobs[h].sliding().expect("landed");
    let inner = |v: &Vector, c: Vector| (v.x - c.x).abs().max((v.z - c.z).abs()) < HALF * 0.6;
    let c = s.centroid();
    let tops: Vec<f32> = s
        .control_points()
        .iter()
        .zip(s.control_surface())
        .filter(|(p, _)| inner(p, c))
        .map(|(_, v)| v.y)
        .collect();
    let bottoms: Vec<f32> = s
        .control_points()
        .iter()
        .filter(|p| inner(p, c))
        .map(|p| p.y)
        .collect();
    let spread = |v: &[f32]| {
        v.iter().cloned().fold(f32::MIN, f32::max) - v.iter().cloned().fold(f32::MAX, f32::min)
    };
    assert!(tops.len() > 20);
    assert!(
        spread(&tops) < 1e-4,
        "the pool's inside is not flat: {}",
        spread(&tops)
    );
    assert!(spread(&bottoms) < 1e-4);
    (tops[0], bottoms[0])
}

/// Rays on a flat pool whose top is the plane y = h: a ray from (x0, y0, z0) along unit d hits
/// it at t = (y0 - h) / (-d.y) (where the hit lands over the flat inside), with the normal +y
/// facing the ray; rays that point away, end short of the plane or pass beside the pool miss.
#[test]
fn ray_hits_a_flat_pool_where_the_plane_closed_form_says() {
    let (_world, blobs, fluid, h) = pools(&[Vector::ZERO]);
    let (top, _) = pool_levels(&blobs, h[0]);
    assert!((top - DEPTH).abs() < 0.05 * DEPTH, "top {top}");
    let q = fluid.queries();
    let mut checked = 0;
    for (k, tilt) in [0.0f32, 0.3, 0.6, 1.0].iter().enumerate() {
        for az in 0..6 {
            let a = az as f32 * 1.047 + 0.1 * k as f32;
            let d = Vector::new(tilt.sin() * a.cos(), -tilt.cos(), tilt.sin() * a.sin());
            let y0 = 3.0;
            let t = (y0 - top) / -d.y;
            // Start so that the hit lands at (0.3, ., -0.2), inside the flat part.
            let o = Vector::new(0.3, top, -0.2) - d * t;
            let hit = q
                .cast_ray(&blobs, &Ray::new(o, d), 100.0, true)
                .unwrap_or_else(|| panic!("tilt {tilt}, azimuth {az}: missed"));
            assert_eq!(hit.blob, h[0]);
            assert!(
                (hit.time_of_impact - t).abs() < 1e-4,
                "{} vs {t}",
                hit.time_of_impact
            );
            assert!(hit.normal.dot(Vector::Y) > 0.9999, "{:?}", hit.normal);
            assert!(q.cast_ray(&blobs, &Ray::new(o, -d), 100.0, true).is_none());
            assert!(q
                .cast_ray(&blobs, &Ray::new(o, d), t - 0.01, true)
                .is_none());
            checked += 1;
        }
    }
    assert_eq!(checked, 24);
    // Beside the pool: a vertical ray at x = 3 m (the pool ends at 2).
    let beside = Ray::new(Vector::new(HALF + 1.0, 3.0, 0.0), -Vector::Y);
    assert!(q.cast_ray(&blobs, &beside, 100.0, true).is_none());
    // From inside: a solid cast hits at once, a hollow one at the surface above.
    let inside = Ray::new(Vector::new(0.1, 0.5 * top, 0.1), Vector::Y);
    assert_eq!(
        q.cast_ray(&blobs, &inside, 10.0, true)
            .unwrap()
            .time_of_impact,
        0.0
    );
    let up = q.cast_ray(&blobs, &inside, 10.0, false).unwrap();
    assert!((up.time_of_impact - 0.5 * top).abs() < 1e-4);
    assert!(up.normal.dot(Vector::Y) < -0.9999, "faces the origin below");
}

/// A point in the pool: its blob, the column's depth (top - bottom), how far under the
/// surface it is, the velocity the test gave the fluid, and the material's numbers.
#[test]
fn point_query_gives_depth_velocity_and_material_of_a_known_state() {
    let (mut world, mut blobs, mut fluid, h) =
        pools(&[Vector::new(-3.0, 0.0, 0.0), Vector::new(3.0, 0.0, 0.0)]);
    let v = [Vector::new(0.3, 0.0, -0.2), Vector::new(-0.1, 0.0, 0.05)];
    for (k, handle) in h.iter().enumerate() {
        blobs
            .get_mut(*handle)
            .unwrap()
            .sliding_mut()
            .unwrap()
            .set_velocity(v[k]);
    }
    // Velocities changed, not the geometry: the index still holds.
    let q = fluid.queries().clone();
    for (k, handle) in h.iter().enumerate() {
        let (top, bottom) = pool_levels(&blobs, *handle);
        let x = if k == 0 { -3.0 } else { 3.0 };
        for y in [bottom + 1e-3, 0.3 * top, top - 1e-3] {
            let p = q
                .intersect_point(&blobs, Vector::new(x + 0.37, y, 0.21))
                .unwrap_or_else(|| panic!("pool {k}, y = {y}: no fluid"));
            assert_eq!(p.blob, *handle);
            assert_eq!(p.phase, Phase::Sliding);
            assert!(
                (p.depth - (top - bottom)).abs() < 1e-5,
                "{} vs {}",
                p.depth,
                top - bottom
            );
            assert!((p.immersion - (top - y)).abs() < 1e-5);
            assert!((p.surface - top).abs() < 1e-5);
            assert!(
                (p.velocity - v[k]).length() < 1e-5,
                "{:?} vs {:?}",
                p.velocity,
                v[k]
            );
            assert_eq!(p.material.density, GLUE_DENSITY);
            assert_eq!(p.material.viscosity, 1.0e6);
            assert_eq!(p.temperature, None);
        }
        // Above the surface, under the ground, and between the pools: no fluid.
        assert!(q
            .intersect_point(&blobs, Vector::new(x, top + 0.01, 0.0))
            .is_none());
        assert!(q
            .intersect_point(&blobs, Vector::new(x, bottom - 0.01, 0.0))
            .is_none());
    }
    assert!(q
        .intersect_point(&blobs, Vector::new(0.0, 0.1, 0.0))
        .is_none());
    // A removed blob is skipped at once, the index not rebuilt yet.
    blobs.remove(h[0], &mut world);
    assert!(q
        .intersect_point(&blobs, Vector::new(-3.0, 0.1, 0.0))
        .is_none());
    fluid.update_queries(&world, &blobs);
    assert!(fluid
        .queries()
        .intersect_point(&blobs, Vector::new(3.0, 0.1, 0.0))
        .is_some());
}

/// A box over the pool's flat inside holds area x depth of fluid; cut at half the depth it
/// holds half of that; a box beside the pool holds none.
#[test]
fn box_query_volume_is_area_times_depth() {
    let (_world, blobs, fluid, h) = pools(&[Vector::ZERO]);
    let (top, bottom) = pool_levels(&blobs, h[0]);
    let q = fluid.queries();
    let (a, b) = (0.8f32, 0.6f32);
    let whole = Aabb::new(Vector::new(-a, -1.0, -b), Vector::new(a, 2.0, b));
    let found = q.intersect_aabb(&blobs, &whole);
    assert_eq!(found.len(), 1);
    let expected = 4.0 * a * b * (top - bottom);
    assert!(
        (found[0].volume / expected - 1.0).abs() < 1e-3,
        "{} vs {expected}",
        found[0].volume
    );
    let mid = 0.5 * (top + bottom);
    let half = Aabb::new(Vector::new(-a, mid, -b), Vector::new(a, 2.0, b));
    let v = q.intersect_aabb(&blobs, &half)[0].volume;
    assert!((v / (0.5 * expected) - 1.0).abs() < 1e-3, "{v}");
    let beside = Aabb::new(Vector::new(2.5, -1.0, -1.0), Vector::new(4.0, 2.0, 1.0));
    assert!(q.intersect_aabb(&blobs, &beside).is_empty());
}

/// A flying blob is its rigid hull: a point inside it is in the blob with the body's velocity,
/// a ray from above hits the hull's top, and a point beside it is in no fluid.
#[test]
fn flying_blobs_answer_with_their_hull() {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let v = Vector::new(1.0, 0.0, 0.0);
    let h = spawn(
        &mut blobs,
        &mut world,
        FluidParams::default(),
        Vector::new(0.0, 6.0, 0.0),
        v,
    );
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 2);
    assert_eq!(blobs[h].phase(), Phase::Flying);
    let rb = &world.bodies[blobs[h].body().unwrap()];
    let c = rb.center_of_mass();
    let p = fluid
        .queries()
        .intersect_point(&blobs, c)
        .expect("inside the hull");
    assert_eq!((p.blob, p.phase), (h, Phase::Flying));
    assert!((p.velocity - rb.linvel()).length() < 1e-5);
    assert!(
        p.depth > 0.3 && p.depth <= 0.5 + 1e-3,
        "the cap is 0.5 m high: {}",
        p.depth
    );
    let down = Ray::new(c + Vector::new(0.0, 5.0, 0.0), -Vector::Y);
    let hit = fluid
        .queries()
        .cast_ray(&blobs, &down, 100.0, true)
        .unwrap();
    let top = c.y + 5.0 - hit.time_of_impact;
    assert!((top - p.surface).abs() < 1e-3, "{top} vs {}", p.surface);
    assert!(fluid
        .queries()
        .intersect_point(&blobs, c + Vector::new(3.0, 0.0, 0.0))
        .is_none());
}

/// The index answers as a scan of every triangle of every blob does, over 2000 generated
/// points among nine blobs that landed and spread on a bumpy slope (same blob, same surface
/// height to the bit).
#[test]
fn index_agrees_with_a_scan_of_every_triangle() {
    let ground = |x: f32, z: f32| -0.2 * x + 0.15 * (0.7 * z).sin();
    let mut world = world_with_terrain(40.0, ground);
    let mut blobs = BlobSet::new();
    for k in 0..9 {
        let at = Vector::new(
            -4.0 + 2.2 * (k % 3) as f32,
            3.0,
            -2.5 + 2.2 * (k / 3) as f32,
        );
        spawn(
            &mut blobs,
            &mut world,
            FluidParams::default(),
            at,
            Vector::ZERO,
        );
    }
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 90);
    let q = fluid.queries();
    let mut seed = 12345u32;
    let mut rnd = || {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (seed >> 8) as f32 / (1u32 << 24) as f32
    };
    let (mut inside, mut total) = (0, 0);
    for _ in 0..2000 {
        let (x, z) = (-6.0 + 9.0 * rnd(), -5.0 + 9.0 * rnd());
        // From just under the ground to above the thickest fluid.
        let p = Vector::new(x, ground(x, z) - 0.05 + 0.6 * rnd(), z);
        let expected = scan(&blobs, p);
        let got = q
            .intersect_point(&blobs, p)
            .map(|f| (f.blob, f.surface.to_bits()));
        assert_eq!(got, expected, "at {p:?}");
        inside += usize::from(got.is_some());
        total += 1;
    }
    assert!(
        inside > 100 && inside < total,
        "{inside} of {total} in the fluid"
    );
}

/// The brute force: every triangle of every sliding blob, the highest surface over the point.
fn scan(blobs: &BlobSet, p: Vector) -> Option<(BlobHandle, u32)> {
    let mut best: Option<(BlobHandle, f32)> = None;
    for (h, b) in blobs.iter() {
        let s = b.sliding().expect("all landed");
        let (ps, vs) = (s.control_points(), s.control_surface());
        for t in s.rest().triangles() {
            let [a, b2, c] = t.map(|i| i as usize);
            let Some(w) = bary(p, ps[a], ps[b2], ps[c]) else {
                continue;
            };
            let lerp = |f: &[Vector]| f[a] * w[0] + f[b2] * w[1] + f[c] * w[2];
            let (lo, hi) = (lerp(ps).y, lerp(vs).y);
            let (lo, hi) = (lo.min(hi), lo.max(hi));
            if lo <= p.y && p.y <= hi && best.is_none_or(|(_, top)| hi > top) {
                best = Some((h, hi));
            }
            // One triangle per blob, the first over the point (as the index takes it).
            break;
        }
    }
    best.map(|(h, top)| (h, top.to_bits()))
}

/// The same barycentric test as the crate's (horizontal projection, 1e-6 slack).
fn bary(p: Vector, a: Vector, b: Vector, c: Vector) -> Option<[f32; 3]> {
    let det = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
    if det.abs() < 1e-12 {
        return None;
    }
    let u = ((p.x - a.x) * (c.z - a.z) - (c.x - a.x) * (p.z - a.z)) / det;
    let v = ((b.x - a.x) * (p.z - a.z) - (p.x - a.x) * (b.z - a.z)) / det;
    let w = 1.0 - u - v;
    (u >= -1e-6 && v >= -1e-6 && w >= -1e-6).then_some([w, u, v])
}
