//! How one control point meets the ground, for both models: flying and landing, sliding onto
//! the surface, stopping at a wall or an obstacle, leaving over an edge.
//!
//! This is geometry only. What a model does with a point's velocity when it lands, meets a
//! wall or pushes a prop is its own physics (the paper's adhesion, the calibrated model's layer
//! momentum), so [`Motion`] says where the point goes and why, and the model writes the
//! velocity. Every ray a move casts is counted by the caller from [`RAYS_PER_MOVE`].

use crate::ground::surface::{ObstacleHit, SlidingSurface, SurfaceHit};
use crate::ground::Sampler;
use crate::math::{Real, Vector};
use crate::params::FluidParams;

/// How far outside an obstacle a point that met it is put back, m.
const OBSTACLE_SKIN: Real = 1e-3;
/// A rise this much above the climbable slope, per metre of height, still counts as ground: the
/// rounding of two f32 heights (a few ulps), not a step a point may climb.
const CLIMB_ROUNDING: Real = 1e-6;
/// Rays one [`Motion::fly`] or [`Motion::slide`] casts.
pub(crate) const RAYS_PER_MOVE: u32 = 1;

/// Where a point in the air went over a sub-step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Flight {
    /// Where it is now, m.
    pub point: Vector,
    /// Its velocity, m/s: on landing, with the part into the ground absorbed.
    pub velocity: Vector,
    /// The ground's normal if it landed.
    pub landed: Option<Vector>,
}

/// Where a point on the ground went when moved towards a target.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Slide {
    /// Onto the ground at `hit`.
    Onto(SurfaceHit),
    /// Against a wall steeper than the climbable slope: the point stays where it was.
    /// `direction` is the horizontal unit direction it tried to move in.
    Wall {
        /// The horizontal unit direction of the move.
        direction: Vector,
    },
    /// Over an edge (no ground below the target, or a drop steeper than the climbable slope):
    /// the point leaves the ground at the target, as a [`Flight`] there would end (put back out
    /// of the ground if the target is under it).
    Edge(Flight),
}

/// The ground rules of one blob's points: its sampler's rays and its climbable slope.
pub(crate) struct Motion<'a> {
    sampler: &'a Sampler,
    /// The tangent of the steepest slope a point climbs (or drops down while on the ground).
    climb: Real,
    /// The cosine of that slope: a surface whose normal has at least this upward part is a
    /// floor a point lands on; a steeper one is a wall it is put back out of.
    floor: Real,
}

impl<'a> Motion<'a> {
    /// The rules of a blob with this sampler and these parameters.
    pub fn new(sampler: &'a Sampler, params: &FluidParams) -> Self {
        Self {
            sampler,
            climb: params.max_climb_slope.to_radians().tan().min(1e6),
            floor: params.max_climb_slope.to_radians().cos().max(0.0),
        }
    }

    /// A point in the air at `from` with `velocity`: ballistic under `gravity` over `h` s,
    /// landing on the first surface below the fall, where the velocity's part into the
    /// ground is absorbed (the impact) and its part along it kept.
    pub fn fly<S: SlidingSurface + ?Sized>(
        &self,
        surface: &S,
        from: Vector,
        velocity: Vector,
        gravity: Vector,
        h: Real,
    ) -> Flight {
        let vel = velocity + gravity * h;
        let target = from + vel * h;
        let top = from.y.max(target.y) + 1e-3;
        let origin = Vector::new(target.x, top, target.z);
        match surface.cast_down(origin, top - target.y + 1e-3) {
            Some(hit) => Flight {
                point: hit.point,
                velocity: vel - hit.normal * vel.dot(hit.normal),
                landed: Some(hit.normal),
            },
            None => self.in_air(surface, target, vel),
        }
    }

    /// A point that ends a move at `p` with velocity `vel`, off the ground: in the air there,
    /// unless `p` is under the ground (a move across a steep face, which the downward ray cast
    /// from under it misses). Then it leaves the ground by the nearest way: onto a floor it
    /// lands on, or out of a wall, a skin off it, with its velocity into the wall taken.
    fn in_air<S: SlidingSurface + ?Sized>(&self, surface: &S, p: Vector, vel: Vector) -> Flight {
        match surface.below(p) {
            None => Flight {
                point: p,
                velocity: vel,
                landed: None,
            },
            Some(out) if out.normal.y >= self.floor => Flight {
                point: out.point,
                velocity: vel - out.normal * vel.dot(out.normal),
                landed: Some(out.normal),
            },
            Some(out) => Flight {
                point: out.point + out.normal * OBSTACLE_SKIN,
                velocity: vel - out.normal * vel.dot(out.normal).min(0.0),
                landed: None,
            },
        }
    }

    /// The obstacle a point on the ground meets moving from `from` to `target`, and where it
    /// stops instead: just outside the obstacle.
    pub fn obstacle<S: SlidingSurface + ?Sized>(
        &self,
        surface: &S,
        from: Vector,
        target: Vector,
    ) -> Option<(ObstacleHit, Vector)> {
        surface
            .obstacle(from, target)
            .map(|ob| (ob, ob.point + ob.normal * OBSTACLE_SKIN))
    }

    /// A point on the ground at `from` moved towards `target` (already stopped at any
    /// obstacle) with velocity `vel`: onto the ground below the target, against a wall, or over
    /// an edge. The climb is judged by angle: a rise (or a drop) steeper than the climbable
    /// slope over the move's horizontal run, whatever the run.
    pub fn slide<S: SlidingSurface + ?Sized>(
        &self,
        surface: &S,
        from: Vector,
        target: Vector,
        vel: Vector,
    ) -> Slide {
        let ground = self.sampler.project(surface, target);
        let run = Vector::new(target.x - from.x, 0.0, target.z - from.z).length();
        let reach = self.climb * run + CLIMB_ROUNDING * (1.0 + from.y.abs());
        // A drop steeper than the climbable slope is an edge: the point leaves the ground there
        // and falls, rather than snapping down.
        let edge = ground.is_some_and(|hit| from.y - hit.point.y > reach);
        match ground.filter(|_| !edge) {
            Some(hit) if hit.point.y - from.y > reach => Slide::Wall {
                direction: Vector::new(target.x - from.x, 0.0, target.z - from.z)
                    .normalize_or_zero(),
            },
            Some(hit) => Slide::Onto(hit),
            None => Slide::Edge(self.in_air(surface, target, vel)),
        }
    }
}

/// `v` without its part along `d` (unit) when that part is positive: what a wall in the
/// direction `d` leaves of a velocity.
#[inline]
pub(crate) fn without_into(v: Vector, d: Vector) -> Vector {
    let into = v.dot(d);
    if into > 0.0 {
        v - d * into
    } else {
        v
    }
}
