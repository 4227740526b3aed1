//! The fluid's acceleration structure for queries, in two levels: a sparse grid over the
//! horizontal plane holding each sliding blob's box, and in each blob a dense grid of its SC
//! triangles (with the fluid's top over them), both built in linear time (counting, no sort
//! of triangles), at the first query after a step. The flying blobs' hulls are kept as the
//! step left them. Everything is laid out in handle order, so every query visits its
//! candidates in the same order on every run.

use super::blob_set::{BlobHandle, BlobSet};
use super::coupling::barycentric;
use super::fluid_blob::State;
use crate::blob::Blob;
use crate::math::{Pose, Real, Vector};
use rapier3d::parry::shape::SharedShape;
use rapier3d::prelude::{ColliderSet, RigidBodySet};

/// One flying blob as the index saw it: its hull, pose and rigid motion.
#[derive(Clone)]
pub(super) struct FlyingHull {
    pub blob: BlobHandle,
    pub shape: SharedShape,
    pub pose: Pose,
    pub linvel: Vector,
    pub angvel: Vector,
    pub centre: Vector,
    pub mins: Vector,
    pub maxs: Vector,
}

/// The flying blobs' hulls as they are now, in handle order.
pub(super) fn flying_hulls(
    blobs: &BlobSet,
    bodies: &RigidBodySet,
    colliders: &ColliderSet,
    out: &mut Vec<FlyingHull>,
) {
    out.clear();
    for (handle, b) in blobs.iter() {
        let State::Flying { body, collider } = &b.state else {
            continue;
        };
        let (Some(rb), Some(co)) = (bodies.get(*body), colliders.get(*collider)) else {
            continue;
        };
        let aabb = co.compute_aabb();
        if !(aabb.mins.is_finite() && aabb.maxs.is_finite()) {
            continue;
        }
        out.push(FlyingHull {
            blob: handle,
            shape: co.shared_shape().clone(),
            pose: *co.position(),
            linvel: rb.linvel(),
            angvel: rb.angvel(),
            centre: rb.center_of_mass(),
            mins: aabb.mins,
            maxs: aabb.maxs,
        });
    }
}

/// A dense grid over one blob's footprint: cell (i, k) holds `items[start[c]..start[c + 1]]`
/// with `c = i * nz + k`, triangle indices in increasing order.
#[derive(Debug, Clone, Default)]
pub(super) struct LocalGrid {
    /// The grid's corner (x, z), m.
    pub origin: (Real, Real),
    pub cell: Real,
    pub nx: i32,
    pub nz: i32,
    start: Vec<u32>,
    items: Vec<u32>,
}

/// One sliding blob's place in the index.
#[derive(Debug, Clone)]
pub(super) struct Indexed {
    pub blob: BlobHandle,
    /// Its fluid's box (bottom and top), m.
    pub mins: Vector,
    pub maxs: Vector,
    pub grid: LocalGrid,
}

/// The index. `top` holds `(cell key, slot in sliding)` over cells of `top_cell` m, sorted.
#[derive(Clone, Default)]
pub(super) struct FluidIndex {
    pub top_cell: Real,
    pub top: Vec<(u64, u32)>,
    pub sliding: Vec<Indexed>,
    /// The box of every sliding blob, m (`None`: none).
    pub bounds: Option<(Vector, Vector)>,
}

/// A blob's grid has at most this many cells per triangle (a blob spread thin over a wide
/// area gets coarser cells instead of a huge grid).
const CELLS_PER_TRIANGLE: usize = 4;
/// How far a triangle's box is grown for the grid, m: the barycentric test's slack lets a
/// point a hair outside in.
const EDGE_PAD: Real = 1e-4;

/// The cell coordinate of `v` (m) in cells of `cell` m from `origin`, clamped to 32 bits.
pub(super) fn cell_coord(v: Real, origin: Real, cell: Real) -> i32 {
    let c = ((v - origin) / cell).floor();
    if c.is_nan() {
        return 0;
    }
    c.clamp(i32::MIN as Real, i32::MAX as Real) as i32
}

/// The key of top cell (i, k), ordered like (i, k).
pub(super) fn key(i: i32, k: i32) -> u64 {
    let flip = |c: i32| (c as u32) ^ 0x8000_0000;
    (u64::from(flip(i)) << 32) | u64::from(flip(k))
}

/// The six corners of a triangle's fluid: its SC points then the top over each.
pub(super) fn prism(blob: &Blob, t: [u32; 3]) -> Option<[Vector; 6]> {
    let (p, v) = (blob.control_points(), blob.control_surface());
    let [a, b, c] = t.map(|i| i as usize);
    if a.max(b).max(c) >= p.len().min(v.len()) {
        return None;
    }
    Some([p[a], p[b], p[c], v[a], v[b], v[c]])
}

fn bounds_of(c: &[Vector]) -> (Vector, Vector) {
    c.iter()
        .fold((c[0], c[0]), |(l, h), p| (l.min(*p), h.max(*p)))
}

/// The fluid column of a sliding blob's triangle over (x, z): bottom and top heights (m), the
/// velocity (m/s, interpolated from the control points'), if (x, z) is over the triangle.
pub(super) fn column(blob: &Blob, t: [u32; 3], x: Real, z: Real) -> Option<(Real, Real, Vector)> {
    let (p, v, h) = (
        blob.control_points(),
        blob.control_surface(),
        blob.velocities(),
    );
    let idx = t.map(|i| i as usize);
    if idx
        .iter()
        .any(|&i| i >= p.len() || i >= v.len() || i >= h.len())
    {
        return None;
    }
    let w = barycentric(x, z, p[idx[0]], p[idx[1]], p[idx[2]])?;
    let lerp = |f: &[Vector]| f[idx[0]] * w[0] + f[idx[1]] * w[1] + f[idx[2]] * w[2];
    let (bottom, top) = (lerp(p).y, lerp(v).y);
    Some((bottom.min(top), bottom.max(top), lerp(h)))
}

impl LocalGrid {
    /// The grid of a blob's triangles (`boxes`: each one's horizontal box, m).
    fn build(boxes: &[(Vector, Vector)], lo: Vector, hi: Vector) -> Self {
        let mut sizes: Vec<Real> = boxes
            .iter()
            .map(|(l, h)| (h.x - l.x).max(h.z - l.z))
            .collect();
        let (w, d) = ((hi.x - lo.x).max(1e-3), (hi.z - lo.z).max(1e-3));
        // A cell about the median triangle's size, so a point meets a handful of triangles;
        // no finer than the cap on the cell count allows.
        let mid = sizes.len() / 2;
        let median = if sizes.is_empty() {
            1.0
        } else {
            *sizes.select_nth_unstable_by(mid, Real::total_cmp).1
        };
        let max_cells = (CELLS_PER_TRIANGLE * boxes.len()).max(1) as Real;
        let cell = median.max((w * d / max_cells).sqrt()).max(1e-3);
        let nx = ((w / cell).floor() as i32 + 1).max(1);
        let nz = ((d / cell).floor() as i32 + 1).max(1);
        // Each triangle's cell range, once: (x - origin) / cell truncated (never negative
        // here; the pad covers the rounding against the queries' floor).
        let inv = 1.0 / cell;
        let at = |v: Real, o: Real, n: i32| ((((v - o) * inv).max(0.0)) as i32).min(n - 1);
        let ranges: Vec<[i32; 4]> = boxes
            .iter()
            .map(|(l, h)| {
                [
                    at(l.x - EDGE_PAD, lo.x, nx),
                    at(h.x + EDGE_PAD, lo.x, nx),
                    at(l.z - EDGE_PAD, lo.z, nz),
                    at(h.z + EDGE_PAD, lo.z, nz),
                ]
            })
            .collect();
        // Counting sort: counts, prefix sums, then each triangle in order into its cells.
        let n = (nx * nz) as usize;
        let mut start = vec![0u32; n + 1];
        for &[i0, i1, k0, k1] in &ranges {
            for i in i0..=i1 {
                for k in k0..=k1 {
                    start[(i * nz + k) as usize + 1] += 1;
                }
            }
        }
        for c in 0..n {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; start[n] as usize];
        for (t, &[i0, i1, k0, k1]) in ranges.iter().enumerate() {
            for i in i0..=i1 {
                for k in k0..=k1 {
                    let c = (i * nz + k) as usize;
                    items[fill[c] as usize] = t as u32;
                    fill[c] += 1;
                }
            }
        }
        LocalGrid {
            origin: (lo.x, lo.z),
            cell,
            nx,
            nz,
            start,
            items,
        }
    }

    /// How many (cell, triangle) entries it holds.
    pub fn entries(&self) -> usize {
        self.items.len()
    }

    /// The triangles of cell (i, k) (empty outside the grid).
    pub fn triangles(&self, i: i32, k: i32) -> &[u32] {
        if i < 0 || k < 0 || i >= self.nx || k >= self.nz {
            return &[];
        }
        let c = (i * self.nz + k) as usize;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// The triangles over (x, z).
    pub fn at(&self, x: Real, z: Real) -> &[u32] {
        let (ox, oz) = self.origin;
        self.triangles(cell_coord(x, ox, self.cell), cell_coord(z, oz, self.cell))
    }
}

impl FluidIndex {
    /// The index of the sliding blobs now, in handle order. A blob with non-finite geometry
    /// is left out (queries never return NaN).
    pub fn build(blobs: &BlobSet) -> Self {
        let mut ix = FluidIndex::default();
        let mut boxes: Vec<(Vector, Vector)> = Vec::new();
        for (handle, b) in blobs.iter() {
            let State::Sliding(s) = &b.state else {
                continue;
            };
            boxes.clear();
            for t in s.rest().triangles() {
                match prism(s, *t) {
                    Some(c) => boxes.push(bounds_of(&c)),
                    None => boxes.push((Vector::NAN, Vector::NAN)),
                }
            }
            let finite = boxes.iter().all(|b| b.0.is_finite() && b.1.is_finite());
            let Some(first) = boxes.first().filter(|_| finite) else {
                continue;
            };
            let (lo, hi) = boxes
                .iter()
                .fold(*first, |(l, h), b| (l.min(b.0), h.max(b.1)));
            ix.sliding.push(Indexed {
                blob: handle,
                mins: lo,
                maxs: hi,
                grid: LocalGrid::build(&boxes, lo, hi),
            });
        }
        // Top cells as large as the largest blob, so a blob's box covers at most 2 x 2.
        ix.top_cell = ix
            .sliding
            .iter()
            .map(|s| (s.maxs.x - s.mins.x).max(s.maxs.z - s.mins.z))
            .fold(1e-3, Real::max);
        for (slot, s) in ix.sliding.iter().enumerate() {
            let c = ix.top_cell;
            for i in cell_coord(s.mins.x, 0.0, c)..=cell_coord(s.maxs.x, 0.0, c) {
                for k in cell_coord(s.mins.z, 0.0, c)..=cell_coord(s.maxs.z, 0.0, c) {
                    ix.top.push((key(i, k), slot as u32));
                }
            }
        }
        // Stable: within a cell, the slots stay in handle order.
        ix.top.sort_by_key(|e| e.0);
        for s in &ix.sliding {
            ix.bounds = Some(match ix.bounds {
                Some((l, h)) => (l.min(s.mins), h.max(s.maxs)),
                None => (s.mins, s.maxs),
            });
        }
        ix
    }

    /// The sliding blobs (slots, in handle order) whose top cell is (i, k).
    pub fn top_slots(&self, i: i32, k: i32) -> impl Iterator<Item = u32> + '_ {
        let key = key(i, k);
        let start = self.top.partition_point(|e| e.0 < key);
        self.top[start..]
            .iter()
            .take_while(move |e| e.0 == key)
            .map(|e| e.1)
    }
}
