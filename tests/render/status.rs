//! The status text and what the examples' docs claim they show: the text names the simulated
//! time, the fluid's time per step and each blob's state on its own line, wrapped to fit any
//! frame; the volcano's lava is at rest by the end of its demo.

use frf::io::scene::Scene;
use frf::rapier::{BlobSet, FluidPipeline, Phase};
use frf::render::app::fluid_frames;
use frf::render::hud::{fluids_status_lines, text_width, wrap_lines, Hud, HELP, REST_SPEED};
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

/// Status lines as long as they get: a sliding blob's full cost line (five-digit step
/// times) and `blobs` blob lines, and the key help.
fn long_lines(blob: &frf::Blob, blobs: usize) -> Vec<String> {
    use frf::render::FluidFrame;
    let status = Status {
        step_us: 12345.0,
        total_us: Some(67890.0),
        time: 123.4,
        mode: "wireframe",
        fps: Some(59.0),
        paused: true,
        ..Status::default()
    };
    let frames: Vec<FluidFrame> = (0..blobs).map(|_| FluidFrame::sliding(blob)).collect();
    let mut lines = fluids_status_lines(&status, &frames);
    lines.extend(HELP.iter().map(|l| l.to_string()));
    lines
}

/// The words of `lines`, without the field separators.
fn words(lines: &[String]) -> Vec<String> {
    lines
        .iter()
        .flat_map(|l| l.split_whitespace())
        .filter(|w| *w != "|")
        .map(String::from)
        .collect()
}

/// Over frame widths from 120 to 1920 px and text sizes from 8 to 40 px: every wrapped line
/// fits the width (measured with the font's advance widths) unless it is one word alone,
/// nothing is lost or reordered, and a line that fits is left whole.
#[test]
fn the_hud_wraps_to_any_width() {
    let (scene, _, _) = volcano();
    let blob = scene.blob().expect("the scene's blob");
    let lines = long_lines(&blob, 6);
    let mut cases = 0;
    for width in (120..=1920).step_by(37) {
        for size in [8.0, 10.0, 11.25, 13.0, 17.5, 24.0, 40.0] {
            let width = width as f32;
            let wrapped = wrap_lines(&lines, size, width);
            assert_eq!(words(&wrapped), words(&lines), "{width} px, size {size}");
            for line in &wrapped {
                let one_word = line.split_whitespace().count() == 1;
                assert!(
                    text_width(line, size) <= width || one_word,
                    "{width} px, size {size}: `{line}` is {:.0} px wide",
                    text_width(line, size)
                );
            }
            for line in &lines {
                if text_width(&format!("  {line}"), size) <= width {
                    assert!(
                        wrapped.contains(line),
                        "`{line}` fits {width} px but was broken"
                    );
                }
            }
            cases += 1;
        }
    }
    assert_eq!(cases, 49 * 7);
    // The README's hero size: the status line is too long for it and is wrapped.
    let hero = wrap_lines(&lines[..1], Hud::size_for(225), 400.0 - 17.0);
    assert!(hero.len() > 1, "{hero:?}");
}

/// The advance widths [`text_width`] uses are the rendered ones: a line drawn with kiss3d's
/// default font ends where its measured width says (within 3 % and 3 px: kerning, and the
/// last glyph's side bearing).
#[test]
fn the_measured_text_width_is_the_drawn_one() {
    use frf::render::kiss3d::prelude::*;
    use frf::render::{block_on, Surface};
    let _gpu = crate::lock();
    let (w, h) = (900u32, 240u32);
    let samples = [
        "t = 45.0 s simulated | fluid 1234 us/step (whole step 5678 us)",
        "blob 5: at rest (0.04 m/s, under 0.05 m/s) | 201 control points",
        "mouse drag: turn   arrows: move   PgUp/PgDn: up/down   C: follow",
        "ABCDEFGHIJKLMNOPQRSTUVWXYZ abcdefghijklmnopqrstuvwxyz 0123456789",
        "!\"#$%&'()*+,-./:;<=>?@[\\]^_`{|}~ WWW mmm iii",
    ];
    let size = 24.0;
    let mut surface = block_on(Surface::offscreen(w, h, None, usize::MAX));
    let mut scene = SceneNode3d::empty();
    let mut camera = OrbitCamera3d::default();
    block_on(surface.render(&mut scene, &mut camera));
    let blank = surface.snap_image();
    let font = Font::default();
    for (k, text) in samples.iter().enumerate() {
        let at = Vec2::new(8.0, 8.0 + 44.0 * k as f32);
        surface
            .window_mut()
            .draw_text(text, at, size, &font, Color::new(1.0, 1.0, 1.0, 1.0));
    }
    block_on(surface.render(&mut scene, &mut camera));
    let text = surface.snap_image();
    for (k, sample) in samples.iter().enumerate() {
        let rows = 8 + 44 * k as u32..8 + 44 * k as u32 + 34;
        let right = (0..w)
            .filter(|&x| {
                rows.clone()
                    .any(|y| crate::pixels::differ(text.get_pixel(x, y).0, blank.get_pixel(x, y).0))
            })
            .max()
            .expect("the text is drawn") as f32;
        let drawn = right + 1.0 - 8.0;
        let measured = text_width(sample, size);
        eprintln!("`{sample}`: drawn {drawn:.0} px, measured {measured:.1} px");
        assert!(
            (drawn - measured).abs() <= 0.03 * measured + 3.0,
            "`{sample}`: drawn {drawn} px wide, measured {measured} px"
        );
    }
}

/// The columns (first, last) where the status text and the help of six sliding blobs with
/// long step times change a `w` x `h` frame of the volcano scene.
fn hud_columns(w: u32, h: u32) -> (u32, u32) {
    use frf::render::{block_on, FluidFrame, SceneSetup, SceneView, Surface, ViewSettings};
    let config = crate::data("config.txt");
    let (scene, _, _) = volcano();
    let blob = scene.blob().expect("the scene's blob");
    let status = Status {
        step_us: 12345.0,
        total_us: Some(67890.0),
        time: 123.4,
        ..Status::default()
    };
    let frames: Vec<FluidFrame> = (0..6).map(|_| FluidFrame::sliding(&blob)).collect();
    let mut setup = SceneSetup::from_config(&config, &scene).expect("render setup");
    setup.settings = ViewSettings::default();
    let mut surface = block_on(Surface::offscreen(w, h, None, usize::MAX));
    let mut view = SceneView::new(&setup, surface.window_mut()).expect("scene view");
    view.add_fluid(&blob, None).expect("fluid view");
    let mut render = |view: &mut SceneView, on: bool| {
        view.settings.status = on;
        view.settings.help = on;
        block_on(view.frame_fluids(&mut surface, &frames, &status, 0.0));
        surface.snap_image()
    };
    let off = render(&mut view, false);
    let on = render(&mut view, true);
    let changed =
        |x: u32| (0..h).any(|y| crate::pixels::differ(on.get_pixel(x, y).0, off.get_pixel(x, y).0));
    let columns: Vec<u32> = (0..w).filter(|&x| changed(x)).collect();
    (columns[0], *columns.last().expect("the text is drawn"))
}

/// On the frame sizes the docs use (the README's 400x225 hero, the tests' 320x240, the
/// default 800x600), the status text and the help stay inside the frame: no text pixel in
/// the right margin, and the text still uses the frame's width (it is not over-wrapped).
#[test]
fn the_hud_fits_the_frame() {
    let _gpu = crate::lock();
    for (w, h) in [(400u32, 225u32), (320, 240), (800, 600)] {
        // A thread per surface: kiss3d 0.47 keeps its GPU context in thread-locals (see
        // memory.rs).
        let (left, right) = std::thread::spawn(move || hud_columns(w, h))
            .join()
            .expect("the frame renders");
        eprintln!("{w}x{h}: text from x = {left} to {right}");
        assert!(right < w - 4, "{w}x{h}: text reaches x = {right}");
        assert!(
            right > w / 2,
            "{w}x{h}: the text ends at x = {right}, over-wrapped"
        );
    }
}
