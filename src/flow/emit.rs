//! The emission stage: each vent gives the fluid of one frame to the blob it feeds.
//!
//! A vent's sites are a hexagonal lattice of its spacing over its disc, on the ground under
//! it. The first frame builds a blob over the sites. Every frame after, a point is added at
//! each site no point is within [`VACANT_OVER_SPACING`] spacings of (the fluid has flowed
//! away from it), the surface mesh is rebuilt over the points (`mesh.rs`), and the frame's
//! volume is shared out equally over the points within the disc (the new ones have none
//! yet), each point's velocity and temperature mixed by volume with the fluid's exit
//! velocity (along the ground) and temperature: volume and momentum are added exactly.

use super::flows::{Flows, VentSlot};
use super::mesh::{self, plane_distance, MeshError};
use super::vent::Vent;
use crate::blob::{Blob, BlobBuilder, BlobStatus};
use crate::ground::surface::{SlidingSurface, SurfaceHit};
use crate::math::{Real, Vector, UP};
use crate::model::calibrated::CalibratedState;
use std::sync::Arc;

/// A site is vacant when no point is within this many spacings of it (seen from above).
pub(crate) const VACANT_OVER_SPACING: Real = 0.6;
/// How far above and below a vent's position its sites look for the ground, m (plus the
/// radius).
const PROBE: Real = 2.0;

/// The emission stage of one frame of `dt` s: every vent gives its fluid (see the module).
/// Returns the points added.
pub(crate) fn emit(flows: &mut Flows, surface: &dyn SlidingSurface, dt: f64) -> usize {
    let (t0, t1) = (flows.time, flows.time + dt);
    let mut added = 0;
    for k in 0..flows.vents.len() {
        let slot = &flows.vents[k];
        let volume = slot.vent.rate.volume_until(t1) - slot.vent.rate.volume_until(t0);
        if volume.is_nan() || volume <= 0.0 {
            continue;
        }
        let Some(sites) = ground_sites(&slot.vent, surface) else {
            let slot = &mut flows.vents[k];
            if !slot.warned {
                slot.warned = true;
                log::warn!(
                    "frf: vent {k} at {:?} has no ground under it: it gives nothing",
                    slot.vent.position
                );
            }
            continue;
        };
        let blob = flows.vents[k].blob;
        let gave = match blob {
            None => build(
                &mut flows.vents[k],
                &mut flows.blobs,
                &sites,
                surface,
                volume,
            ),
            Some(b) => {
                let (gave, n) = feed(
                    &flows.vents[k].vent,
                    &mut flows.blobs[b],
                    &sites,
                    surface,
                    volume,
                );
                added += n;
                gave
            }
        };
        if gave {
            flows.vents[k].given += volume;
        }
    }
    flows.time = t1;
    added
}

/// The sites on the ground under the vent (at least three), or `None`.
fn ground_sites(vent: &Vent, surface: &dyn SlidingSurface) -> Option<Vec<SurfaceHit>> {
    let up = PROBE + vent.radius;
    let hits: Vec<SurfaceHit> = vent
        .sites()
        .iter()
        .filter_map(|o| surface.cast_down(vent.position + *o + UP * up, 2.0 * up))
        .collect();
    (hits.len() >= 3).then_some(hits)
}

/// The vent's first fluid: a blob over its sites, holding `volume` m^3.
fn build(
    slot: &mut VentSlot,
    blobs: &mut Vec<Blob>,
    sites: &[SurfaceHit],
    surface: &dyn SlidingSurface,
    volume: f64,
) -> bool {
    let vent = &slot.vent;
    let points: Vec<Vector> = sites.iter().map(|h| h.point).collect();
    // A low cap over the sites for SV's first quarter-second (the rest thickness it blends
    // from): the thickness the volume would have spread evenly over the disc.
    let mean = (volume / (std::f64::consts::PI * (vent.radius as f64).powi(2))) as Real;
    let reach = vent.radius + vent.point_spacing();
    let cap: Vec<Real> = sites
        .iter()
        .map(|h| {
            let r = (plane_distance(h.point, vent.position) / reach as f64) as Real;
            2.0 * mean * (1.0 - r * r).max(0.05)
        })
        .collect();
    let rest = match mesh::rest_over(&points, &cap) {
        Ok(r) => r,
        Err(e) => {
            log::warn!(
                "frf: vent at {:?}: no mesh over its sites ({e:?})",
                vent.position
            );
            return false;
        }
    };
    // The rest frame's origin: the footprint's centre, as the rest shape puts it.
    let (mut lo, mut hi) = (
        Vector::splat(Real::INFINITY),
        Vector::splat(-Real::INFINITY),
    );
    for p in &points {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let origin = Vector::new(0.5 * (lo.x + hi.x), hi.y, 0.5 * (lo.z + hi.z));
    let built = BlobBuilder::new(Arc::new(rest))
        .params(vent.params.clone())
        .position(origin)
        .build(surface);
    let mut blob = match built {
        Ok(b) => b,
        Err(e) => {
            log::warn!(
                "frf: vent at {:?}: no blob over its sites ({e})",
                vent.position
            );
            return false;
        }
    };
    let exit = vent.exit_velocity;
    for (v, n) in blob.velocities.iter_mut().zip(&blob.normals) {
        *v = exit - *n * exit.dot(*n);
    }
    let all: Vec<usize> = (0..blob.len()).collect();
    let Some(st) = blob.calibrated_mut() else {
        return false;
    };
    st.empty();
    st.set_temperature(vent.temperature);
    st.give(&all, volume, vent.temperature);
    CalibratedState::refresh(&mut blob);
    slot.blob = Some(blobs.len());
    blobs.push(blob);
    true
}

/// One frame's fluid for a blob the vent built: points at the vacant sites, then `volume`
/// m^3 over the points within the disc. Returns whether the fluid was given and the points
/// added.
fn feed(
    vent: &Vent,
    blob: &mut Blob,
    sites: &[SurfaceHit],
    surface: &dyn SlidingSurface,
    volume: f64,
) -> (bool, usize) {
    if blob.status != BlobStatus::Active || blob.calibrated().is_none() {
        return (false, 0);
    }
    blob.wake();
    let s = vent.point_spacing();
    let vacant: Vec<&SurfaceHit> = sites
        .iter()
        .filter(|h| {
            let r = (VACANT_OVER_SPACING * s) as f64;
            !blob.points.iter().any(|p| plane_distance(*p, h.point) < r)
        })
        .collect();
    let added = if vacant.is_empty() {
        0
    } else {
        grow(vent, blob, &vacant, surface)
    };
    // The points within the disc take the fluid (a point at the rim's site is within a
    // spacing of the disc's edge).
    let reach = (vent.radius + 0.5 * s) as f64;
    let inside: Vec<usize> = (0..blob.len())
        .filter(|&i| blob.supported[i] && plane_distance(blob.points[i], vent.position) <= reach)
        .collect();
    let exit = vent.exit_velocity;
    let Some(st) = blob.calibrated_mut() else {
        return (false, added);
    };
    let before: Vec<f64> = inside.iter().map(|&i| st.shares()[i] as f64).collect();
    let given = st.give(&inside, volume, vent.temperature);
    // Momentum: the point's fluid and the new fluid at the exit velocity (along the ground).
    for (g, old) in given.iter().zip(before) {
        let i = g.point;
        let n = blob.normals[i];
        let u_new = exit - n * exit.dot(n);
        let total = old + g.volume;
        if total > 0.0 {
            let u = (blob.velocities[i] * old as Real + u_new * g.volume as Real) / total as Real;
            blob.velocities[i] = u;
        }
    }
    CalibratedState::refresh(blob);
    (true, added)
}

/// Adds a point at each vacant site, with the surface mesh rebuilt over all the points;
/// nothing changes if the mesh cannot be built (two points in one place). Returns how many.
fn grow(
    vent: &Vent,
    blob: &mut Blob,
    vacant: &[&SurfaceHit],
    surface: &dyn SlidingSurface,
) -> usize {
    let Some(st) = blob.calibrated() else {
        return 0;
    };
    let thickness = st.thicknesses();
    let vent_h = {
        let near: Vec<Real> = (0..blob.len())
            .filter(|&i| plane_distance(blob.points[i], vent.position) <= vent.radius as f64)
            .map(|i| thickness.get(i).copied().unwrap_or(0.0))
            .collect();
        if near.is_empty() {
            thickness.iter().copied().fold(0.0, Real::max)
        } else {
            near.iter().sum::<Real>() / near.len() as Real
        }
    };
    let mut points = blob.points.clone();
    points.extend(vacant.iter().map(|h| h.point));
    let mut heights: Vec<Real> = (0..blob.len())
        .map(|i| thickness.get(i).copied().unwrap_or(0.0))
        .collect();
    heights.extend(vacant.iter().map(|_| vent_h));
    let rest = match mesh::rest_over(&points, &heights) {
        Ok(r) => r,
        Err(MeshError::Coincident) | Err(MeshError::Degenerate) => return 0,
        Err(MeshError::Setup(e)) => {
            log::debug!("frf: vent points not added this frame: {e}");
            return 0;
        }
    };
    let exit = vent.exit_velocity;
    for h in vacant {
        let n = h.normal;
        blob.points.push(h.point);
        blob.velocities.push(exit - n * exit.dot(n));
        blob.supported.push(true);
        blob.normals.push(n);
        blob.lambda.push(1.0);
        let g = blob.sampler.sample(surface, h.point, n);
        blob.ground.push(g);
        blob.surface_vertices.push(h.point);
        if let Some(st) = blob.calibrated_mut() {
            st.push_point(n, vent_h, vent.temperature);
        }
    }
    blob.rest = Arc::new(rest);
    vacant.len()
}
