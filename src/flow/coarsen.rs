//! The coarsen stage: where the fluid is thick and slow, pairs of close points become one, so
//! a long eruption's point count stays bounded.
//!
//! A point may coarsen when it is slower than [`Coarsening::speed`], outside every vent's
//! disc (where points are added), and its own spacing `sqrt(v_i / h_i)` is under
//! [`Coarsening::spacing_over_thickness`] times its thickness. Two such points closer than
//! half that target spacing (the smaller of the two) become one: the shares summed (the
//! rounding to `Real` carried, so the volume is exact), at the volume-weighted centre put
//! back on the ground, with the volume-weighted velocity (the momentum kept to `Real`
//! rounding), normal and temperature. Pairs are taken closest first, each point once a frame.

use super::flows::Flows;
use super::points::pick;
use crate::blob::{Blob, BlobStatus};
use crate::ground::surface::{SlidingSurface, SurfaceHit};
use crate::math::{Real, Vector, UP};
use crate::model::calibrated::{Grid, Pair};

/// When and how far the flows coarsen (`Flows::coarsening`). Off by default: it trades
/// accuracy for points (measured in `tests/flows/coarsen.rs`; with [`Coarsening::POOLS`] on,
/// Huppert's fed current of `tests/flows/fed.rs` is lost: its slow, thin front coarsens
/// to a few large points).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coarsening {
    /// Points slower than this may coarsen, m/s (0, the default, turns coarsening off).
    pub speed: Real,
    /// The spacing coarsening aims at, over the local thickness (2 in [`Coarsening::POOLS`]:
    /// a 1 m deep pool is resolved at 2 m).
    pub spacing_over_thickness: Real,
}

impl Coarsening {
    /// Off: no point is ever merged.
    pub const OFF: Self = Self {
        speed: 0.0,
        spacing_over_thickness: 2.0,
    };
    /// For long eruptions whose pools need not be resolved finely: points slower than 5 cm/s
    /// whose spacing is under twice their thickness merge pairwise.
    pub const POOLS: Self = Self {
        speed: 0.05,
        spacing_over_thickness: 2.0,
    };
}

impl Default for Coarsening {
    fn default() -> Self {
        Self::OFF
    }
}

/// The coarsen stage over every blob. Returns how many points were merged away.
pub(crate) fn coarsen(flows: &mut Flows, surface: &dyn SlidingSurface) -> usize {
    let c = flows.coarsening;
    if c.speed.is_nan() || c.speed <= 0.0 {
        return 0;
    }
    let discs: Vec<(Vector, f64)> = flows
        .vents
        .iter()
        .map(|s| {
            let v = &s.vent;
            (v.position, (v.radius + 2.0 * v.point_spacing()) as f64)
        })
        .collect();
    let mut removed = 0;
    for blob in &mut flows.blobs {
        if let Some((next, n)) = coarsen_blob(blob, surface, &c, &discs) {
            *blob = next;
            removed += n;
        }
    }
    removed
}

/// The blob with its close slow points merged pairwise, and how many went, or `None`.
fn coarsen_blob(
    blob: &Blob,
    surface: &dyn SlidingSurface,
    c: &Coarsening,
    discs: &[(Vector, f64)],
) -> Option<(Blob, usize)> {
    if blob.status != BlobStatus::Active || blob.asleep || blob.len() < 16 {
        return None;
    }
    let st = blob.calibrated()?;
    let (v, h) = (st.shares(), st.thicknesses());
    let n = blob.len();
    let target: Vec<Real> = (0..n)
        .map(|i| {
            let outside = discs
                .iter()
                .all(|(p, r)| super::mesh::plane_distance(blob.points[i], *p) > *r);
            let slow = blob.velocities[i].length() < c.speed;
            let spacing = if h[i] > 0.0 {
                (v[i] / h[i]).sqrt()
            } else {
                Real::INFINITY
            };
            let aim = c.spacing_over_thickness * h[i];
            if outside && slow && blob.supported[i] && spacing < aim {
                aim
            } else {
                0.0
            }
        })
        .collect();
    let reach = 0.5 * target.iter().copied().fold(0.0, Real::max);
    if reach <= 0.0 {
        return None;
    }
    let mut pairs: Vec<Pair> = Vec::new();
    Grid::default().pairs(&blob.points, reach, &mut pairs);
    pairs.retain(|p| p.r < 0.5 * target[p.i as usize].min(target[p.j as usize]));
    if pairs.is_empty() {
        return None;
    }
    pairs.sort_by(|a, b| a.r.total_cmp(&b.r).then(a.i.cmp(&b.i)).then(a.j.cmp(&b.j)));
    let mut taken = vec![false; n];
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for p in &pairs {
        let (i, j) = (p.i as usize, p.j as usize);
        if !(taken[i] || taken[j]) {
            taken[i] = true;
            taken[j] = true;
            merged.push((i.min(j), i.max(j)));
        }
    }
    let mut next = blob.clone();
    let mut gone = vec![false; n];
    for &(i, j) in &merged {
        let (vi, vj) = (v[i] as f64, v[j] as f64);
        let w = (vi / (vi + vj).max(f64::MIN_POSITIVE)) as Real;
        let mid = blob.points[i] * w + blob.points[j] * (1.0 - w);
        // Put back on the ground (between two points on it, it is on it to the ground's
        // curvature over half a spacing, where the ray misses).
        let hit = blob.sampler.project(surface, mid).unwrap_or(SurfaceHit {
            point: mid,
            normal: (blob.normals[i] * w + blob.normals[j] * (1.0 - w)).normalize_or(UP),
        });
        next.points[i] = hit.point;
        next.normals[i] = hit.normal;
        next.velocities[i] = blob.velocities[i] * w + blob.velocities[j] * (1.0 - w);
        next.surface_vertices[i] =
            blob.surface_vertices[i] * w + blob.surface_vertices[j] * (1.0 - w);
        if let Some(s) = next.calibrated_mut() {
            s.combine(i, j, hit.normal);
        }
        gone[j] = true;
    }
    let keep: Vec<usize> = (0..n).filter(|&k| !gone[k]).collect();
    let out = pick(&next, &keep, true)?;
    Some((out, n - keep.len()))
}
