//! Validation of the calibrated model (`model = calibrated`) against closed-form results of
//! lubrication theory, one module per result. Each test states its physics, its scene and its
//! tolerance; `docs/CALIBRATED.md` records the numbers measured.

mod bingham;
mod film;
mod huppert;
mod inertia;
mod presets;
mod steps;
#[cfg(feature = "rapier")]
mod stokes;

use frf::{Blob, FrfPipeline, RestShape, SlidingSurface, Vector};

pub const G: f32 = 9.81;

pub fn gravity() -> Vector {
    Vector::new(0.0, -G, 0.0)
}

/// The seed-like cap of radius 1 m and height 0.5 m (1 m^3) with `n` points, its rings
/// holding points in proportion to their radius (the seed's 201 points are 7 rings).
pub fn cap(n: usize) -> RestShape {
    let rings = ((n as f64 / 4.1).sqrt().round() as usize).max(3);
    RestShape::cap(1.0, 0.5, rings, n).unwrap()
}

/// A flat-topped sheet `lx` by `lz` m on a square lattice of spacing `s`, `h0` m thick, its
/// rim vertices at zero thickness (a rest mesh needs a base plane through its lowest vertex).
pub fn sheet(lx: f32, lz: f32, s: f32, h0: f32) -> RestShape {
    let nx = (lx / s).round() as usize + 1;
    let nz = (lz / s).round() as usize + 1;
    let mut pos = Vec::with_capacity(nx * nz);
    for a in 0..nx {
        for b in 0..nz {
            let rim = a == 0 || b == 0 || a == nx - 1 || b == nz - 1;
            pos.push(Vector::new(
                a as f32 * s,
                if rim { 0.0 } else { h0 },
                b as f32 * s,
            ));
        }
    }
    let k = |a: usize, b: usize| (a * nz + b) as u32;
    let mut tris = Vec::new();
    for a in 0..nx - 1 {
        for b in 0..nz - 1 {
            tris.push([k(a, b), k(a + 1, b), k(a + 1, b + 1)]);
            tris.push([k(a, b), k(a + 1, b + 1), k(a, b + 1)]);
        }
    }
    RestShape::from_mesh(&pos, &tris, None).unwrap()
}

/// Steps `blob` through `frames` frames of `dt` and returns the most sub-steps one took.
pub fn run(
    pipeline: &mut FrfPipeline,
    blob: &mut Blob,
    ground: &dyn SlidingSurface,
    dt: f32,
    frames: usize,
) -> u32 {
    let mut most = 0;
    for _ in 0..frames {
        let s = pipeline.step(blob, ground, gravity(), dt);
        assert_eq!(s.dropped_time, 0.0, "a frame ran out of sub-steps");
        most = most.max(s.substeps);
    }
    assert_finite(blob);
    most
}

/// Nothing non-finite, and the blob still active.
pub fn assert_finite(blob: &Blob) {
    assert_eq!(*blob.status(), frf::BlobStatus::Active);
    for v in blob
        .control_points()
        .iter()
        .chain(blob.velocities())
        .chain(blob.surface_vertices())
    {
        assert!(v.is_finite(), "{v:?}");
    }
    assert!(blob.volume().is_finite());
}

/// The number of SC triangles turned over (seen from above) since the rest mesh.
pub fn folded(blob: &Blob) -> usize {
    let p = blob.control_points();
    blob.triangles()
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|i| p[i as usize]);
            (b - a).cross(c - a).y <= 0.0
        })
        .count()
}

/// Least-squares slope and intercept of `y` on `x`.
pub fn fit_line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}
