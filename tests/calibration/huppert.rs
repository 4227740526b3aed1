//! Huppert (1982, J. Fluid Mech. 121:43): a constant volume V of viscous fluid spreading on a
//! horizontal plane, once its initial shape is forgotten, is the similarity solution of the
//! lubrication equation `h_t = (g / (3 nu)) div(h^3 grad h)`: its front is at
//!
//! `r_N(t) = 0.894 (g V^3 t / (3 nu))^(1/8)`, `nu = mu / rho`,
//!
//! and its thickness `h(r, t) = [9 nu (r_N^2 - r^2) / (16 g t)]^(1/3)` inside it. The front of
//! the discrete blob is blurred over a kernel radius, so `r_N` is measured from the volume's
//! second moment, which for Huppert's profile is `3/7 r_N^2` (the integral of
//! `r^2 (1 - r^2/r_N^2)^(1/3)` over that of `(1 - r^2/r_N^2)^(1/3)`):
//! `r_N = sqrt(7/3 sum_i v_i |x_i - c|^2 / V)`, with `v_i` the points' volume shares.
//!
//! The seed's cap (1 m^3, radius 1 m) of basaltic lava without yield stress (nu = 0.385
//! m^2/s) spreads for 200 s to r_N = 2.3 m; the similarity regime holds from about 10 s.
//! Over the last decade, 20-200 s, the fitted exponent must be within 0.01 of 1/8 and the
//! prefactor within 5 % of 0.894, at 201 points and at 3000.

use crate::*;
use frf::{BlobBuilder, FluidParams, Material, ParrySurface};
use std::sync::Arc;

/// `(t, r_N)` samples of the run, and the blob at the end.
fn spread(n: usize, t_end: f64) -> (Vec<(f64, f64)>, Blob, u64) {
    let ground = ParrySurface::heightfield(frf::terrain::flat(40.0, 40.0, 0.0).unwrap());
    let mut p = FluidParams::preset(Material::BasalticLava);
    p.yield_stress = 0.0;
    // Long frames: the stability bound alone sets the sub-steps.
    p.max_substep = 0.0;
    p.max_substeps = 100_000;
    let mut blob = BlobBuilder::new(Arc::new(cap(n)))
        .params(p)
        .build(&ground)
        .unwrap();
    let mut pipeline = FrfPipeline::new();
    let mut samples = Vec::new();
    let mut substeps = 0u64;
    while blob.time() < t_end {
        // Frames a twentieth of the elapsed time: about 45 per decade.
        let frame = (0.05 * blob.time()).max(0.01).min(t_end - blob.time());
        let s = pipeline.step(&mut blob, &ground, gravity(), frame as f32);
        assert_eq!(s.dropped_time, 0.0);
        substeps += s.substeps as u64;
        samples.push((blob.time(), front_radius(&blob)));
    }
    assert_finite(&blob);
    (samples, blob, substeps)
}

/// `r_N` from the second moment of the volume shares about their centre, m.
fn front_radius(blob: &Blob) -> f64 {
    let c = blob.calibrated().unwrap();
    let pts = blob.control_points();
    let v: Vec<f64> = c.shares().iter().map(|v| *v as f64).collect();
    let total: f64 = v.iter().sum();
    let (mut cx, mut cz) = (0.0, 0.0);
    for (p, w) in pts.iter().zip(&v) {
        cx += p.x as f64 * w / total;
        cz += p.z as f64 * w / total;
    }
    let m2: f64 = pts
        .iter()
        .zip(&v)
        .map(|(p, w)| ((p.x as f64 - cx).powi(2) + (p.z as f64 - cz).powi(2)) * w)
        .sum();
    (7.0 / 3.0 * m2 / total).sqrt()
}

/// The exponent and the prefactor of `r_N = k (g V^3 t / (3 nu))^(1/8)` over the last decade.
fn huppert_fit(n: usize) -> (f64, f64, u64, usize) {
    let t_end = 200.0;
    let (samples, blob, substeps) = spread(n, t_end);
    let p = blob.params();
    let nu = (p.viscosity / p.density) as f64;
    let volume = blob.calibrated().unwrap().volume() as f64;
    let late: Vec<(f64, f64)> = samples
        .iter()
        .filter(|s| s.0 >= t_end / 10.0)
        .map(|s| (s.0.ln(), s.1.ln()))
        .collect();
    let (exponent, _) = fit_line(&late);
    let scale = |t: f64| (G as f64 * volume.powi(3) * t / (3.0 * nu)).powf(0.125);
    let prefactor = samples
        .iter()
        .filter(|s| s.0 >= t_end / 10.0)
        .map(|s| s.1 / scale(s.0))
        .sum::<f64>()
        / late.len() as f64;
    eprintln!(
        "huppert, {n} points: exponent {exponent:.4}, prefactor {prefactor:.4} ({:.4} of 0.894), \
         {substeps} sub-steps, {} frames, {} folded triangles, SV/V {:.4}",
        prefactor / 0.894,
        samples.len(),
        folded(&blob),
        blob.volume() as f64 / volume
    );
    (exponent, prefactor, substeps, folded(&blob))
}

#[test]
fn a_blob_of_201_points_spreads_as_huppert_says() {
    let (exponent, prefactor, _, folds) = huppert_fit(201);
    assert!((exponent - 0.125).abs() < 0.01, "exponent {exponent}");
    assert!(
        (prefactor / 0.894 - 1.0).abs() < 0.05,
        "prefactor {prefactor}"
    );
    assert_eq!(folds, 0, "the mesh stays untangled");
}

#[test]
fn a_blob_of_3000_points_spreads_as_huppert_says() {
    let (exponent, prefactor, _, folds) = huppert_fit(3000);
    assert!((exponent - 0.125).abs() < 0.01, "exponent {exponent}");
    assert!(
        (prefactor / 0.894 - 1.0).abs() < 0.05,
        "prefactor {prefactor}"
    );
    assert_eq!(folds, 0, "the mesh stays untangled");
}
