//! Blobs in a rapier scene: a set with generational handles, and the builder that spawns one.

use crate::blob::{Blob, BlobBuilder};
use crate::kernel::RepulsionKernel;
use crate::laws::{AdhesionLaw, RedistributionLaw};
use crate::math::{Pose, Real, Vector};
use crate::params::FluidParams;
use crate::rest_shape::RestShape;
use rapier3d::prelude::{
    ColliderBuilder, ColliderHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
};
use std::sync::Arc;

/// A blob's handle in a [`BlobSet`]: stays valid until the blob is removed, and is never
/// reused for another blob.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BlobHandle {
    index: u32,
    generation: u32,
}

/// Where a blob is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// A rigid body in flight, keeping its shape (rapier moves it).
    Flying,
    /// Control points on the ground (the FRF model moves it).
    Sliding,
}

/// Spawns a blob into a rapier scene: its rest mesh, parameters, pose and velocity.
#[must_use]
#[derive(Debug, Clone)]
pub struct FluidBlobBuilder {
    pub(crate) core: BlobBuilder,
    pub(crate) rest: Arc<RestShape>,
    pub(crate) params: FluidParams,
    pub(crate) pose: Pose,
    pub(crate) linvel: Vector,
    pub(crate) angvel: Vector,
}

impl FluidBlobBuilder {
    /// A blob of this rest shape, default parameters, at the origin, at rest.
    pub fn new(rest: Arc<RestShape>) -> Self {
        Self {
            core: BlobBuilder::new(rest.clone()),
            rest,
            params: FluidParams::default(),
            pose: Pose::IDENTITY,
            linvel: Vector::ZERO,
            angvel: Vector::ZERO,
        }
    }

    /// The model's parameters (`density` gives the body's mass).
    pub fn params(mut self, params: FluidParams) -> Self {
        self.params = params;
        self
    }

    /// The rest shape's pose (its base plane's centre and orientation), m.
    pub fn pose(mut self, pose: Pose) -> Self {
        self.pose = pose;
        self
    }

    /// The rest shape's position (its base plane's centre), m.
    pub fn translation(mut self, translation: Vector) -> Self {
        self.pose.translation = translation;
        self
    }

    /// The initial linear velocity, m/s.
    pub fn linvel(mut self, linvel: Vector) -> Self {
        self.linvel = linvel;
        self
    }

    /// The initial angular velocity, rad/s.
    pub fn angvel(mut self, angvel: Vector) -> Self {
        self.angvel = angvel;
        self
    }

    /// A repulsion kernel instead of the parameters' (see [`BlobBuilder::kernel`]).
    pub fn kernel(mut self, kernel: Arc<dyn RepulsionKernel>) -> Self {
        self.core = self.core.kernel(kernel);
        self
    }

    /// An adhesion law instead of the paper's.
    pub fn adhesion_law(mut self, law: Arc<dyn AdhesionLaw>) -> Self {
        self.core = self.core.adhesion_law(law);
        self
    }

    /// A redistribution law instead of the paper's.
    pub fn redistribution_law(mut self, law: Arc<dyn RedistributionLaw>) -> Self {
        self.core = self.core.redistribution_law(law);
        self
    }
}

pub(crate) enum State {
    Flying {
        body: RigidBodyHandle,
        collider: ColliderHandle,
    },
    Sliding(Box<Blob>),
}

/// One blob of a [`BlobSet`].
pub struct FluidBlob {
    pub(crate) spec: FluidBlobBuilder,
    pub(crate) state: State,
    pub(crate) handoff: Option<Handoff>,
}

/// What a blob brought to the ground when it landed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handoff {
    /// The pipeline's simulated time of the landing, s.
    pub time: f64,
    /// The body's velocity as it arrived (before the contact was resolved), m/s.
    pub velocity: Vector,
    /// Its angular velocity, rad/s.
    pub angular_velocity: Vector,
    /// The control points' total momentum at the hand-off (each carries mass / n), kg m/s:
    /// the tangential part of the body's motion; the normal part is absorbed.
    pub point_momentum: Vector,
}

impl std::fmt::Debug for FluidBlob {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FluidBlob")
            .field("phase", &self.phase())
            .field("points", &self.spec.rest.len())
            .finish()
    }
}

impl FluidBlob {
    /// Flying or sliding.
    pub fn phase(&self) -> Phase {
        match self.state {
            State::Flying { .. } => Phase::Flying,
            State::Sliding(_) => Phase::Sliding,
        }
    }

    /// The rigid body while it flies.
    pub fn body(&self) -> Option<RigidBodyHandle> {
        match self.state {
            State::Flying { body, .. } => Some(body),
            State::Sliding(_) => None,
        }
    }

    /// The rigid body's collider while it flies.
    pub fn collider(&self) -> Option<ColliderHandle> {
        match self.state {
            State::Flying { collider, .. } => Some(collider),
            State::Sliding(_) => None,
        }
    }

    /// The FRF blob once it slides.
    pub fn sliding(&self) -> Option<&Blob> {
        match &self.state {
            State::Sliding(b) => Some(b),
            State::Flying { .. } => None,
        }
    }

    /// The rest shape.
    pub fn rest(&self) -> &Arc<RestShape> {
        &self.spec.rest
    }

    /// The parameters.
    pub fn params(&self) -> &FluidParams {
        &self.spec.params
    }

    /// The blob's mass, density x rest volume, kg.
    pub fn mass(&self) -> Real {
        self.spec.params.density * self.spec.rest.volume()
    }

    /// What it brought to the ground, once it has landed.
    pub fn handoff(&self) -> Option<&Handoff> {
        self.handoff.as_ref()
    }

    /// The visible surface's vertices, m: the flying body's posed rest mesh, or SV.
    pub fn surface_vertices(&self, world: &PhysicsWorld) -> Vec<Vector> {
        match &self.state {
            State::Sliding(b) => b.surface_vertices().to_vec(),
            State::Flying { body, .. } => {
                let pose = world.bodies[*body].position();
                self.spec
                    .rest
                    .surface_vertices()
                    .iter()
                    .map(|v| pose.transform_point(*v))
                    .collect()
            }
        }
    }
}

struct Slot {
    generation: u32,
    blob: Option<FluidBlob>,
}

/// The blobs of a scene. Iteration is in handle-index order, so stepping is deterministic.
#[derive(Default)]
pub struct BlobSet {
    slots: Vec<Slot>,
    free: Vec<u32>,
    len: usize,
}

impl std::fmt::Debug for BlobSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list()
            .entries(self.iter().map(|(h, b)| (h, b.phase())))
            .finish()
    }
}

impl BlobSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// How many blobs.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Spawns a blob as a dynamic rigid body in `world`: its collider is the convex hull of the
    /// rest mesh, its mass `density x` rest volume, with continuous collision detection.
    pub fn insert(&mut self, builder: FluidBlobBuilder, world: &mut PhysicsWorld) -> BlobHandle {
        let rest = &builder.rest;
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(builder.pose)
                .linvel(builder.linvel)
                .angvel(builder.angvel)
                .ccd_enabled(true),
        );
        let hull = ColliderBuilder::convex_hull(rest.surface_vertices())
            .unwrap_or_else(|| ColliderBuilder::ball(rest.radius().max(1e-3)))
            .mass(builder.params.density * rest.volume())
            .friction(0.0)
            .restitution(0.0);
        let collider = world.insert_collider(hull, Some(body));
        let blob = FluidBlob {
            spec: builder,
            state: State::Flying { body, collider },
            handoff: None,
        };
        self.len += 1;
        match self.free.pop() {
            Some(index) => {
                let slot = &mut self.slots[index as usize];
                slot.blob = Some(blob);
                BlobHandle {
                    index,
                    generation: slot.generation,
                }
            }
            None => {
                self.slots.push(Slot {
                    generation: 0,
                    blob: Some(blob),
                });
                BlobHandle {
                    index: self.slots.len() as u32 - 1,
                    generation: 0,
                }
            }
        }
    }

    /// Removes a blob, and its rigid body if it is flying. Its handle is dead afterwards.
    pub fn remove(&mut self, handle: BlobHandle, world: &mut PhysicsWorld) -> Option<FluidBlob> {
        let slot = self.slots.get_mut(handle.index as usize)?;
        if slot.generation != handle.generation {
            return None;
        }
        let blob = slot.blob.take()?;
        slot.generation = slot.generation.wrapping_add(1);
        self.free.push(handle.index);
        self.len -= 1;
        if let State::Flying { body, .. } = blob.state {
            world.remove_body_with_colliders(body, true);
        }
        Some(blob)
    }

    /// The blob of a handle, if it is alive.
    pub fn get(&self, handle: BlobHandle) -> Option<&FluidBlob> {
        let slot = self.slots.get(handle.index as usize)?;
        (slot.generation == handle.generation)
            .then_some(slot.blob.as_ref())
            .flatten()
    }

    pub(crate) fn get_mut(&mut self, handle: BlobHandle) -> Option<&mut FluidBlob> {
        let slot = self.slots.get_mut(handle.index as usize)?;
        if slot.generation == handle.generation {
            slot.blob.as_mut()
        } else {
            None
        }
    }

    /// True when the handle's blob is alive.
    pub fn contains(&self, handle: BlobHandle) -> bool {
        self.get(handle).is_some()
    }

    /// Every blob with its handle, in handle-index order.
    pub fn iter(&self) -> impl Iterator<Item = (BlobHandle, &FluidBlob)> {
        self.slots.iter().enumerate().filter_map(|(i, s)| {
            s.blob.as_ref().map(|b| {
                (
                    BlobHandle {
                        index: i as u32,
                        generation: s.generation,
                    },
                    b,
                )
            })
        })
    }

    pub(crate) fn iter_mut(&mut self) -> impl Iterator<Item = &mut FluidBlob> {
        self.slots.iter_mut().filter_map(|s| s.blob.as_mut())
    }

    /// True when the collider is a flying blob's.
    pub fn is_blob_collider(&self, collider: ColliderHandle) -> bool {
        self.iter().any(|(_, b)| b.collider() == Some(collider))
    }
}

impl std::ops::Index<BlobHandle> for BlobSet {
    type Output = FluidBlob;
    fn index(&self, handle: BlobHandle) -> &FluidBlob {
        self.get(handle).expect("BlobSet: no blob with this handle")
    }
}
