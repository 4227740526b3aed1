//! Props in the fluid (the paper's §15: pressure, Archimedes): a prop inside a blob feels the
//! weight of the fluid it displaces, upwards, and a viscous drag towards the fluid's motion;
//! the fluid feels the drag back.
//!
//! The drag is that of the sphere of the displaced volume (radius R) moving at `v - u`
//! through fluid moving at `u`: `F = -6 pi mu R (v - u) (1 + 0.15 Re^0.687)`, Stokes' law with
//! the Schiller-Naumann correction (`C_d = 24 / Re (1 + 0.15 Re^0.687)`), `Re = 2 R rho |v - u|
//! / mu`. It holds from creeping flow (Re << 1, Stokes) to Re of a few hundred; a prop's
//! terminal speed follows it within 10 % at Re = 0.1, 10 and 100 (tests/rapier/drag.rs).

use super::blob_set::BlobHandle;
use crate::blob::Blob;
use crate::math::{Real, Vector, UP};
use rapier3d::prelude::{Collider, ColliderHandle, Ray, RigidBody, RigidBodyHandle};

/// The fluid's forces on one prop over the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PropForces {
    /// The prop's collider.
    pub collider: ColliderHandle,
    /// Its body.
    pub body: RigidBodyHandle,
    /// The volume of fluid it displaces, m^3.
    pub displaced_volume: Real,
    /// Buoyancy, `-density g V`, N.
    pub buoyancy: Vector,
    /// Viscous drag (mean over the step), N: Stokes' law with the Schiller-Naumann correction
    /// for the prop's Reynolds number (see [`crate::rapier`]).
    pub drag: Vector,
    /// Momentum the flow gave it by running into it, N s.
    pub push: Vector,
}

/// How much of a blob a collider displaces, and where.
pub(crate) struct Immersion {
    pub volume: Real,
    /// The largest height of fluid over the collider's bottom, m.
    pub depth: Real,
    pub centre: Vector,
    pub fluid_velocity: Vector,
    /// The control points of the fluid it cuts, with their weights (summing to 1).
    pub points: Vec<(usize, Real)>,
}

/// Samples per side of the grid over a prop's footprint on which the fluid it displaces is
/// measured (the fluid's own columns are too coarse for a prop smaller than them).
const GRID: usize = 8;

/// The fluid of `blob` that `collider` displaces: on a grid over the prop's footprint, the
/// overlap of the prop's vertical extent with the fluid's (from SC up to SV, interpolated in the
/// SC triangle under the sample).
pub(crate) fn immersion(blob: &Blob, collider: &Collider) -> Option<Immersion> {
    let aabb = collider.compute_aabb();
    let (shape, pose) = (collider.shape(), collider.position());
    let (ps, vs, hs) = (
        blob.control_points(),
        blob.control_surface(),
        blob.velocities(),
    );
    // The SC triangles under the footprint, by their horizontal bounds.
    let tris: Vec<[u32; 3]> = blob
        .rest()
        .triangles()
        .iter()
        .copied()
        .filter(|t| {
            let xs = t.map(|i| ps[i as usize].x);
            let zs = t.map(|i| ps[i as usize].z);
            let (x0, x1) = (xs[0].min(xs[1]).min(xs[2]), xs[0].max(xs[1]).max(xs[2]));
            let (z0, z1) = (zs[0].min(zs[1]).min(zs[2]), zs[0].max(zs[1]).max(zs[2]));
            x1 >= aabb.mins.x && x0 <= aabb.maxs.x && z1 >= aabb.mins.z && z0 <= aabb.maxs.z
        })
        .collect();
    if tris.is_empty() {
        return None;
    }
    let (wx, wz) = (
        (aabb.maxs.x - aabb.mins.x) / GRID as Real,
        (aabb.maxs.z - aabb.mins.z) / GRID as Real,
    );
    let cell = wx * wz;
    let span = aabb.maxs.y - aabb.mins.y + 2.0;
    let (mut volume, mut moment, mut vel) = (0.0, Vector::ZERO, Vector::ZERO);
    let mut depth: Real = 0.0;
    let mut weights: Vec<(usize, Real)> = Vec::new();
    for a in 0..GRID {
        for b in 0..GRID {
            let x = aabb.mins.x + (a as Real + 0.5) * wx;
            let z = aabb.mins.z + (b as Real + 0.5) * wz;
            // The fluid here: the SC triangle under (x, z), barycentric.
            let Some((t, w)) = tris.iter().find_map(|t| {
                let [p, q, r] = t.map(|i| ps[i as usize]);
                barycentric(x, z, p, q, r).map(|w| (*t, w))
            }) else {
                continue;
            };
            let idx = t.map(|i| i as usize);
            let lerp = |f: &dyn Fn(usize) -> Vector| {
                f(idx[0]) * w[0] + f(idx[1]) * w[1] + f(idx[2]) * w[2]
            };
            let (bottom, top) = (lerp(&|i| ps[i]).y, lerp(&|i| vs[i]).y);
            let (lo, hi) = (bottom.min(top), bottom.max(top));
            if hi <= aabb.mins.y || lo >= aabb.maxs.y {
                continue;
            }
            // The prop here.
            let down = Ray::new(Vector::new(x, aabb.maxs.y + 1.0, z), -UP);
            let Some(t_top) = shape.cast_ray(pose, &down, span, true) else {
                continue;
            };
            let up = Ray::new(Vector::new(x, aabb.mins.y - 1.0, z), UP);
            let Some(t_bot) = shape.cast_ray(pose, &up, span, true) else {
                continue;
            };
            let (s_top, s_bot) = (aabb.maxs.y + 1.0 - t_top, aabb.mins.y - 1.0 + t_bot);
            let overlap = hi.min(s_top) - lo.max(s_bot);
            if overlap <= 0.0 {
                continue;
            }
            let dv = cell * overlap;
            depth = depth.max(overlap);
            volume += dv;
            moment += Vector::new(x, 0.5 * (hi.min(s_top) + lo.max(s_bot)), z) * dv;
            vel += lerp(&|i| hs[i]) * dv;
            for k in 0..3 {
                weights.push((idx[k], w[k] * dv));
            }
        }
    }
    if volume <= 0.0 {
        return None;
    }
    weights.sort_unstable_by_key(|e| e.0);
    let mut points: Vec<(usize, Real)> = Vec::new();
    for (i, w) in weights {
        match points.last_mut() {
            Some(last) if last.0 == i => last.1 += w / volume,
            _ => points.push((i, w / volume)),
        }
    }
    Some(Immersion {
        volume,
        depth,
        centre: moment / volume,
        fluid_velocity: vel / volume,
        points,
    })
}

/// Barycentric weights of (x, z) in the horizontal projection of triangle (p, q, r), if inside.
pub(super) fn barycentric(x: Real, z: Real, p: Vector, q: Vector, r: Vector) -> Option<[Real; 3]> {
    let det = (q.x - p.x) * (r.z - p.z) - (r.x - p.x) * (q.z - p.z);
    if det.abs() < 1e-12 {
        return None;
    }
    let u = ((x - p.x) * (r.z - p.z) - (r.x - p.x) * (z - p.z)) / det;
    let v = ((q.x - p.x) * (z - p.z) - (x - p.x) * (q.z - p.z)) / det;
    let w = 1.0 - u - v;
    (u >= -1e-6 && v >= -1e-6 && w >= -1e-6).then_some([w, u, v])
}

/// One immersion's drag on a prop: the linear rate `6 pi mu R f(Re)` (kg/s) and the spin decay
/// rate numerator `8 pi mu R^3 / (2/5 R^2) = 20 pi mu R` (kg/s; over the prop's mass it is the
/// spin's decay rate for a solid sphere's inertia), with R the radius of the sphere of the
/// displaced volume.
///
/// `f(Re) = 1 + 0.15 Re^0.687` is the Schiller-Naumann correction to Stokes' law (drag
/// coefficient `C_d = 24 / Re (1 + 0.15 Re^0.687)`), valid from creeping flow to a Reynolds
/// number `Re = 2 R density |v - u| / mu` of about 800; Stokes' law alone (`f = 1`) is 1.7
/// times too weak at Re = 15. `relative_speed` is the prop's speed through the fluid at the
/// step's start, m/s (the rate is held over the step).
pub(crate) fn drag_rates(
    imm: &Immersion,
    viscosity: Real,
    density: Real,
    relative_speed: Real,
) -> (Real, Real) {
    let pi = std::f32::consts::PI;
    let r = (3.0 * imm.volume / (4.0 * pi)).cbrt();
    let reynolds = 2.0 * r * density.max(0.0) * relative_speed / viscosity;
    let correction = if reynolds.is_finite() && reynolds > 0.0 {
        1.0 + 0.15 * reynolds.powf(0.687)
    } else {
        1.0
    };
    (
        6.0 * pi * viscosity * r * correction,
        20.0 * pi * viscosity * r,
    )
}

/// A prop's share of one blob's drag: what the fluid gets back once the step has moved it.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct DragPart {
    pub blob: BlobHandle,
    pub collider: ColliderHandle,
    /// The control points it cuts, with weights summing to 1.
    pub points: Vec<(usize, Real)>,
    /// `6 pi mu R`, kg/s.
    pub rate: Real,
    /// The fluid's velocity there, m/s.
    pub fluid_velocity: Vector,
}

/// Everything the fluid does to one body over a step, summed over its colliders and blobs.
#[derive(Debug, Clone)]
pub(crate) struct Soak {
    pub body: RigidBodyHandle,
    /// Buoyancy, N, and its torque about the centre of mass, N m.
    pub buoyancy: Vector,
    pub torque: Vector,
    /// Sum of `6 pi mu R`, kg/s, and of `6 pi mu R u`, kg m/s^2.
    pub rate: Real,
    pub rate_velocity: Vector,
    /// Sum of the spin decay numerators, kg/s.
    pub spin_rate: Real,
    pub parts: Vec<DragPart>,
}

/// A body's motion over the coming step, solved in closed form: the velocity rapier moves it
/// with (the step's mean, its gravity taken off) and the one it ends with.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Plan {
    pub body: RigidBodyHandle,
    /// The centre of mass before the step, m.
    pub start: Vector,
    pub linear_mean: Vector,
    pub linear_end: Vector,
    pub angular_mean: Vector,
    pub angular_end: Vector,
    pub parts: Vec<DragPart>,
}

/// `(1 - e^-k) / k` and `e^-k`: the mean and the end of a unit relaxation over k relaxation
/// times.
fn relaxation(k: Real) -> (Real, Real) {
    let keep = (-k).exp();
    let mean = if k < 1e-3 {
        1.0 - 0.5 * k + k * k / 6.0
    } else {
        -(-k).exp_m1() / k
    };
    (mean, keep)
}

/// The step of a body in the fluid: `v' = a - (v - u) / T` with `a` its gravity plus buoyancy
/// over its mass, `T = m / sum(6 pi mu R)` and `u` the rate-weighted fluid velocity, solved
/// exactly over `dt` from its velocity now (`v(t) = w + (v0 - w) e^(-t/T)`, `w = u + a T`);
/// likewise the spin under the buoyancy's torque, `w' = I^-1 tau - w / T_s`. Integrating the
/// drag with the forces (rather than after rapier has integrated them) keeps a ball whose
/// relaxation time is short against the step at Stokes' speed. `None`: no drag to integrate
/// (massless body, no viscosity): the forces go to rapier as they are.
pub(crate) fn plan(body: &RigidBody, gravity: Vector, soak: Soak, dt: Real) -> Option<Plan> {
    let m = body.mass();
    if !(m > 0.0 && soak.rate > 0.0 && dt > 0.0) {
        return None;
    }
    let a = gravity * body.gravity_scale() + soak.buoyancy / m;
    let t = m / soak.rate;
    let u = soak.rate_velocity / soak.rate;
    let terminal = u + a * t;
    let (mean, keep) = relaxation(dt / t);
    let v0 = body.linvel();
    let spin_t = m / soak.spin_rate.max(Real::MIN_POSITIVE);
    let spin_terminal = body.mass_properties().effective_world_inv_inertia * soak.torque * spin_t;
    let (spin_mean, spin_keep) = relaxation(dt / spin_t);
    let w0 = body.angvel();
    let plan = Plan {
        body: soak.body,
        start: body.center_of_mass(),
        linear_mean: terminal + (v0 - terminal) * mean,
        linear_end: terminal + (v0 - terminal) * keep,
        angular_mean: spin_terminal + (w0 - spin_terminal) * spin_mean,
        angular_end: spin_terminal + (w0 - spin_terminal) * spin_keep,
        parts: soak.parts,
    };
    let finite = [
        plan.linear_mean,
        plan.linear_end,
        plan.angular_mean,
        plan.angular_end,
    ]
    .into_iter()
    .all(crate::math::is_finite);
    finite.then_some(plan)
}

/// After rapier's step: the body's true velocity is the plan's end plus whatever rapier's
/// solver changed (contacts, joints). A contact that stopped the mean motion stops the true
/// motion into it too.
pub(crate) fn true_velocity(planned_mean: Vector, planned_end: Vector, after: Vector) -> Vector {
    let change = after - planned_mean;
    let mut v = planned_end + change;
    // Rounding (the gravity taken off by a force) changes it by far less than this.
    let significant = change.length() > 1e-5 + 1e-3 * planned_mean.length();
    let n = change.normalize_or_zero();
    if significant && n != Vector::ZERO {
        let into = v.dot(n);
        if into < 0.0 {
            v -= n * into;
        }
    }
    v
}
