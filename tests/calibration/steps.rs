//! The calibrated step as a numerical method: a pure function of its inputs, and nearly
//! independent of the frame rate (the sub-steps follow the stability bound, not the frames).

use crate::*;
use frf::{BlobBuilder, FluidParams, Material, ParrySurface};
use std::sync::Arc;

/// The blob after `seconds` at `hz` frames a second, and its centroid at the start.
fn honey_on_a_slope(hz: u32, seconds: f32) -> (Blob, frf::Vector) {
    let ground = ParrySurface::heightfield(frf::terrain::incline(80.0, 20.0, 0.0).unwrap());
    let mut blob = BlobBuilder::new(Arc::new(cap(201)))
        .params(FluidParams::preset(Material::Honey))
        .position(frf::Vector::new(-20.0, 0.0, 0.0))
        .build(&ground)
        .unwrap();
    let start = blob.centroid();
    let mut pipeline = FrfPipeline::new();
    run(
        &mut pipeline,
        &mut blob,
        &ground,
        1.0 / hz as f32,
        (seconds * hz as f32) as usize,
    );
    (blob, start)
}

/// Two runs of the same scene are bitwise the same.
#[test]
fn the_calibrated_step_is_deterministic() {
    let (a, b) = (honey_on_a_slope(60, 1.0).0, honey_on_a_slope(60, 1.0).0);
    assert_eq!(a.control_points(), b.control_points());
    assert_eq!(a.surface_vertices(), b.surface_vertices());
}

/// Honey on 20 degrees for 2 s at 30, 60 and 240 frames a second: the centroids agree within
/// 1 % of the distance run (measured: 0.1 %).
#[test]
fn the_run_out_hardly_depends_on_the_frame_rate() {
    let runs: Vec<(u32, (Blob, frf::Vector))> = [30, 60, 240]
        .into_iter()
        .map(|hz| (hz, honey_on_a_slope(hz, 2.0)))
        .collect();
    let start = runs[2].1 .1;
    let reference = runs[2].1 .0.centroid();
    let run_out = (reference - start).length();
    let offs: Vec<(u32, f32)> = runs
        .iter()
        .map(|(hz, (b, _))| {
            let off = (b.centroid() - reference).length();
            eprintln!(
                "{hz} Hz: centroid {:?}, {off:.4} m from 240 Hz's ({:.2} % of {run_out:.2} m)",
                b.centroid(),
                100.0 * off / run_out
            );
            (*hz, off)
        })
        .collect();
    for (hz, off) in offs {
        assert!(off < 0.01 * run_out, "{hz} Hz is {off} m off");
    }
}
