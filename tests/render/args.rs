//! The windowed examples' command line and how long `app::run` runs.

use frf::rapier::{BlobSet, FluidBlobBuilder};
use frf::render::app::{self, RapierSim};
use frf::render::{block_on, RenderArgs, SceneSetup};
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, Vector};
use std::sync::Arc;

fn parse(args: &[&str]) -> Result<RenderArgs, String> {
    RenderArgs::parse(args.iter().map(|s| s.to_string()))
}

/// `--seconds S` is read in both spellings; a missing, non-numeric, zero, negative or
/// infinite value is an error naming the flag, not a silent default.
#[test]
fn seconds_is_parsed_and_checked() {
    assert_eq!(parse(&[]).unwrap().seconds, None);
    assert_eq!(parse(&["--seconds", "2.5"]).unwrap().seconds, Some(2.5));
    assert_eq!(parse(&["--seconds=4"]).unwrap().seconds, Some(4.0));
    for bad in [
        &["--seconds"][..],
        &["--seconds", "x"],
        &["--seconds", "0"],
        &["--seconds=-1"],
        &["--seconds", "inf"],
    ] {
        let e = parse(bad).expect_err("a bad --seconds is refused");
        assert!(e.contains("--seconds"), "`{e}` does not name the flag");
    }
}

/// With `--seconds 0.5`, a headless run of 1000 frames (one 1/60 s step each) stops at the
/// first frame showing 0.5 s of simulated time: frames 0 to 30, so 31 frames, and the
/// simulation's clock reads 0.5 s.
#[test]
fn a_run_stops_after_the_given_simulated_seconds() {
    let _gpu = crate::lock();
    let mut world = PhysicsWorld::default();
    world.insert_collider(
        ColliderBuilder::cuboid(10.0, 0.5, 10.0).translation(Vector::new(0.0, -0.5, 0.0)),
        None,
    );
    let mut blobs = BlobSet::new();
    let rest = Arc::new(frf::RestShape::cap(1.0, 0.5, 5, 80).unwrap());
    blobs
        .insert(
            FluidBlobBuilder::new(rest).translation(Vector::new(0.0, 2.0, 0.0)),
            &mut world,
        )
        .unwrap();
    let mut sim = RapierSim::new(world, blobs);
    let mut args = parse(&[
        "--headless",
        "--frames",
        "1000",
        "--seconds",
        "0.5",
        "--size",
        "160x120",
        "--no-hud",
    ])
    .unwrap();
    args.out = std::env::temp_dir().join(format!("frf-render-seconds-{}", std::process::id()));
    let frames = block_on(app::run(
        &args,
        "seconds",
        &SceneSetup::default(),
        &mut sim,
        &[],
    ))
    .expect("it runs");
    let _ = std::fs::remove_dir_all(&args.out);
    assert_eq!(frames, 31, "frames rendered");
    assert!(
        (sim.pipeline.time() - 0.5).abs() < 1e-3,
        "stopped at {} s",
        sim.pipeline.time()
    );
}
