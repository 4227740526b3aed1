//! Inserting a blob into a rapier scene: the builder is checked before anything is added, and
//! a blob given inside or under the ground is put on it.

use super::builder::FluidBlobBuilder;
use crate::math::{Real, UP};
use crate::surface::{below_on_shape, cast_down_on_shape, SlidingSurface, SurfaceHit};
use crate::{BlobError, ParrySurface, Pose, Vector};
use rapier3d::parry::shape::SharedShape;
use rapier3d::prelude::{Collider, PhysicsWorld};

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

/// The scene's fixed, solid colliders as a ground: the highest hit of a downward ray over all
/// of them, and the first that holds a point inside or under it.
struct FixedColliders<'a>(Vec<&'a Collider>);

impl SlidingSurface for FixedColliders<'_> {
    fn cast_down(&self, origin: Vector, max_dist: Real) -> Option<SurfaceHit> {
        self.0
            .iter()
            .filter_map(|co| cast_down_on_shape(co.shape(), co.position(), origin, max_dist))
            .max_by(|a, b| a.point.y.total_cmp(&b.point.y))
    }
    fn below(&self, point: Vector) -> Option<SurfaceHit> {
        self.0
            .iter()
            .find_map(|co| below_on_shape(co.shape(), co.position(), point))
    }
}

/// How far the pose must rise so that no vertex of the posed rest mesh lies inside or under
/// the scene's fixed colliders (m, 0 when none does). Each vertex's column lands as the core's
/// placement lands a control point ([`crate::ground::land_column`]): dropped from the blob's
/// top onto the first outside of a solid below it, a column that starts inside a solid (a
/// closed TriMesh, a cuboid, under a heightfield) rising out of it first; so a blob spawned
/// under a heightfield or inside a closed mesh finds the surface over it, while one spawned
/// under an overhang keeps the ground beneath it.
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
    let grounds = FixedColliders(
        world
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
            .collect(),
    );
    if grounds.0.is_empty() {
        return 0.0;
    }
    let mut lift: Real = 0.0;
    for v in &posed {
        let ground =
            crate::ground::land_column(&grounds, v.x, v.z, top + 1e-3, 2.0 * FAR_ABOVE, FAR_ABOVE);
        if let Some(hit) = ground {
            lift = lift.max(hit.point.y - v.y);
        }
    }
    lift
}
