//! One generated scene run with the contract checked after every step.

use crate::terrain::Terrain;
use frf::*;
use std::sync::{Arc, OnceLock};

/// Gravity, m/s^2.
pub const G: Real = 9.81;
/// A point this far under the ground is under it, m (f32 heights of a few metres round to
/// well under this).
pub const UNDER: Real = 1e-4;
/// A rise over a step's run beyond `tan(max_climb_slope) run` by more than this is a climb, m.
pub const CLIMB_SLACK: Real = 1e-4;

/// A small blob (61 points, 0.8 m across) so that the generated runs take seconds in debug.
pub fn rest() -> Arc<RestShape> {
    static REST: OnceLock<Arc<RestShape>> = OnceLock::new();
    REST.get_or_init(|| Arc::new(RestShape::cap(0.4, 0.2, 4, 61).expect("cap")))
        .clone()
}

/// What broke the contract, counted over every point after every step.
#[derive(Debug, Default, Clone, Copy)]
pub struct Violations {
    /// Point-steps checked.
    pub checked: usize,
    /// Points under the ground.
    pub below: usize,
    /// Points on the ground that rose steeper than the climbable slope.
    pub climbed: usize,
    /// Points faster than the free-fall bound.
    pub too_fast: usize,
    /// The deepest point under the ground, m; the steepest climb's excess rise, m; the largest
    /// ratio of a speed to its bound.
    pub worst: (Real, Real, Real),
    /// The largest `|V / V0 - 1|` of the enclosed volume after a frame with every point on
    /// the ground, and after any frame.
    pub volume: (Real, Real),
}

impl Violations {
    pub fn add(&mut self, o: &Violations) {
        self.checked += o.checked;
        self.below += o.below;
        self.climbed += o.climbed;
        self.too_fast += o.too_fast;
        self.worst.0 = self.worst.0.max(o.worst.0);
        self.worst.1 = self.worst.1.max(o.worst.1);
        self.worst.2 = self.worst.2.max(o.worst.2);
        self.volume.0 = self.volume.0.max(o.volume.0);
        self.volume.1 = self.volume.1.max(o.volume.1);
    }
}

/// A blob of `params` dropped at `drop` (centre, velocity) onto `t`, run `seconds` at frames
/// of `dt`, the contract checked after every frame:
/// - no point under the ground by more than [`UNDER`];
/// - no point supported before and after a frame rose more than `tan(max_climb_slope)` times
///   its horizontal run, plus [`CLIMB_SLACK`];
/// - no point faster than `sqrt(v0^2 + 2 g (y_max - y))`, `v0` the fastest start speed and
///   `y_max` the highest of the blob's start (its SV) and the ground, nor than the bound the
///   pipeline holds it to, [`Blob::speed_bound`].
pub fn run_checked(
    t: &Terrain,
    params: FluidParams,
    (at, v): (Vector, Vector),
    dt: Real,
    seconds: Real,
) -> Violations {
    let climb = params.max_climb_slope.to_radians().tan();
    let mut blob = BlobBuilder::new(rest())
        .params(params)
        .position(Vector::new(at.x, t.top + 1.0, at.z))
        .velocity(v)
        .build(&t.surface)
        .expect("blob builds");
    let v0 = blob.max_speed();
    let y_max = blob
        .surface_vertices()
        .iter()
        .chain(blob.control_points())
        .map(|p| p.y)
        .fold(t.top, Real::max);
    let mut pipeline = FrfPipeline::new();
    let mut out = Violations::default();
    let steps = (seconds / dt).round() as usize;
    for _ in 0..steps {
        let before: Vec<(Vector, bool)> = blob
            .control_points()
            .iter()
            .copied()
            .zip(blob.supported().iter().copied())
            .collect();
        pipeline.step(&mut blob, &t.surface, Vector::new(0.0, -G, 0.0), dt);
        let off = (blob.volume() / blob.rest().volume() - 1.0).abs();
        out.volume.1 = out.volume.1.max(off);
        if blob.supported().iter().all(|s| *s) {
            out.volume.0 = out.volume.0.max(off);
        }
        let now = blob
            .control_points()
            .iter()
            .zip(blob.supported())
            .zip(blob.velocities());
        for (((p, on), vel), (q, was_on)) in now.zip(&before) {
            out.checked += 1;
            let depth = t.depth(*p);
            if depth > UNDER {
                out.below += 1;
            }
            out.worst.0 = out.worst.0.max(depth);
            if *on && *was_on {
                let run = Vector::new(p.x - q.x, 0.0, p.z - q.z).length();
                let excess = (p.y - q.y) - climb * run;
                if excess > CLIMB_SLACK {
                    out.climbed += 1;
                }
                out.worst.1 = out.worst.1.max(excess);
            }
            let bound = (v0 * v0 + 2.0 * G * (y_max - p.y).max(0.0)).sqrt();
            let ratio = vel.length() / bound.max(1e-6);
            // The scene's bound, and the one the pipeline holds every point to (the blob's
            // energy head: its own start and, in the paper's model, the repulsion's share).
            let held = blob.speed_bound(p.y, G);
            if ratio > 1.0 + 1e-4 || vel.length() > held * (1.0 + 1e-5) + 1e-6 {
                out.too_fast += 1;
            }
            out.worst.2 = out.worst.2.max(ratio);
        }
    }
    out
}
