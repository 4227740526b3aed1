//! Time steps from 1e-5 s to a 0.5 s frame hitch, and frames longer than the sub-step cap.

use crate::common::*;
use frf::*;

/// Every frame length from 1e-5 s to 0.5 s keeps the blob finite, under the free-fall bound
/// and within the volume bound on a 30-degree slope; a frame is cut into equal sub-steps no
/// longer than `max_substep`, so 1e-5 s takes one sub-step and 0.5 s takes 30.
#[test]
fn every_frame_length_from_1e_5_to_half_a_second() {
    for (dt, frames, substeps) in [
        (1e-5, 600, 1),
        (1e-4, 200, 1),
        (1e-3, 100, 1),
        (DT, 60, 1),
        (0.1, 10, 6),
        (0.5, 4, 30),
    ] {
        let mut w = Watch::on(incline(60.0, 30.0), FluidParams::default(), Vector::ZERO);
        let start = w.blob.centroid();
        for _ in 0..frames {
            let s = w.step(dt);
            assert_eq!(s.substeps, substeps, "dt {dt}");
            assert_eq!(s.dropped_time, 0.0, "dt {dt}");
        }
        let moved = w.moved_from(start);
        eprintln!(
            "timestep dt {dt:e}: {frames} frames, moved {:.4} m, fastest {:.3} m/s (bound {:.3}), \
             worst |V/V0 - 1| {:.2e}",
            moved.length(),
            w.fastest.0,
            w.fastest.1,
            w.worst_volume
        );
        assert!(moved.x >= 0.0, "dt {dt}: moved uphill {moved:?}");
    }
}

/// A 0.5 s frame hitch is the same 30 sub-steps as 30 frames of 1/60 s: the control points
/// and velocities end bitwise equal (SV is rebuilt once instead of 30 times, from the same
/// points).
#[test]
fn a_half_second_hitch_is_thirty_frames() {
    let mut a = Watch::on(incline(60.0, 30.0), FluidParams::default(), Vector::ZERO);
    let mut b = Watch::on(incline(60.0, 30.0), FluidParams::default(), Vector::ZERO);
    a.run(1.0, DT);
    b.run(1.0, DT);
    a.step(0.5);
    b.run(0.5, DT);
    assert_eq!(a.blob.control_points(), b.blob.control_points());
    assert_eq!(a.blob.velocities(), b.blob.velocities());
    assert!(max_gap(a.blob.surface_vertices(), b.blob.surface_vertices()) < 1e-4);
}

/// A frame longer than `max_substeps` sub-steps can cover (here 10 s: 600 sub-steps wanted,
/// 240 allowed) takes 240 and reports the 6 s it dropped; the blob stays finite and bounded.
/// With `max_substep = 0` (the paper's one step per frame) a 0.5 s frame is cut into the
/// fewest equal steps no longer than the repulsion's stable step: coarse, but finite and
/// bounded too.
#[test]
fn overlong_frames_drop_time_and_single_steps_stay_finite() {
    let mut w = Watch::on(incline(60.0, 30.0), FluidParams::default(), Vector::ZERO);
    let s = w.step(10.0);
    assert_eq!(s.substeps, 240);
    assert!((s.dropped_time - 6.0).abs() < 1e-3, "{}", s.dropped_time);
    let one = FluidParams {
        max_substep: 0.0,
        ..FluidParams::default()
    };
    let mut w = Watch::on(incline(60.0, 30.0), one, Vector::ZERO);
    let parts = (0.5 / w.blob.stable_dt()).ceil() as u32;
    for _ in 0..10 {
        assert_eq!(w.step(0.5).substeps, parts.max(1));
    }
    eprintln!(
        "timestep one 0.5 s step per frame: fastest {:.3} m/s (bound {:.3}), worst |V/V0 - 1| \
         {:.2e}",
        w.fastest.0, w.fastest.1, w.worst_volume
    );
}

/// Zero, negative and non-finite frame times, and non-finite gravity, do nothing at all.
#[test]
fn degenerate_frames_do_nothing() {
    let mut w = Watch::on(incline(60.0, 30.0), FluidParams::default(), Vector::ZERO);
    let before = w.blob.control_points().to_vec();
    for dt in [0.0, -1.0, Real::NAN, Real::INFINITY] {
        let s = w.step(dt);
        assert_eq!(s.substeps, 0);
    }
    w.gravity = Vector::new(0.0, Real::NAN, 0.0);
    w.pipeline.step(&mut w.blob, &w.ground, w.gravity, DT);
    assert_eq!(w.blob.control_points(), &before[..]);
    assert_eq!(w.blob.time(), 0.0);
}

/// The stiffness check with `max_substep = 0` (issue 12): the paper's one step per frame is
/// cut by the pipeline into the fewest equal steps no longer than the repulsion's stable step
/// (`F_max n dt^2 / (m (d0 - d_min)) < 4`, with a factor 2), so a repulsion 10 000 times the
/// seed's stays bounded: every point under the free-fall-plus-repulsion bound, every number
/// finite, the blob active, each internal step no longer than `stable_dt`.
#[test]
fn max_substep_zero_never_steps_past_the_stable_step() {
    let params = FluidParams {
        max_substep: 0.0,
        max_repulsion: 1.0e4,
        ..FluidParams::default()
    };
    let mut w = Watch::on(flat(), params, Vector::ZERO);
    let stable = w.blob.stable_dt();
    assert!(
        stable < DT / 4.0,
        "not stiff enough to test: stable_dt {stable} s"
    );
    for _ in 0..120 {
        let stats = w.step(DT);
        assert!(stats.substeps >= 1);
        assert!(
            DT / stats.substeps as Real <= stable * (1.0 + 1e-5),
            "a step of {} s past the stable {stable} s",
            DT / stats.substeps as Real
        );
    }
}
