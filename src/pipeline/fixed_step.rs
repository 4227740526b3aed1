//! The fixed-step accumulator, for scenes stepped the way rapier's are.

use crate::math::Real;

/// A fixed-step accumulator, the way rapier scenes are stepped: feed it each frame's wall time
/// and it says how many steps of its fixed `dt` to take; the remainder carries over to the next
/// frame. A frame longer than `max_steps` steps (a hitch, a breakpoint) takes only
/// `max_steps` and drops the rest of its time (counted in [`FixedStep::dropped_time`]), so
/// a slow frame never snowballs. [`FixedStep::alpha`] says how far real time has run past the
/// last step, to blend what is drawn between the last two states.
///
/// (Without it, [`FrfPipeline::step`](super::FrfPipeline::step) takes any `dt` and cuts it into sub-steps of at most
/// `max_substep` itself; the accumulator is for scenes whose rapier world wants a fixed dt.)
///
/// ```
/// use frf::pipeline::FixedStep;
/// let mut clock = FixedStep::new(1.0 / 60.0);
/// assert_eq!(clock.advance(1.0 / 60.0), 1);
/// assert_eq!(clock.advance(0.5 / 60.0), 0); // half a step waits
/// assert_eq!(clock.advance(0.5 / 60.0), 1);
/// assert_eq!(clock.advance(0.5), 30); // a 0.5 s hitch: 30 steps (the default cap)
/// assert_eq!(clock.advance(2.0), 30); // beyond the cap the time is dropped
/// assert!((clock.dropped_time() - 1.5).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FixedStep {
    dt: Real,
    max_steps: u32,
    accumulated: f64,
    dropped: f64,
    steps: u64,
}

impl FixedStep {
    /// Steps of `dt` s (clamped to at least 1 us), at most as many per frame as cover 0.5 s.
    pub fn new(dt: Real) -> Self {
        let dt = if dt.is_finite() {
            dt.max(1e-6)
        } else {
            1.0 / 60.0
        };
        Self {
            dt,
            max_steps: (0.5 / dt as f64).ceil().max(1.0) as u32,
            accumulated: 0.0,
            dropped: 0.0,
            steps: 0,
        }
    }

    /// At most `max_steps` steps per frame (at least 1).
    #[must_use]
    pub fn with_max_steps(mut self, max_steps: u32) -> Self {
        self.max_steps = max_steps.max(1);
        self
    }

    /// The fixed step, s.
    pub fn dt(&self) -> Real {
        self.dt
    }

    /// Adds a frame of `frame_time` s and returns how many fixed steps to take now. Negative
    /// or non-finite frame times count as zero.
    pub fn advance(&mut self, frame_time: f64) -> u32 {
        if frame_time > 0.0 && frame_time.is_finite() {
            self.accumulated += frame_time;
        }
        let dt = self.dt as f64;
        // A frame of exactly dt (in f64, against dt in f32) is one step, not zero.
        let wanted = (self.accumulated / dt + 1e-4).floor().max(0.0);
        let n = wanted.min(self.max_steps as f64);
        if wanted > n {
            self.dropped += (wanted - n) * dt;
            self.accumulated -= (wanted - n) * dt;
        }
        self.accumulated -= n * dt;
        self.steps += n as u64;
        n as u32
    }

    /// [`FixedStep::advance`], calling `step(dt)` once per fixed step; returns the steps taken.
    pub fn run(&mut self, frame_time: f64, mut step: impl FnMut(Real)) -> u32 {
        let n = self.advance(frame_time);
        for _ in 0..n {
            step(self.dt);
        }
        n
    }

    /// How far real time has run past the last step, in steps, in [0, 1).
    pub fn alpha(&self) -> Real {
        (self.accumulated / self.dt as f64).clamp(0.0, 0.999_999) as Real
    }

    /// Time dropped by frames longer than `max_steps` steps, s.
    pub fn dropped_time(&self) -> f64 {
        self.dropped
    }

    /// Simulated time: steps taken times dt, s.
    pub fn simulated_time(&self) -> f64 {
        self.steps as f64 * self.dt as f64
    }
}
