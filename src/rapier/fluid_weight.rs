//! The fluid's weight on the moving bodies it stands on (with `GroundFilter::moving_bodies`):
//! each supported control point's real mass times gravity, on the dynamic body under it, at
//! the point. A crate carrying a blob presses on the floor with both weights.

use super::blob_set::BlobSet;
use super::pipeline::is_blob;
use crate::math::{Vector, UP};
use rapier3d::prelude::{ColliderHandle, PhysicsWorld, QueryFilter, Ray, RigidBodyHandle};

/// How far above and below a control point the body under it is looked for, m.
const REACH: f32 = 0.05;

/// Each dynamic body's share of the sliding fluid's weight: (body, force N, torque N m about
/// its centre of mass), by body handle.
pub(super) fn weights_on_bodies(
    world: &PhysicsWorld,
    blobs: &BlobSet,
    blob_colliders: &[ColliderHandle],
) -> Vec<(RigidBodyHandle, Vector, Vector)> {
    let not_blob = |h: ColliderHandle, _: &rapier3d::prelude::Collider| !is_blob(blob_colliders, h);
    let qp = world.broad_phase.as_query_pipeline(
        world.narrow_phase.query_dispatcher(),
        &world.bodies,
        &world.colliders,
        QueryFilter::only_dynamic()
            .exclude_sensors()
            .predicate(&not_blob),
    );
    let mut out: Vec<(RigidBodyHandle, Vector, Vector)> = Vec::new();
    for (_, b) in blobs.iter() {
        let Some(s) = b.sliding() else {
            continue;
        };
        for (i, (p, on)) in s.control_points().iter().zip(s.supported()).enumerate() {
            if !*on {
                continue;
            }
            let ray = Ray::new(*p + UP * REACH, -UP);
            let Some((h, _)) = qp.cast_ray(&ray, 2.0 * REACH, true) else {
                continue;
            };
            let Some(body) = world.colliders.get(h).and_then(|c| c.parent()) else {
                continue;
            };
            let Some(rb) = world.bodies.get(body) else {
                continue;
            };
            let f = world.gravity * s.point_mass(i);
            let t = (*p - rb.center_of_mass()).cross(f);
            let key = |h: RigidBodyHandle| h.into_raw_parts();
            match out.binary_search_by_key(&key(body), |e| key(e.0)) {
                Ok(k) => {
                    out[k].1 += f;
                    out[k].2 += t;
                }
                Err(k) => out.insert(k, (body, f, t)),
            }
        }
    }
    out
}
