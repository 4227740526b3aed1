//! Drag on props follows the Schiller-Naumann law, `C_d = 24 / Re (1 + 0.15 Re^0.687)`,
//! valid from creeping flow to Re of a few hundred: a sphere's terminal speed in a pool, from
//! Re = 0.1 (Stokes) to Re = 100 (where Stokes' law alone would make it 4.5 times too fast).

use crate::common::*;
use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline};
use frf::FluidParams;
use rapier3d::prelude::*;
use std::sync::Arc;

const RHO_F: f32 = 1200.0;
const RHO_S: f32 = 7800.0;

/// The terminal speed of a sphere (radius `r`, m) in the fluid of viscosity `mu` (Pa s): its
/// weight less buoyancy, `(rho_s - rho_f) g 4/3 pi r^3`, equal to the drag
/// `6 pi mu r u (1 + 0.15 Re^0.687)`, `Re = 2 r rho_f u / mu`, solved by fixed-point
/// iteration (a contraction: the correction's slope is below 0.687). Returns (u m/s, Re).
fn closed_balance(r: f32, mu: f32) -> (f64, f64) {
    let (r, mu) = (f64::from(r), f64::from(mu));
    let pi = std::f64::consts::PI;
    let weight = f64::from(RHO_S - RHO_F) * f64::from(G) * 4.0 / 3.0 * pi * r.powi(3);
    let mut u = 0.0;
    for _ in 0..500 {
        let re = 2.0 * r * f64::from(RHO_F) * u / mu;
        u = weight / (6.0 * pi * mu * r * (1.0 + 0.15 * re.powf(0.687)));
    }
    (u, 2.0 * r * f64::from(RHO_F) * u / mu)
}

/// A steel ball let go at its terminal speed just under the surface of a 2.5 m deep pool (no
/// repulsion: it keeps its shape) of viscosity `mu`: its mean sinking speed from two
/// relaxation times on until its bottom is 0.3 m off the floor, m/s.
fn sinking_speed(r: f32, mu: f32, start_speed: f32) -> f32 {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let rest = Arc::new(frf::RestShape::cap(3.0, 2.5, 12, 600).unwrap());
    let p = FluidParams {
        max_repulsion: 0.0,
        density: RHO_F,
        viscosity: mu,
        ..FluidParams::default()
    };
    blobs
        .insert(
            FluidBlobBuilder::new(rest)
                .params(p)
                .translation(Vector::new(0.0, 0.01, 0.0)),
            &mut world,
        )
        .unwrap();
    let mut fluid = FluidPipeline::new();
    run(&mut fluid, &mut world, &mut blobs, 30);
    let ball = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.05, 2.3 - r, 0.02))
            .linvel(Vector::new(0.0, -start_speed, 0.0)),
    );
    world.insert_collider(ColliderBuilder::ball(r).density(RHO_S), Some(ball));
    let mass = world.bodies[ball].mass();
    let relax = mass * start_speed / ((RHO_S - RHO_F) / RHO_S * mass * G);
    let mut track = Vec::new();
    for step in 0..600 {
        fluid.step(&mut world, &mut blobs);
        let (t, y) = (step as f32 / 60.0, world.bodies[ball].translation().y);
        if y - r < 0.3 {
            break;
        }
        if t > 2.0 * relax {
            track.push((t, y));
        }
    }
    assert!(track.len() > 10, "{} steps measured", track.len());
    let ((t0, y0), (t1, y1)) = (track[0], *track.last().unwrap());
    (y0 - y1) / (t1 - t0)
}

/// At Re = 0.1, 10 and 100, the ball sinks at the Schiller-Naumann terminal speed within 10 %
/// (Stokes' law alone would be 1.3 and 4.5 times faster at the last two).
#[test]
fn drag_follows_schiller_naumann_from_creeping_flow_to_re_100() {
    for (r, mu, re_wanted) in [(0.1, 580.0, 0.1), (0.05, 15.8, 10.0), (0.02, 0.78, 100.0)] {
        let (u, re) = closed_balance(r, mu);
        assert!((re / re_wanted - 1.0).abs() < 0.05, "Re {re}");
        let stokes = 2.0 * f64::from((RHO_S - RHO_F) * G * r * r / (9.0 * mu));
        let speed = sinking_speed(r, mu, u as f32);
        eprintln!(
            "drag: Re {re:.2}: sank at {speed:.4} m/s, Schiller-Naumann {u:.4} ({:.3}), Stokes {stokes:.4}",
            f64::from(speed) / u
        );
        assert!(
            (f64::from(speed) / u - 1.0).abs() < 0.1,
            "Re {re:.2}: {speed} m/s vs {u} m/s"
        );
    }
}
