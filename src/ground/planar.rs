//! The planar shortcut: where the ground under a ring of rays is provably one plane (a
//! half-space, a box's top, a flat heightfield cell or mesh triangle), the ring's samples are
//! placed on it instead of cast (see [`super::surface::SlidingSurface::planar_below`]).

use super::surface::{heightfield_lookup, SurfaceHit};
use crate::math::{Pose, Real, Rotation, Vector};

/// How far beyond the asked radius the plane must hold, m: the rays' tilt (1e-6 m per metre
/// of ray, on both axes) and rounding.
pub(crate) fn disc_margin(max_dist: Real) -> Real {
    1e-5 + 3e-6 * max_dist.abs()
}

/// Triangles looked at under one disc before giving up: a mesh finer than that under a ring
/// is not planar there anyway.
const MAX_CANDIDATES: usize = 24;

/// Whether [`planar_on_shape`] can ever hold for `shape` at `pose`: a cheap test made before
/// casting anything, so that other shapes do not pay for a ray the ring would not use.
pub(crate) fn may_be_planar(shape: &dyn parry3d::shape::Shape, pose: &Pose) -> bool {
    shape.as_halfspace().is_some()
        || shape.as_cuboid().is_some()
        || (pose.rotation == Rotation::IDENTITY
            && (shape.as_heightfield().is_some() || shape.as_trimesh().is_some()))
}

/// Whether `hit`, the downward ray's hit from `origin` on `shape` at `pose`, lies on a plane
/// that is the whole surface any downward ray of `max_dist` meets from the same height within
/// `radius` (m) horizontally: a heightfield triangle or an upward-facing mesh triangle with no
/// other triangle over the disc (both unrotated), a cuboid's face at any pose, or a half-space
/// whose solid lies below. Anything else, or any doubt: `false`.
pub(crate) fn planar_on_shape(
    shape: &dyn parry3d::shape::Shape,
    pose: &Pose,
    origin: Vector,
    max_dist: Real,
    radius: Real,
    hit: &SurfaceHit,
) -> bool {
    if !(radius >= 0.0 && max_dist.is_finite() && crate::math::is_finite(origin)) {
        return false;
    }
    // The ray started above the surface (a ray from inside a solid hits at once).
    if !(hit.point.y < origin.y && hit.normal.y > 1e-3) {
        return false;
    }
    if let Some(hs) = shape.as_halfspace() {
        // One plane everywhere, its solid below.
        return (pose.rotation * hs.normal).y > 1e-3;
    }
    let r = radius + disc_margin(max_dist);
    if let Some(cuboid) = shape.as_cuboid() {
        // The face the ray entered (any pose: a tilted box's top is a plane too). A ray from
        // outside that face's plane meets the box first where it crosses the face, if it
        // crosses it inside the face: so the disc's shadow on the plane, stretched by up to
        // 1 / n.y along the slope, must lie inside the face.
        let h = cuboid.half_extents.to_array();
        let inverse = pose.rotation.inverse();
        let n = (inverse * hit.normal).to_array();
        let at = (inverse * (hit.point - pose.translation)).to_array();
        let Some(k) = (0..3).find(|&k| n[k].abs() > 1.0 - 1e-5) else {
            return false;
        };
        let size = h.iter().fold(0.0, |m: Real, x| m.max(x.abs()));
        let reach = r / hit.normal.y + 1e-5 * (1.0 + size);
        return (at[k].abs() - h[k]).abs() <= 1e-4 * (1.0 + size)
            && (0..3).all(|a| a == k || at[a].abs() + reach < h[a]);
    }
    if pose.rotation != Rotation::IDENTITY {
        return false;
    }
    let local = origin - pose.translation;
    let c = [local.x, local.z];
    if let Some(hf) = shape.as_heightfield() {
        if hf.scale().cmpgt(Vector::ZERO).all() {
            // The lookup's triangle and its room, checked against the cast's hit.
            let Some((own, room)) =
                heightfield_lookup::<true>(hf, pose.translation, origin, max_dist)
            else {
                return false;
            };
            return room > r
                && (own.point.y - hit.point.y).abs() <= 1e-4 * (1.0 + own.point.y.abs())
                && own.normal.dot(hit.normal) > 1.0 - 1e-4;
        }
        // The cells tile the plane and a heightfield has one height per (x, z): a disc inside
        // one present triangle sees nothing else.
        let Some((i, j)) = hf.cell_at_point(local) else {
            return false;
        };
        let (a, b) = hf.triangles_at(i, j);
        return [a, b]
            .into_iter()
            .flatten()
            .any(|t| disc_inside(&t, c, r) && on_plane(&t, local, hit, pose));
    }
    if let Some(tm) = shape.as_trimesh() {
        // Every triangle a ring ray can meet meets the column over the disc, down to the
        // rays' reach; exactly one may reach over the disc, and it must cover all of it.
        let column = parry3d::bounding_volume::Aabb::new(
            Vector::new(c[0] - r, local.y - max_dist - r, c[1] - r),
            Vector::new(c[0] + r, local.y + r, c[1] + r),
        );
        let mut found = false;
        for (k, id) in tm.bvh().intersect_aabb(&column).enumerate() {
            if k == MAX_CANDIDATES {
                return false;
            }
            let t = tm.triangle(id);
            if disc_inside(&t, c, r) {
                if found || !on_plane(&t, local, hit, pose) {
                    return false;
                }
                found = true;
            } else if disc_meets(&t, c, r) {
                return false;
            }
        }
        return found;
    }
    false
}

/// The triangle's corners seen from above, (x, z), counter-clockwise.
fn projected(t: &parry3d::shape::Triangle) -> Option<[[Real; 2]; 3]> {
    let p = [[t.a.x, t.a.z], [t.b.x, t.b.z], [t.c.x, t.c.z]];
    let area =
        (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
    if !area.is_finite() || area.abs() < 1e-12 {
        return None;
    }
    Some(if area > 0.0 { p } else { [p[0], p[2], p[1]] })
}

/// The radius of the largest disc inside the triangle seen from above, m (0 if it is seen
/// edge-on): twice its area over its perimeter.
pub(crate) fn inradius(t: &parry3d::shape::Triangle) -> Real {
    let Some(p) = projected(t) else {
        return 0.0;
    };
    let area =
        (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
    let side = |a: [Real; 2], b: [Real; 2]| ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    let perimeter = side(p[0], p[1]) + side(p[1], p[2]) + side(p[2], p[0]);
    // `area` is twice the triangle's, so r = 2 A / P is `area / perimeter`.
    (area.abs() / perimeter).max(0.0)
}

/// The signed distance (x, z) from `c` to the line through `a`, `b`: positive on the left.
fn edge_distance(a: [Real; 2], b: [Real; 2], c: [Real; 2]) -> Real {
    let (ex, ez) = (b[0] - a[0], b[1] - a[1]);
    let len = (ex * ex + ez * ez).sqrt();
    (ex * (c[1] - a[1]) - ez * (c[0] - a[0])) / len
}

/// The disc of radius `r` around `c` lies inside the triangle seen from above.
fn disc_inside(t: &parry3d::shape::Triangle, c: [Real; 2], r: Real) -> bool {
    projected(t).is_some_and(|p| (0..3).all(|k| edge_distance(p[k], p[(k + 1) % 3], c) > r))
}

/// The disc of radius `r` around `c` may meet the triangle seen from above (a vertical
/// triangle counts if its box does: it would stand in the rays' way).
fn disc_meets(t: &parry3d::shape::Triangle, c: [Real; 2], r: Real) -> bool {
    let Some(p) = projected(t) else {
        return true;
    };
    // Separated only if the disc lies wholly outside one edge's line, or beyond a corner.
    let outside_edge = (0..3).any(|k| edge_distance(p[k], p[(k + 1) % 3], c) < -r);
    if outside_edge {
        return false;
    }
    let inside = (0..3).all(|k| edge_distance(p[k], p[(k + 1) % 3], c) >= 0.0);
    if inside {
        return true;
    }
    // Within r of the triangle's boundary, by its nearest segment.
    (0..3).any(|k| segment_distance(p[k], p[(k + 1) % 3], c) <= r)
}

/// The distance (x, z) from `c` to the segment `a`..`b`.
fn segment_distance(a: [Real; 2], b: [Real; 2], c: [Real; 2]) -> Real {
    let (ex, ez) = (b[0] - a[0], b[1] - a[1]);
    let (dx, dz) = (c[0] - a[0], c[1] - a[1]);
    let s = ((dx * ex + dz * ez) / (ex * ex + ez * ez)).clamp(0.0, 1.0);
    let (qx, qz) = (dx - s * ex, dz - s * ez);
    (qx * qx + qz * qz).sqrt()
}

/// The hit lies on the triangle's plane (a check that the cast found this triangle), and the
/// triangle faces up.
fn on_plane(t: &parry3d::shape::Triangle, local: Vector, hit: &SurfaceHit, pose: &Pose) -> bool {
    let n = (t.b - t.a).cross(t.c - t.a);
    let n = if n.y < 0.0 { -n } else { n }.normalize_or_zero();
    let facing_up = n.y > 1e-3;
    if !facing_up {
        return false;
    }
    let y = t.a.y - (n.x * (local.x - t.a.x) + n.z * (local.z - t.a.z)) / n.y;
    let h = hit.point - pose.translation;
    (h.y - y).abs() <= 1e-4 * (1.0 + y.abs()) && hit.normal.dot(n) > 1.0 - 1e-4
}
