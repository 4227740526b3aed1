//! Point, ray and box queries on the fluid of a [`BlobSet`], answered from the index the
//! pipeline's last stage builds ([`FluidPipeline::queries`]): which blob, how deep, how fast,
//! of what, and where a ray meets the fluid's surface. The fluid of a sliding blob is the
//! column between its control points P (on the ground) and the visible surface over them,
//! interpolated in SC's triangles; a flying blob's is its rigid hull.
//!
//! [`FluidPipeline::queries`]: super::FluidPipeline::queries

use super::blob_set::{BlobHandle, BlobSet};
use super::fluid_blob::{Phase, State};
use super::fluid_index::{cell_coord, column, flying_hulls, prism, FluidIndex, FlyingHull};
use crate::materials::MaterialProperties;
use crate::math::{Real, Vector, UP};
use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::parry::query::Ray;
use rapier3d::prelude::{ColliderSet, RigidBodySet};
use std::sync::OnceLock;

/// The fluid at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidPoint {
    /// The blob the point is in.
    pub blob: BlobHandle,
    /// Flying (its rigid hull) or sliding (its column on the ground).
    pub phase: Phase,
    /// The fluid's depth over the point's horizontal position: its column from the bottom
    /// (the ground under a sliding blob) to its surface, m.
    pub depth: Real,
    /// How far under the fluid's surface the point is, m (0 at the surface, `depth` at the
    /// bottom).
    pub immersion: Real,
    /// The height of the fluid's surface over the point, m.
    pub surface: Real,
    /// The fluid's velocity there, m/s: the control points' interpolated (the column's mean
    /// velocity), or the flying body's rigid motion at the point.
    pub velocity: Vector,
    /// The blob's density (kg/m^3), viscosity (Pa s) and yield stress (Pa).
    pub material: MaterialProperties,
    /// The fluid's temperature, K: `None` until the model carries heat.
    pub temperature: Option<Real>,
}

/// Where a ray first meets the fluid's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidRayHit {
    /// The blob hit.
    pub blob: BlobHandle,
    /// The ray's parameter at the hit (`ray.point_at(time_of_impact)`; m for a unit
    /// direction). 0 when a solid cast starts inside the fluid.
    pub time_of_impact: Real,
    /// The surface's unit normal there, facing the ray's origin.
    pub normal: Vector,
    /// The fluid's velocity at the hit, m/s.
    pub velocity: Vector,
}

/// The fluid of one blob inside a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidInBox {
    /// The blob.
    pub blob: BlobHandle,
    /// The volume of its fluid inside the box, m^3 (sampled on a grid over the box's
    /// footprint as fine as the index's cells, at most 64 x 64 samples).
    pub volume: Real,
}

/// The fluid of a [`BlobSet`] as queries see it: an acceleration structure over every blob,
/// rebuilt at the end of each [`super::FluidPipeline::step`] (or by
/// [`FluidQueries::update`] after blobs were inserted or removed between steps). Queries take
/// the set they were built from; a blob removed since is skipped, one inserted since is not
/// seen until the next update.
#[derive(Clone, Default)]
pub struct FluidQueries {
    flying: Vec<FlyingHull>,
    /// The sliding blobs' index, built at the first query after an update (a game that does
    /// not query pays nothing for it).
    index: OnceLock<FluidIndex>,
}

impl std::fmt::Debug for FluidQueries {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let ix = self.index.get();
        f.debug_struct("FluidQueries")
            .field("flying", &self.flying.len())
            .field("sliding", &ix.map(|ix| ix.sliding.len()))
            .field("top_cell", &ix.map(|ix| ix.top_cell))
            .field(
                "cells",
                &ix.map(|ix| {
                    ix.sliding
                        .iter()
                        .map(|s| s.grid.nx * s.grid.nz)
                        .sum::<i32>()
                }),
            )
            .field(
                "entries",
                &ix.map(|ix| ix.sliding.iter().map(|s| s.grid.entries()).sum::<usize>()),
            )
            .finish()
    }
}

/// Most grid cells a ray visits in one grid before giving up (a ray is clipped to the fluid's
/// box first, so only a degenerate index reaches this).
const MAX_RAY_CELLS: usize = 1 << 20;
/// How far boxes are grown for the point and ray tests, m (the triangles' own slack).
const PAD: Real = 1e-4;
/// Most samples per side of a box query.
const MAX_BOX_SAMPLES: usize = 64;

impl FluidQueries {
    /// Takes the blobs as they are now: the flying bodies' hulls at once, the sliding blobs'
    /// index at the next query.
    pub fn update(&mut self, blobs: &BlobSet, bodies: &RigidBodySet, colliders: &ColliderSet) {
        flying_hulls(blobs, bodies, colliders, &mut self.flying);
        self.index = OnceLock::new();
    }

    /// The sliding blobs' index, built now if this is the first query since the update.
    fn index(&self, blobs: &BlobSet) -> &FluidIndex {
        self.index.get_or_init(|| FluidIndex::build(blobs))
    }

    /// The fluid containing `point` (m), if any: where blobs overlap, the one whose surface
    /// is highest there (then the lowest handle).
    pub fn intersect_point(&self, blobs: &BlobSet, point: Vector) -> Option<FluidPoint> {
        if !point.is_finite() {
            return None;
        }
        let mut best: Option<FluidPoint> = None;
        let mut consider = |c: FluidPoint| {
            if best.is_none_or(|b| c.surface > b.surface) {
                best = Some(c);
            }
        };
        self.columns(blobs, point.x, point.z, |blob, bottom, top, velocity| {
            if bottom <= point.y && point.y <= top {
                consider(sample(
                    blobs,
                    blob,
                    Phase::Sliding,
                    bottom,
                    top,
                    point.y,
                    velocity,
                ));
            }
        });
        for f in &self.flying {
            if !inside_box(point, f.mins, f.maxs) || !f.shape.contains_point(&f.pose, point) {
                continue;
            }
            if let Some((bottom, top)) = hull_column(f, point.x, point.z) {
                let v = f.linvel + f.angvel.cross(point - f.centre);
                consider(sample(
                    blobs,
                    f.blob,
                    Phase::Flying,
                    bottom,
                    top,
                    point.y,
                    v,
                ));
            }
        }
        best
    }

    /// Calls `found(blob, bottom, top, velocity)` for each sliding blob's column over (x, z),
    /// in handle order (one per blob: its first triangle there).
    fn columns(
        &self,
        blobs: &BlobSet,
        x: Real,
        z: Real,
        mut found: impl FnMut(BlobHandle, Real, Real, Vector),
    ) {
        let ix = self.index(blobs);
        let c = ix.top_cell;
        for slot in ix.top_slots(cell_coord(x, 0.0, c), cell_coord(z, 0.0, c)) {
            let entry = &ix.sliding[slot as usize];
            let (lo, hi) = (entry.mins, entry.maxs);
            if x < lo.x - PAD || x > hi.x + PAD || z < lo.z - PAD || z > hi.z + PAD {
                continue;
            }
            let Some(s) = self.sliding_blob(blobs, slot) else {
                continue;
            };
            let tris = s.rest().triangles();
            for &t in entry.grid.at(x, z) {
                let Some(&t) = tris.get(t as usize) else {
                    continue;
                };
                if let Some((bottom, top, v)) = column(s, t, x, z) {
                    found(entry.blob, bottom, top, v);
                    break;
                }
            }
        }
    }

    fn sliding_blob<'a>(&self, blobs: &'a BlobSet, slot: u32) -> Option<&'a crate::Blob> {
        let handle = self.index(blobs).sliding.get(slot as usize)?.blob;
        match &blobs.get(handle)?.state {
            State::Sliding(s) => Some(s),
            State::Flying { .. } => None,
        }
    }

    /// The first point where `ray` meets the fluid's surface within `max_toi` (in units of the
    /// ray's direction): the top of the sliding blobs' fluid, or a flying blob's hull. With
    /// `solid`, a ray starting inside the fluid hits at 0.
    pub fn cast_ray(
        &self,
        blobs: &BlobSet,
        ray: &Ray,
        max_toi: Real,
        solid: bool,
    ) -> Option<FluidRayHit> {
        if !(ray.origin.is_finite() && ray.dir.is_finite()) || ray.dir == Vector::ZERO {
            return None;
        }
        if solid {
            if let Some(p) = self.intersect_point(blobs, ray.origin) {
                let n = -ray.dir.normalize();
                return Some(FluidRayHit {
                    blob: p.blob,
                    time_of_impact: 0.0,
                    normal: n,
                    velocity: p.velocity,
                });
            }
        }
        let mut best = self.cast_sliding(blobs, ray, max_toi);
        for f in &self.flying {
            let toi_max = best.map_or(max_toi, |b| b.time_of_impact);
            let Some(hit) = f
                .shape
                .cast_ray_and_get_normal(&f.pose, ray, toi_max, solid)
            else {
                continue;
            };
            if best.is_none_or(|b| hit.time_of_impact < b.time_of_impact) {
                let at = ray.point_at(hit.time_of_impact);
                best = Some(FluidRayHit {
                    blob: f.blob,
                    time_of_impact: hit.time_of_impact,
                    normal: hit.normal,
                    velocity: f.linvel + f.angvel.cross(at - f.centre),
                });
            }
        }
        best
    }

    /// The ray against the sliding blobs' tops: the top grid's cells walked along the ray's
    /// horizontal track from where it enters the fluid's box, and in each blob met there its
    /// own grid's cells along the ray.
    fn cast_sliding(&self, blobs: &BlobSet, ray: &Ray, max_toi: Real) -> Option<FluidRayHit> {
        let ix = self.index(blobs);
        let (lo, hi) = ix.bounds?;
        let (t0, t1) = clip(
            ray,
            lo - Vector::splat(PAD),
            hi + Vector::splat(PAD),
            max_toi,
        )?;
        let mut best: Option<FluidRayHit> = None;
        let mut done: Vec<u32> = Vec::new();
        walk(ray, t0, t1, (0.0, 0.0), ix.top_cell, |i, k, exit| {
            for slot in ix.top_slots(i, k) {
                if done.contains(&slot) {
                    continue;
                }
                done.push(slot);
                let limit = best.map_or(max_toi, |b| b.time_of_impact);
                if let Some(hit) = self.cast_blob(blobs, slot, ray, limit) {
                    best = Some(hit);
                }
            }
            // A hit before this cell's exit is in a cell already walked: nothing nearer.
            best.is_some_and(|b| b.time_of_impact <= exit)
        });
        best
    }

    /// The ray against one sliding blob's top, nearer than `max_toi`.
    fn cast_blob(
        &self,
        blobs: &BlobSet,
        slot: u32,
        ray: &Ray,
        max_toi: Real,
    ) -> Option<FluidRayHit> {
        let entry = &self.index(blobs).sliding[slot as usize];
        let s = self.sliding_blob(blobs, slot)?;
        let pad = Vector::splat(PAD);
        let (t0, t1) = clip(ray, entry.mins - pad, entry.maxs + pad, max_toi)?;
        let (tris, h) = (s.rest().triangles(), s.velocities());
        let grid = &entry.grid;
        let mut best: Option<FluidRayHit> = None;
        walk(ray, t0, t1, grid.origin, grid.cell, |i, k, exit| {
            for &t in grid.triangles(i, k) {
                let Some(&t) = tris.get(t as usize) else {
                    continue;
                };
                let Some(c) = prism(s, t) else {
                    continue;
                };
                let limit = best.map_or(max_toi, |b| b.time_of_impact);
                let Some((toi, w)) = ray_triangle(ray, c[3], c[4], c[5], limit) else {
                    continue;
                };
                let [a, b, cc] = t.map(|i| i as usize);
                let (Some(ha), Some(hb), Some(hc)) = (h.get(a), h.get(b), h.get(cc)) else {
                    continue;
                };
                let mut n = (c[4] - c[3]).cross(c[5] - c[3]).normalize_or_zero();
                if n.dot(ray.dir) > 0.0 {
                    n = -n;
                }
                best = Some(FluidRayHit {
                    blob: entry.blob,
                    time_of_impact: toi,
                    normal: n,
                    velocity: *ha * w[0] + *hb * w[1] + *hc * w[2],
                });
            }
            best.is_some_and(|b| b.time_of_impact <= exit)
        });
        best
    }

    /// Each blob's fluid inside `aabb` (m), in handle order; blobs with none are left out.
    pub fn intersect_aabb(&self, blobs: &BlobSet, aabb: &Aabb) -> Vec<FluidInBox> {
        let (lo, hi) = (aabb.mins, aabb.maxs);
        let mut out: Vec<FluidInBox> = Vec::new();
        if !(lo.is_finite() && hi.is_finite()) || lo.cmpgt(hi).any() {
            return out;
        }
        let ix = self.index(blobs);
        let everything = ix
            .bounds
            .into_iter()
            .chain(self.flying.iter().map(|f| (f.mins, f.maxs)))
            .reduce(|(l, h), (l2, h2)| (l.min(l2), h.max(h2)));
        let Some((flo, fhi)) = everything else {
            return out;
        };
        if lo.cmpgt(fhi).any() || hi.cmplt(flo).any() {
            return out;
        }
        // As fine as the finest blob grid in the box, at most MAX_BOX_SAMPLES a side.
        let cell = ix
            .sliding
            .iter()
            .filter(|s| !(s.mins.cmpgt(hi).any() || s.maxs.cmplt(lo).any()))
            .map(|s| s.grid.cell)
            .fold(Real::INFINITY, Real::min);
        let samples = |extent: Real| {
            let n = (extent / (0.5 * cell)).ceil();
            if n.is_finite() {
                (n as usize).clamp(1, MAX_BOX_SAMPLES)
            } else {
                MAX_BOX_SAMPLES
            }
        };
        let (nx, nz) = (samples(hi.x - lo.x), samples(hi.z - lo.z));
        let (wx, wz) = ((hi.x - lo.x) / nx as Real, (hi.z - lo.z) / nz as Real);
        let area = wx * wz;
        let mut add = |blob: BlobHandle, bottom: Real, top: Real| {
            let overlap = top.min(hi.y) - bottom.max(lo.y);
            if overlap > 0.0 {
                match out.binary_search_by_key(&blob, |f| f.blob) {
                    Ok(k) => out[k].volume += overlap * area,
                    Err(k) => out.insert(
                        k,
                        FluidInBox {
                            blob,
                            volume: overlap * area,
                        },
                    ),
                }
            }
        };
        for a in 0..nx {
            for b in 0..nz {
                let x = lo.x + (a as Real + 0.5) * wx;
                let z = lo.z + (b as Real + 0.5) * wz;
                self.columns(blobs, x, z, |blob, bottom, top, _| add(blob, bottom, top));
                for f in &self.flying {
                    let over = x >= f.mins.x && x <= f.maxs.x && z >= f.mins.z && z <= f.maxs.z;
                    if let Some((bottom, top)) = over.then(|| hull_column(f, x, z)).flatten() {
                        add(f.blob, bottom, top);
                    }
                }
            }
        }
        out
    }
}

fn inside_box(p: Vector, lo: Vector, hi: Vector) -> bool {
    !(p.cmplt(lo).any() || p.cmpgt(hi).any())
}

/// What a query returns for a point at height `y` in a column from `bottom` to `top`.
fn sample(
    blobs: &BlobSet,
    blob: BlobHandle,
    phase: Phase,
    bottom: Real,
    top: Real,
    y: Real,
    velocity: Vector,
) -> FluidPoint {
    let p = blobs.get(blob).map(|b| b.params());
    let material = MaterialProperties {
        density: p.map_or(0.0, |p| p.density),
        viscosity: p.map_or(0.0, |p| p.viscosity),
        yield_stress: p.map_or(0.0, |p| p.yield_stress),
    };
    FluidPoint {
        blob,
        phase,
        depth: top - bottom,
        immersion: top - y,
        surface: top,
        velocity,
        material,
        temperature: None,
    }
}

/// A flying hull's vertical extent over (x, z): bottom and top, m.
fn hull_column(f: &FlyingHull, x: Real, z: Real) -> Option<(Real, Real)> {
    let span = f.maxs.y - f.mins.y + 2.0;
    let down = Ray::new(Vector::new(x, f.maxs.y + 1.0, z), -UP);
    let top = f.maxs.y + 1.0 - f.shape.cast_ray(&f.pose, &down, span, true)?;
    let up = Ray::new(Vector::new(x, f.mins.y - 1.0, z), UP);
    let bottom = f.mins.y - 1.0 + f.shape.cast_ray(&f.pose, &up, span, true)?;
    (top >= bottom).then_some((bottom, top))
}

/// Walks the cells of a grid (cells of `cell` m from `origin` (x, z)) that the ray's
/// horizontal track crosses between parameters `t0` and `t1` (a 2-D DDA), in order; `visit(i,
/// k, exit)` gets each cell and the parameter where the ray leaves it, and returns true to
/// stop.
fn walk(
    ray: &Ray,
    t0: Real,
    t1: Real,
    origin: (Real, Real),
    cell: Real,
    mut visit: impl FnMut(i32, i32, Real) -> bool,
) {
    let (o, d) = (ray.origin, ray.dir);
    let start = o + d * t0;
    let (mut i, mut k) = (
        cell_coord(start.x, origin.0, cell),
        cell_coord(start.z, origin.1, cell),
    );
    let axis = |o: Real, d: Real, c: i32| -> (i32, Real, Real) {
        if d > 0.0 {
            (1, ((c as Real + 1.0) * cell - o) / d, cell / d)
        } else if d < 0.0 {
            (-1, (c as Real * cell - o) / d, -cell / d)
        } else {
            (0, Real::INFINITY, Real::INFINITY)
        }
    };
    let (si, mut ti, di) = axis(o.x - origin.0, d.x, i);
    let (sk, mut tk, dk) = axis(o.z - origin.1, d.z, k);
    for _ in 0..MAX_RAY_CELLS {
        let exit = ti.min(tk).min(t1);
        if visit(i, k, exit) || exit >= t1 {
            return;
        }
        if ti <= tk {
            i += si;
            ti += di;
        } else {
            k += sk;
            tk += dk;
        }
    }
}

/// The ray's parameter range inside the box `[lo, hi]` and `[0, max_toi]` (slabs).
fn clip(ray: &Ray, lo: Vector, hi: Vector, max_toi: Real) -> Option<(Real, Real)> {
    let (mut t0, mut t1): (Real, Real) = (0.0, max_toi);
    for a in 0..3 {
        let (o, d) = (ray.origin[a], ray.dir[a]);
        if d == 0.0 {
            if o < lo[a] || o > hi[a] {
                return None;
            }
            continue;
        }
        let (mut ta, mut tb) = ((lo[a] - o) / d, (hi[a] - o) / d);
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
        }
        t0 = t0.max(ta);
        t1 = t1.min(tb);
    }
    (t0 <= t1).then_some((t0, t1))
}

/// The ray against triangle (a, b, c), either side (Moller-Trumbore): its parameter in
/// `[0, max_toi]` and the hit's barycentric weights of a, b, c.
fn ray_triangle(
    ray: &Ray,
    a: Vector,
    b: Vector,
    c: Vector,
    max_toi: Real,
) -> Option<(Real, [Real; 3])> {
    let (e1, e2) = (b - a, c - a);
    let p = ray.dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = ray.origin - a;
    let u = s.dot(p) * inv;
    const EDGE: Real = 1e-6;
    if !(-EDGE..=1.0 + EDGE).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = ray.dir.dot(q) * inv;
    if v < -EDGE || u + v > 1.0 + EDGE {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t >= 0.0 && t <= max_toi).then_some((t, [1.0 - u - v, u, v]))
}
