//! Inserting a blob into a rapier scene: the builder is checked before anything is added, and
//! a blob given inside or under the ground is put on it.

use super::builder::FluidBlobBuilder;
use crate::math::{Real, UP};
use crate::{BlobError, ParrySurface, Pose, Vector};
use rapier3d::parry::shape::SharedShape;
use rapier3d::prelude::{PhysicsWorld, Ray};

/// Why a blob could not be inserted into a [`super::BlobSet`]. Nothing was added to the set or
/// to the rapier world.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InsertError {
    /// The FRF model refuses the blob's parameters or rest shape: it could never land.
    #[error("FluidBlobBuilder: {0}")]
    Blob(#[from] BlobError),
    /// A pose or velocity component is NaN or infinite.
    #[error("FluidBlobBuilder::{field} is not finite: {value}")]
    NonFinite {
        /// The builder's setter: `pose`, `linvel` or `angvel`.
        field: &'static str,
        /// The value, as text.
        value: String,
    },
}

/// Everything the model would refuse at landing, refused now: the builder is built once on a
/// flat plane under its pose (the blob is dropped; only the checks matter).
pub(crate) fn validate(spec: &FluidBlobBuilder) -> Result<(), InsertError> {
    let pose = spec.core.pose;
    let finite = [
        ("pose", pose.translation, pose.rotation.is_finite()),
        ("linvel", spec.linvel, true),
        ("angvel", spec.angvel, true),
    ];
    for (field, v, also) in finite {
        if !(v.is_finite() && also) {
            let value = if field == "pose" {
                format!("{pose:?}")
            } else {
                format!("{v:?}")
            };
            return Err(InsertError::NonFinite { field, value });
        }
    }
    let plane = ParrySurface::new(
        SharedShape::halfspace(UP),
        Pose::from_translation(pose.translation),
    );
    spec.core.clone().pose(pose).build(&plane)?;
    Ok(())
}

/// How far above the scene a column looks down for the ground when none is under the blob's
/// top, m (as the core's placement does).
const FAR_ABOVE: Real = 1.0e4;

/// How far the pose must rise so that no vertex of the posed rest mesh lies inside or under
/// the scene's fixed colliders (m, 0 when none does). Each vertex's column is cast downwards
/// from the blob's top; a column that starts inside a solid, or finds nothing below the top,
/// is cast from far above, so a blob spawned under a heightfield finds the surface over it,
/// while one spawned under an overhang keeps the ground beneath it.
pub(crate) fn lift_out_of_ground(spec: &FluidBlobBuilder, world: &PhysicsWorld) -> Real {
    let pose = spec.core.pose;
    let rest = &spec.core.rest;
    let posed: Vec<Vector> = rest
        .surface_vertices()
        .iter()
        .chain(rest.base_points())
        .map(|v| pose.transform_point(*v))
        .collect();
    let top = posed
        .iter()
        .map(|v| v.y)
        .fold(pose.translation.y, Real::max);
    let grounds: Vec<_> = world
        .colliders
        .iter()
        .filter(|(_, co)| {
            !co.is_sensor()
                && co
                    .parent()
                    .and_then(|b| world.bodies.get(b))
                    .is_none_or(|b| b.is_fixed())
        })
        .map(|(_, co)| co)
        .collect();
    if grounds.is_empty() {
        return 0.0;
    }
    // The highest hit of a downward ray from `from`, and whether it started inside a solid.
    let cast = |from: Vector| -> Option<(Real, bool)> {
        let ray = Ray::new(from, -UP);
        grounds
            .iter()
            .filter_map(|co| {
                co.shape()
                    .cast_ray(co.position(), &ray, 2.0 * FAR_ABOVE, true)
            })
            .map(|toi| (from.y - toi, toi <= 0.0))
            .max_by(|a, b| a.0.total_cmp(&b.0))
    };
    let mut lift: Real = 0.0;
    for v in &posed {
        let near = cast(Vector::new(v.x, top + 1e-3, v.z)).filter(|(_, inside)| !inside);
        let ground = near.or_else(|| cast(Vector::new(v.x, top + FAR_ABOVE, v.z)));
        if let Some((y, _)) = ground {
            lift = lift.max(y - v.y);
        }
    }
    lift
}
