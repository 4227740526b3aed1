//! Sleeping: a blob at rest goes to sleep, costs nothing while it sleeps, and wakes when
//! something touches it or its ground changes.

use crate::common::*;
use frf::*;

/// Runs until the blob sleeps (at most `limit` s); returns when it fell asleep, s.
fn until_asleep(w: &mut Watch, limit: Real) -> Option<f64> {
    for _ in 0..(limit / DT) as usize {
        w.step(DT);
        if w.blob.is_asleep() {
            return Some(w.blob.time());
        }
    }
    None
}

/// The seed blob spreads on flat ground, settles and falls asleep (its points slower than
/// `sleep_speed` for `sleep_time`); its velocities are then exactly zero and a step computes
/// nothing: no ray, no pair, the points untouched, time still running.
#[test]
fn a_settled_blob_sleeps_and_costs_nothing() {
    let mut w = Watch::on(flat(), FluidParams::default(), Vector::ZERO);
    let at = until_asleep(&mut w, 60.0).expect("never fell asleep");
    eprintln!(
        "sleep: asleep after {at:.2} s at radius {:.3} m",
        w.blob.footprint_radius()
    );
    assert!(at > 5.0, "fell asleep while spreading, at {at} s");
    assert_eq!(w.blob.max_speed(), 0.0);
    assert_eq!(w.blob.status(), &BlobStatus::Active);
    let before = w.blob.control_points().to_vec();
    let t0 = w.blob.time();
    for _ in 0..60 {
        let s = w.step(DT);
        assert!(s.asleep && s.rays == 0 && s.pairs == 0 && s.substeps == 0);
    }
    assert_eq!(w.blob.control_points(), &before[..]);
    assert!((w.blob.time() - t0 - 1.0).abs() < 1e-4);
}

/// A sleeping blob wakes when its ground changes (the surface's revision moves): here the
/// flat ground is tilted to 30 degrees under it, and it slides off downhill.
#[test]
fn a_ground_change_wakes_it() {
    let mut w = Watch::on(flat(), FluidParams::default(), Vector::ZERO);
    until_asleep(&mut w, 60.0).expect("asleep");
    // Same heightfield, now turned about z by -30 degrees (downhill +x), as a moved body.
    let tilt = Pose::from_parts(
        Vector::ZERO,
        frf::math::Rotation::from_rotation_z(-30f32.to_radians()),
    );
    w.ground.set_pose(tilt);
    let start = w.blob.mean_point();
    let s = w.step(DT);
    assert!(!s.asleep && !w.blob.is_asleep(), "did not wake");
    w.run(1.0, DT);
    let moved = w.blob.mean_point().x - start.x;
    eprintln!("sleep: woken by the ground, slid {moved:.3} m in 1 s");
    assert!(moved > 0.1, "moved {moved}");
}

/// A sleeping blob wakes when a velocity is given to it (a prop's drag, a user's push) faster
/// than its sleep speed, and ignores smaller ones; it wakes when a moving point of another blob
/// comes within reach, but not for another sleeping blob beside it.
#[test]
fn a_touch_wakes_it() {
    let mut w = Watch::on(flat(), FluidParams::default(), Vector::ZERO);
    until_asleep(&mut w, 60.0).expect("asleep");
    let mut b = w.blob.clone();
    b.add_velocity(0, Vector::new(1e-6, 0.0, 0.0));
    assert!(b.is_asleep(), "a tiny push woke it");
    assert_eq!(b.max_speed(), 0.0);
    b.add_velocity(0, Vector::new(0.2, 0.0, 0.0));
    assert!(!b.is_asleep(), "a push did not wake it");

    let mut b = w.blob.clone();
    let mut pipe = FrfPipeline::new();
    let near = vec![b.control_points()[0] + Vector::new(0.02, 0.0, 0.0)];
    let still = vec![Vector::ZERO];
    pipe.step_among(&mut b, &w.ground, G, DT, &near, &still);
    assert!(b.is_asleep(), "a sleeping neighbour woke it");
    let moving = vec![Vector::new(-0.5, 0.0, 0.0)];
    pipe.step_among(&mut b, &w.ground, G, DT, &near, &moving);
    assert!(!b.is_asleep(), "a moving neighbour did not wake it");
    let far = vec![Vector::new(30.0, 0.0, 0.0)];
    let mut c = w.blob.clone();
    pipe.step_among(&mut c, &w.ground, G, DT, &far, &moving);
    assert!(c.is_asleep(), "a far neighbour woke it");
}

/// What does not rest does not sleep: a blob sliding down 30 degrees never falls asleep, nor
/// does the paper's model (`preset = seed`: sleep_speed 0), nor a blob with sleeping off.
#[test]
fn moving_blobs_and_the_seed_model_stay_awake() {
    let mut w = Watch::on(incline(60.0, 30.0), FluidParams::default(), Vector::ZERO);
    assert!(until_asleep(&mut w, 10.0).is_none());
    let mut b = blob(&flat(), FluidParams::seed(), Vector::ZERO);
    let mut pipe = FrfPipeline::new();
    let ground = flat();
    for _ in 0..600 {
        pipe.step(&mut b, &ground, G, DT);
    }
    assert!(!b.is_asleep());
    let off = FluidParams {
        sleep_speed: 0.0,
        ..FluidParams::default()
    };
    let mut w = Watch::on(flat(), off, Vector::ZERO);
    assert!(until_asleep(&mut w, 40.0).is_none());
}

/// The calibrated model sleeps as the paper's does: wet mud (a Bingham fluid, yield stress
/// 146 Pa) spreads on flat ground, slows as its layer thins towards what the yield stress
/// holds, and falls asleep once every point stayed below `sleep_speed` (here 5 mm/s: the
/// yield factor only slows the creep asymptotically, below 2 mm/s after 30 s) for `sleep_time`; asleep, a step computes nothing (no ray, no pair, no sub-step) and
/// leaves the points exactly where they are. Tilting the ground to 30 degrees wakes it and it
/// runs downhill (its thickness is then above the yield thickness `tau_y / (rho g sin 30)`,
/// about 2 cm); a push faster than `sleep_speed` wakes it too, a smaller one does not.
#[test]
fn a_calibrated_blob_sleeps_and_wakes() {
    let mud = FluidParams {
        sleep_speed: 5e-3,
        ..FluidParams::preset(Material::WetMud)
    };
    let mut w = Watch::on(flat(), mud, Vector::ZERO);
    assert!(w.blob.calibrated().is_some());
    let at = until_asleep(&mut w, 60.0).expect("the mud never fell asleep");
    let radius = w.blob.footprint_radius();
    eprintln!("sleep: calibrated mud asleep after {at:.2} s at radius {radius:.3} m");
    // It spread first (the rest cap's radius is 1 m) and slept only once it had stopped.
    assert!(radius > 1.02, "radius {radius}");
    assert!(at > w.blob.params().sleep_time as f64, "asleep at {at} s");
    assert_eq!(w.blob.max_speed(), 0.0);
    assert_eq!(w.blob.status(), &BlobStatus::Active);
    let before = w.blob.control_points().to_vec();
    let volume = w.blob.volume();
    for _ in 0..60 {
        let s = w.step(DT);
        assert!(s.asleep && s.rays == 0 && s.pairs == 0 && s.substeps == 0);
    }
    assert_eq!(w.blob.control_points(), &before[..]);
    assert_eq!(w.blob.volume(), volume);

    // A push below sleep_speed is left out; one above wakes it, and it moves.
    let mut pushed = w.blob.clone();
    let slow = 0.5 * pushed.params().sleep_speed;
    pushed.add_velocity(0, Vector::new(slow, 0.0, 0.0));
    assert!(pushed.is_asleep(), "a push below sleep_speed woke it");
    pushed.add_velocity(0, Vector::new(0.2, 0.0, 0.0));
    assert!(!pushed.is_asleep(), "a push did not wake it");
    let s = w.pipeline.step(&mut pushed, &w.ground, G, DT).clone();
    assert!(!s.asleep && s.substeps > 0 && s.rays > 0, "{s:?}");

    // The ground tilts under it (downhill +x): it wakes and runs off.
    let tilt = Pose::from_parts(
        Vector::ZERO,
        frf::math::Rotation::from_rotation_z(-30f32.to_radians()),
    );
    w.ground.set_pose(tilt);
    let start = w.blob.mean_point();
    let s = w.step(DT);
    assert!(!s.asleep && !w.blob.is_asleep(), "the tilt did not wake it");
    w.run(1.0, DT);
    let moved = w.blob.mean_point().x - start.x;
    eprintln!("sleep: calibrated mud woken by the tilt, ran {moved:.3} m in 1 s");
    assert!(moved > 0.05, "moved {moved}");
}
