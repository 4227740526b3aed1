//! Memory stays flat over a headless run: the peak resident memory after 240 frames of the
//! volcano demo is within 20 % of the peak after 60 (a leak per frame, on whatever GPU driver
//! the machine has, would grow it by the frame count: 180 frames more, so 1 MB a frame on a
//! ~700 MB process fails it). Through `crate::lock`, wgpu is kept off lavapipe, as in the
//! examples (`frf::render::headless::avoid_lavapipe`); `memory.sh` checks every example.

use frf::io::scene::Scene;
use frf::rapier::BlobSet;
use frf::render::app::{self, RapierSim};
use frf::render::{block_on, RenderArgs, SceneSetup};

/// This process's peak resident memory, kB (`VmHWM`), on Linux.
fn peak_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn render_volcano(frames: usize) {
    let config = crate::data("config.txt");
    let scene = Scene::from_config(&config).expect("Data/config.txt loads");
    let setup = SceneSetup::from_config(&config, &scene).expect("render setup");
    let (mut world, _ground) = scene.rapier_world();
    let mut blobs = BlobSet::new();
    blobs
        .insert(scene.thrown_blob(), &mut world)
        .expect("the scene's blob");
    let mut sim = RapierSim::new(world, blobs);
    let out = std::env::temp_dir().join(format!("frf-render-memory-{}", std::process::id()));
    let frames = frames.to_string();
    let mut args = RenderArgs::parse(
        [
            "--headless",
            "--frames",
            &frames,
            "--stills",
            "0",
            "--steps-per-frame",
            "4",
            "--size",
            "160x120",
        ]
        .map(String::from),
    )
    .unwrap();
    args.out = out.clone();
    let run = block_on(app::run(&args, "memory", &setup, &mut sim, &[])).expect("it runs");
    let _ = std::fs::remove_dir_all(&out);
    assert_eq!(run.frames.to_string(), frames);
}

#[test]
fn memory_stays_flat_over_a_headless_run() {
    let _gpu = crate::lock();
    let Some(start) = peak_kb() else {
        eprintln!("no /proc/self/status: memory not checked");
        return;
    };
    // Each run on a thread of its own: kiss3d 0.47 keeps GPU objects in thread-locals that
    // outlive its context, so a second surface on the same thread finds stale bind group
    // layouts (wgpu-core: "Cannot get non-existent resource BindGroupLayoutId").
    let on_a_thread = |frames| std::thread::spawn(move || render_volcano(frames)).join();
    on_a_thread(60).expect("60 frames render");
    let after_60 = peak_kb().unwrap();
    on_a_thread(240).expect("240 frames render");
    let after_240 = peak_kb().unwrap();
    eprintln!("peak RSS: {start} kB at start, {after_60} kB after 60 frames, {after_240} kB after 240 more");
    assert!(
        after_240 * 10 < after_60 * 12,
        "peak RSS grew from {after_60} kB (60 frames) to {after_240} kB (240 frames)"
    );
}
