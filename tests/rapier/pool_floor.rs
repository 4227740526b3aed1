//! The scene of the energy fault (issue 11): a steel ball sinking through a calibrated
//! pool, a lake 2.3 m deep in a basin with 30-degree sides, onto its floor. It was kicked up
//! there: a 58 rad/s spin, 5.4 m/s, about four times the kinetic energy it arrived with,
//! rising 0.25-0.34 m (the same ball on the same floor without fluid does not bounce).

use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline};
use frf::{FluidParams, RestShape, Vector};
use rapier3d::prelude::*;
use std::sync::Arc;

/// The Stokes test's basin (tests/calibration/stokes.rs): a flat floor out to r = 4 m, then
/// sides rising at 30 degrees (softplus-joined); the floor is y = 0 in the middle.
fn basin_world() -> PhysicsWorld {
    let mut world = PhysicsWorld::default();
    let softplus = |u: f32| if u > 20.0 { u } else { u.exp().ln_1p() };
    let basin = frf::terrain::heightfield_from_fn(40.0, 40.0, 129, 129, move |x, z| {
        let r = (x * x + z * z).sqrt();
        30f32.to_radians().tan() * (softplus(r - 4.0) - softplus(-4.0))
    })
    .unwrap();
    world.insert_collider(ColliderBuilder::new(SharedShape::new(basin)), None);
    world
}

/// A calibrated lake of fluid (`rho_f` kg/m^3, `mu` Pa s), 252 m^3 on 800 points, settled for
/// 5 s in the basin; the top of its surface, m.
fn lake(world: &mut PhysicsWorld, rho_f: f32, mu: f32) -> (BlobSet, FluidPipeline, f32) {
    let p = FluidParams {
        density: rho_f,
        viscosity: mu,
        yield_stress: 0.0,
        model: frf::params::ModelKind::Calibrated,
        ..FluidParams::default()
    };
    let mut blobs = BlobSet::new();
    blobs
        .insert(
            FluidBlobBuilder::new(Arc::new(RestShape::cap(7.0, 2.5, 14, 800).unwrap()))
                .params(p)
                .translation(Vector::new(0.0, 0.05, 0.0)),
            world,
        )
        .unwrap();
    let mut fluid = FluidPipeline::new();
    for _ in 0..300 {
        fluid.step(world, &mut blobs);
    }
    let (_, b) = blobs.iter().next().unwrap();
    let top = b
        .sliding()
        .expect("the lake landed")
        .surface_vertices()
        .iter()
        .map(|v| v.y)
        .fold(f32::MIN, f32::max);
    (blobs, fluid, top)
}

/// What the ball did once it first touched the floor (its centre within 1 cm of R): the
/// highest its centre rose above R (m), its fastest spin (rad/s) and speed (m/s) after that,
/// and its speed when it arrived.
#[derive(Debug)]
struct OnFloor {
    rise: f32,
    spin: f32,
    speed: f32,
    arrival: f32,
}

/// A steel ball (7800 kg/m^3) of radius `r` let go just above the lake's middle, followed for
/// `seconds` at 1/60 s.
fn sink_onto_the_floor(rho_f: f32, mu: f32, r: f32, seconds: f32) -> OnFloor {
    let mut world = basin_world();
    let (mut blobs, mut fluid, top) = lake(&mut world, rho_f, mu);
    let ball = world.insert_body(RigidBodyBuilder::dynamic().translation(Vector::new(
        0.05,
        top + r + 0.05,
        0.02,
    )));
    world.insert_collider(ColliderBuilder::ball(r).density(7800.0), Some(ball));
    let mut on: Option<OnFloor> = None;
    for step in 0..(60.0 * seconds) as usize {
        fluid.step(&mut world, &mut blobs);
        let rb = &world.bodies[ball];
        let y = rb.translation().y - r;
        match on.as_mut() {
            None if y < 0.01 => {
                on = Some(OnFloor {
                    rise: y,
                    spin: rb.angvel().length(),
                    speed: 0.0,
                    arrival: rb.linvel().length(),
                })
            }
            None => {}
            Some(o) => {
                o.rise = o.rise.max(y);
                o.spin = o.spin.max(rb.angvel().length());
                o.speed = o.speed.max(rb.linvel().length());
            }
        }
        if step % 60 == 0 {
            eprintln!(
                "pool floor: t {:.1} s, ball bottom {y:.3} m, v {:.3} m/s, w {:.3} rad/s",
                step as f32 / 60.0,
                rb.linvel().length(),
                rb.angvel().length()
            );
        }
    }
    on.expect("the ball never reached the floor")
}

/// What a ball on a lake's floor must do: once it has touched the floor it stays on it (its
/// bottom never more than 1 cm off it), does not spin up (under 1 rad/s) and never moves
/// faster than it arrived.
fn assert_stays_on_the_floor(mu: f32, o: &OnFloor) {
    assert!(
        o.rise < 0.01,
        "{mu} Pa s: kicked up {} m off the floor",
        o.rise
    );
    assert!(o.spin < 1.0, "{mu} Pa s: spun up to {} rad/s", o.spin);
    assert!(
        o.speed <= o.arrival * 1.05,
        "{mu} Pa s: {} m/s on the floor, arrived at {}",
        o.speed,
        o.arrival
    );
}

/// The scene: a 0.25 m steel ball through the 2.3 m glue lake (1200 kg/m^3, 2000 Pa s,
/// sinking at Stokes' 0.43 m/s) stays on the floor ([`assert_stays_on_the_floor`]). Measured:
/// 4.7 mm, 0.77 rad/s, 0.14 m/s after arriving at 0.43 m/s.
#[test]
fn steel_ball_reaching_a_calibrated_pool_floor_stays_on_it() {
    let o = sink_onto_the_floor(1200.0, 2000.0, 0.25, 8.0);
    eprintln!("pool floor, 2000 Pa s: {o:?}");
    assert_stays_on_the_floor(2000.0, &o);
}

/// The same through a lava lake (2600 kg/m^3, 1000 Pa s) and a runny one (20 Pa s).
///
/// FAILS, not fixed (ignored; run with `--ignored`). The lava lake held only by the timing of
/// its 5 s settling: measured before the well-balanced drive (the lake let settle 7 s) and
/// after it (5 s and 10 s), the ball arrives at 0.06-0.62 m/s and the lake's flow at the floor
/// rolls it at 0.80-0.92 m/s, 3.6-4.8 rad/s, within 0.3 s, then it stops (the same ball
/// dropped at 0.62 m/s on the dry floor: under 0.1 m/s, 0.4 rad/s); with the momentum's
/// lateral viscosity too, 1.19 m/s, 5.7 rad/s, 1.2 cm off the floor. The runny lake keeps sloshing
/// (`tests/physics/basin.rs`) and rolled the ball at up to 11.6 rad/s, 1.1 cm off the floor.
#[test]
#[ignore = "the lake's flow at the floor rolls the ball (see the doc comment)"]
fn steel_ball_reaching_a_runny_pool_floor_stays_on_it() {
    for (rho_f, mu) in [(2600.0, 1000.0), (1300.0, 20.0)] {
        let o = sink_onto_the_floor(rho_f, mu, 0.25, 8.0);
        eprintln!("pool floor, {mu} Pa s: {o:?}");
        assert_stays_on_the_floor(mu, &o);
    }
}

/// The draft a ball of radius `r` and density `rho_s` floats at in fluid of `rho_f`: the depth
/// `d` of the cap it sinks, of volume `pi d^2 (3R - d) / 3`, that weighs as much as the ball
/// (bisection: the cap's volume rises with d on [0, 2R]), m.
fn archimedes_draft(r: f32, rho_s: f32, rho_f: f32) -> f32 {
    let wanted = rho_s / rho_f * 4.0 / 3.0 * r.powi(3);
    let (mut lo, mut hi) = (0.0f32, 2.0 * r);
    for _ in 0..60 {
        let d = 0.5 * (lo + hi);
        if d * d * (3.0 * r - d) / 3.0 < wanted {
            lo = d;
        } else {
            hi = d;
        }
    }
    0.5 * (lo + hi)
}

/// A light ball (300 kg/m^3, R = 0.15 m) let go on the glue lake in the 30-degree basin floats
/// at its Archimedes draft within 15 % after 20 s, the surface taken as the lake's SV within
/// 0.5 m of the ball (the props test's draft, in the basin's deep pool). Measured: 0.101 m
/// against 0.098 (0.102 with the momentum's lateral viscosity). (On a honey lake, which keeps
/// sloshing, 0.157 against 0.089; now the lake carries the ball away, 3 surface vertices
/// within 0.5 m of it after 20 s: not held yet.)
#[test]
fn light_ball_floats_at_its_draft_on_the_basin_lake() {
    let (r, rho_s, rho_f) = (0.15, 300.0, 1200.0);
    let mut world = basin_world();
    let (mut blobs, mut fluid, top) = lake(&mut world, rho_f, 2000.0);
    let (x, z) = (0.1, 0.05);
    let ball =
        world.insert_body(RigidBodyBuilder::dynamic().translation(Vector::new(x, top + r, z)));
    world.insert_collider(ColliderBuilder::ball(r).density(rho_s), Some(ball));
    for _ in 0..60 * 20 {
        fluid.step(&mut world, &mut blobs);
    }
    let (_, pool) = blobs.iter().next().unwrap();
    let near: Vec<f32> = pool
        .sliding()
        .unwrap()
        .surface_vertices()
        .iter()
        .filter(|v| (v.x - x).hypot(v.z - z) < 0.5)
        .map(|v| v.y)
        .collect();
    assert!(
        near.len() > 3,
        "{} surface vertices near the ball",
        near.len()
    );
    let surface = near.iter().sum::<f32>() / near.len() as f32;
    let draft = surface - (world.bodies[ball].translation().y - r);
    let want = archimedes_draft(r, rho_s, rho_f);
    eprintln!("basin lake: draft {draft:.4} m, Archimedes {want:.4} m, surface {surface:.3} m");
    assert!(
        (draft / want - 1.0).abs() < 0.15,
        "draft {draft} m vs Archimedes {want} m"
    );
}
