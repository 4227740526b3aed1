//! Noticing, every step, that the ground changed: a ground collider added, removed, moved or
//! given another shape, even when the count stays the same (one swapped for another in a
//! frame). Also keeps the lowest ground height, for the world bound.

use super::pipeline::GroundFilter;
use crate::math::Real;
use rapier3d::prelude::{Collider, PhysicsWorld, RigidBodySet};

/// One ground collider as last seen: its handle, pose, shape and world box, by their bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Seen {
    handle: (u32, u32),
    pose: [u32; 7],
    /// The shape's allocation: `set_shape` gives a new one.
    shape: usize,
    aabb: [u32; 6],
}

/// The ground colliders of the last step, in the collider set's order.
#[derive(Debug, Default)]
pub(crate) struct GroundWatch {
    seen: Vec<Seen>,
    scratch: Vec<Seen>,
    lowest: Option<Real>,
}

/// Whether a collider is ground under `filter` (sensors never are).
pub(crate) fn is_ground(filter: &GroundFilter, bodies: &RigidBodySet, co: &Collider) -> bool {
    if co.is_sensor() {
        return false;
    }
    if let Some(g) = filter.groups {
        if !co.collision_groups().test(g) {
            return false;
        }
    }
    filter.moving_bodies
        || co
            .parent()
            .and_then(|b| bodies.get(b))
            .is_none_or(|b| b.is_fixed())
}

fn bits<const N: usize>(v: [f32; N]) -> [u32; N] {
    v.map(f32::to_bits)
}

impl GroundWatch {
    /// Looks at the ground colliders now; true when they differ from the last look (the first
    /// look counts as a change). One pass over the colliders, no allocation once warm. A shape
    /// edited in place (`shape_mut`) that keeps its box is not seen: call
    /// [`super::FluidPipeline::ground_changed`] for that.
    pub(crate) fn update(&mut self, world: &PhysicsWorld, filter: &GroundFilter) -> bool {
        self.scratch.clear();
        let mut lowest: Option<Real> = None;
        for (h, co) in world.colliders.iter() {
            if !is_ground(filter, &world.bodies, co) {
                continue;
            }
            let pose = co.position();
            let t = pose.translation.to_array();
            let r = pose.rotation.to_array();
            let aabb = co.compute_aabb();
            lowest = Some(lowest.map_or(aabb.mins.y, |y| y.min(aabb.mins.y)));
            let shape = std::sync::Arc::as_ptr(&co.shared_shape().0) as *const () as usize;
            self.scratch.push(Seen {
                handle: h.into_raw_parts(),
                pose: bits([t[0], t[1], t[2], r[0], r[1], r[2], r[3]]),
                shape,
                aabb: bits([
                    aabb.mins.x,
                    aabb.mins.y,
                    aabb.mins.z,
                    aabb.maxs.x,
                    aabb.maxs.y,
                    aabb.maxs.z,
                ]),
            });
        }
        let first = self.lowest.is_none() && self.seen.is_empty();
        let changed = first || self.scratch != self.seen;
        std::mem::swap(&mut self.seen, &mut self.scratch);
        self.lowest = lowest;
        changed
    }

    /// The lowest point of the ground colliders' boxes at the last look, m (`None`: no ground).
    pub(crate) fn lowest(&self) -> Option<Real> {
        self.lowest
    }
}
