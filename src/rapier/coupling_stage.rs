//! The coupling stages of [`FluidPipeline`]: after rapier's step, the immersed props get
//! their true velocities back and the fluid the drag's reaction; after the fluid's step, the
//! flow's pushes on props and the buoyancy and drag they feel over the next step.

use super::blob_set::BlobSet;
use super::coupling::{self, PropForces};
use super::fluid_blob::State;
use super::fluid_weight::weights_on_bodies;
use super::pipeline::FluidPipeline;
use super::prop_forces::{immerse_props, prop_entry, push_props};
use crate::math::{Real, Vector};
use rapier3d::prelude::{ColliderHandle, PhysicsWorld};

impl FluidPipeline {
    /// After rapier's step: the immersed props moved with their planned mean velocities; they
    /// get their true velocities back, and the fluid the drag's reaction, from how far each
    /// prop really moved (a prop held by a contact drags nothing).
    pub(super) fn finish_plans(&mut self, world: &mut PhysicsWorld, blobs: &mut BlobSet, dt: Real) {
        self.drags.clear();
        for plan in self.plans.drain(..) {
            let Some(rb) = world.bodies.get_mut(plan.body) else {
                continue;
            };
            let moved = rb.center_of_mass() - plan.start;
            let v = coupling::true_velocity(plan.linear_mean, plan.linear_end, rb.linvel());
            let w = plan.angular_end + (rb.angvel() - plan.angular_mean);
            rb.set_linvel(v, true);
            rb.set_angvel(w, true);
            for part in plan.parts {
                // The drag's impulse over the step, -6 pi mu R (x - u dt), on the prop; the
                // fluid it cuts gets it back, shared by weight.
                let impulse = -(moved - part.fluid_velocity * dt) * part.rate;
                self.drags.push((part.collider, impulse / dt));
                let Some(State::Sliding(blob)) = blobs.get_mut(part.blob).map(|b| &mut b.state)
                else {
                    continue;
                };
                // Each point by the mass it stands for, so the fluid gets exactly the momentum
                // the prop lost (the calibrated model's shares differ point to point).
                for &(i, weight) in &part.points {
                    blob.add_velocity(i, -impulse * (weight / blob.point_mass(i)));
                }
            }
        }
    }

    /// Stage 4: the flow's pushes on the props (impulses), and the motion the fluid gives the
    /// props inside it over rapier's next step: buoyancy and drag (Schiller-Naumann) integrated with
    /// gravity in closed form (`coupling::plan`).
    pub(super) fn couple(
        &mut self,
        world: &mut PhysicsWorld,
        blobs: &mut BlobSet,
        blob_colliders: &[ColliderHandle],
        impulses: Vec<(ColliderHandle, Vector, Vector)>,
        dt: Real,
    ) {
        let mut forces: Vec<PropForces> = Vec::new();
        push_props(world, &mut forces, impulses);
        if !self.ground.moving_bodies {
            for &(h, drag) in &self.drags {
                if let Some(k) = prop_entry(&mut forces, world, h) {
                    forces[k].drag += drag;
                }
            }
            let soaks = immerse_props(world, blobs, blob_colliders, &mut forces);
            self.apply_soaks(world, soaks, dt);
        } else {
            // The fluid standing on moving bodies weighs on them (taken back next step).
            for (body, f, t) in weights_on_bodies(world, blobs, blob_colliders) {
                if let Some(rb) = world.bodies.get_mut(body) {
                    rb.add_force(f, true);
                    rb.add_torque(t, true);
                    self.applied.push((body, f, t));
                }
            }
        }
        self.prop_forces = forces;
    }

    /// Buoyancy and drag on each immersed body: a drag plan rapier's step follows, or (no drag)
    /// buoyancy as a force rapier integrates with gravity.
    fn apply_soaks(&mut self, world: &mut PhysicsWorld, soaks: Vec<coupling::Soak>, dt: Real) {
        let gravity = world.gravity;
        for soak in soaks {
            let Some(rb) = world.bodies.get_mut(soak.body) else {
                continue;
            };
            let (body, buoyancy, torque) = (soak.body, soak.buoyancy, soak.torque);
            match coupling::plan(rb, gravity, soak, dt) {
                Some(plan) => {
                    // rapier moves the body at the step's mean velocity, its gravity taken off
                    // by a force (taken back after the step); buoyancy and drag are in the
                    // plan.
                    let weight = gravity * (rb.gravity_scale() * rb.mass());
                    rb.add_force(-weight, true);
                    self.applied.push((body, -weight, Vector::ZERO));
                    rb.set_linvel(plan.linear_mean, true);
                    rb.set_angvel(plan.angular_mean, true);
                    self.plans.push(plan);
                }
                None => {
                    rb.add_force(buoyancy, true);
                    rb.add_torque(torque, true);
                    self.applied.push((body, buoyancy, torque));
                }
            }
        }
    }
}
