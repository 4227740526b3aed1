//! Huppert's fed current (1982, J. Fluid Mech. 121:43): a constant flux Q of viscous fluid
//! from a point source on a horizontal plane spreads as the similarity solution for a volume
//! `Q t` (`similarity.rs`, alpha = 1): its front is at
//!
//! `r_N(t) = eta_N (g Q^3 / (3 nu))^(1/8) t^(1/2)`, `eta_N = 0.715` (computed there).
//!
//! As in the fixed-volume test (tests/calibration/huppert.rs) the front of the discrete flow
//! is blurred over a kernel radius, so `r_N` is measured from the volume's second moment
//! about the vent, `r_N^2 = (sum_i v_i |x_i|^2 / V) / m`, with `m` the similarity profile's
//! moment ratio (computed there too, 0.404 for this profile against 3/7 for a fixed volume).
//!
//! The vent: 0.01 m^3/s of basaltic lava without yield stress (nu = 0.385 m^2/s) over a disc
//! of 0.1 m radius, frames of 1/20 s; the run lasts 80 s, to r_N = 1.5 m, and the fit is over
//! 20-80 s, once the front is ten vent radii out (the disc is not a point: over 15-60 s the
//! exponent was 0.4907, the disc's size still showing).

use crate::similarity::similarity;
use crate::*;
use frf::flow::{Flows, Vent};
use frf::{Blob, FluidParams, Material, ParrySurface};

/// `r_N` from the second moment of the volume shares about `centre` (x, z), m.
pub fn front_radius(blob: &Blob, centre: (f64, f64), moment_ratio: f64) -> f64 {
    let c = blob.calibrated().unwrap();
    let (mut m2, mut v) = (0.0, 0.0);
    for (p, w) in blob.control_points().iter().zip(c.shares()) {
        let w = *w as f64;
        m2 += ((p.x as f64 - centre.0).powi(2) + (p.z as f64 - centre.1).powi(2)) * w;
        v += w;
    }
    (m2 / v / moment_ratio).sqrt()
}

/// Least-squares slope and intercept of `y` on `x`.
pub fn fit_line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = sxy / sxx;
    (slope, my - slope * mx)
}

#[test]
fn a_fed_current_spreads_as_huppert_says() {
    let (q, t_end, t_fit) = (0.01f64, 80.0f64, 20.0f64);
    let ground = ParrySurface::heightfield(frf::terrain::flat(40.0, 40.0, 0.0).unwrap());
    let mut p = FluidParams::preset(Material::BasalticLava);
    p.yield_stress = 0.0;
    p.max_substep = 0.0;
    p.max_substeps = 100_000;
    let nu = (p.viscosity / p.density) as f64;
    let mut flows = Flows::new();
    let id = flows
        .add_vent(Vent::new(Vector::ZERO, q).params(p).radius(0.1))
        .unwrap();
    let sim = similarity(1.0);
    let scale = (G as f64 * q.powi(3) / (3.0 * nu)).powf(0.125);
    let mut pipeline = FrfPipeline::new();
    let mut samples = Vec::new();
    let dt = 1.0 / 20.0;
    while flows.time() < t_end {
        let s = pipeline.step_flows(&mut flows, &ground, gravity(), dt);
        assert_eq!(s.dropped_time, 0.0);
        let t = flows.time();
        if t >= t_fit {
            let blob = flows.blob_of(id).unwrap();
            samples.push((t, front_radius(blob, (0.0, 0.0), sim.moment_ratio)));
        }
    }
    let blob = flows.blob_of(id).unwrap();
    assert!((flows.fluid_volume() / (q * flows.time()) - 1.0).abs() < 1e-9);
    let logs: Vec<(f64, f64)> = samples.iter().map(|s| (s.0.ln(), s.1.ln())).collect();
    let (exponent, _) = fit_line(&logs);
    let prefactor = samples
        .iter()
        .map(|s| s.1 / (scale * s.0.sqrt()))
        .sum::<f64>()
        / samples.len() as f64;
    eprintln!(
        "fed current: exponent {exponent:.4}, prefactor {prefactor:.4} against eta_N {:.4} \
         ({:.4}), {} points at {t_end} s, r_N {:.3} m",
        sim.front,
        prefactor / sim.front,
        blob.len(),
        samples.last().unwrap().1
    );
    assert!((exponent - 0.5).abs() < 0.01, "exponent {exponent}");
    assert!(
        (prefactor / sim.front - 1.0).abs() < 0.03,
        "prefactor {prefactor}"
    );
}
