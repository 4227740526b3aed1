//! Splitting: a flow parted by a wedge on an incline becomes two blobs once its parts no
//! longer touch (a point of one within half a support radius of a point of the other); the
//! parts' volumes add up to the flow's exactly (the f64 sum of the shares, bit for bit), and
//! each part moves downhill only (its centre of volume moves down the fall line, +x, frame by
//! frame, with no part climbing back).
//!
//! The scene: a 15 degree incline falling towards +x with a wedge 1.5 m tall, its tip at
//! x = 0 pointing uphill and its sides opening at 30 degrees each; a 1 m^3 cap of golden
//! syrup laid on the fall line 2 m uphill of the tip, 12 s.

use crate::*;
use frf::flow::Flows;
use frf::{BlobBuilder, FluidParams, Material, ParrySurface, RestShape};
use std::sync::Arc;

fn centre(b: &frf::Blob) -> (f64, f64) {
    let shares = b.calibrated().unwrap().shares();
    let (mut x, mut z, mut v) = (0.0, 0.0, 0.0);
    for (p, w) in b.control_points().iter().zip(shares) {
        x += p.x as f64 * *w as f64;
        z += p.z as f64 * *w as f64;
        v += *w as f64;
    }
    (x / v, z / v)
}

#[test]
fn a_wedge_splits_a_flow_into_parts_that_move_downhill() {
    let slope = 15.0_f32.to_radians().tan();
    let half = 30.0_f32.to_radians().tan();
    let hf = frf::terrain::heightfield_from_fn(24.0, 12.0, 481, 241, move |x, z| {
        let wedge = if x > 0.0 && z.abs() < half * x {
            1.5
        } else {
            0.0
        };
        -slope * x + wedge
    })
    .unwrap();
    let ground = ParrySurface::heightfield(hf);
    let rest = Arc::new(RestShape::cap(0.8, 0.5, 10, 401).unwrap());
    let mut p = FluidParams::preset(Material::GoldenSyrup);
    p.max_substeps = 10_000;
    let blob = BlobBuilder::new(rest)
        .params(p)
        .position(Vector::new(-2.0, 1.0, 0.0))
        .build(&ground)
        .unwrap();
    let mut flows = Flows::new();
    flows.add_blob(blob).unwrap();
    let volume = flows.fluid_volume();
    let mut pipeline = FrfPipeline::new();
    let mut split_at = None;
    let mut last: Vec<(f64, f64)> = Vec::new();
    for _ in 0..(12 * 60) {
        let s = pipeline.step_flows(&mut flows, &ground, gravity(), 1.0 / 60.0);
        assert_eq!(s.dropped_time, 0.0);
        assert_eq!(
            flows.fluid_volume(),
            volume,
            "the parts' volumes add up exactly"
        );
        let now: Vec<(f64, f64)> = flows.blobs().iter().map(centre).collect();
        if now.len() >= 2 && split_at.is_none() {
            split_at = Some(flows.time());
            eprintln!(
                "split at {:.2} s into {:?} points",
                flows.time(),
                flows.blobs().iter().map(|b| b.len()).collect::<Vec<_>>()
            );
        } else if split_at.is_some() && now.len() == last.len() {
            for (a, b) in now.iter().zip(&last) {
                assert!(a.0 >= b.0 - 1e-6, "a part moved uphill: {} -> {}", b.0, a.0);
            }
        }
        last = now;
    }
    assert!(split_at.is_some(), "the wedge split the flow");
    let parts: Vec<(f64, f64)> = flows.blobs().iter().map(centre).collect();
    eprintln!("parts at the end: {parts:?}");
    // One part on each side of the wedge, both past its tip.
    assert!(
        parts.iter().any(|c| c.1 > 0.2) && parts.iter().any(|c| c.1 < -0.2),
        "{parts:?}"
    );
    assert!(parts.iter().all(|c| c.0 > 0.0), "{parts:?}");
}
