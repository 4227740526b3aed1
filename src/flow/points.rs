//! Points taken out of a blob (a part split off, points coarsened away): the blob of a subset
//! of its points, every per-point field picked alike, the mesh rebuilt over them.

use super::mesh;
use crate::blob::Blob;
use crate::math::Real;
use crate::model::calibrated::CalibratedState;
use std::sync::Arc;

/// The blob of points `idx` of `blob` (in that order), with the carry of rounded volume if
/// `carry`; `None` if no mesh can be built over them.
pub(crate) fn pick(blob: &Blob, idx: &[usize], carry: bool) -> Option<Blob> {
    let st = blob.calibrated()?;
    let points: Vec<_> = idx.iter().map(|&i| blob.points[i]).collect();
    let heights: Vec<Real> = idx.iter().map(|&i| st.thicknesses()[i]).collect();
    let rest = mesh::rest_over(&points, &heights).ok()?;
    let state = st.select(idx, carry);
    let mut part = blob.clone();
    part.points = points;
    part.velocities = idx.iter().map(|&i| blob.velocities[i]).collect();
    part.supported = idx.iter().map(|&i| blob.supported[i]).collect();
    part.normals = idx.iter().map(|&i| blob.normals[i]).collect();
    part.lambda = idx.iter().map(|&i| blob.lambda[i]).collect();
    part.ground = idx.iter().map(|&i| blob.ground[i]).collect();
    part.surface_vertices = idx.iter().map(|&i| blob.surface_vertices[i]).collect();
    part.rest = Arc::new(rest);
    if let Some(s) = part.calibrated_mut() {
        *s = state;
    }
    CalibratedState::refresh(&mut part);
    Some(part)
}
