//! A flying blob's arrival on the ground: the velocity it really has when it hits, from the
//! drop it made in the step, whatever the step's length.

use super::blob_set::{BlobHandle, BlobSet};
use crate::math::Real;
use crate::Vector;
use rapier3d::prelude::PhysicsWorld;

/// A flying blob's motion before rapier's step.
pub(crate) struct Arrival {
    pub blob: BlobHandle,
    pub linvel: Vector,
    pub angvel: Vector,
    /// Its centre of mass, m.
    pub centre: Vector,
}

impl Arrival {
    /// The velocity it hits the ground with, its centre now at `centre`: what it had plus
    /// gravity over the part of the step it really fell, `v + g tau`, with `tau` (at most the
    /// step) the time free fall takes over the drop its centre made, so the speed is never
    /// more than free fall allows (the contact solver's answer is not the arrival). With a
    /// long step the contact stops the body short of where gravity alone takes it: a 1 s step
    /// at a 0.3 m fall hands off 2.4 m/s, not the step's whole 9.8.
    pub fn impact_velocity(&self, gravity: Vector, dt: Real, centre: Vector) -> Vector {
        let g = gravity.length();
        if !g.is_finite() || g <= 0.0 {
            return self.linvel;
        }
        let down = gravity / g;
        let (falling, drop) = (self.linvel.dot(down), (centre - self.centre).dot(down));
        // g tau^2 / 2 + falling tau = drop.
        let disc = falling * falling + 2.0 * g * drop;
        let tau = if disc > 0.0 {
            ((disc.sqrt() - falling) / g).clamp(0.0, dt)
        } else {
            0.0
        };
        self.linvel + gravity * tau
    }
}

impl Arrival {
    /// After rapier's step: a body the step stopped short (continuous collision detection
    /// puts it at the time of impact but leaves it the whole step's velocity) keeps only the
    /// downward speed its real drop gives ([`Arrival::impact_velocity`]). Free flight, where
    /// the drop is the whole step's, is left as rapier made it.
    pub fn clamp_fall(&self, world: &mut PhysicsWorld, blobs: &BlobSet, dt: Real) {
        let gravity = world.gravity;
        let Some(rb) = blobs
            .get(self.blob)
            .and_then(|b| b.body())
            .and_then(|h| world.bodies.get_mut(h))
        else {
            return;
        };
        let down = gravity.normalize_or_zero();
        let v = rb.linvel();
        let excess = (v - self.impact_velocity(gravity, dt, rb.center_of_mass())).dot(down);
        // Less is rounding in the drop's arithmetic.
        if excess > 1e-4 * (1.0 + gravity.length() * dt) {
            rb.set_linvel(v - down * excess, true);
        }
    }
}
