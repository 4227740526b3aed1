//! The status text and what the examples' docs claim they show: the text names the simulated
//! time, the fluid's time per step and each blob's state on its own line; the volcano's lava
//! is at rest by the end of its demo.

use frf::io::scene::Scene;
use frf::rapier::{BlobSet, FluidPipeline, Phase};
use frf::render::app::fluid_frames;
use frf::render::hud::{fluids_status_lines, REST_SPEED};
use frf::render::Status;

fn volcano() -> (Scene, rapier3d::prelude::PhysicsWorld, BlobSet) {
    let scene = Scene::from_config(&crate::data("config.txt")).expect("Data/config.txt loads");
    let (mut world, _ground) = scene.rapier_world();
    let mut blobs = BlobSet::new();
    blobs
        .insert(scene.thrown_blob(), &mut world)
        .expect("the scene's blob");
    (scene, world, blobs)
}

/// In flight the text says the rigid bodies carry the blob (no fluid cost to show) and gives
/// its speed; once it slides, the fluid's time per step and the control points; headless
/// there is no frame rate; every blob has its own line.
#[test]
fn the_status_text_tells_time_cost_and_state() {
    let (_, mut world, mut blobs) = volcano();
    let mut fluid = FluidPipeline::new();
    for _ in 0..30 {
        fluid.step(&mut world, &mut blobs);
    }
    let status = |fluid: &FluidPipeline| Status {
        step_us: fluid.frf_time_us(),
        total_us: Some(123.0),
        time: fluid.time(),
        mode: "textured",
        ..Status::default()
    };
    let frames = fluid_frames(&blobs, &world);
    let lines = fluids_status_lines(&status(&fluid), &frames);
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(lines[0].starts_with("t = 0.5 s simulated"), "{}", lines[0]);
    assert!(lines[0].contains("in flight"), "{}", lines[0]);
    assert!(
        !lines[0].contains("FPS"),
        "headless text shows no frame rate: {}",
        lines[0]
    );
    let speed: f32 = lines[1]
        .trim_start_matches("blob 0: flying, ")
        .trim_end_matches(" m/s")
        .parse()
        .unwrap_or_else(|_| panic!("a flying blob's speed: {}", lines[1]));
    assert!(speed > 1.0, "the thrown blob flies at {speed} m/s");

    while blobs.iter().next().unwrap().1.phase() == Phase::Flying {
        fluid.step(&mut world, &mut blobs);
        assert!(fluid.time() < 10.0, "the lava lands within 10 s");
    }
    for _ in 0..10 {
        fluid.step(&mut world, &mut blobs);
    }
    let frames = fluid_frames(&blobs, &world);
    let lines = fluids_status_lines(&status(&fluid), &frames);
    assert!(
        lines[0].contains("fluid ") && lines[0].contains("us/step"),
        "{}",
        lines[0]
    );
    assert!(lines[0].contains("201 control points"), "{}", lines[0]);
    assert!(lines[1].starts_with("blob 0: sliding"), "{}", lines[1]);
    let windowed = Status {
        fps: Some(59.6),
        ..status(&fluid)
    };
    assert!(fluids_status_lines(&windowed, &frames)[0].ends_with("60 FPS"));
}

/// The volcano example's docs say the mass comes to rest at the foot: by the end of its demo
/// (45 s), its mean control-point speed is under the stated rest speed and the text says
/// "at rest".
#[test]
fn the_volcano_lava_is_at_rest_by_the_end_of_its_demo() {
    let (_, mut world, mut blobs) = volcano();
    let mut fluid = FluidPipeline::new();
    while fluid.time() < 45.0 {
        fluid.step(&mut world, &mut blobs);
    }
    let frames = fluid_frames(&blobs, &world);
    eprintln!(
        "volcano at {:.1} s: {} at {:.3} m/s (rest speed {REST_SPEED} m/s)",
        fluid.time(),
        frames[0].phase,
        frames[0].speed
    );
    assert_eq!(frames[0].phase, "at rest", "{} m/s", frames[0].speed);
    let lines = fluids_status_lines(&Status::default(), &frames);
    assert!(lines[1].starts_with("blob 0: at rest"), "{}", lines[1]);
}
