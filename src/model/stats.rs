//! What a step did and what it cost ([`StepStats`]), and the momentum it gave obstacles
//! ([`ObstacleImpulse`]): written by both models, summed by the pipeline.

use crate::math::{Real, Vector};
use std::time::Instant;

/// Momentum the flow gave one obstacle over a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleImpulse {
    /// The obstacle's id (see [`crate::ObstacleHit::id`]).
    pub obstacle: u64,
    /// The total impulse, N s.
    pub impulse: Vector,
    /// The sum of the contact points (divide by `contacts` for their mean), m.
    pub point_sum: Vector,
    /// How many point contacts made it.
    pub contacts: u32,
}

/// What one [`crate::FrfPipeline::step`] did and what it cost.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepStats {
    /// Sub-steps taken.
    pub substeps: u32,
    /// Simulated time dropped because `max_substeps` was reached, s.
    pub dropped_time: Real,
    /// Ray casts made.
    pub rays: usize,
    /// Interacting repulsion pairs summed, over all sub-steps.
    pub pairs: usize,
    /// Wall time in ground sampling (steps 1, 2 and 9), microseconds.
    pub sampling_us: f64,
    /// Wall time in the repulsion (step 3), microseconds.
    pub repulsion_us: f64,
    /// Wall time sliding the points (steps 4-8), microseconds.
    pub slide_us: f64,
    /// Wall time rebuilding SV and correcting the volume (steps 10-11), microseconds.
    pub rebuild_us: f64,
    /// Wall time of the whole step, microseconds.
    pub total_us: f64,
    /// The blob slept through the step: nothing was computed (see [`crate::Blob::is_asleep`]).
    pub asleep: bool,
}

/// A step's statistics and obstacle pushes, as a model writes them.
#[derive(Debug, Default, Clone)]
pub(crate) struct StepReport {
    pub stats: StepStats,
    /// Sorted by obstacle id.
    pub impulses: Vec<ObstacleImpulse>,
}

impl StepReport {
    /// Empties both, for a new step.
    pub fn clear(&mut self) {
        self.stats = StepStats::default();
        self.impulses.clear();
    }

    /// Adds one point's push on obstacle `id` at `point` (N s), keeping the list sorted by id.
    pub fn record_impulse(&mut self, id: u64, point: Vector, impulse: Vector) {
        match self.impulses.binary_search_by_key(&id, |e| e.obstacle) {
            Ok(k) => {
                let e = &mut self.impulses[k];
                e.impulse += impulse;
                e.point_sum += point;
                e.contacts += 1;
            }
            Err(k) => self.impulses.insert(
                k,
                ObstacleImpulse {
                    obstacle: id,
                    impulse,
                    point_sum: point,
                    contacts: 1,
                },
            ),
        }
    }
}

/// Adds one blob's statistics to a sum over blobs (`substeps` and `dropped_time`: the most).
pub(crate) fn add_stats(total: &mut StepStats, s: &StepStats) {
    total.substeps = total.substeps.max(s.substeps);
    total.dropped_time = total.dropped_time.max(s.dropped_time);
    total.rays += s.rays;
    total.pairs += s.pairs;
    total.sampling_us += s.sampling_us;
    total.repulsion_us += s.repulsion_us;
    total.slide_us += s.slide_us;
    total.rebuild_us += s.rebuild_us;
    total.total_us += s.total_us;
}

/// Microseconds since `t`.
pub(crate) fn us(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e6
}
