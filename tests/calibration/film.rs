//! The film law (Nusselt; Jeffreys 1925): a uniform sheet of thickness h (normal to the
//! ground) on a slope theta flows with the depth-averaged speed
//!
//! `u = rho g sin(theta) h^2 / (3 mu)`
//!
//! (no slip at the ground, no stress at the free surface, inertia negligible: basaltic lava
//! 0.26 m thick has a Reynolds number `u h / nu` of 0.2).
//!
//! A sheet 8 m by 6 m, 0.3 m thick where it was laid, on a lattice of 0.25 m, is put on a
//! 30-degree incline: dropped straight down its points stretch along the fall line by
//! 1/cos(theta), so its thickness normal to the ground is `0.3 cos(theta)`. Laid at rest, it
//! reaches the film speed over the viscous time `h^2 / (3 nu)` (0.06 s); after 0.5 s of that,
//! the points of its middle half (lengthwise) and 40 % (across), far from the ends where the
//! sheet thins or piles up, move for 1 s; their mean speed must be within 5 % of the film law.

use crate::*;
use frf::{BlobBuilder, FluidParams, Material, ParrySurface};
use std::sync::Arc;

#[test]
fn a_long_uniform_sheet_flows_at_the_film_speed() {
    let angle: f32 = 30.0;
    let (lx, lz, spacing, h0) = (8.0, 6.0, 0.25, 0.3);
    let ground = ParrySurface::heightfield(frf::terrain::incline(60.0, angle, 0.0).unwrap());
    let mut p = FluidParams::preset(Material::BasalticLava);
    p.yield_stress = 0.0;
    let mut blob = BlobBuilder::new(Arc::new(sheet(lx, lz, spacing, h0)))
        .params(p.clone())
        .build(&ground)
        .unwrap();
    let t = angle.to_radians();
    let h = h0 * t.cos();
    let film = p.density * G * t.sin() * h * h / (3.0 * p.viscosity);
    let mut pipeline = FrfPipeline::new();
    let spin_up = run(&mut pipeline, &mut blob, &ground, 1.0 / 60.0, 30);
    let t0 = blob.time();
    let start = blob.control_points().to_vec();
    let centre = blob.mean_point();
    let middle: Vec<usize> = (0..start.len())
        .filter(|&i| {
            let d = start[i] - centre;
            (d.x / t.cos()).abs() < 0.25 * lx && d.z.abs() < 0.2 * lz
        })
        .collect();
    let most = run(&mut pipeline, &mut blob, &ground, 1.0 / 60.0, 60).max(spin_up);
    let travelled: f32 = middle
        .iter()
        .map(|&i| (blob.control_points()[i] - start[i]).length())
        .sum::<f32>()
        / middle.len() as f32;
    let speed = travelled / (blob.time() - t0) as f32;
    let c = blob.calibrated().unwrap();
    let thickness: f32 =
        middle.iter().map(|&i| c.thicknesses()[i]).sum::<f32>() / middle.len() as f32;
    eprintln!(
        "film: {} middle points, speed {speed:.4} m/s, film law {film:.4} m/s ({:+.2} %), \
         kernel thickness {thickness:.4} m for {h:.4} m, {most} sub-steps a frame",
        middle.len(),
        100.0 * (speed / film - 1.0)
    );
    assert!(middle.len() > 50);
    assert!((speed / film - 1.0).abs() < 0.05, "{speed} vs {film}");
    // The sheet slides along the fall line.
    let drift = middle
        .iter()
        .map(|&i| (blob.control_points()[i] - start[i]).z.abs())
        .fold(0.0, f32::max);
    assert!(drift < 0.02, "sideways drift {drift} m");
}
