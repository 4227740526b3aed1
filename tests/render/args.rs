//! The windowed examples' command line, how long `app::run` runs and what a headless run
//! leaves (the animation and the stills).

use frf::rapier::{BlobSet, FluidBlobBuilder};
use frf::render::app::{self, RapierSim};
use frf::render::{block_on, Demo, RenderArgs, SceneSetup};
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
    let run = block_on(app::run(
        &args,
        "seconds",
        &SceneSetup::default(),
        &mut sim,
        &[],
    ))
    .expect("it runs");
    let _ = std::fs::remove_dir_all(&args.out);
    assert_eq!(run.frames, 31, "frames rendered");
    assert!(
        (sim.pipeline.time() - 0.5).abs() < 1e-3,
        "stopped at {} s",
        sim.pipeline.time()
    );
}

/// Unknown flags are refused with the closest known one; values are checked; `--help` and
/// positional arguments are reported to the program.
#[test]
fn flags_are_checked() {
    let e = parse(&["--bogus"]).expect_err("an unknown flag is refused");
    assert!(e.contains("unknown flag `--bogus`"), "{e}");
    let e = parse(&["--headles"]).expect_err("a typo is refused");
    assert!(e.contains("did you mean `--headless`"), "{e}");
    let e = parse(&["-x"]).expect_err("an unknown short flag is refused");
    assert!(e.contains("`-x`"), "{e}");
    for bad in [
        &["--frames", "0"][..],
        &["--frames", "many"],
        &["--size", "0x10"],
        &["--mode", "shiny"],
        &["--set", "adhesion"],
        &["--out"],
    ] {
        let e = parse(bad).expect_err("a bad value is refused");
        assert!(e.contains(bad[0]), "`{e}` does not name {}", bad[0]);
    }
    assert!(parse(&["--help"]).unwrap().help);
    assert!(parse(&["-h"]).unwrap().help);
    let a = parse(&["scene.txt", "--set", "adhesion=0.9", "--set=viscosity = 3"]).unwrap();
    assert_eq!(a.one_positional().unwrap(), Some("scene.txt"));
    assert!(a.no_positional().is_err());
    assert_eq!(
        a.sets,
        vec![
            ("adhesion".to_string(), "0.9".to_string()),
            ("viscosity".to_string(), "3".to_string())
        ]
    );
    let two = parse(&["a", "b"]).unwrap();
    assert!(two.one_positional().unwrap_err().contains("`b`"));
}

/// Headless with no `--frames`, a run renders its whole demo: frames spread over the demo's
/// simulated seconds (several steps each), every one in the GIF animation and six of them,
/// first to last, as PNG stills.
#[test]
fn the_whole_demo_is_one_animation_and_a_few_stills() {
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
        .expect("a valid blob");
    let mut sim = RapierSim::new(world, blobs);
    let mut args = parse(&["--headless", "--size", "160x120"]).unwrap();
    args.out = std::env::temp_dir().join(format!("frf-render-demo-{}", std::process::id()));
    let setup = SceneSetup {
        demo: Demo {
            seconds: 2.0,
            frames: 13,
        },
        ..SceneSetup::default()
    };
    let run = block_on(app::run(&args, "demo", &setup, &mut sim, &[])).expect("it runs");
    let written = run.written.clone().unwrap_or_default();
    let mut stills: Vec<String> = std::fs::read_dir(&args.out)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    stills.sort();
    let gif = std::fs::File::open(args.out.join("demo.gif")).expect("the animation exists");
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(gif)).unwrap();
    let frames = image::AnimationDecoder::into_frames(decoder)
        .collect_frames()
        .expect("the animation decodes");
    let _ = std::fs::remove_dir_all(&args.out);
    assert_eq!(run.frames, 13, "frames rendered");
    assert!(
        (1.99..2.2).contains(&run.time),
        "the demo's 2 s were shown: {} s",
        run.time
    );
    assert_eq!(frames.len(), 13, "frames in the animation");
    assert_eq!(frames[0].buffer().dimensions(), (160, 120));
    assert_eq!(
        stills,
        [0, 2, 4, 7, 9, 12].map(|i| format!("frame_{i:04}.png")),
        "the stills"
    );
    assert!(
        written.contains("demo.gif") && written.contains("6 stills"),
        "{written}"
    );
}
