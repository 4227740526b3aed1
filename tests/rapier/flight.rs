//! Flight is rapier's, and the impact hands the body's motion to the control points.

use crate::common::*;
use frf::rapier::{BlobSet, FluidPipeline, Phase};
use frf::FluidParams;
use rapier3d::prelude::*;

/// Before impact the blob is a rigid body in free fall (no air drag): its centre follows
/// `p0 + v0 t + g t^2 / 2`. rapier integrates with symplectic Euler, which is ahead of the
/// exact parabola by `g t dt / 2`, so that is the tolerance (plus 1 mm); the shape is kept
/// exactly (a rigid body), and with no spin its orientation too.
#[test]
fn pre_impact_path_is_ballistic() {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let (p0, v0) = (Vector::new(0.0, 20.0, 0.0), Vector::new(4.0, 3.0, -2.0));
    let h = spawn(&mut blobs, &mut world, FluidParams::default(), p0, v0);
    let body = blobs[h].body().unwrap();
    let com0 = world.bodies[body].center_of_mass();
    let mut fluid = FluidPipeline::new();
    let dt = world.integration_parameters.dt;
    let mut checked = 0;
    for k in 1..=90 {
        fluid.step(&mut world, &mut blobs);
        if blobs[h].phase() != Phase::Flying {
            break;
        }
        let t = k as f32 * dt;
        let expected = com0 + v0 * t + Vector::new(0.0, -G, 0.0) * (0.5 * t * t);
        let rb = &world.bodies[body];
        let err = (rb.center_of_mass() - expected).length();
        assert!(err <= 0.5 * G * t * dt + 1e-3, "t = {t}: off by {err} m");
        assert!((rb.linvel() - (v0 + Vector::new(0.0, -G * t, 0.0))).length() < 1e-3);
        assert!(rb.rotation().angle_between(Rotation::IDENTITY) < 1e-5);
        checked += 1;
    }
    assert!(checked >= 60, "it flew {checked} steps");
}

/// The body's collider is the rest mesh's hull and its mass is density x rest volume.
#[test]
fn the_flying_body_has_the_blobs_mass() {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let p = FluidParams {
        density: 1400.0,
        ..FluidParams::default()
    };
    let h = spawn(
        &mut blobs,
        &mut world,
        p,
        Vector::new(0.0, 5.0, 0.0),
        Vector::ZERO,
    );
    let rb = &world.bodies[blobs[h].body().unwrap()];
    let expected = 1400.0 * blobs[h].rest().volume();
    assert!(
        (rb.mass() - expected).abs() < 1e-3 * expected,
        "{} vs {expected}",
        rb.mass()
    );
    assert!((blobs[h].mass() - expected).abs() < 1e-3);
}

/// At impact on a 25-degree slope, the control points carry the tangential part of the body's
/// arriving momentum and lose the normal part (the paper ignores elastic response). The
/// arriving velocity is checked here against the ballistic flight, independently of the crate
/// (the impact comes within the last steps: at most three steps' gravity short of its end);
/// each point carries mass / n, so for a body that does not spin the points' momentum equals the
/// body's tangential momentum up to float rounding (0.5 % allowed). Once on the ground, the
/// rigid body is gone from rapier's world.
#[test]
fn the_hand_off_keeps_tangential_momentum() {
    let angle = 25f32.to_radians();
    let mut world = world_with_terrain(80.0, |x, _| -angle.tan() * x);
    let mut blobs = BlobSet::new();
    let (p0, v0) = (Vector::new(-5.0, 8.0, 1.0), Vector::new(2.0, 1.0, 1.5));
    let h = spawn(&mut blobs, &mut world, FluidParams::default(), p0, v0);
    let bodies_before = world.bodies.len();
    let mut fluid = FluidPipeline::new();
    for _ in 0..300 {
        fluid.step(&mut world, &mut blobs);
        if blobs[h].phase() == Phase::Sliding {
            break;
        }
    }
    let b = &blobs[h];
    let handoff = *b.handoff().expect("landed");
    let t = handoff.time as f32;
    // The ballistic velocity at the landing step's end. The arrival is the velocity at the
    // contact, from the body's real drop: within the last three steps (the one rapier's
    // contact or CCD stopped it in, the one the contact was found in, the landing), so it has
    // the horizontal part exactly and at most three steps' gravity less downwards.
    let arriving = v0 + Vector::new(0.0, -G * t, 0.0);
    let (v, dt) = (handoff.velocity, 1.0 / 60.0);
    assert!(
        (v.x - arriving.x).abs() < 1e-4 && (v.z - arriving.z).abs() < 1e-4,
        "{v:?}"
    );
    assert!(
        v.y >= arriving.y - 1e-4 && v.y <= arriving.y + 3.0 * G * dt,
        "{v:?} vs {arriving:?}"
    );
    let n = Vector::new(angle.sin(), angle.cos(), 0.0);
    let tangential = (v - n * v.dot(n)) * b.mass();
    let err = (handoff.point_momentum - tangential).length() / tangential.length();
    assert!(
        err < 0.005,
        "points {:?} vs body {tangential:?}",
        handoff.point_momentum
    );
    assert!(handoff.point_momentum.dot(n).abs() < 1e-3 * tangential.length());
    assert!(arriving.dot(n) < -5.0, "a real normal part was absorbed");
    assert_eq!(
        world.bodies.len(),
        bodies_before - 1,
        "the rigid body left the scene"
    );
    assert!(b.body().is_none() && b.collider().is_none());
}

/// A spinning body hands its spin to the points too (v + w x r); with the points' mass spread
/// evenly, the momentum still matches the body's tangential momentum within a few percent (the
/// points' centroid is not exactly the body's centre of mass).
#[test]
fn a_spinning_blob_keeps_its_momentum_at_the_hand_off() {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let h = blobs
        .insert(
            frf::rapier::FluidBlobBuilder::new(seed_cap())
                .translation(Vector::new(0.0, 4.0, 0.0))
                .linvel(Vector::new(3.0, 0.0, 0.0))
                .angvel(Vector::new(0.0, 2.0, 0.0)),
            &mut world,
        )
        .unwrap();
    let mut fluid = FluidPipeline::new();
    for _ in 0..120 {
        fluid.step(&mut world, &mut blobs);
        if blobs[h].phase() == Phase::Sliding {
            break;
        }
    }
    let hand = *blobs[h].handoff().expect("landed");
    let expected = Vector::new(3.0, 0.0, 0.0) * blobs[h].mass();
    let err = (hand.point_momentum - expected).length() / expected.length();
    assert!(err < 0.03, "{:?} vs {expected:?}", hand.point_momentum);
    // The spin shows as a swirl: points on opposite sides move oppositely about the centre.
    let s = blobs[h].sliding().unwrap();
    let c = s.mean_point();
    let swirl: f32 = s
        .control_points()
        .iter()
        .zip(s.velocities())
        .map(|(p, v)| (*p - c).cross(*v).y)
        .sum();
    assert!(swirl > 0.0, "the spin about +y carried over: {swirl}");
}

/// A 1 s step at impact: a blob falling 0.3 m arrived at 15 m/s (the hand-off took the step's
/// whole gravity though the contact stopped the fall short). Energy bounds every speed: at
/// 1/30, 1/60, 1/240 s and a 1 s step, from the drop to 3 s later, neither the body nor any
/// control point (nor the hand-off) moves faster than free fall from the blob's top at release
/// (0.8 m above the ground: 3.96 m/s).
#[test]
fn a_long_step_at_impact_gives_no_speed_from_nowhere() {
    let v_max = (2.0 * G * 0.8f32).sqrt();
    for dt in [1.0 / 30.0, 1.0 / 60.0, 1.0 / 240.0, 1.0] {
        let mut world = flat_world();
        world.integration_parameters.dt = dt;
        let mut blobs = BlobSet::new();
        let h = spawn(
            &mut blobs,
            &mut world,
            frf::FluidParams::default(),
            Vector::new(0.0, 0.3, 0.0),
            Vector::ZERO,
        );
        let mut fluid = FluidPipeline::new();
        let mut fastest: f32 = 0.0;
        for _ in 0..((3.0 / dt) as usize).max(4) {
            fluid.step(&mut world, &mut blobs);
            assert_finite(&blobs, &world);
            let b = &blobs[h];
            let speed = match (b.body(), b.sliding()) {
                (Some(body), _) => world.bodies[body].linvel().length(),
                (_, Some(s)) => s.max_speed(),
                _ => unreachable!(),
            };
            let handed = b.handoff().map_or(0.0, |o| o.velocity.length());
            fastest = fastest.max(speed).max(handed);
        }
        eprintln!("flight: dt {dt:.4} s: fastest {fastest:.3} m/s (free fall {v_max:.3})");
        assert_eq!(blobs[h].phase(), Phase::Sliding, "dt {dt}: landed");
        assert!(fastest <= v_max, "dt {dt}: {fastest} m/s > {v_max} m/s");
    }
}
