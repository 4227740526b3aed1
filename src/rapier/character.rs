//! Characters in the fluid: what a collider (a character's capsule) standing or sinking in the
//! fluid feels, and how that slows the motion a `KinematicCharacterController` is asked for.
//!
//! The immersed part is measured as the props' is (the overlap of the collider's vertical
//! extent with the fluid's columns on an 8 x 8 grid over its footprint). On it act
//!
//! - viscous drag, Stokes' law on the sphere of the immersed volume (radius R):
//!   `F = 6 pi mu R v` (N), the props' law without its inertial correction (a character is
//!   slow: `Re = 2 R rho v / mu` is 1e-3 in glue at 1 m/s);
//! - the yield stress: a Bingham fluid holds a sphere still below the force
//!   `F_y = 14 pi R^2 tau_y` (N). That is Beris, Tsamopoulos, Armstrong & Brown's (1985, J.
//!   Fluid Mech. 158:219) yield criterion `Y = 3 tau_y / (2 R g drho) = 0.143` solved for the
//!   net weight `4/3 pi R^3 g drho` it holds;
//! - buoyancy, `rho g V` (N, up).
//!
//! Moving through it is quasi-steady (the drag's relaxation time `m / (6 pi mu R)` is
//! milliseconds in glue): a character driving with force `F` (N) walks at
//! `v = min(v_wanted, (F - F_y) / (6 pi mu R))`, and one of mass `m` sinks at the balance of
//! its net weight against the drag, `v_s = (m g - rho g V - F_y) / (6 pi mu R)` (0 once it
//! floats or the yield stress holds it), both relative to the fluid's own motion.

use super::blob_set::BlobSet;
use super::coupling::immersion;
use crate::math::{Real, Vector, UP};
use rapier3d::prelude::Collider;

/// Beris et al.'s (1985) yield force coefficient: `F_y = YIELD_COEFFICIENT pi R^2 tau_y`.
pub const YIELD_COEFFICIENT: Real = 14.0;

/// What a character's collider feels from the fluid around it (all sliding blobs together).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharacterFluid {
    /// How deep it stands in the fluid: the largest height of fluid over its bottom, m.
    pub depth: Real,
    /// The volume of fluid it displaces, m^3.
    pub volume: Real,
    /// The fluid's mean velocity over the immersed part, m/s.
    pub fluid_velocity: Vector,
    /// The fluid's density, kg/m^3 (volume-weighted over the blobs it is in).
    pub density: Real,
    /// Its viscosity, Pa s (volume-weighted).
    pub viscosity: Real,
    /// Its yield stress, Pa (volume-weighted).
    pub yield_stress: Real,
}

impl CharacterFluid {
    /// The radius of the sphere of the immersed volume, m.
    pub fn radius(&self) -> Real {
        (3.0 * self.volume / (4.0 * std::f32::consts::PI)).cbrt()
    }

    /// The viscous drag per unit speed, `6 pi mu R`, kg/s.
    pub fn drag_rate(&self) -> Real {
        6.0 * std::f32::consts::PI * self.viscosity.max(0.0) * self.radius()
    }

    /// The force the yield stress holds still, `14 pi R^2 tau_y`, N.
    pub fn yield_force(&self) -> Real {
        let r = self.radius();
        YIELD_COEFFICIENT * std::f32::consts::PI * r * r * self.yield_stress.max(0.0)
    }

    /// The speed (m/s) a character driving with `drive` N walks at through the fluid, wanting
    /// `wanted` m/s: `min(wanted, (drive - F_y) / (6 pi mu R))`, relative to the fluid.
    pub fn walking_speed(&self, wanted: Real, drive: Real) -> Real {
        let rate = self.drag_rate();
        // NaN (no viscosity known) walks freely too.
        if rate.is_nan() || rate <= 0.0 {
            return wanted;
        }
        ((drive - self.yield_force()).max(0.0) / rate).min(wanted)
    }

    /// The speed (m/s, downwards) a character of `mass` kg sinks at under gravity `g` (m/s^2):
    /// `(m g - rho g V - F_y) / (6 pi mu R)`, 0 when it floats or the yield stress holds it.
    /// `None` without drag (it falls freely).
    pub fn sinking_speed(&self, mass: Real, g: Real) -> Option<Real> {
        let rate = self.drag_rate();
        (rate > 0.0).then(|| {
            let net = mass * g - self.density * g * self.volume - self.yield_force();
            net.max(0.0) / rate
        })
    }

    /// The velocity (m/s) a kinematic character should move at this step, given the one it
    /// wants (`wanted`, m/s, its fall included), its `mass` (kg), the force it walks with
    /// (`drive`, N) and `gravity` (m/s^2): the horizontal part slowed to the walking speed,
    /// the fall to the sinking speed, both relative to the fluid (which carries it).
    pub fn slowed(&self, wanted: Vector, mass: Real, drive: Real, gravity: Vector) -> Vector {
        let up = (-gravity).try_normalize().unwrap_or(UP);
        let g = gravity.length();
        let rel = wanted - self.fluid_velocity;
        let vertical = rel.dot(up);
        let horizontal = rel - up * vertical;
        let speed = horizontal.length();
        let walk = if speed > 0.0 {
            horizontal * (self.walking_speed(speed, drive) / speed)
        } else {
            Vector::ZERO
        };
        let fall = if vertical < 0.0 {
            self.sinking_speed(mass, g)
                .map_or(vertical, |s| vertical.max(-s))
        } else {
            // Climbing out is walking upwards.
            self.walking_speed(vertical, drive)
        };
        self.fluid_velocity + walk + up * fall
    }
}

impl BlobSet {
    /// What `collider` (a character's capsule, anywhere: with or without a body) feels from
    /// the sliding blobs' fluid now; `None` when it is in none.
    pub fn character_fluid(&self, collider: &Collider) -> Option<CharacterFluid> {
        let aabb = collider.compute_aabb();
        let (mut volume, mut moment) = (0.0, Vector::ZERO);
        let mut depth: Real = 0.0;
        let (mut density, mut viscosity, mut yield_stress) = (0.0, 0.0, 0.0);
        for (_, b) in self.iter() {
            let Some(s) = b.sliding() else {
                continue;
            };
            let (lo, hi) = s.bounds();
            if lo.cmpgt(aabb.maxs).any() || hi.cmplt(aabb.mins).any() {
                continue;
            }
            let Some(imm) = immersion(s, collider) else {
                continue;
            };
            let p = s.params();
            volume += imm.volume;
            depth = depth.max(imm.depth);
            moment += imm.fluid_velocity * imm.volume;
            density += p.density * imm.volume;
            viscosity += p.viscosity * imm.volume;
            yield_stress += p.yield_stress * imm.volume;
        }
        (volume > 0.0).then(|| CharacterFluid {
            depth,
            volume,
            fluid_velocity: moment / volume,
            density: density / volume,
            viscosity: viscosity / volume,
            yield_stress: yield_stress / volume,
        })
    }
}
