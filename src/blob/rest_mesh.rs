//! The rest mesh's checks and measures, for [`super::rest_shape::RestShape`]: whether it is a
//! cap, its orientation and rim, how its SV vertices sit over the control triangles, and its
//! points' spacing.

use super::rest_shape::SurfaceDriver;
use crate::error::SetupError;
use crate::math::{Real, Vector};

/// The sizes `generate::cap_mesh` accepts.
pub(super) fn check_cap(
    radius: Real,
    height: Real,
    rings: usize,
    vertex_count: usize,
) -> Result<(), SetupError> {
    let positive = |x: Real| x > 0.0 && x.is_finite();
    if positive(radius) && positive(height) && crate::generate::cap_fits(rings, vertex_count) {
        Ok(())
    } else {
        Err(SetupError::CapSize {
            radius,
            height,
            rings,
            vertex_count,
        })
    }
}

/// The rest frame's origin: the lowest vertex's height, the footprint's centre.
pub(super) fn frame(positions: &[Vector]) -> Vector {
    let y0 = positions
        .iter()
        .map(|p| p.y)
        .fold(Real::INFINITY, Real::min);
    let (mut lo, mut hi) = (
        Vector::splat(Real::INFINITY),
        Vector::splat(-Real::INFINITY),
    );
    for p in positions {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    Vector::new(0.5 * (lo.x + hi.x), y0, 0.5 * (lo.z + hi.z))
}

/// Barycentric coordinates of (x, z) in the triangle (a, b, c) seen from above, in f64 so a
/// vertex on an edge comes out on it.
fn barycentric(q: Vector, a: Vector, b: Vector, c: Vector) -> [f64; 3] {
    let (ax, az) = (a.x as f64, a.z as f64);
    let (e1, e2) = (
        (b.x as f64 - ax, b.z as f64 - az),
        (c.x as f64 - ax, c.z as f64 - az),
    );
    let d = (q.x as f64 - ax, q.z as f64 - az);
    let det = e1.0 * e2.1 - e1.1 * e2.0;
    let u = (d.0 * e2.1 - d.1 * e2.0) / det;
    let v = (e1.0 * d.1 - e1.1 * d.0) / det;
    [1.0 - u - v, u, v]
}

/// Horizontal distance from q to the segment a-b.
fn segment_distance(q: Vector, a: Vector, b: Vector) -> Real {
    let (ab, aq) = (
        Vector::new(b.x - a.x, 0.0, b.z - a.z),
        Vector::new(q.x - a.x, 0.0, q.z - a.z),
    );
    let t = (aq.dot(ab) / ab.length_squared().max(Real::MIN_POSITIVE)).clamp(0.0, 1.0);
    (aq - ab * t).length()
}

/// For every point `q` (projected), the triangle of `tris` over `base` it follows: the one
/// containing it (the most interior, for a point on an edge; the lowest index on a tie), or,
/// outside them all, the nearest (its distance in [`SurfaceDriver::outside`]). Triangles are
/// bucketed on a grid of their bounds, so this is about linear in the points.
/// The first vertex of `mesh` (located in the other mesh's triangles) farther outside the other
/// footprint than `limit` (m), as an error naming it.
pub(super) fn footprint_within(
    located: &[SurfaceDriver],
    limit: Real,
    mesh: &'static str,
) -> Result<(), SetupError> {
    match located.iter().position(|d| d.outside > limit) {
        Some(vertex) => Err(SetupError::FootprintMismatch {
            mesh,
            vertex,
            distance: located[vertex].outside,
            limit,
        }),
        None => Ok(()),
    }
}

pub(super) fn locate(points: &[Vector], base: &[Vector], tris: &[[u32; 3]]) -> Vec<SurfaceDriver> {
    let (mut lo, mut hi) = (
        Vector::splat(Real::INFINITY),
        Vector::splat(-Real::INFINITY),
    );
    for p in base {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let cells = (tris.len() as f64).sqrt().ceil().max(1.0) as usize;
    let size = ((hi.x - lo.x).max(hi.z - lo.z) / cells as Real).max(1e-6);
    let cell_of = |x: Real, z: Real| {
        let i = (((x - lo.x) / size).floor().max(0.0) as usize).min(cells - 1);
        let j = (((z - lo.z) / size).floor().max(0.0) as usize).min(cells - 1);
        (i, j)
    };
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); cells * cells];
    for (t, tri) in tris.iter().enumerate() {
        let [a, b, c] = tri.map(|i| base[i as usize]);
        let (i0, j0) = cell_of(a.x.min(b.x).min(c.x), a.z.min(b.z).min(c.z));
        let (i1, j1) = cell_of(a.x.max(b.x).max(c.x), a.z.max(b.z).max(c.z));
        for i in i0..=i1 {
            for j in j0..=j1 {
                grid[i * cells + j].push(t as u32);
            }
        }
    }
    let driver = |t: usize, w: [f64; 3], outside: Real| SurfaceDriver {
        points: tris[t],
        weights: w.map(|x| x as Real),
        outside,
    };
    points
        .iter()
        .map(|&q| {
            let (i, j) = cell_of(q.x, q.z);
            let mut best: Option<(usize, [f64; 3])> = None;
            for &t in &grid[i * cells + j] {
                let t = t as usize;
                let [a, b, c] = tris[t].map(|k| base[k as usize]);
                let w = barycentric(q, a, b, c);
                let inner = w[0].min(w[1]).min(w[2]);
                if inner >= -1e-9 && best.is_none_or(|(_, bw)| inner > bw[0].min(bw[1]).min(bw[2]))
                {
                    best = Some((t, w));
                }
            }
            if let Some((t, w)) = best {
                return driver(t, w, 0.0);
            }
            // Outside the footprint: the nearest triangle, by its edges' distance.
            let (mut t_best, mut d_best) = (0, Real::INFINITY);
            for (t, tri) in tris.iter().enumerate() {
                let [a, b, c] = tri.map(|k| base[k as usize]);
                let d = segment_distance(q, a, b)
                    .min(segment_distance(q, b, c))
                    .min(segment_distance(q, c, a));
                if d < d_best {
                    (t_best, d_best) = (t, d);
                }
            }
            let [a, b, c] = tris[t_best].map(|k| base[k as usize]);
            driver(t_best, barycentric(q, a, b, c), d_best)
        })
        .collect()
}

pub(super) fn check_distinct_projections(base: &[Vector], tol: Real) -> Result<(), SetupError> {
    let mut order: Vec<usize> = (0..base.len()).collect();
    order.sort_by(|&a, &b| base[a].x.total_cmp(&base[b].x).then(a.cmp(&b)));
    for (k, &a) in order.iter().enumerate() {
        for &b in &order[k + 1..] {
            if base[b].x - base[a].x > tol {
                break;
            }
            if (base[b].z - base[a].z).abs() <= tol {
                let (a, b) = (a.min(b), a.max(b));
                return Err(SetupError::CoincidentProjection {
                    a,
                    b,
                    x: base[a].x,
                    z: base[a].z,
                });
            }
        }
    }
    Ok(())
}

/// Every triangle must face the same way seen from above; returns them counter-clockwise.
pub(super) fn orient_upwards(
    vertices: &[Vector],
    triangles: &[[u32; 3]],
) -> Result<Vec<[u32; 3]>, SetupError> {
    let up_y = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| vertices[i as usize]);
        let n = (b - a).cross(c - a);
        (n.y, n.length())
    };
    let positive = triangles.iter().filter(|t| up_y(t).0 > 0.0).count();
    let flip = positive * 2 < triangles.len();
    let mut out = Vec::with_capacity(triangles.len());
    for (i, t) in triangles.iter().enumerate() {
        let (ny, len) = up_y(t);
        if ny.abs() <= 1e-9 * len.max(Real::MIN_POSITIVE) || len == 0.0 {
            return Err(SetupError::Vertical {
                triangle: i,
                vertices: *t,
            });
        }
        if (ny > 0.0) == flip {
            return Err(SetupError::Folded {
                triangle: i,
                vertices: *t,
            });
        }
        out.push(if flip { [t[0], t[2], t[1]] } else { *t });
    }
    Ok(out)
}

/// Directed edges whose reverse is in no triangle, sorted: a mesh's outline (a rest shape's
/// footprint, a flow's rim).
pub(crate) fn boundary_edges(triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let mut edges: Vec<[u32; 2]> = triangles
        .iter()
        .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
        .collect();
    edges.sort_unstable();
    edges
        .iter()
        .filter(|e| edges.binary_search(&[e[1], e[0]]).is_err())
        .copied()
        .collect()
}

/// (smallest pair distance, mean nearest-neighbour distance), by a sweep along x.
pub(super) fn nearest_neighbour_stats(p: &[Vector]) -> (Real, Real) {
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p[a].x.total_cmp(&p[b].x).then(a.cmp(&b)));
    let mut min_all = Real::INFINITY;
    let mut sum = 0.0f64;
    for k in 0..order.len() {
        let a = order[k];
        let mut best = Real::INFINITY;
        for &b in order[k + 1..].iter() {
            if p[b].x - p[a].x >= best {
                break;
            }
            best = best.min(p[a].distance(p[b]));
        }
        for &b in order[..k].iter().rev() {
            if p[a].x - p[b].x >= best {
                break;
            }
            best = best.min(p[a].distance(p[b]));
        }
        min_all = min_all.min(best);
        sum += best as f64;
    }
    (min_all, (sum / p.len() as f64) as Real)
}
