//! Fluid query benchmarks (a bench binary, `harness = false`): 100 blobs of the seed's
//! 201-point cap landed on flat ground in a 10 x 10 grid, then
//!
//! 1. point queries ([`FluidQueries::intersect_point`]) at generated points over the scene
//!    (about half of them in the fluid);
//! 2. ray casts ([`FluidQueries::cast_ray`]): straight down, and slanted at 45 degrees across
//!    the scene;
//! 3. box queries ([`FluidQueries::intersect_aabb`]) of a character's size (0.6 x 1.8 x 0.6 m);
//! 4. the index's build, once per step at the first query after it (a step only marks it
//!    stale; a game that never queries never pays for it).
//!
//! Each is timed on this thread's CPU clock (`CLOCK_THREAD_CPUTIME_ID`, so other processes on
//! the core do not count) in batches; the median batch's time per query is reported. The
//! target of issue 15 (at most 1 us per point query with 100 blobs, one core) is judged at the
//! end. `cargo bench --bench query` runs it; `-- --quick` is the CI smoke (few queries,
//! nothing judged).

use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline, FluidQueries, Phase};
use frf::{FluidParams, RestShape};
use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::prelude::*;
use std::sync::Arc;

/// This thread's CPU time so far, ns.
fn cpu_ns() -> u64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    assert!(ok, "no per-thread CPU clock");
    t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Spacing of the blobs' grid, m (the caps are 2 m across and spread a little).
const SPACING: f32 = 2.6;
const SIDE: usize = 10;

/// The scene: flat ground, 100 landed blobs.
fn scene() -> (PhysicsWorld, BlobSet, FluidPipeline) {
    let mut world = PhysicsWorld::default();
    world.insert_collider(
        ColliderBuilder::cuboid(40.0, 1.0, 40.0).translation(Vector::new(0.0, -1.0, 0.0)),
        None,
    );
    let rest = Arc::new(RestShape::cap(1.0, 0.5, 7, 201).expect("seed cap"));
    let mut blobs = BlobSet::new();
    for i in 0..SIDE {
        for k in 0..SIDE {
            let at = Vector::new(grid(i), 0.01, grid(k));
            let b = FluidBlobBuilder::new(rest.clone())
                .params(FluidParams::default())
                .translation(at);
            blobs.insert(b, &mut world).expect("a valid blob");
        }
    }
    let mut fluid = FluidPipeline::new();
    for _ in 0..10 {
        fluid.step(&mut world, &mut blobs);
    }
    assert!(blobs.iter().all(|(_, b)| b.phase() == Phase::Sliding));
    (world, blobs, fluid)
}

fn grid(i: usize) -> f32 {
    (i as f32 - 0.5 * (SIDE - 1) as f32) * SPACING
}

/// A generator of points over the scene (a fixed LCG: the same points every run).
struct Points(u32);
impl Points {
    fn unit(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (self.0 >> 8) as f32 / (1u32 << 24) as f32
    }
    fn next(&mut self) -> Vector {
        let half = 0.5 * SIDE as f32 * SPACING;
        Vector::new(
            -half + 2.0 * half * self.unit(),
            0.3 * self.unit(),
            -half + 2.0 * half * self.unit(),
        )
    }
}

/// ns per call of `query` over `n` generated points, median of `batches` batches; and how
/// many of the calls found fluid.
fn time(batches: usize, n: usize, mut query: impl FnMut(Vector) -> bool) -> (f64, usize) {
    let mut per = Vec::new();
    let mut found = 0;
    for b in 0..batches {
        let mut gen = Points(7 + b as u32);
        let points: Vec<Vector> = (0..n).map(|_| gen.next()).collect();
        found = 0;
        let t = cpu_ns();
        for p in &points {
            found += usize::from(query(*p));
        }
        per.push((cpu_ns() - t) as f64 / n as f64);
    }
    (median(per), found)
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let (batches, n) = if quick { (3, 2_000) } else { (15, 200_000) };
    println!(
        "# frf fluid query benchmarks ({} build, {} blobs)",
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "optimised"
        },
        SIDE * SIDE
    );
    let (world, blobs, mut fluid) = scene();
    if std::env::args().any(|a| a == "--rebuild-only") {
        // For a profiler: the rebuild alone.
        for _ in 0..300 {
            fluid.update_queries(&world, &blobs);
            let _ = fluid.queries().intersect_point(&blobs, Vector::ZERO);
        }
        return;
    }
    let q: FluidQueries = fluid.queries().clone();
    let b = &blobs;
    // Built here, not in the first timed batch.
    let _ = q.intersect_point(b, Vector::ZERO);
    let (point_ns, hits) = time(batches, n, |p| q.intersect_point(b, p).is_some());
    println!(
        "point query: {point_ns:.0} ns median ({} of {n} points in the fluid)",
        hits
    );
    let (down_ns, hits) = time(batches, n, |p| {
        let ray = Ray::new(p + Vector::new(0.0, 5.0, 0.0), -Vector::Y);
        q.cast_ray(b, &ray, 20.0, true).is_some()
    });
    println!("ray straight down: {down_ns:.0} ns median ({hits} of {n} hit)");
    let (slant_ns, hits) = time(batches, n / 10, |p| {
        let d = Vector::new(1.0, -1.0, 0.3).normalize();
        let ray = Ray::new(p + Vector::new(-3.0, 3.0, -0.9), d);
        q.cast_ray(b, &ray, 30.0, true).is_some()
    });
    println!(
        "ray slanted 45 degrees: {slant_ns:.0} ns median ({hits} of {} hit)",
        n / 10
    );
    let (box_ns, hits) = time(batches, n / 10, |p| {
        let half = Vector::new(0.3, 0.9, 0.3);
        !q.intersect_aabb(b, &Aabb::new(p - half, p + half))
            .is_empty()
    });
    println!("box query (0.6 x 1.8 x 0.6 m): {box_ns:.0} ns median ({hits} hit)");
    println!("index: {q:?}");
    let mut rebuild = Vec::new();
    for _ in 0..(if quick { 3 } else { 50 }) {
        let t = cpu_ns();
        fluid.update_queries(&world, &blobs);
        let _ = fluid.queries().intersect_point(&blobs, Vector::ZERO);
        rebuild.push((cpu_ns() - t) as f64 / 1e3);
    }
    println!(
        "index build (once per step, at the first query): {:.0} us median",
        median(rebuild)
    );
    if quick {
        println!("quick run: nothing judged");
        return;
    }
    let limit = 1000.0;
    if point_ns <= limit {
        println!("MET     point query with 100 blobs: {point_ns:.0} ns <= {limit} ns");
    } else {
        println!("MISSED  point query with 100 blobs: {point_ns:.0} ns > {limit} ns");
    }
}
