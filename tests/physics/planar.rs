//! The ring sampling's planar shortcut (`SlidingSurface::planar_below`): where the ground is
//! provably one plane under a whole sampling ring, the ring's samples are placed on it instead
//! of cast. Its promise is checked ray by ray, where it must not apply (rings across a
//! triangle's edge, a second layer of mesh above the ground), and over whole runs against the
//! same runs with every ray cast.

use crate::common::*;
use frf::*;

/// Any surface with the shortcut off: it answers only `cast_down`, so every ring is cast.
struct Casting<'a>(&'a ParrySurface);

impl SlidingSurface for Casting<'_> {
    fn cast_down(&self, origin: Vector, max_dist: Real) -> Option<SurfaceHit> {
        self.0.cast_down(origin, max_dist)
    }
    fn revision(&self) -> u64 {
        self.0.revision()
    }
}

/// y on the bumpy terrains of these tests, m.
fn bumps(x: Real, z: Real) -> Real {
    (0.7 * x).sin() + 0.3 * (1.3 * z).cos() + 0.05 * x
}

/// The grid of `n` x `n` cells over 16 m under [`bumps`] as a heightfield, and the same
/// triangles as a TriMesh (plus `extra` triangles).
fn terrains(n: usize, extra: &[[Vector; 3]]) -> (ParrySurface, ParrySurface) {
    let field = terrain::heightfield_from_fn(16.0, 16.0, n + 1, n + 1, bumps).expect("heightfield");
    let cell = 16.0 / n as Real;
    let mut vertices = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let (x, z) = (-8.0 + j as Real * cell, -8.0 + i as Real * cell);
            vertices.push(Vector::new(x, bumps(x, z), z));
        }
    }
    let at = |i: usize, j: usize| (i * (n + 1) + j) as u32;
    let mut triangles = Vec::new();
    for i in 0..n {
        for j in 0..n {
            triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    for t in extra {
        let k = vertices.len() as u32;
        vertices.extend_from_slice(t);
        triangles.push([k, k + 1, k + 2]);
    }
    let tm = terrain::trimesh(vertices, triangles).expect("trimesh");
    (hf(field), ParrySurface::trimesh(tm))
}

/// The promise, ray by ray: wherever `planar_below` answers, the downward rays from 40
/// origins at the same height within the radius hit the plane it gave, heights within
/// 1e-5 m and normals within 1e-5 (f32 heights of ~1 m round by ~1e-7 m; the rays' 1e-6
/// tilt moves a hit ~1e-5 m over 11 m of ray on a slope of 1), on a heightfield and on a
/// TriMesh of the same triangles (0.5 m cells), 3000 origins each; and it answers at
/// hundreds of them (a 0.1 m disc fits inside a 0.5 m cell's triangle at ~10 % of points).
#[test]
fn planar_promise_holds_ray_by_ray() {
    let (hf, tm) = terrains(32, &[]);
    let (len, radius) = (11.0, 0.1);
    for (name, s) in [("heightfield", &hf), ("trimesh", &tm)] {
        let mut planar = 0;
        for k in 0..3000u32 {
            let fx = ((k as Real) * 0.618_034).fract();
            let fz = ((k as Real) * 0.754_878).fract();
            let (x, z) = (-7.5 + 15.0 * fx, -7.5 + 15.0 * fz);
            let origin = Vector::new(x, bumps(x, z) + 1.0, z);
            let Some(c) = s.planar_below(origin, len, radius) else {
                continue;
            };
            planar += 1;
            let cast = s.cast_down(origin, len).expect("the centre's own ray");
            assert_eq!(
                cast, c,
                "{name} {origin:?}: planar_below's hit is cast_down's"
            );
            for m in 0..40 {
                let a = m as Real * 2.4;
                let r = radius * ((m as Real + 0.5) / 40.0).sqrt();
                let o = origin + Vector::new(r * a.cos(), 0.0, r * a.sin());
                let hit = s.cast_down(o, len).expect("a ray over the plane hits");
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
        eprintln!("{name}: planar at {planar} of 3000 origins");
        assert!(planar > 200, "{name}: planar at only {planar} origins");
    }
}

/// Where the shortcut must not apply: a ring across a triangle's edge (the disc's centre within
/// 0.02 m of a cell's side or diagonal: two planes under it), over a heightfield's border, and
/// under a second layer of mesh (a small roof triangle 0.5 m above the mesh ground, which
/// the rays from above meet first), and for a ring wider than any triangle: `planar_below`
/// answers `None` at every such origin.
#[test]
fn planar_refused_across_edges_and_under_a_roof() {
    let roof = [
        Vector::new(1.0, bumps(1.2, 1.2) + 0.5, 1.0),
        Vector::new(1.6, bumps(1.2, 1.2) + 0.5, 1.0),
        Vector::new(1.0, bumps(1.2, 1.2) + 0.5, 1.6),
    ];
    let (hf, tm) = terrains(32, &[roof]);
    let (len, radius) = (11.0, 0.1);
    let mut checked = 0;
    for k in 0..500u32 {
        // Within 0.02 m of a grid line x = const, the edge of two cells in both terrains; and
        // of the cells' diagonals, which the two split differently: the heightfield from
        // (x0 + 0.5, z0) to (x0, z0 + 0.5), the mesh from (x0, z0) to (x0 + 0.5, z0 + 0.5).
        let (i, j) = ((k * 7) % 30 + 1, (k * 13) % 30 + 1);
        let (x0, z0) = (-8.0 + 0.5 * j as Real, -8.0 + 0.5 * i as Real);
        let t = 0.1 + 0.4 * ((k as Real) * 0.618_034).fract();
        let off = 0.02 * (((k as Real) * 0.754_878).fract() - 0.5);
        let at = |x: Real, z: Real| Vector::new(x, bumps(x, z) + 1.0, z);
        for (name, s, origin) in [
            ("heightfield", &hf, at(x0 + off, z0 + t)),
            ("trimesh", &tm, at(x0 + off, z0 + t)),
            ("heightfield", &hf, at(x0 + 0.5 - t + off, z0 + t)),
            ("trimesh", &tm, at(x0 + t + off, z0 + t)),
        ] {
            assert!(
                s.planar_below(origin, len, radius).is_none(),
                "{name}: planar across an edge at {origin:?}"
            );
            checked += 1;
        }
    }
    // Under the roof, whose one triangle the rays meet first.
    let under = Vector::new(1.15, bumps(1.15, 1.15) + 2.0, 1.15);
    assert!(tm.cast_down(under, 11.0).unwrap().point.y > bumps(1.15, 1.15) + 0.4);
    for o in [
        under,
        Vector::new(1.05, under.y, 1.45),
        Vector::new(0.95, under.y, 1.2),
    ] {
        assert!(
            tm.planar_below(o, len, radius).is_none(),
            "planar under the roof at {o:?}"
        );
    }
    // A ring wider than any triangle (0.2 m; the cells' triangles hold discs of 0.146 m).
    for k in 0..200u32 {
        let x = -7.0 + 14.0 * ((k as Real) * 0.618_034).fract();
        let z = -7.0 + 14.0 * ((k as Real) * 0.754_878).fract();
        let o = Vector::new(x, bumps(x, z) + 1.0, z);
        assert!(
            tm.planar_below(o, len, 0.2).is_none(),
            "a 0.2 m ring planar at {o:?}"
        );
        assert!(
            hf.planar_below(o, len, 0.2).is_none(),
            "a 0.2 m ring planar at {o:?}"
        );
    }
    // Over the border of the heightfield, half the ring finds nothing.
    let border = Vector::new(7.95, bumps(7.95, 0.3) + 1.0, 0.3);
    assert!(hf.planar_below(border, len, radius).is_none());
    assert_eq!(checked, 2000);
}

/// Whole runs agree with the shortcut on and off: the seed blob sliding 4 s (0.66 m) over the
/// bumpy heightfield and the same TriMesh with 2 m cells (0.05 m rings: the shortcut at most
/// points) ends with every control point within 1 mm of the same run with every ray cast,
/// the mean point within 10 um and the SV vertices within 1 cm (the runs differ only by the
/// cast ring's rounding, ~1e-7 m a sample, which the steps carry on; the blob piles up 4.4 m
/// thick in a hollow, where the SV rebuild magnifies the points' differences ~15 times).
#[test]
fn runs_agree_with_the_shortcut_off() {
    let (hf, tm) = terrains(8, &[]);
    for (name, ground) in [("heightfield", hf), ("trimesh", tm)] {
        let start = Vector::new(-2.0, 0.0, 0.5);
        let mut fast = blob_on(&ground, FluidParams::default(), start);
        let mut cast = fast.clone();
        let (mut pf, mut pc) = (FrfPipeline::new(), FrfPipeline::new());
        let c0 = fast.mean_point();
        for _ in 0..240 {
            pf.step(&mut fast, &ground, G, DT);
            pc.step(&mut cast, &Casting(&ground), G, DT);
        }
        assert_finite(&fast);
        let travel = (fast.mean_point() - c0).length();
        let worst = max_move(fast.control_points(), cast.control_points());
        let mean = (fast.mean_point() - cast.mean_point()).length();
        let sv = max_move(fast.surface_vertices(), cast.surface_vertices());
        eprintln!(
            "{name}: travel {travel:.3} m; apart: points {worst:.2e} m, mean {mean:.2e} m, \
             SV {sv:.2e} m, centroids {:.2e} m",
            (fast.centroid() - cast.centroid()).length()
        );
        assert!(travel > 0.3, "{name}: the blob barely moved ({travel} m)");
        assert!(worst < 1e-3, "{name}: a point {worst} m off the cast run");
        assert!(mean < 1e-5, "{name}: mean point {mean} m off the cast run");
        assert!(sv < 1e-2, "{name}: an SV vertex {sv} m off the cast run");
    }
}
