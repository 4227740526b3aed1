//! The calibrated model ([`ModelKind::Calibrated`](crate::params::ModelKind)): the control
//! points of the FRF model moved by lubrication theory in SI units, so that a blob of a real
//! material ([`crate::Material`]) runs out, spreads and stops as that material does.
//!
//! The same [`Blob`] data as the paper's model (control points P on the ground, their
//! velocities, the visible surface SV rebuilt over them every step), so the rapier layer, the
//! runner and the renderer work unchanged; only the laws differ:
//!
//! 1. **Volume shares.** Each control point carries a fixed volume `v_i` (m^3), set once from
//!    the rest mesh (the volume of the part of the cap nearest it); they sum to the blob's
//!    volume, so volume is conserved by construction.
//! 2. **Thickness** (`thickness.rs`): `h_i` from the shares by a Shepard-normalised Wendland C2
//!    kernel estimate with a support radius `H = 3 sqrt(median(v_i/h_i))` recomputed every
//!    sub-step, distances measured in the surface.
//! 3. **Velocity** (`flow.rs`): the layer's depth-averaged momentum relaxing, over the viscous
//!    time `T = h^2 / (3 nu)` (the friction taken implicitly), to the viscous film law
//!    `u = a h^2 / (3 nu)` with `a = g sin(theta)` along the slope `- g cos(theta) grad h`
//!    (the free surface's slope, which spreads a blob on flat ground; other blobs' fluid adds
//!    to it), slowed by Hulme's yield factor and zero below the yield thickness
//!    `h_c = tau_y / (rho |a|)`. Thin layers are at the film speed at once (lubrication
//!    theory); thick runny ones keep their momentum for about T (a blob's arrival velocity, a
//!    prop's drag). The points move with the fluid's volume-weighted mean velocity within
//!    their kernel (XSPH), so neighbours do not overtake.
//! 4. **Time step**: sub-steps no longer than the exact stability limit of that scheme for the
//!    kernel's shortest thickness wave (`flow::wave_step`: the diffusion bound
//!    `0.1 H^2 3 nu / (g cos(theta) h^3)` where T is short, growing to the wave bound
//!    `0.45 H / sqrt(g cos(theta) h)` where T is long), and than two motion bounds, as many as
//!    a frame needs up to `max_substeps`; the points move, stop at walls and obstacles (giving
//!    them the push of the fluid column), fall over edges, and are put back on the ground.
//! 5. **SV**: `V_i = P_i + h_i N_i`, blended from the rest thickness over the first
//!    quarter-second (the kernel's thickness differs from the rest mesh's, whose rim is
//!    zero), and rescaled to enclose the shares' volume when `volume_correction` is on.
//!
//! See `docs/CALIBRATED.md` for the validation against closed-form results (Huppert's
//! spreading law, the film law, Bingham stopping, Stokes sinking, the momentum's decay), the
//! cost in sub-steps and the limits (inertia to first order only: no advection of momentum,
//! so runny fluids thicker than a few centimetres are approximate; blobs meeting do not
//! merge).

mod flow;
mod neighbours;
mod thickness;

use crate::blob::{Blob, BlobStatus};
use crate::ground::surface::SlidingSurface;
use crate::math::{is_finite, Real, Vector, UP};
use crate::pipeline::{ObstacleImpulse, StepStats};
use flow::FilmLaw;
use neighbours::{Grid, Pair};
use std::time::Instant;
use thickness::Estimate;

/// How far outside an obstacle a point that met it is put back, m.
const OBSTACLE_SKIN: Real = 1e-3;
/// A rise this much above the climbable slope still counts as ground (surface noise), m.
const CLIMB_TOLERANCE: Real = 0.01;
/// SV blends from the rest thickness to the kernel's over this long, s.
const DISPLAY_BLEND: Real = 0.25;
/// Above this Reynolds number `u h / nu` the flow is outside lubrication theory (logged once).
const REYNOLDS_LIMIT: Real = 1.0;

/// The calibrated model's state of one blob: the volume shares and the last kernel estimates.
///
/// ```
/// use std::sync::Arc;
/// use frf::{BlobBuilder, FluidParams, FrfPipeline, Material, ParrySurface, RestShape, Vector};
/// let ground = ParrySurface::heightfield(frf::terrain::flat(20.0, 20.0, 0.0).unwrap());
/// let rest = Arc::new(RestShape::cap(1.0, 0.5, 7, 201).unwrap());
/// let mut blob = BlobBuilder::new(rest)
///     .params(FluidParams::preset(Material::GoldenSyrup))
///     .build(&ground)
///     .unwrap();
/// let mut pipeline = FrfPipeline::new();
/// for _ in 0..60 {
///     pipeline.step(&mut blob, &ground, Vector::new(0.0, -9.81, 0.0), 1.0 / 60.0);
/// }
/// let c = blob.calibrated().unwrap();
/// // The shares keep the volume exactly; the syrup spread and thinned.
/// assert!((c.volume() / blob.rest().volume() - 1.0).abs() < 1e-4);
/// assert!(blob.footprint_radius() > 1.2 && c.max_thickness() < 0.45);
/// ```
#[derive(Debug, Clone)]
pub struct CalibratedState {
    shares: Vec<Real>,
    estimate: Estimate,
    normals: Vec<Vector>,
    drive: Vec<Vector>,
    g_normal: Vec<Real>,
    support: Real,
    /// The estimate is of the points where they are now.
    fresh: bool,
    reynolds: Real,
    warned: bool,
    grid: Grid,
    pairs: Vec<Pair>,
    scratch: Vec<Real>,
    mean_velocity: Vec<Vector>,
    backup: Vec<Vector>,
    /// The film law's velocity at each point, m/s (the target the velocity relaxes to).
    film: Vec<Vector>,
    /// The velocities a sub-step moves the points with (XSPH-blended), m/s.
    next: Vec<Vector>,
    /// Each point's own velocity after the sub-step (the momentum kept), m/s.
    relaxed: Vec<Vector>,
    /// The gradient of the other blobs' thickness at each point (their fluid's free surface
    /// adds to this blob's), unitless.
    external: Vec<Vector>,
    other_grid: Grid,
    other_pairs: Vec<Pair>,
}

impl CalibratedState {
    /// Each control point's fixed share of the volume, m^3.
    pub fn shares(&self) -> &[Real] {
        &self.shares
    }

    /// The blob's volume, the sum of the shares, m^3 (constant).
    pub fn volume(&self) -> Real {
        self.shares.iter().map(|v| *v as f64).sum::<f64>() as Real
    }

    /// The thickness at each control point, normal to the ground, m (the kernel estimate of
    /// the last step).
    pub fn thicknesses(&self) -> &[Real] {
        &self.estimate.thickness
    }

    /// The largest thickness, m.
    pub fn max_thickness(&self) -> Real {
        self.estimate.thickness.iter().copied().fold(0.0, Real::max)
    }

    /// The kernel's support radius H of the last step, m.
    pub fn support_radius(&self) -> Real {
        self.support
    }

    /// The driving acceleration at each point at the last sub-step, `g sin(theta)` along the
    /// slope less `g cos(theta)` times the thickness gradient, m/s^2.
    pub fn drive(&self) -> &[Vector] {
        &self.drive
    }

    /// The largest Reynolds number `|u| h / nu` at the last sub-step. Lubrication theory holds
    /// well below 1; above, the real fluid's inertia matters, which the model has to first
    /// order only (the momentum relaxing to the film law over `h^2 / (3 nu)`, not advected).
    pub fn reynolds_number(&self) -> Real {
        self.reynolds
    }

    /// Sets the kernel estimates at the points' current positions.
    fn estimate_at(&mut self, points: &[Vector], fallback_support: Real) {
        let mut support =
            thickness::support_radius(&self.shares, &self.estimate.thickness, &mut self.scratch);
        if !(support > 0.0 && support.is_finite()) {
            support = fallback_support;
        }
        self.support = support;
        self.grid.pairs(points, support, &mut self.pairs);
        self.estimate.compute(&self.shares, &self.pairs, support);
        self.fresh = true;
    }
}

impl Blob {
    /// The calibrated model's state (volume shares, thicknesses, support radius, Reynolds
    /// number), or `None` for a blob of the paper's model.
    pub fn calibrated(&self) -> Option<&CalibratedState> {
        self.calibrated.as_deref()
    }
}

/// Sets up the calibrated state of a blob just built (nothing for the paper's model): the
/// volume shares from the rest mesh, the first thickness estimate, and SV.
pub(crate) fn init(blob: &mut Blob) {
    if blob.params.model != crate::params::ModelKind::Calibrated {
        return;
    }
    let rest = blob.rest.clone();
    let n = rest.len();
    let cv = rest.thickness();
    let base = rest.base_points();
    // Each vertex's share: the volume over its barycentric third of every rest triangle
    // around it, where the linear thickness averages (22 h_a + 7 h_b + 7 h_c) / 36.
    let mut shares = vec![0.0f64; n];
    let mut areas = vec![0.0f64; n];
    for t in rest.triangles() {
        let [a, b, c] = t.map(|i| i as usize);
        let area = 0.5 * (base[b] - base[a]).cross(base[c] - base[a]).y.abs() as f64;
        let h = [cv[a] as f64, cv[b] as f64, cv[c] as f64];
        for (k, &v) in [a, b, c].iter().enumerate() {
            let own = h[k];
            let others = h[0] + h[1] + h[2] - own;
            shares[v] += area / 3.0 * (22.0 * own + 7.0 * others) / 36.0;
            areas[v] += area / 3.0;
        }
    }
    let total: f64 = shares.iter().sum();
    let scale = if total > 0.0 {
        rest.volume() as f64 / total
    } else {
        1.0
    };
    let shares: Vec<Real> = shares.iter().map(|v| (v * scale) as Real).collect();
    // A first thickness for the first support radius: share over rest area.
    let first: Vec<Real> = shares
        .iter()
        .zip(&areas)
        .map(|(v, a)| {
            if *a > 0.0 {
                (*v as f64 / a) as Real
            } else {
                0.0
            }
        })
        .collect();
    let mut estimate = Estimate::default();
    estimate.thickness = first;
    let mut state = CalibratedState {
        shares,
        estimate,
        normals: blob.normals.clone(),
        drive: vec![Vector::ZERO; n],
        g_normal: vec![0.0; n],
        support: 0.0,
        fresh: false,
        reynolds: 0.0,
        warned: false,
        grid: Grid::default(),
        pairs: Vec::new(),
        scratch: Vec::new(),
        mean_velocity: Vec::new(),
        backup: Vec::new(),
        film: Vec::new(),
        next: Vec::new(),
        relaxed: Vec::new(),
        external: vec![Vector::ZERO; n],
        other_grid: Grid::default(),
        other_pairs: Vec::new(),
    };
    state.estimate_at(&blob.points, fallback_support(blob));
    // The builder's velocities (along the ground) are kept: the layer's momentum, which the
    // viscous friction takes away over `h^2 / (3 nu)` (a blob handed off from flight).
    rebuild_surface(blob, &state);
    blob.calibrated = Some(Box::new(state));
}

/// A support radius to use when the shares give none (every thickness zero).
fn fallback_support(blob: &Blob) -> Real {
    thickness::SUPPORT_OVER_SPACING * blob.rest.spacing().max(1e-3)
}

fn us(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e6
}

/// One frame of the calibrated model: sub-steps of the layer's momentum equation until `dt` is
/// covered, then SV. `others` are other blobs' control points near by (m, held fixed over the
/// frame) and `others_velocity` their velocities (m/s): their fluid's free surface adds to
/// this blob's, and the blobs meet in an inelastic contact (see `other_blobs` and `contact`).
/// Fills `stats` (the kernel estimates count as `repulsion_us`, the moves as `slide_us`) and
/// the pushes on obstacles.
#[allow(clippy::too_many_arguments)]
pub(crate) fn step(
    blob: &mut Blob,
    surface: &dyn SlidingSurface,
    gravity: Vector,
    dt: Real,
    others: &[Vector],
    others_velocity: &[Vector],
    stats: &mut StepStats,
    impulses: &mut Vec<ObstacleImpulse>,
) {
    let start = Instant::now();
    *stats = StepStats::default();
    impulses.clear();
    if blob.status != BlobStatus::Active || !(dt > 0.0 && dt.is_finite()) || !is_finite(gravity) {
        return;
    }
    let Some(mut st) = blob.calibrated.take() else {
        return;
    };
    st.backup.clear();
    st.backup.extend_from_slice(&blob.points);
    st.backup.extend_from_slice(&blob.velocities);
    if blob.ground_revision != Some(surface.revision()) {
        reproject(blob, &mut st, surface, stats);
    }
    let p = blob.params.clone();
    let law = FilmLaw::new(p.viscosity, p.density, p.yield_stress);
    let longest = if p.max_substep > 0.0 {
        p.max_substep
    } else {
        Real::INFINITY
    };
    let fallback = fallback_support(blob);
    let mut remaining = dt;
    let mut n = 0u32;
    while remaining > 0.0 {
        if n >= p.max_substeps {
            stats.dropped_time = remaining;
            log::warn!(
                "frf: calibrated step of {dt} s needs more than {n} sub-steps; {remaining} s dropped"
            );
            break;
        }
        let t = Instant::now();
        if !st.fresh {
            st.estimate_at(&blob.points, fallback);
        }
        stats.pairs += st.pairs.len();
        stats.repulsion_us += us(t);
        let t = Instant::now();
        other_blobs(blob, &mut st, others);
        flow_velocities(blob, &mut st, &law, gravity);
        let waves = flow::wave_step(
            &law,
            st.support,
            &st.estimate.thickness,
            &st.g_normal,
            &st.drive,
            &blob.supported,
        )
        .min(longest);
        // The motion bounds need the velocities the sub-step moves with, which depend on its
        // length: take them at the wave bound, then again at the sub-step if it is shorter
        // (a shorter sub-step keeps the velocities nearer the last ones, which passed).
        let first = waves.min(remaining);
        relaxed_velocities(blob, &mut st, &law, first);
        let bound = waves.min(flow::motion_step(
            st.support,
            &st.next,
            &blob.supported,
            &st.pairs,
        ));
        let h = if bound >= remaining || bound.is_nan() || bound <= 0.0 {
            remaining
        } else {
            remaining / (remaining / bound).ceil()
        };
        if h != first {
            relaxed_velocities(blob, &mut st, &law, h);
        }
        contact(blob, &mut st, others_velocity);
        for (i, u) in st.relaxed.iter().enumerate() {
            if blob.supported[i] {
                blob.velocities[i] = *u;
            }
        }
        move_points(blob, &mut st, surface, gravity, h, stats, impulses);
        st.fresh = false;
        stats.slide_us += us(t);
        remaining = if h >= remaining { 0.0 } else { remaining - h };
        blob.time += h as f64;
        n += 1;
    }
    stats.substeps = n;
    let t = Instant::now();
    st.estimate_at(&blob.points, fallback);
    stats.repulsion_us += us(t);
    if st.reynolds > REYNOLDS_LIMIT && !st.warned {
        st.warned = true;
        log::info!(
            "frf: calibrated blob at Reynolds number {:.2e} (u h / nu): inertia matters \
             here, and the model has it to first order only (the layer's momentum relaxing \
             to the film law, no advection of momentum)",
            st.reynolds
        );
    }
    let t = Instant::now();
    rebuild_surface(blob, &st);
    stats.rebuild_us = us(t);
    contain(blob, &mut st);
    blob.calibrated = Some(st);
    stats.total_us = us(start);
}

/// The ground moved or changed: every point on the ground is put back on it.
fn reproject(
    blob: &mut Blob,
    st: &mut CalibratedState,
    surface: &dyn SlidingSurface,
    stats: &mut StepStats,
) {
    for i in 0..blob.points.len() {
        if !blob.supported[i] {
            continue;
        }
        match blob.sampler.project(surface, blob.points[i]) {
            Some(hit) => {
                blob.points[i] = hit.point;
                st.normals[i] = hit.normal;
            }
            None => blob.supported[i] = false,
        }
    }
    stats.rays += blob.points.len();
    blob.ground_revision = Some(surface.revision());
    st.fresh = false;
}

/// The drive and the film law's velocity at every point on the ground (points in the air
/// have neither).
fn flow_velocities(blob: &Blob, st: &mut CalibratedState, law: &FilmLaw, gravity: Vector) {
    let n = blob.points.len();
    st.film.clear();
    st.film.resize(n, Vector::ZERO);
    st.external.resize(n, Vector::ZERO);
    for i in 0..n {
        if !blob.supported[i] {
            st.drive[i] = Vector::ZERO;
            st.g_normal[i] = 0.0;
            continue;
        }
        let gradient = st.estimate.gradient[i] + st.external[i];
        let (a, gn) = FilmLaw::drive(gravity, st.normals[i], gradient);
        st.drive[i] = a;
        st.g_normal[i] = gn;
        st.film[i] = law.velocity(a, st.estimate.thickness[i]);
    }
}

/// The velocities of a sub-step of `h` s: each point's own relaxes towards the film law's over
/// the viscous time ([`flow::relax`]), into `st.relaxed` (the momentum kept), and the points
/// move with it blended to the fluid's mean around it (XSPH), into `st.next`. Only the motion is
/// blended, not the momentum: blending the momentum every sub-step would be a viscosity that
/// grows with the sub-step rate. Points in the air keep theirs. Keeps the largest Reynolds
/// number `|u| h / nu`.
fn relaxed_velocities(blob: &Blob, st: &mut CalibratedState, law: &FilmLaw, h: Real) {
    let n = blob.points.len();
    st.relaxed.clear();
    st.relaxed.extend((0..n).map(|i| {
        if blob.supported[i] {
            flow::relax(
                law,
                blob.velocities[i],
                st.film[i],
                st.estimate.thickness[i],
                h,
            )
        } else {
            blob.velocities[i]
        }
    }));
    st.next.clear();
    st.next.extend_from_slice(&st.relaxed);
    flow::smooth_velocities(
        &st.pairs,
        &st.estimate.weights,
        &st.shares,
        thickness::wendland(0.0, st.support),
        &blob.supported,
        &mut st.next,
        flow::VELOCITY_BLEND,
        &mut st.mean_velocity,
        &mut st.scratch,
    );
    let mut re: Real = 0.0;
    for i in 0..n {
        if blob.supported[i] {
            re = re.max(st.next[i].length() * st.estimate.thickness[i] / law.nu);
        }
    }
    st.reynolds = re;
}

/// Within half a support radius (about one and a half spacings) of another blob's point, a
/// point's velocity towards it, relative to it, is halved away (the other blob's step takes the
/// other half), in its motion and in its momentum: the paper's mode's inelastic contact, so two
/// blobs that meet fast do not run into each other before the pressure of their common
/// surface has turned them.
fn contact(blob: &Blob, st: &mut CalibratedState, others_velocity: &[Vector]) {
    let reach = 0.5 * st.support;
    for p in &st.other_pairs {
        let (i, j) = (p.i as usize, p.j as usize);
        if !(p.r < reach && p.r > 0.0 && blob.supported[i]) {
            continue;
        }
        let n = p.d / p.r;
        let other = others_velocity.get(j).copied().unwrap_or(Vector::ZERO);
        let approach = (st.next[i] - other).dot(n);
        if approach < 0.0 {
            let dv = n * (-0.5 * approach);
            st.next[i] += dv;
            st.relaxed[i] += dv;
        }
    }
}

/// The gradient of the other blobs' thickness at this blob's points, into `st.external`: the
/// other points within the support radius taken as fluid of this blob's mean share (the
/// pipeline passes positions only), summed with the same kernel as this blob's own thickness.
/// Added to the blob's own thickness gradient, it is the slope of the two fluids' common free
/// surface: where two blobs meet each pushes the other back with the hydrostatic pressure of
/// its column (the symmetric SPH pressure force between the two sets of points), so they pile
/// up against each other instead of passing through.
fn other_blobs(blob: &Blob, st: &mut CalibratedState, others: &[Vector]) {
    let n = blob.points.len();
    st.external.clear();
    st.external.resize(n, Vector::ZERO);
    if others.is_empty() || n == 0 {
        return;
    }
    let share = st.volume() / n as Real;
    let support = st.support;
    st.other_grid
        .cross_pairs(&blob.points, others, support, &mut st.other_pairs);
    for p in &st.other_pairs {
        let i = p.i as usize;
        if blob.supported[i] {
            st.external[i] += p.d * (share * thickness::wendland_slope_over_r(p.r, support));
        }
    }
}

/// Moves every point by its velocity over `h` seconds: on the ground, stopping at walls and
/// obstacles and falling over edges; in the air, ballistically until it lands.
fn move_points(
    blob: &mut Blob,
    st: &mut CalibratedState,
    surface: &dyn SlidingSurface,
    gravity: Vector,
    h: Real,
    stats: &mut StepStats,
    impulses: &mut Vec<ObstacleImpulse>,
) {
    let climb = blob.params.max_climb_slope.to_radians().tan().min(1e6);
    let density = blob.params.density;
    let mut rays = 0;
    for i in 0..blob.points.len() {
        let from = blob.points[i];
        if !blob.supported[i] {
            let vel = blob.velocities[i] + gravity * h;
            let target = from + vel * h;
            let top = from.y.max(target.y) + 1e-3;
            rays += 1;
            match surface.cast_down(Vector::new(target.x, top, target.z), top - target.y + 1e-3) {
                Some(hit) => {
                    // Landing: the momentum along the ground is kept (the friction takes it).
                    blob.points[i] = hit.point;
                    blob.velocities[i] = vel - hit.normal * vel.dot(hit.normal);
                    blob.supported[i] = true;
                    st.normals[i] = hit.normal;
                }
                None => {
                    blob.points[i] = target;
                    blob.velocities[i] = vel;
                }
            }
            continue;
        }
        // `vel` moves the point (the XSPH-blended velocity), `mom` is its own velocity, the
        // layer's momentum; a wall or a prop takes the same part of both.
        let mut vel = st.next[i];
        let mut mom = blob.velocities[i];
        if vel == Vector::ZERO {
            continue;
        }
        let mut target = from + vel * h;
        if let Some(ob) = surface.obstacle(from, target) {
            // Stopped by a prop: the column pushes it with its weight's driving part.
            let into = vel.dot(ob.normal);
            if into < 0.0 {
                let push = st.drive[i].dot(ob.normal).min(0.0);
                let mass = density * st.shares[i];
                record_impulse(impulses, ob.id, ob.point, ob.normal * (push * mass * h));
                vel -= ob.normal * into;
            }
            mom -= ob.normal * mom.dot(ob.normal).min(0.0);
            target = ob.point + ob.normal * OBSTACLE_SKIN;
        }
        rays += 1;
        let ground = blob.sampler.project(surface, target);
        let run = Vector::new(target.x - from.x, 0.0, target.z - from.z).length();
        let edge = ground.is_some_and(|hit| from.y - hit.point.y > climb * run + CLIMB_TOLERANCE);
        match ground.filter(|_| !edge) {
            Some(hit) => {
                if hit.point.y - from.y > climb * run + CLIMB_TOLERANCE {
                    // A wall: the point stays, and loses its velocity into the wall.
                    let d =
                        Vector::new(target.x - from.x, 0.0, target.z - from.z).normalize_or_zero();
                    mom -= d * mom.dot(d).max(0.0);
                    blob.velocities[i] = mom;
                    continue;
                }
                mom -= hit.normal * mom.dot(hit.normal);
                blob.points[i] = hit.point;
                st.normals[i] = hit.normal;
            }
            None => {
                // Over an edge: it falls with the velocity it left with.
                blob.points[i] = target;
                blob.supported[i] = false;
                mom = vel;
            }
        }
        blob.velocities[i] = mom;
    }
    stats.rays += rays;
}

fn record_impulse(impulses: &mut Vec<ObstacleImpulse>, id: u64, point: Vector, impulse: Vector) {
    match impulses.binary_search_by_key(&id, |e| e.obstacle) {
        Ok(k) => {
            let e = &mut impulses[k];
            e.impulse += impulse;
            e.point_sum += point;
            e.contacts += 1;
        }
        Err(k) => impulses.insert(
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

/// SV over the points: `V_i = P_i + c h_i N_i`, blended in from the rest thickness, with `c`
/// the volume correction's scale.
fn rebuild_surface(blob: &mut Blob, st: &CalibratedState) {
    let cv = blob.rest.thickness();
    let s = (blob.time as Real / DISPLAY_BLEND).clamp(0.0, 1.0);
    let w = s * s * (3.0 - 2.0 * s);
    let mut offsets = std::mem::take(&mut blob.surface_vertices);
    for i in 0..blob.points.len() {
        let h = cv[i] + (st.estimate.thickness[i] - cv[i]) * w;
        let nrm = if blob.supported[i] { st.normals[i] } else { UP };
        blob.normals[i] = nrm;
        offsets[i] = nrm * h;
    }
    let scale = if blob.params.volume_correction {
        let poly = crate::model::volume::thickness_polynomial(
            &blob.points,
            &offsets,
            blob.rest.triangles(),
            blob.rest.boundary(),
        );
        crate::model::volume::solve_scale(
            &poly,
            st.volume() as f64,
            blob.thickness_scale as f64,
            blob.params.volume_scale_min as f64,
            blob.params.volume_scale_max as f64,
        ) as Real
    } else {
        1.0
    };
    blob.thickness_scale = scale;
    for (v, q) in offsets.iter_mut().zip(&blob.points) {
        *v = *q + *v * scale;
    }
    blob.surface_vertices = offsets;
    let (volume, centroid) = crate::model::volume::volume_and_centroid(
        &blob.points,
        &blob.surface_vertices,
        blob.rest.triangles(),
        blob.rest.boundary(),
    );
    blob.volume = volume;
    blob.centroid = centroid;
}

/// Puts a blob whose numbers broke back to its state before the step, and freezes it.
fn contain(blob: &mut Blob, st: &mut CalibratedState) {
    let bad = blob
        .points
        .iter()
        .chain(&blob.velocities)
        .chain(&blob.surface_vertices)
        .position(|v| !is_finite(*v));
    let Some(k) = bad.or_else(|| (!blob.volume.is_finite()).then_some(0)) else {
        return;
    };
    let n = blob.points.len();
    let reason = format!(
        "non-finite {} at control point {} (calibrated model)",
        ["position", "velocity", "surface vertex"][(k / n).min(2)],
        k % n
    );
    log::error!("frf: blob frozen at t = {:.4} s: {reason}", blob.time);
    blob.points.copy_from_slice(&st.backup[..n]);
    blob.velocities.copy_from_slice(&st.backup[n..]);
    blob.ground_revision = None;
    for (v, p) in blob.surface_vertices.iter_mut().zip(&blob.points) {
        if !is_finite(*v) {
            *v = *p;
        }
    }
    if !blob.volume.is_finite() {
        blob.volume = 0.0;
    }
    st.fresh = false;
    blob.status = BlobStatus::Frozen {
        reason,
        time: blob.time,
    };
}
