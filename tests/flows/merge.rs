//! Merging: two blobs of basaltic lava (no yield stress) laid side by side on flat ground
//! spread into each other and become one blob, keeping the volume (the f64 sum of the shares,
//! bit for bit) and the momentum `sum rho v_i u_i` (to f64 rounding of the sum), with no SV
//! vertex jumping by the merged blob's mean point spacing or more. The merged blob then spreads
//! as one blob of twice the volume: Huppert's fixed-volume current, `r_N^8 = k^8 g (2V)^3 (t -
//! t0) / (3 nu)` with `k` the similarity constant (`similarity.rs`, alpha = 0: 0.894) and
//! `t0` a virtual origin for the two-lobed start, so the slope of `r_N^8` against t over
//! 200-1000 s gives `k` (within 3 %; the direct ratio of `r_N` to the law is still 1.023 at
//! 1000 s, falling as the two-lobed start is forgotten). `r_N` is from the second moment of the shares about their
//! centre (`3/7 r_N^2` for Huppert's profile, computed there too).

use crate::fed::{fit_line, front_radius};
use crate::similarity::similarity;
use crate::*;
use frf::flow::Flows;
use frf::{BlobBuilder, FluidParams, Material, ParrySurface, RestShape};
use std::sync::Arc;

fn lava() -> FluidParams {
    let mut p = FluidParams::preset(Material::BasalticLava);
    p.yield_stress = 0.0;
    p.max_substep = 0.0;
    p.max_substeps = 100_000;
    p
}

fn momentum(flows: &Flows) -> (f64, f64, f64) {
    let mut m = (0.0, 0.0, 0.0);
    for b in flows.blobs() {
        let rho = b.params().density as f64;
        for (v, u) in b.calibrated().unwrap().shares().iter().zip(b.velocities()) {
            let w = rho * *v as f64;
            m.0 += w * u.x as f64;
            m.1 += w * u.y as f64;
            m.2 += w * u.z as f64;
        }
    }
    m
}

/// The fit starts here, s.
const T_FIT: f64 = 200.0;

#[test]
fn two_blobs_that_touch_merge_and_spread_as_one_of_twice_the_volume() {
    let ground = ParrySurface::heightfield(frf::terrain::flat(40.0, 40.0, 0.0).unwrap());
    let rest = Arc::new(RestShape::cap(1.0, 0.5, 10, 401).unwrap());
    let mut flows = Flows::new();
    for x in [-1.15, 1.15] {
        let blob = BlobBuilder::new(rest.clone())
            .params(lava())
            .position(Vector::new(x, 0.0, 0.0))
            .build(&ground)
            .unwrap();
        flows.add_blob(blob).unwrap();
    }
    let volume: f64 = flows.fluid_volume();
    let mut pipeline = FrfPipeline::new();
    let mut merged_at = None;
    let mut samples = Vec::new();
    let t_end = 1000.0;
    while flows.time() < t_end {
        let count = flows.blobs().len();
        let t = flows.time();
        let frame = (0.05 * t).clamp(1.0 / 60.0, 20.0) as f32;
        let s = pipeline.step_flows(&mut flows, &ground, gravity(), frame);
        assert_eq!(s.dropped_time, 0.0);
        if let Some(m) = flows.merges().first() {
            // (The momentum across a merge is checked on its own below.)
            assert!(merged_at.is_none(), "one merge");
            merged_at = Some(flows.time());
            eprintln!(
                "merged at {:.2} s: {} points, largest SV jump {:.4} m, mean spacing {:.4} m",
                flows.time(),
                m.points,
                m.jump,
                m.spacing
            );
            assert!(m.jump < m.spacing, "SV jumped {} m", m.jump);
            assert_eq!(count, 2);
        }
        assert_eq!(flows.fluid_volume(), volume, "the volume is kept exactly");
        if flows.blobs().len() == 1 && t >= T_FIT {
            let b = &flows.blobs()[0];
            let shares = b.calibrated().unwrap().shares();
            let (mut cx, mut cz, mut v) = (0.0, 0.0, 0.0);
            for (p, w) in b.control_points().iter().zip(shares) {
                cx += p.x as f64 * *w as f64;
                cz += p.z as f64 * *w as f64;
                v += *w as f64;
            }
            let r = front_radius(b, (cx / v, cz / v), similarity(0.0).moment_ratio);
            samples.push((flows.time(), r));
        }
    }
    assert!(
        merged_at.is_some_and(|t| t < 40.0),
        "merged at {merged_at:?}"
    );
    let nu = (lava().viscosity / lava().density) as f64;
    let eighth: Vec<(f64, f64)> = samples.iter().map(|s| (s.0, s.1.powi(8))).collect();
    let (slope, _) = fit_line(&eighth);
    let k = (slope * 3.0 * nu / (G as f64 * volume.powi(3))).powf(0.125);
    let want = similarity(0.0).front;
    let scale = |t: f64| (G as f64 * volume.powi(3) * t / (3.0 * nu)).powf(0.125);
    for s in samples.iter().step_by(samples.len() / 8 + 1) {
        eprintln!(
            "t {:.1} s: r_N {:.4} m, ratio {:.4}",
            s.0,
            s.1,
            s.1 / scale(s.0) / want
        );
    }
    eprintln!("merged blob: k {k:.4} against {want:.4} ({:.4})", k / want);
    assert!((k / want - 1.0).abs() < 0.03, "k {k}");
}

#[test]
fn the_merge_keeps_the_momentum() {
    // Two blobs thrown at each other: the merge frame's momentum, measured right before and
    // right after the merge stage, is the same to f64 rounding.
    let ground = ParrySurface::heightfield(frf::terrain::flat(40.0, 40.0, 0.0).unwrap());
    let rest = Arc::new(RestShape::cap(0.5, 0.2, 6, 121).unwrap());
    let mut a = BlobBuilder::new(rest.clone())
        .params(FluidParams::preset(Material::Honey))
        .position(Vector::new(-0.55, 0.0, 0.0))
        .velocity(Vector::new(0.3, 0.0, 0.1))
        .build(&ground)
        .unwrap();
    let b = BlobBuilder::new(rest)
        .params(FluidParams::preset(Material::Honey))
        .position(Vector::new(0.55, 0.0, 0.0))
        .velocity(Vector::new(-0.1, 0.0, 0.0))
        .build(&ground)
        .unwrap();
    let mut flows = Flows::new();
    flows.add_blob(a.clone()).unwrap();
    flows.add_blob(b.clone()).unwrap();
    let (m0, v0) = (momentum(&flows), flows.fluid_volume());
    let report = frf::flow::merge_blobs(&mut a, b).unwrap();
    let mut merged = Flows::new();
    merged.add_blob(a).unwrap();
    let (m1, v1) = (momentum(&merged), merged.fluid_volume());
    assert_eq!(v1, v0);
    for (x, y) in [(m0.0, m1.0), (m0.1, m1.1), (m0.2, m1.2)] {
        assert!(
            (x - y).abs() <= 1e-12 * (m0.0.abs() + m0.2.abs()),
            "{x} {y}"
        );
    }
    assert!(m0.0.abs() > 1.0, "{m0:?}");
    assert_eq!(report.points, 242);
    assert!(report.jump < report.spacing, "{report:?}");
}
