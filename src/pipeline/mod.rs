//! One FRF step over a blob on a surface: the paper's eleven steps, as named stages in order.
//!
//! A frame of `dt` seconds is cut into equal sub-steps no longer than `max_substep` (and no
//! longer than the repulsion's stable step). Each sub-step runs
//! [`sample_ground`](FrfPipeline) (steps 1-2, only where the ground is not already known),
//! `repulsion` (step 3), `slide` (steps 4-8: pull, adhesion, move, back onto the surface) and
//! `resample` (step 9 at the new positions). Once per frame, `rebuild_surface` runs steps
//! 10-11 (redistribution, thickness, SV) and the volume correction, `contain` checks that
//! nothing became non-finite, and `settle` puts a blob that has come to rest to sleep (a
//! sleeping blob's step is a few comparisons, until something wakes it).
//!
//! The per-point stages run one point after the other, or with the `parallel` feature on
//! rayon's threads ([`FrfPipeline::step_parallel`], [`FrfPipeline::step_all_parallel`]) with
//! the same bits. [`FixedStep`] is the fixed-step accumulator for scenes stepped rapier-style.

use crate::blob::{Blob, BlobStatus};
use crate::ground::surface::SlidingSurface;
use crate::ground::{Ground, Sampler};
use crate::math::{is_finite, Real, Vector, UP};
use crate::model::paper::laws::AdhesionLaw;
use crate::model::paper::repulsion::{self, RepulsionScratch};
use crate::params::{FluidParams, NormalRule, SlopeRule};
use std::time::Instant;

/// How far outside an obstacle a point that met it is put back, m.
const OBSTACLE_SKIN: Real = 1e-3;
/// A rise this much above the climbable slope still counts as ground (surface noise), m.
const CLIMB_TOLERANCE: Real = 0.01;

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

/// What one [`FrfPipeline::step`] did and what it cost.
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
    /// The blob slept through the step: nothing was computed (see [`Blob::is_asleep`]).
    pub asleep: bool,
}

/// Runs FRF steps. Holds only reusable buffers and the last step's statistics; all state is in
/// the [`Blob`].
///
/// ```
/// use std::sync::Arc;
/// use frf::{BlobBuilder, FrfPipeline, ParrySurface, RestShape, Vector, terrain};
/// let slope = ParrySurface::heightfield(terrain::incline(40.0, 30.0, 0.0).unwrap());
/// let rest = Arc::new(RestShape::cap(1.0, 0.5, 7, 201).unwrap());
/// let mut blob = BlobBuilder::new(rest).build(&slope).unwrap();
/// let mut pipeline = FrfPipeline::new();
/// let start = blob.centroid();
/// for _ in 0..60 {
///     pipeline.step(&mut blob, &slope, Vector::new(0.0, -9.81, 0.0), 1.0 / 60.0);
/// }
/// assert!(blob.centroid().x > start.x + 0.1); // downhill is +x
/// ```
#[derive(Debug, Default, Clone)]
pub struct FrfPipeline {
    forces: Vec<Vector>,
    backup: Vec<Vector>,
    scratch: RepulsionScratch,
    impulses: Vec<ObstacleImpulse>,
    contact_dv: Vec<Vector>,
    grounds: Vec<Ground>,
    slid: Vec<Slid>,
    moved: Vec<bool>,
    rebuild: RebuildScratch,
    stats: StepStats,
}

/// How the per-point stages run: one point after the other, or (the `parallel` feature) on
/// rayon's threads. Either way each point's result is the same function of the same inputs,
/// written back in point order, so both give the same bits.
trait Exec<S: ?Sized> {
    const PARALLEL: bool;
    /// `out[i] = f(surface, i)` for i in 0..n.
    fn map<T: Send, F: Fn(&S, usize) -> T + Sync + Send>(
        surface: &S,
        n: usize,
        out: &mut Vec<T>,
        f: F,
    );
}

struct Serial;

impl<S: ?Sized> Exec<S> for Serial {
    const PARALLEL: bool = false;
    fn map<T: Send, F: Fn(&S, usize) -> T + Sync + Send>(
        surface: &S,
        n: usize,
        out: &mut Vec<T>,
        f: F,
    ) {
        out.clear();
        out.extend((0..n).map(|i| f(surface, i)));
    }
}

#[cfg(feature = "parallel")]
struct Parallel;

#[cfg(feature = "parallel")]
impl<S: ?Sized + Sync> Exec<S> for Parallel {
    const PARALLEL: bool = true;
    fn map<T: Send, F: Fn(&S, usize) -> T + Sync + Send>(
        surface: &S,
        n: usize,
        out: &mut Vec<T>,
        f: F,
    ) {
        use rayon::prelude::*;
        // About eight pieces per thread: coarse enough that the splitting costs nothing next
        // to the work, fine enough to even out points that cost more (more rays). A fixed
        // piece size would leave a few large items (the volume sums' chunks) on one thread.
        let piece = (n / (8 * rayon::current_num_threads())).max(1);
        (0..n)
            .into_par_iter()
            .with_min_len(piece)
            .map(|i| f(surface, i))
            .collect_into_vec(out);
    }
}

/// What the slide did to one point.
#[derive(Debug, Clone, Copy)]
struct Slid {
    point: Vector,
    velocity: Vector,
    supported: bool,
    /// The ground's normal where the point went (the ray's, until `resample`).
    normal: Option<Vector>,
    /// The point moved, or its ground did: its ring must be sampled again.
    moved: bool,
    rays: u32,
    /// (obstacle, contact point, impulse) if it ran into one.
    impulse: Option<(u64, Vector, Vector)>,
}

/// What one point's slide reads of the point.
#[derive(Debug, Clone, Copy)]
struct PointIn {
    from: Vector,
    velocity: Vector,
    supported: bool,
    ground: Ground,
    force: Vector,
    /// The contact velocity change from other blobs, if any are near.
    dv: Option<Vector>,
}

/// What every point's slide reads of the blob and the step.
struct SlideCtx<'a> {
    sampler: &'a Sampler,
    adhesion: &'a dyn AdhesionLaw,
    params: &'a FluidParams,
    gravity: Vector,
    h: Real,
    inv_m: Real,
    climb: Real,
    mass: Real,
    /// The ground has not changed since it was sampled.
    ground_known: bool,
}

/// Steps 4-8 for point `i`: L from gravity along the slope (less what adhesion holds) plus
/// F_p/m; H damped by B; P moved by H dt and put back onto the surface. A point stops at walls
/// and obstacles, leaves the ground over an edge and falls freely until it lands.
fn slide_point<S: SlidingSurface + ?Sized>(c: &SlideCtx, surface: &S, pt: PointIn) -> Slid {
    let p = c.params;
    let (h, gravity) = (c.h, c.gravity);
    let from = pt.from;
    let mut out = Slid {
        point: from,
        velocity: pt.velocity,
        supported: pt.supported,
        normal: None,
        moved: true,
        rays: 0,
        impulse: None,
    };
    if !pt.supported {
        // In the air: ballistic, then land on the first surface below the fall.
        let vel = pt.velocity + gravity * h;
        let target = from + vel * h;
        let top = from.y.max(target.y) + 1e-3;
        let origin = Vector::new(target.x, top, target.z);
        out.rays = 1;
        match surface.cast_down(origin, top - target.y + 1e-3) {
            Some(hit) => {
                // The normal part of the velocity is absorbed, as at the impact.
                out.point = hit.point;
                out.velocity = vel - hit.normal * vel.dot(hit.normal);
                out.supported = true;
                out.normal = Some(hit.normal);
            }
            None => {
                out.point = target;
                out.velocity = vel;
            }
        }
        return out;
    }
    let g = &pt.ground;
    let pull = match p.slope {
        SlopeRule::FittedPlane => {
            let nrm = g.plane_normal;
            gravity - nrm * gravity.dot(nrm)
        }
        SlopeRule::LowestSample => {
            let s = g.lowest;
            let s2 = s.length_squared();
            if s2 > 1e-20 {
                s * (gravity.dot(s) / s2)
            } else {
                Vector::ZERO
            }
        }
    };
    let mut push = pt.force * c.inv_m;
    if p.tangent_velocity {
        // Only the repulsion along the ground moves a point; the part into the ground would be
        // turned sideways by the re-projection (a drift that never rests).
        let nrm = g.plane_normal;
        push -= nrm * push.dot(nrm);
    }
    let l = c.adhesion.hold(pull) + push;
    let v0 = match pt.dv {
        Some(dv) => pt.velocity + dv,
        None => pt.velocity,
    };
    let mut vel = c.adhesion.integrate(v0, l, h);
    let mut target = from + vel * h;
    if let Some(ob) = surface.obstacle(from, target) {
        // Stop at the obstacle; the velocity into it becomes its momentum.
        let into = vel.dot(ob.normal);
        if into < 0.0 {
            out.impulse = Some((ob.id, ob.point, ob.normal * (into * c.mass)));
            vel -= ob.normal * into;
        }
        target = ob.point + ob.normal * OBSTACLE_SKIN;
    }
    if vel == Vector::ZERO && c.ground_known {
        // Not moving on unchanged ground: the point stays exactly where it is.
        out.velocity = vel;
        out.moved = false;
        return out;
    }
    out.rays = 1;
    let ground = c.sampler.project(surface, target);
    let run = Vector::new(target.x - from.x, 0.0, target.z - from.z).length();
    // A drop steeper than the climbable slope is an edge: the point leaves the ground there
    // and falls, rather than snapping down.
    let edge = ground.is_some_and(|hit| from.y - hit.point.y > c.climb * run + CLIMB_TOLERANCE);
    match ground.filter(|_| !edge) {
        Some(hit) => {
            if hit.point.y - from.y > c.climb * run + CLIMB_TOLERANCE {
                // A wall: the point stays, and loses its velocity into the wall.
                let d = Vector::new(target.x - from.x, 0.0, target.z - from.z).normalize_or_zero();
                let into = vel.dot(d);
                if into > 0.0 {
                    vel -= d * into;
                }
                out.velocity = vel;
                out.moved = false;
                return out;
            }
            if p.tangent_velocity {
                vel -= hit.normal * vel.dot(hit.normal);
            }
            out.point = hit.point;
            out.normal = Some(hit.normal);
        }
        None => {
            // Over an edge: the point leaves the ground and falls.
            out.point = target;
            out.supported = false;
        }
    }
    out.velocity = vel;
    out
}

fn us(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e6
}

impl FrfPipeline {
    /// A pipeline with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// The last step's statistics.
    pub fn stats(&self) -> &StepStats {
        &self.stats
    }

    /// Advances `blob` by `dt` seconds on `surface` under `gravity` (m/s^2, e.g.
    /// `(0, -9.81, 0)`). A frozen blob, or `dt <= 0`, does nothing. Non-finite numbers never
    /// leave a step: a blob whose numbers break is put back and frozen.
    pub fn step(
        &mut self,
        blob: &mut Blob,
        surface: &dyn SlidingSurface,
        gravity: Vector,
        dt: Real,
    ) -> &StepStats {
        self.step_among(blob, surface, gravity, dt, &[], &[])
    }

    /// [`FrfPipeline::step`] with other blobs' control points near by (positions m and
    /// velocities m/s, held fixed over the step): they repel this blob's points with its own
    /// kernel, and within the kernel's reach a point's velocity towards one of them is halved
    /// away (the other blob's step takes the other half): an inelastic contact, so two blobs
    /// never pass through each other. Stepping every blob against the others' state from before
    /// any of them moved keeps the result independent of the order the blobs are stepped in.
    /// A blob of the calibrated model takes the other points as fluid adding to its free
    /// surface (whose slope pushes it back) and meets them in the same inelastic contact, within
    /// its kernel's support radius (`docs/CALIBRATED.md`).
    pub fn step_among(
        &mut self,
        blob: &mut Blob,
        surface: &dyn SlidingSurface,
        gravity: Vector,
        dt: Real,
        others: &[Vector],
        others_velocity: &[Vector],
    ) -> &StepStats {
        if blob.params.model == crate::params::ModelKind::Calibrated {
            // The calibrated model (src/calibrated): lubrication theory on the same points; the
            // other blobs' points add their fluid to the free surface, and meet this blob's in
            // the same inelastic contact.
            let (stats, impulses) = (&mut self.stats, &mut self.impulses);
            crate::model::calibrated::step(
                blob,
                surface,
                gravity,
                dt,
                others,
                others_velocity,
                stats,
                impulses,
            );
            return &self.stats;
        }
        self.run::<dyn SlidingSurface, Serial>(blob, surface, gravity, dt, others, others_velocity)
    }

    /// [`FrfPipeline::step`] with the per-point stages (ground sampling, repulsion, sliding)
    /// spread over rayon's threads (the `parallel` feature). The result is bitwise the serial
    /// step's: every point's numbers are computed by the same code from the same inputs, and
    /// every sum is taken in the serial order. Worth it from a few thousand control points.
    #[cfg(feature = "parallel")]
    pub fn step_parallel(
        &mut self,
        blob: &mut Blob,
        surface: &(dyn SlidingSurface + Sync),
        gravity: Vector,
        dt: Real,
    ) -> &StepStats {
        if blob.params.model != crate::params::ModelKind::Paper {
            return self.step(blob, surface, gravity, dt);
        }
        self.run::<dyn SlidingSurface + Sync, Parallel>(blob, surface, gravity, dt, &[], &[])
    }

    /// Steps every blob of `blobs` by `dt` on `surface`, one after the other, each on its own
    /// (no repulsion between them: see [`FrfPipeline::step_among`] for blobs that touch).
    /// Returns the summed statistics (wall times add up; `substeps` is the most any blob took).
    pub fn step_all(
        &mut self,
        blobs: &mut [Blob],
        surface: &dyn SlidingSurface,
        gravity: Vector,
        dt: Real,
    ) -> StepStats {
        let mut total = StepStats::default();
        for blob in blobs.iter_mut() {
            add_stats(&mut total, self.step(blob, surface, gravity, dt));
        }
        total.asleep = blobs.iter().all(|b| b.is_asleep());
        total
    }

    /// [`FrfPipeline::step_all`] on rayon's threads (the `parallel` feature): many blobs are
    /// stepped side by side, each serially; fewer blobs than threads are stepped one after
    /// the other with [`FrfPipeline::step_parallel`]. Either way every blob ends with the bits
    /// [`FrfPipeline::step_all`] gives it.
    #[cfg(feature = "parallel")]
    pub fn step_all_parallel(
        &mut self,
        blobs: &mut [Blob],
        surface: &(dyn SlidingSurface + Sync),
        gravity: Vector,
        dt: Real,
    ) -> StepStats {
        use rayon::prelude::*;
        let wall = Instant::now();
        let mut total = StepStats::default();
        if blobs.len() < rayon::current_num_threads() {
            for blob in blobs.iter_mut() {
                add_stats(&mut total, self.step_parallel(blob, surface, gravity, dt));
            }
        } else {
            let each: Vec<StepStats> = blobs
                .par_iter_mut()
                .map_init(FrfPipeline::new, |pipeline, blob| {
                    pipeline.step(blob, surface, gravity, dt).clone()
                })
                .collect();
            for s in &each {
                add_stats(&mut total, s);
            }
        }
        total.total_us = us(wall);
        total.asleep = blobs.iter().all(|b| b.is_asleep());
        total
    }

    fn run<S: SlidingSurface + ?Sized, E: Exec<S> + Exec<()>>(
        &mut self,
        blob: &mut Blob,
        surface: &S,
        gravity: Vector,
        dt: Real,
        others: &[Vector],
        others_velocity: &[Vector],
    ) -> &StepStats {
        let start = Instant::now();
        self.stats = StepStats::default();
        self.impulses.clear();
        if blob.status != BlobStatus::Active || !(dt > 0.0 && dt.is_finite()) || !is_finite(gravity)
        {
            return &self.stats;
        }
        if blob.asleep {
            if blob.ground_revision == Some(surface.revision())
                && !disturbed(blob, others, others_velocity)
            {
                blob.time += dt as f64;
                self.stats.asleep = true;
                self.stats.total_us = us(start);
                return &self.stats;
            }
            blob.wake();
        }
        let p = &blob.params;
        let (n, h, dropped) = if p.max_substep > 0.0 {
            let h_max = p.max_substep.min(blob.stable_dt);
            let wanted = (dt / h_max).ceil().max(1.0);
            if wanted > p.max_substeps as Real {
                let n = p.max_substeps;
                (n, h_max, dt - h_max * n as Real)
            } else {
                let n = wanted as u32;
                (n, dt / n as Real, 0.0)
            }
        } else {
            (1, dt, 0.0)
        };
        if dropped > 0.0 {
            log::warn!("frf: step of {dt} s needs more than {n} sub-steps; {dropped} s dropped");
        }
        self.stats.substeps = n;
        self.stats.dropped_time = dropped;

        // Keep the last finite state, to put back if this step breaks.
        self.backup.clear();
        self.backup.extend_from_slice(&blob.points);
        self.backup.extend_from_slice(&blob.velocities);
        self.backup.extend_from_slice(&blob.normals);

        if blob.ground_revision != Some(surface.revision()) {
            blob.ground_revision = None;
        }
        for _ in 0..n {
            self.sample_ground::<S, E>(blob, surface);
            self.repulsion::<S, E>(blob, others, others_velocity);
            self.slide::<S, E>(blob, surface, gravity, h);
            self.resample::<S, E>(blob, surface);
            blob.time += h as f64;
        }
        let t = Instant::now();
        rebuild::<E>(blob, &mut self.rebuild);
        self.stats.rebuild_us = us(t);
        self.contain(blob);
        settle(blob, dt - dropped);
        self.stats.total_us = us(start);
        &self.stats
    }

    /// Steps 1-2: sample the ground ring at every point, where it is not known already.
    fn sample_ground<S: SlidingSurface + ?Sized, E: Exec<S>>(
        &mut self,
        blob: &mut Blob,
        surface: &S,
    ) {
        if blob.ground_revision.is_some() {
            return;
        }
        let t = Instant::now();
        let (sampler, points) = (&blob.sampler, &blob.points);
        E::map(surface, points.len(), &mut self.grounds, |s, i| {
            let q = points[i];
            let normal = match sampler.project(s, q) {
                Some(hit) => hit.normal,
                None => UP,
            };
            sampler.sample(s, q, normal)
        });
        // The new rings take the old ones' place (the old become scratch): no copy.
        std::mem::swap(&mut blob.ground, &mut self.grounds);
        self.stats.rays += blob.points.len() * (1 + blob.sampler.rays_per_point());
        blob.ground_revision = Some(surface.revision());
        self.stats.sampling_us += us(t);
    }

    /// Step 3: the repulsion F_p on every point.
    fn repulsion<S: ?Sized, E: Exec<S>>(
        &mut self,
        blob: &mut Blob,
        others: &[Vector],
        others_velocity: &[Vector],
    ) {
        let t = Instant::now();
        self.forces.clear();
        self.forces.resize(blob.points.len(), Vector::ZERO);
        let eps = 1e-6 * blob.rest.spacing();
        #[cfg(feature = "parallel")]
        let accumulate = if E::PARALLEL {
            repulsion::accumulate_parallel
        } else {
            repulsion::accumulate
        };
        #[cfg(not(feature = "parallel"))]
        let accumulate = repulsion::accumulate;
        self.stats.pairs += accumulate(
            &blob.points,
            blob.kernel.as_ref(),
            blob.params.neighbour_search,
            eps,
            &mut self.forces,
            &mut self.scratch,
        );
        self.contact_dv.clear();
        if !others.is_empty() {
            self.contact_dv.resize(blob.points.len(), Vector::ZERO);
            self.stats.pairs += repulsion::accumulate_from(
                &blob.points,
                &blob.velocities,
                others,
                others_velocity,
                blob.kernel.as_ref(),
                eps,
                &mut self.forces,
                &mut self.contact_dv,
            );
        }
        self.stats.repulsion_us += us(t);
    }

    /// Steps 4-8 for every point (see [`slide_point`]).
    fn slide<S: SlidingSurface + ?Sized, E: Exec<S>>(
        &mut self,
        blob: &mut Blob,
        surface: &S,
        gravity: Vector,
        h: Real,
    ) {
        let t = Instant::now();
        let p = &blob.params;
        let ctx = SlideCtx {
            sampler: &blob.sampler,
            adhesion: blob.adhesion.as_ref(),
            params: p,
            gravity,
            h,
            inv_m: 1.0 / p.point_mass,
            climb: p.max_climb_slope.to_radians().tan().min(1e6),
            // The physical mass of one point, kg, for the momentum given to obstacles.
            mass: p.density * blob.rest.volume() / blob.points.len() as Real,
            ground_known: surface.revision() == blob.ground_revision.unwrap_or(u64::MAX),
        };
        let n = blob.points.len();
        let mut rays = 0;
        let mut hits = Vec::new();
        self.moved.clear();
        if E::PARALLEL {
            // Every point from the same inputs on the threads, then written back in order.
            let (points, velocities, supported, ground) = (
                &blob.points,
                &blob.velocities,
                &blob.supported,
                &blob.ground,
            );
            let (forces, contact_dv) = (&self.forces, &self.contact_dv);
            E::map(surface, n, &mut self.slid, |s, i| {
                let pt = PointIn {
                    from: points[i],
                    velocity: velocities[i],
                    supported: supported[i],
                    ground: ground[i],
                    force: forces[i],
                    dv: contact_dv.get(i).copied(),
                };
                slide_point(&ctx, s, pt)
            });
            rays = write_back(blob, &self.slid, &mut self.moved, &mut hits);
        } else {
            // One point after the other, in place (each point reads only its own inputs).
            for i in 0..n {
                let pt = PointIn {
                    from: blob.points[i],
                    velocity: blob.velocities[i],
                    supported: blob.supported[i],
                    ground: blob.ground[i],
                    force: self.forces[i],
                    dv: self.contact_dv.get(i).copied(),
                };
                let o = slide_point(&ctx, surface, pt);
                blob.points[i] = o.point;
                blob.velocities[i] = o.velocity;
                blob.supported[i] = o.supported;
                if let Some(nrm) = o.normal {
                    blob.ground[i].plane_normal = nrm;
                }
                self.moved.push(o.moved);
                rays += o.rays as usize;
                if let Some(hit) = o.impulse {
                    hits.push(hit);
                }
            }
        }
        for (id, at, impulse) in hits {
            self.record_impulse(id, at, impulse);
        }
        self.stats.rays += rays;
        self.stats.slide_us += us(t);
    }

    fn record_impulse(&mut self, id: u64, point: Vector, impulse: Vector) {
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

    /// The momentum the flow gave each obstacle during the last step (sorted by obstacle id).
    pub fn obstacle_impulses(&self) -> &[ObstacleImpulse] {
        &self.impulses
    }

    /// Step 9: the ground (and so N) at the points' new positions. A point that did not move
    /// (on unchanged ground) keeps the ring it has: sampling it again gives the same bits.
    fn resample<S: SlidingSurface + ?Sized, E: Exec<S>>(&mut self, blob: &mut Blob, surface: &S) {
        let t = Instant::now();
        match blob.params.normal {
            NormalRule::FittedPlane => {
                let (sampler, points, ground, moved) =
                    (&blob.sampler, &blob.points, &blob.ground, &self.moved);
                E::map(surface, points.len(), &mut self.grounds, |s, i| {
                    if moved[i] {
                        sampler.sample(s, points[i], ground[i].plane_normal)
                    } else {
                        ground[i]
                    }
                });
                // The new rings take the old ones' place (the old become scratch): no copy.
                std::mem::swap(&mut blob.ground, &mut self.grounds);
                for (nrm, g) in blob.normals.iter_mut().zip(&blob.ground) {
                    *nrm = g.plane_normal;
                }
                let resampled = self.moved.iter().filter(|m| **m).count();
                self.stats.rays += resampled * blob.sampler.rays_per_point();
                blob.ground_revision = Some(surface.revision());
            }
            NormalRule::SampleCross => {
                // The paper's N comes from the samples taken before the move; the ground at
                // the new positions is sampled at the start of the next step.
                for i in 0..blob.points.len() {
                    blob.normals[i] = blob.ground[i].cross_normal;
                }
                blob.ground_revision = None;
            }
        }
        self.stats.sampling_us += us(t);
    }

    /// Puts a blob whose numbers broke back to its last finite state, and freezes it.
    fn contain(&mut self, blob: &mut Blob) {
        let groups: [(&str, &[Vector]); 4] = [
            ("position", &blob.points),
            ("velocity", &blob.velocities),
            ("surface vertex", &blob.surface_vertices),
            ("normal", &blob.normals),
        ];
        let bad = groups.iter().find_map(|(name, values)| {
            values
                .iter()
                .position(|v| !is_finite(*v))
                .map(|k| (*name, k))
        });
        let scalars =
            blob.volume.is_finite() && blob.thickness_scale.is_finite() && is_finite(blob.centroid);
        let Some((what, k)) = bad.or_else(|| (!scalars).then_some(("surface vertex", 0))) else {
            return;
        };
        let n = blob.points.len();
        let reason = if what == "surface vertex" && blob.rest.drivers().is_some() {
            format!("non-finite surface vertex {k}")
        } else {
            format!("non-finite {what} at control point {k}")
        };
        log::error!("frf: blob frozen at t = {:.4} s: {reason}", blob.time);
        // The points, velocities and normals as they were before the step, and SV, lambda,
        // volume and centroid rebuilt from them: every output finite and consistent.
        blob.points.copy_from_slice(&self.backup[..n]);
        blob.velocities.copy_from_slice(&self.backup[n..2 * n]);
        blob.normals.copy_from_slice(&self.backup[2 * n..3 * n]);
        blob.ground_revision = None;
        if !blob.thickness_scale.is_finite() {
            blob.thickness_scale = 1.0;
        }
        rebuild_surface(blob);
        let rebuilt = blob.surface_vertices.iter().all(|v| is_finite(*v))
            && blob.lambda.iter().all(|l| l.is_finite())
            && blob.volume.is_finite()
            && blob.thickness_scale.is_finite()
            && is_finite(blob.centroid);
        if !rebuilt {
            // The laws themselves break: SV falls onto SC.
            flatten_surface(blob);
            blob.lambda.iter_mut().for_each(|l| *l = 1.0);
            blob.thickness_scale = 1.0;
            blob.volume = 0.0;
            blob.centroid = blob.mean_point();
        }
        blob.status = BlobStatus::Frozen {
            reason,
            time: blob.time,
        };
    }
}

/// A fixed-step accumulator, the way rapier scenes are stepped: feed it each frame's wall time
/// and it says how many steps of its fixed `dt` to take; the remainder carries over to the next
/// frame. A frame longer than `max_steps` steps (a hitch, a breakpoint) takes only
/// `max_steps` and drops the rest of its time (counted in [`FixedStep::dropped_time`]), so
/// a slow frame never snowballs. [`FixedStep::alpha`] says how far real time has run past the
/// last step, to blend what is drawn between the last two states.
///
/// (Without it, [`FrfPipeline::step`] takes any `dt` and cuts it into sub-steps of at most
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

/// Writes the slide's results back into the blob, each point's into its own slots (on the
/// threads with `parallel`: a serial copy of 100 000 points costs as much as a stage's gain);
/// `moved` gets each point's flag and `hits` the impulses in point order. Returns the rays cast.
fn write_back(
    blob: &mut Blob,
    slid: &[Slid],
    moved: &mut Vec<bool>,
    hits: &mut Vec<(u64, Vector, Vector)>,
) -> usize {
    let one = |o: &Slid, p: &mut Vector, v: &mut Vector, s: &mut bool, g: &mut Ground| {
        *p = o.point;
        *v = o.velocity;
        *s = o.supported;
        if let Some(nrm) = o.normal {
            g.plane_normal = nrm;
        }
        o.rays as usize
    };
    moved.clear();
    moved.resize(slid.len(), false);
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let piece = (slid.len() / (8 * rayon::current_num_threads())).max(1);
        let rays = (
            slid.par_iter(),
            blob.points.par_iter_mut(),
            blob.velocities.par_iter_mut(),
            blob.supported.par_iter_mut(),
            blob.ground.par_iter_mut(),
            moved.par_iter_mut(),
        )
            .into_par_iter()
            .with_min_len(piece)
            .map(|(o, p, v, s, g, m)| {
                *m = o.moved;
                one(o, p, v, s, g)
            })
            .sum();
        // Collected in point order (rayon keeps an indexed iterator's order).
        hits.par_extend(slid.par_iter().filter_map(|o| o.impulse));
        rays
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut rays = 0;
        for (i, o) in slid.iter().enumerate() {
            moved[i] = o.moved;
            rays += one(
                o,
                &mut blob.points[i],
                &mut blob.velocities[i],
                &mut blob.supported[i],
                &mut blob.ground[i],
            );
            hits.extend(o.impulse);
        }
        rays
    }
}

fn add_stats(total: &mut StepStats, s: &StepStats) {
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

/// Whether another blob's point moves within reach of a sleeping blob (its box, grown by the
/// kernel's reach, as it fell asleep). Other sleeping blobs do not wake it.
fn disturbed(blob: &Blob, others: &[Vector], others_velocity: &[Vector]) -> bool {
    let (lo, hi) = blob.sleep_box;
    let v2 = blob.params.sleep_speed * blob.params.sleep_speed;
    others.iter().enumerate().any(|(k, q)| {
        q.cmpge(lo).all()
            && q.cmple(hi).all()
            && others_velocity
                .get(k)
                .is_some_and(|v| v.length_squared() > v2)
    })
}

/// Sleeping: a blob whose every point stayed slower than `sleep_speed` (all on the ground)
/// for `sleep_time` falls asleep, with its velocities zeroed.
fn settle(blob: &mut Blob, dt: Real) {
    let p = &blob.params;
    if p.sleep_speed <= 0.0 || blob.status != BlobStatus::Active {
        return;
    }
    let v2 = p.sleep_speed * p.sleep_speed;
    let still = blob.velocities.iter().all(|v| v.length_squared() <= v2)
        && blob.supported.iter().all(|s| *s);
    if !still {
        blob.still_time = 0.0;
        return;
    }
    blob.still_time += dt as f64;
    if blob.still_time >= p.sleep_time as f64 {
        blob.fall_asleep();
    }
}

/// Triangles per chunk of the volume sums. Fixed (not the thread count), so the serial and the
/// parallel sums add the same partial sums in the same order.
const VOLUME_CHUNK: usize = 4096;

type V64 = [f64; 3];

#[inline]
fn cross64(a: V64, b: V64) -> V64 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
#[inline]
fn dot64(a: V64, b: V64) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline]
fn add64(a: V64, b: V64) -> V64 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The volume enclosed by SV and SC and its first moment, as polynomials in the thickness scale
/// c (`V = P + c K`): `sum vol[k] c^k` m^3 and `sum mom[k] c^k` m^4 (about the points' mean).
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    vol: [f64; 4],
    mom: [V64; 5],
}

impl Moments {
    fn add(&mut self, o: &Moments) {
        for k in 0..4 {
            self.vol[k] += o.vol[k];
        }
        for k in 0..5 {
            self.mom[k] = add64(self.mom[k], o.mom[k]);
        }
    }

    /// The tetrahedron (0, u_a + c w_a, u_b + c w_b, u_c + c w_c): six times its signed
    /// volume, a cubic in c, and 24 times its moment (volume times the centroid
    /// `(a + b + c) / 4`), a quartic (the factors are divided out once, in [`Moments::scaled`]).
    /// With `twin`, the same triangle over the points reversed (SC) is added too: its volume
    /// is minus the constant term, so the constant terms cancel.
    #[inline(always)]
    fn tet(&mut self, u: [V64; 3], w: [V64; 3], twin: bool) {
        let uab = cross64(u[0], u[1]);
        let mix = add64(cross64(u[0], w[1]), cross64(w[0], u[1]));
        let wab = cross64(w[0], w[1]);
        let p0 = dot64(uab, u[2]);
        let p1 = dot64(uab, w[2]) + dot64(mix, u[2]);
        let p2 = dot64(mix, w[2]) + dot64(wab, u[2]);
        let p3 = dot64(wab, w[2]);
        let su = add64(add64(u[0], u[1]), u[2]);
        let sw = add64(add64(w[0], w[1]), w[2]);
        if !twin {
            self.vol[0] += p0;
        }
        self.vol[1] += p1;
        self.vol[2] += p2;
        self.vol[3] += p3;
        // (p0 + p1 c + p2 c^2 + p3 c^3)(su + c sw), less the twin's p0 su.
        for j in 0..3 {
            if !twin {
                self.mom[0][j] += p0 * su[j];
            }
            self.mom[1][j] += p1 * su[j] + p0 * sw[j];
            self.mom[2][j] += p2 * su[j] + p1 * sw[j];
            self.mom[3][j] += p3 * su[j] + p2 * sw[j];
            self.mom[4][j] += p3 * sw[j];
        }
    }

    /// Divides out the factors `tet` leaves in: 6 for volumes, 24 for moments.
    fn scaled(mut self) -> Self {
        for v in &mut self.vol {
            *v /= 6.0;
        }
        for m in &mut self.mom {
            for x in m {
                *x /= 24.0;
            }
        }
        self
    }
}

/// The moments of SV's triangles `tris` with their SC twins.
fn chunk_moments(u: &[V64], w: &[V64], tris: &[[u32; 3]]) -> Moments {
    let mut m = Moments::default();
    for &[a, b, c] in tris {
        let (a, b, c) = (a as usize, b as usize, c as usize);
        m.tet([u[a], u[b], u[c]], [w[a], w[b], w[c]], true);
    }
    m
}

/// Reusable buffers of the surface rebuild.
#[derive(Debug, Default, Clone)]
pub(crate) struct RebuildScratch {
    u: Vec<V64>,
    w: Vec<V64>,
    per_point: Vec<(Real, Vector)>,
    /// A finer SV's (P_f, K_f before the thickness scale).
    fine: Vec<(Vector, Vector)>,
    chunks: Vec<Moments>,
}

/// A finer SV vertex's base point and unit normal, from its control triangle.
#[inline]
fn drive(d: crate::SurfaceDriver, points: &[Vector], normals: &[Vector]) -> (Vector, Vector) {
    let [a, b, c] = d.points.map(|i| i as usize);
    let [wa, wb, wc] = d.weights;
    let q = points[a] * wa + points[b] * wb + points[c] * wc;
    let n = (normals[a] * wa + normals[b] * wb + normals[c] * wc).normalize_or(UP);
    (q, n)
}

/// SV laid flat onto SC (`K = 0`): what a rebuild that broke leaves.
fn flatten_surface(blob: &mut Blob) {
    match blob.rest.drivers() {
        Some(drivers) => {
            blob.surface_base.clear();
            for (v, d) in blob.surface_vertices.iter_mut().zip(drivers) {
                *v = drive(*d, &blob.points, &blob.normals).0;
                blob.surface_base.push(*v);
            }
            blob.control_surface.clear();
            blob.control_surface.extend_from_slice(&blob.points);
        }
        None => blob.surface_vertices.copy_from_slice(&blob.points),
    }
}

/// Steps 10-11 and the volume correction: lambda from the redistribution law, K = lambda CV N,
/// V = P + c K with c the scale that keeps the rest volume. The volume and the centroid come
/// from one pass over the triangles (their polynomials in c), summed in fixed chunks. With a
/// finer SV driven by the control points ([`crate::RestShape::drivers`]), P and N are first
/// interpolated to its vertices (on the threads with `parallel`), and the sums run over its mesh.
pub(crate) fn rebuild_surface(blob: &mut Blob) {
    rebuild::<Serial>(blob, &mut RebuildScratch::default());
}

/// `q - o` in f64: the volume sums' coordinates, from the points' mean `o`, m.
#[inline]
fn relative(q: Vector, o: V64) -> V64 {
    [q.x as f64 - o[0], q.y as f64 - o[1], q.z as f64 - o[2]]
}

/// `k` in f64.
#[inline]
fn wide(k: Vector) -> V64 {
    [k.x as f64, k.y as f64, k.z as f64]
}

fn rebuild<E: Exec<()>>(blob: &mut Blob, scratch: &mut RebuildScratch) {
    let n = blob.points.len();
    let (mut y_min, mut y_max) = (Real::INFINITY, -Real::INFINITY);
    let mut o = [0.0f64; 3];
    for q in &blob.points {
        y_min = y_min.min(q.y);
        y_max = y_max.max(q.y);
        o = add64(o, [q.x as f64, q.y as f64, q.z as f64]);
    }
    // Measured from the points' mean, so large world coordinates do not cancel.
    let o = [
        o[0] / n.max(1) as f64,
        o[1] / n.max(1) as f64,
        o[2] / n.max(1) as f64,
    ];
    let cv = blob.rest.thickness();
    let (points, normals, law) = (&blob.points, &blob.normals, blob.redistribution.as_ref());
    E::map(&(), n, &mut scratch.per_point, |_, i| {
        let lambda = law.lambda(points[i].y, y_min, y_max);
        (lambda, normals[i] * (lambda * cv[i]))
    });
    for (l, (lambda, _)) in blob.lambda.iter_mut().zip(&scratch.per_point) {
        *l = *lambda;
    }
    if let Some(drivers) = blob.rest.drivers() {
        // A finer SV: P_f and N_f interpolated from the control points, lambda from P_f's
        // height (the law is not linear), K_f = lambda CV_f N_f with SV's own rest thickness.
        let cvf = blob.rest.surface_thickness();
        E::map(&(), drivers.len(), &mut scratch.fine, |_, f| {
            let (q, k) = drive(drivers[f], points, normals);
            let lambda = law.lambda(q.y, y_min, y_max);
            (q, k * (lambda * cvf[f]))
        });
        let fine = &scratch.fine;
        E::map(&(), fine.len(), &mut scratch.u, |_, f| {
            relative(fine[f].0, o)
        });
        E::map(&(), fine.len(), &mut scratch.w, |_, f| wide(fine[f].1));
    } else {
        let per_point = &scratch.per_point;
        E::map(&(), n, &mut scratch.u, |_, i| relative(points[i], o));
        E::map(&(), n, &mut scratch.w, |_, i| wide(per_point[i].1));
    }
    // The volume sums run over SV's mesh (the finer one, against its interpolated base).
    let tris = blob.rest.surface_triangles();
    let (u, w) = (&scratch.u, &scratch.w);
    E::map(
        &(),
        tris.len().div_ceil(VOLUME_CHUNK),
        &mut scratch.chunks,
        |_, k| {
            let end = ((k + 1) * VOLUME_CHUNK).min(tris.len());
            chunk_moments(u, w, &tris[k * VOLUME_CHUNK..end])
        },
    );
    let mut m = Moments::default();
    for c in &scratch.chunks {
        m.add(c);
    }
    // The skirt along the rim: quads V_b, V_a, P_a, P_b as two triangles.
    let zero = [0.0; 3];
    for &[a, b] in blob.rest.surface_boundary() {
        let (a, b) = (a as usize, b as usize);
        m.tet([u[b], u[a], u[a]], [w[b], w[a], zero], false);
        m.tet([u[b], u[a], u[b]], [w[b], zero, zero], false);
    }
    let m = m.scaled();
    let p = &blob.params;
    let scale = if p.volume_correction {
        crate::model::volume::solve_scale(
            &m.vol,
            blob.rest.volume() as f64,
            blob.thickness_scale as f64,
            p.volume_scale_min as f64,
            p.volume_scale_max as f64,
        ) as Real
    } else {
        1.0
    };
    blob.thickness_scale = scale;
    if blob.rest.drivers().is_some() {
        blob.surface_base.clear();
        blob.control_surface.clear();
        for (v, (q, k)) in blob.surface_vertices.iter_mut().zip(&scratch.fine) {
            *v = *q + *k * scale;
            blob.surface_base.push(*q);
        }
        for (q, (_, k)) in blob.points.iter().zip(&scratch.per_point) {
            blob.control_surface.push(*q + *k * scale);
        }
    } else {
        for ((v, q), (_, k)) in blob
            .surface_vertices
            .iter_mut()
            .zip(&blob.points)
            .zip(&scratch.per_point)
        {
            *v = *q + *k * scale;
        }
    }
    let c = scale as f64;
    let volume = crate::model::volume::eval(&m.vol, c);
    let mut moment = [0.0f64; 3];
    for mk in m.mom.iter().rev() {
        for j in 0..3 {
            moment[j] = moment[j] * c + mk[j];
        }
    }
    blob.volume = volume as Real;
    blob.centroid = if volume.abs() > 1e-30 {
        Vector::new(
            (moment[0] / volume + o[0]) as Real,
            (moment[1] / volume + o[1]) as Real,
            (moment[2] / volume + o[2]) as Real,
        )
    } else {
        Vector::new(o[0] as Real, o[1] as Real, o[2] as Real)
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slope falling along +x with ripples across it: every point's ground differs.
    fn bumpy_slope() -> crate::ParrySurface {
        crate::ParrySurface::heightfield(
            crate::terrain::heightfield_from_fn(40.0, 40.0, 81, 81, |x, z| {
                -0.5 * x + 0.3 * (0.7 * z).sin()
            })
            .unwrap(),
        )
    }

    /// The one-pass polynomials give the volume and centroid that the direct sum over SV, SC
    /// and the skirt gives, on a blob deformed by sliding down a bumpy slope.
    #[test]
    fn one_pass_moments_match_the_direct_sums() {
        use crate::{BlobBuilder, RestShape};
        use std::sync::Arc;
        let ground = bumpy_slope();
        let rest = Arc::new(RestShape::cap(1.0, 0.5, 7, 201).unwrap());
        let mut blob = BlobBuilder::new(rest)
            .position(Vector::new(0.0, 30.0, 0.0))
            .build(&ground)
            .unwrap();
        let mut pipe = FrfPipeline::new();
        for _ in 0..90 {
            pipe.step(&mut blob, &ground, Vector::new(0.0, -9.81, 0.0), 1.0 / 60.0);
        }
        let (v, c) = crate::model::volume::volume_and_centroid(
            &blob.points,
            &blob.surface_vertices,
            blob.rest.triangles(),
            blob.rest.boundary(),
        );
        assert!(
            (blob.volume() / v - 1.0).abs() < 1e-5,
            "{} {v}",
            blob.volume()
        );
        assert!(
            blob.centroid().distance(c) < 1e-5,
            "{:?} {c:?}",
            blob.centroid()
        );
        let poly = crate::model::volume::thickness_polynomial(
            &blob.points,
            &blob
                .surface_vertices
                .iter()
                .zip(&blob.points)
                .map(|(v, p)| *v - *p)
                .collect::<Vec<_>>(),
            blob.rest.triangles(),
            blob.rest.boundary(),
        );
        assert!((crate::model::volume::eval(&poly, 1.0) / v as f64 - 1.0).abs() < 1e-5);
    }
    /// With a finer SV driven by coarser control points, the one-pass volume and centroid are
    /// the direct sums over the fine SV, its interpolated base and the skirt on its rim; and a
    /// rebuild that breaks lays the fine SV flat onto its base (finite, volume 0).
    #[test]
    fn a_driven_fine_sv_sums_its_own_mesh() {
        use crate::{BlobBuilder, RestShape};
        use std::sync::Arc;
        let ground = bumpy_slope();
        let rest = Arc::new(RestShape::coarse_cap(1.0, 0.5, 14, 801, 5, 100).unwrap());
        let mut blob = BlobBuilder::new(rest.clone())
            .position(Vector::new(0.0, 30.0, 0.0))
            .build(&ground)
            .unwrap();
        let mut pipe = FrfPipeline::new();
        for _ in 0..90 {
            pipe.step(&mut blob, &ground, Vector::new(0.0, -9.81, 0.0), 1.0 / 60.0);
        }
        let (v, c) = crate::model::volume::volume_and_centroid(
            blob.surface_base(),
            &blob.surface_vertices,
            rest.surface_triangles(),
            rest.surface_boundary(),
        );
        assert!(
            (blob.volume() / v - 1.0).abs() < 1e-5,
            "{} {v}",
            blob.volume()
        );
        assert!(
            (v / rest.volume() - 1.0).abs() < 1e-5,
            "{v} {}",
            rest.volume()
        );
        assert!(
            blob.centroid().distance(c) < 1e-5,
            "{:?} {c:?}",
            blob.centroid()
        );
        assert_eq!(blob.control_surface().len(), 100);
        flatten_surface(&mut blob);
        assert_eq!(blob.surface_vertices(), blob.surface_base());
        assert_eq!(blob.max_thickness(), 0.0);
    }
}
