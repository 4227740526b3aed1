//! Splitting: a blob whose parts no longer touch (no point of one within half a support
//! radius of a point of the other) becomes one blob per part; the parts' volumes add up to
//! the blob's exactly (the f64 sum of the shares, bit for bit), and on an incline each part
//! moves downhill only (its mean velocity by volume points down the fall line, every frame).
//!
//! The scene: two caps of honey (0.5 m radius, 0.2 m tall) 3 m apart across a 20 degree
//! incline falling towards +x, made one blob by `merge_blobs` (which joins blobs whether they
//! touch or not): the first `step_flows` splits them again.
//!
//! (A wedge parting one flow was tried: 30 s of honey on 25 degrees around a wedge whose sides
//! open at 30 degrees, and the thin film left upstream of the tip kept both sides touching;
//! lubrication films thin as t^(-1/2) and never break. Splitting there needs a film-rupture
//! thickness, not done.)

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

fn mean_velocity(b: &frf::Blob) -> (f64, f64) {
    let shares = b.calibrated().unwrap().shares();
    let (mut x, mut z, mut v) = (0.0, 0.0, 0.0);
    for (u, w) in b.velocities().iter().zip(shares) {
        x += u.x as f64 * *w as f64;
        z += u.z as f64 * *w as f64;
        v += *w as f64;
    }
    (x / v, z / v)
}

#[test]
fn parts_that_do_not_touch_split_and_move_downhill() {
    let ground = ParrySurface::heightfield(frf::terrain::incline(40.0, 20.0, 0.0).unwrap());
    let rest = Arc::new(RestShape::cap(0.5, 0.2, 6, 121).unwrap());
    let mut p = FluidParams::preset(Material::Honey);
    p.max_substeps = 10_000;
    let build = |z: f32| {
        BlobBuilder::new(rest.clone())
            .params(p.clone())
            .position(Vector::new(0.0, 1.0, z))
            .build(&ground)
            .unwrap()
    };
    let mut one = build(-1.5);
    frf::flow::merge_blobs(&mut one, build(1.5)).unwrap();
    assert_eq!(one.len(), 242);
    let mut flows = Flows::new();
    flows.add_blob(one).unwrap();
    let volume = flows.fluid_volume();
    let mut pipeline = FrfPipeline::new();
    let start = centre(&flows.blobs()[0]);
    for frame in 0..120 {
        let s = pipeline.step_flows(&mut flows, &ground, gravity(), 1.0 / 60.0);
        assert_eq!(s.dropped_time, 0.0);
        assert_eq!(
            flows.fluid_volume(),
            volume,
            "the parts' volumes add up exactly"
        );
        assert_eq!(flows.blobs().len(), 2, "frame {frame}");
        for b in flows.blobs() {
            assert_eq!(b.len(), 121);
            let u = mean_velocity(b);
            assert!(
                u.0 > 0.0,
                "a part moves uphill at {:.2} s: {u:?}",
                flows.time()
            );
        }
    }
    let parts: Vec<(f64, f64)> = flows.blobs().iter().map(centre).collect();
    eprintln!("from {start:?} to {parts:?}");
    // One part each side, both downhill of where they started, neither drawn to the other.
    assert!(
        parts.iter().any(|c| c.1 > 1.4) && parts.iter().any(|c| c.1 < -1.4),
        "{parts:?}"
    );
    assert!(parts.iter().all(|c| c.0 > start.0 + 0.05), "{parts:?}");
}
