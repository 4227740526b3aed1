//! Stokes (1851): a sphere of radius R and density `rho_s` sinking through a fluid of density
//! `rho_f` and viscosity `mu`, at a Reynolds number `2 rho_f u R / mu` well below 1, reaches
//!
//! `u = 2 (rho_s - rho_f) g R^2 / (9 mu)`,
//!
//! where its weight less its buoyancy balances the drag `6 pi mu R u`. This checks the rapier
//! layer's coupling (buoyancy on the displaced volume, Stokes drag) against a calibrated pool.
//!
//! The pool: a thick glue (1200 kg/m^3, 2000 Pa s, no yield stress; the glue of the rapier
//! props test), 252 m^3 on 800 points, settled for 5 s into a basin with a flat floor 8 m
//! across and 30-degree sides (smoothly joined): a lake 2.3 m deep in the middle. The ball:
//! steel (7800 kg/m^3), R = 0.25 m, let go just above the middle of the lake, at the game step
//! of 1/60 s. Stokes gives 0.45 m/s at a Reynolds number of 0.13. Its speed is measured from
//! its positions once it has been under the surface for 0.5 s (nine times its relaxation time
//! `2 rho_s R^2 / (9 mu)` = 0.054 s) until its bottom is 0.3 m off the floor; it must be
//! within 15 % of Stokes (measured: -1.4 %).
//!
//! The coupling integrates the drag together with gravity and buoyancy over each step (the
//! exact solution of `v' = g_eff - (v - u) / T`), so the speed holds even where the relaxation
//! time is about one step (`k = dt / relaxation time` near 1). Measured in this pool at 1/60 s:
//! 0.986 of Stokes at k = 0.31 (this ball), 0.985 at k = 0.85 (a 0.15 m steel ball), 0.962 at
//! k = 0.96 (a 0.1 m steel ball in lava of 2600 kg/m^3 and 1000 Pa s); the drag applied after
//! rapier's gravity step had given 1.032, 1.149 and 1.117.

use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline};
use frf::{FluidParams, RestShape, Vector};
use rapier3d::prelude::*;
use std::sync::Arc;

const G: f32 = 9.81;

/// A pool of fluid (density `rho_f`, viscosity `mu`) settled in the basin, a ball (radius
/// `r`, density `rho_s`) let go just above the middle of its surface: the ball's steady
/// sinking speed and Stokes' (both m/s), the Reynolds number and the displaced volume over
/// the ball's.
fn sink(rho_f: f32, mu: f32, rho_s: f32, r: f32) -> (f32, f32, f32, f32) {
    let mut world = PhysicsWorld::default();
    // A flat floor out to r = 4 m, then sides rising at 30 degrees (softplus-joined).
    let softplus = |u: f32| if u > 20.0 { u } else { u.exp().ln_1p() };
    let basin = frf::terrain::heightfield_from_fn(40.0, 40.0, 129, 129, move |x, z| {
        let r = (x * x + z * z).sqrt();
        30f32.to_radians().tan() * (softplus(r - 4.0) - softplus(-4.0))
    })
    .unwrap();
    world.insert_collider(ColliderBuilder::new(SharedShape::new(basin)), None);
    let p = FluidParams {
        density: rho_f,
        viscosity: mu,
        yield_stress: 0.0,
        model: frf::params::ModelKind::Calibrated,
        ..FluidParams::default()
    };
    let mut blobs = BlobSet::new();
    let pool = blobs
        .insert(
            FluidBlobBuilder::new(Arc::new(RestShape::cap(7.0, 2.5, 14, 800).unwrap()))
                .params(p)
                .translation(Vector::new(0.0, 0.05, 0.0)),
            &mut world,
        )
        .unwrap();
    let mut fluid = FluidPipeline::new();
    for _ in 0..300 {
        fluid.step(&mut world, &mut blobs);
    }
    let lake = blobs.get(pool).unwrap().sliding().expect("the pool landed");
    let depth = lake.calibrated().unwrap().max_thickness();
    let surface = lake
        .surface_vertices()
        .iter()
        .map(|v| v.y)
        .fold(f32::MIN, f32::max);
    assert!(depth > 2.0, "the lake is {depth} m deep");

    let ball = world.insert_body(RigidBodyBuilder::dynamic().translation(Vector::new(
        0.05,
        surface + r + 0.05,
        0.02,
    )));
    world.insert_collider(ColliderBuilder::ball(r).density(rho_s), Some(ball));
    let full = 4.0 / 3.0 * std::f32::consts::PI * r * r * r;
    let (mut under_since, mut track) = (None, Vec::new());
    for step in 0..240 {
        fluid.step(&mut world, &mut blobs);
        let y = world.bodies[ball].translation().y;
        let immersed = fluid
            .prop_forces()
            .first()
            .is_some_and(|f| f.displaced_volume > 0.98 * full);
        if !immersed {
            continue;
        }
        let since = *under_since.get_or_insert(step);
        if step - since >= 30 && y - r > 0.3 {
            track.push((step as f32 / 60.0, y));
        }
    }
    assert!(track.len() > 20, "{} steps of steady sinking", track.len());
    let (t0, y0) = track[0];
    let (t1, y1) = *track.last().unwrap();
    let speed = (y0 - y1) / (t1 - t0);
    let stokes = 2.0 * (rho_s - rho_f) * G * r * r / (9.0 * mu);
    let reynolds = 2.0 * rho_f * stokes * r / mu;
    let displaced = fluid
        .prop_forces()
        .first()
        .map_or(0.0, |f| f.displaced_volume);
    let k = (1.0 / 60.0) / (2.0 * rho_s * r * r / (9.0 * mu));
    eprintln!(
        "stokes: R {r} m, rho_s {rho_s}, mu {mu} (k = {k:.2}): lake {depth:.2} m deep; sank at \
         {speed:.4} m/s over {:.2} s, Stokes {stokes:.4} m/s ({:.3}), Re {reynolds:.2}; \
         displaced volume {:.3} of the ball's",
        t1 - t0,
        speed / stokes,
        displaced / full
    );
    (speed, stokes, reynolds, displaced / full)
}

#[test]
fn a_heavy_ball_sinks_through_a_deep_pool_at_the_stokes_speed() {
    let (speed, stokes, reynolds, _) = sink(1200.0, 2000.0, 7800.0, 0.25);
    assert!(reynolds < 1.0);
    assert!((speed / stokes - 1.0).abs() < 0.15, "{speed} vs {stokes}");
}

/// The hard cases: balls whose relaxation time `T = 2 rho_s R^2 / (9 mu)` is about one step
/// (`k = dt / T` = 0.85 for a 0.15 m steel ball in the glue, 0.96 for a 0.1 m one in lava of
/// 2600 kg/m^3 and 1000 Pa s), where a drag applied after rapier has integrated gravity made
/// them sink 12-15 % too fast. With the drag integrated together with gravity and buoyancy,
/// each sinks within 5 % of Stokes' speed.
#[test]
fn balls_relaxing_within_a_step_sink_at_the_stokes_speed() {
    for (rho_f, mu, rho_s, r) in [
        (1200.0, 2000.0, 7800.0, 0.15),
        (2600.0, 1000.0, 7800.0, 0.1),
    ] {
        let (speed, stokes, reynolds, _) = sink(rho_f, mu, rho_s, r);
        assert!(reynolds < 1.0);
        assert!(
            (speed / stokes - 1.0).abs() < 0.05,
            "R {r} m in {mu} Pa s: {speed} m/s vs Stokes {stokes}"
        );
    }
}
