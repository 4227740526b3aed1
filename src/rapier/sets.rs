//! rapier's separate sets, for a scene not held in a [`PhysicsWorld`]: what rapier's own
//! `PhysicsPipeline::step` takes. The fluid's stages run on a world the sets are moved into
//! for the step and moved back out of (a swap of each set, no copy), so the two ways give the
//! same bits.

use crate::math::Vector;
use rapier3d::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager,
    MultibodyJointSet, NarrowPhase, PhysicsPipeline, PhysicsWorld, RigidBodySet, SoftBodySet,
};

/// A rapier scene as separate sets (rapier's query pipeline is the broad phase's
/// `as_query_pipeline`, so it needs no set of its own): what
/// [`super::FluidPipeline::step_with_sets`] steps.
pub struct RapierSets<'a> {
    /// Gravity, m/s^2.
    pub gravity: Vector,
    /// rapier's integration parameters (the step `dt`, s, among them).
    pub integration_parameters: &'a IntegrationParameters,
    /// rapier's physics pipeline.
    pub physics_pipeline: &'a mut PhysicsPipeline,
    /// The islands.
    pub islands: &'a mut IslandManager,
    /// The broad phase.
    pub broad_phase: &'a mut BroadPhaseBvh,
    /// The narrow phase.
    pub narrow_phase: &'a mut NarrowPhase,
    /// The rigid bodies.
    pub bodies: &'a mut RigidBodySet,
    /// The colliders.
    pub colliders: &'a mut ColliderSet,
    /// The impulse joints.
    pub impulse_joints: &'a mut ImpulseJointSet,
    /// The multibody joints.
    pub multibody_joints: &'a mut MultibodyJointSet,
    /// The soft bodies.
    pub soft_bodies: &'a mut SoftBodySet,
    /// The continuous collision detection solver.
    pub ccd_solver: &'a mut CCDSolver,
}

/// A world to move the sets into, kept between steps so that nothing is built per step.
#[derive(Default)]
pub(crate) struct Scratch(pub Box<PhysicsWorld>);

impl std::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Scratch")
    }
}

impl RapierSets<'_> {
    /// Swaps every set with the world's (twice is the identity).
    fn swap(&mut self, w: &mut PhysicsWorld) {
        use std::mem::swap;
        swap(self.physics_pipeline, &mut w.physics_pipeline);
        swap(self.islands, &mut w.islands);
        swap(self.broad_phase, &mut w.broad_phase);
        swap(self.narrow_phase, &mut w.narrow_phase);
        swap(self.bodies, &mut w.bodies);
        swap(self.colliders, &mut w.colliders);
        swap(self.impulse_joints, &mut w.impulse_joints);
        swap(self.multibody_joints, &mut w.multibody_joints);
        swap(self.soft_bodies, &mut w.soft_bodies);
        swap(self.ccd_solver, &mut w.ccd_solver);
    }

    /// Runs `f` on `scratch` holding these sets, then gives them back.
    pub(crate) fn with_world<R>(
        &mut self,
        scratch: &mut PhysicsWorld,
        f: impl FnOnce(&mut PhysicsWorld) -> R,
    ) -> R {
        scratch.gravity = self.gravity;
        scratch.integration_parameters = *self.integration_parameters;
        self.swap(scratch);
        let r = f(scratch);
        self.swap(scratch);
        r
    }
}
