//! "Is this point under the ground, and where is the way out": the containment half of the
//! ground contract ([`SlidingSurface::below`](super::surface::SlidingSurface::below)).
//!
//! A downward ray only sees the ground from above: a point that ended a few millimetres inside
//! a steep face casts from under the surface and misses it. These queries ask the shape itself:
//! a heightfield by its height at the point (a heightfield has nothing below its surface), a
//! `TriMesh` by the side of the first triangle straight above the point (the back of a face
//! seen from inside the solid), any other shape by parry's own containment.

use super::surface::{heightfield_lookup, SurfaceHit};
use crate::math::{Pose, Real, Vector, UP};
use parry3d::query::{PointQuery, Ray, RayCast};
use parry3d::shape::{HeightField, Shape, TriMesh};

/// Where `point` leaves the shape at `pose` if it is under its surface: the nearest surface
/// point and the unit normal that leads out there (world space). `None` if it is above or
/// outside the surface, or the shape gives no answer (a heightfield with a scale <= 0, a
/// `TriMesh` without pseudo-normals, a non-finite point).
pub fn below_on_shape(shape: &dyn Shape, pose: &Pose, point: Vector) -> Option<SurfaceHit> {
    if !crate::math::is_finite(point) {
        return None;
    }
    let identity = *pose == Pose::IDENTITY;
    let local = if identity {
        point
    } else {
        pose.inverse_transform_point(point)
    };
    let hit = if let Some(hf) = shape.as_heightfield() {
        below_heightfield(hf, local)?
    } else if let Some(tm) = shape.as_trimesh() {
        let up = if identity {
            UP
        } else {
            pose.inverse_transform_vector(UP)
        };
        below_trimesh(tm, local, up)?
    } else {
        let proj = shape.project_local_point(local, false);
        if !proj.is_inside {
            return None;
        }
        out_of(local, proj.point, None)?
    };
    let (point, normal) = if identity {
        (hit.point, hit.normal)
    } else {
        (
            pose.transform_point(hit.point),
            pose.transform_vector(hit.normal),
        )
    };
    let normal = normal.normalize_or_zero();
    (crate::math::is_finite(point) && normal != Vector::ZERO)
        .then_some(SurfaceHit { point, normal })
}

/// The heightfield's surface straight above `local` (its own frame) if `local` is under it.
fn below_heightfield(hf: &HeightField, local: Vector) -> Option<SurfaceHit> {
    if !hf.scale().cmpgt(Vector::ZERO).all() {
        return None;
    }
    // From above the whole field, so the lookup always reaches the surface.
    let top = hf.root_aabb().maxs.y + 1.0;
    if local.y >= top {
        return None;
    }
    let origin = Vector::new(local.x, top, local.z);
    let (hit, _) = heightfield_lookup::<false>(hf, Vector::ZERO, origin, Real::INFINITY)?;
    let depth = hit.point.y - local.y;
    if depth <= 0.0 {
        return None;
    }
    // Out by the nearest way, which under a steep face is sideways, not up onto the step.
    let nearest = hf
        .project_local_point_with_max_dist(local, false, depth * 1.0001)
        .map_or(hit.point, |p| p.point);
    out_of(local, nearest, Some(hit.normal))
}

/// The nearest surface point if `local` is inside the mesh: the first triangle straight above
/// it (along `up`) shows its back. An open terrain mesh is "inside" under its sheet; a point
/// under an overhang sees the overhang's underside, its front, and is outside.
fn below_trimesh(tm: &TriMesh, local: Vector, up: Vector) -> Option<SurfaceHit> {
    tm.pseudo_normals()?;
    let ray = Ray::new(local, up);
    let hit = tm.cast_local_ray_and_get_normal(&ray, Real::MAX, false)?;
    let face = tm.triangle(hit.subshape).normal()?;
    if face.dot(up) <= 0.0 {
        return None;
    }
    // The way out is no further than the face above; the nearest point is nearer still.
    let above = local + up * hit.time_of_impact;
    let nearest = tm
        .project_local_point_with_max_dist(local, false, hit.time_of_impact * 1.0001)
        .map_or(above, |p| p.point);
    out_of(local, nearest, Some(face))
}

/// The surface point `nearest` of a point `local` inside, with the normal from the point out
/// through it (`fallback` when the two are too close to give a direction).
fn out_of(local: Vector, nearest: Vector, fallback: Option<Vector>) -> Option<SurfaceHit> {
    let d = nearest - local;
    let len = d.length();
    let normal = if len > 1e-7 * (1.0 + local.abs().max_element()) {
        d / len
    } else {
        fallback?
    };
    Some(SurfaceHit {
        point: nearest,
        normal,
    })
}
