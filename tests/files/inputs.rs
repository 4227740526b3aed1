//! Inputs that used to hang the runner, exhaust memory, blow a blob up silently or give a
//! misleading message: each is now a typed error naming the file, the line and the key, or
//! reads as the user meant. One test per fault, named for it.

use frf::io::bounds::{DT_RANGE, REPORT_INTERVAL_RANGE};
use frf::io::config::read_fluid_params;
use frf::io::obj::load_obj_mesh;
use frf::io::scene::Scene;
use frf::{FluidParams, Real};
use std::time::{Duration, Instant};

/// A scene file's load error, as text, and how long the load took.
fn scene_error(name: &str, text: &str) -> (String, Duration) {
    let dir = crate::scratch(&format!("inputs-{name}"));
    let p = crate::write(&dir, &format!("{name}.scene"), text);
    let t = Instant::now();
    let e = Scene::from_scene_file(&p)
        .map(|_| ())
        .unwrap_err()
        .to_string();
    (e, t.elapsed())
}

/// The stiffness bound `F_max n dt^2 / (m (d0 - d_min)) < 4` held only with sub-steps:
/// `preset = seed` (max_substep = 0) with F_max = 1e4 flew to 2 910 m/s on flat ground. Now
/// the frame step itself is checked when every frame is one step; the seed's own F_max of 1
/// still passes at 60 Hz.
#[test]
fn stiff_repulsion_without_substeps_is_refused() {
    let dir = crate::scratch("inputs-stiff");
    let stiff = crate::write(
        &dir,
        "stiff.scene",
        "terrain = flat\nfluid.preset = seed\nfluid.max_repulsion = 1e4\n",
    );
    let scene = Scene::from_scene_file(&stiff).unwrap();
    assert_eq!(scene.params.max_substep, 0.0);
    let e = scene.blob().map(|_| ()).unwrap_err().to_string();
    assert!(
        e.contains("max_repulsion") && e.contains("too stiff") && e.contains("max_substep = 0"),
        "{e}"
    );
    // The paper's own model is stable at its frame step, with room to spare.
    let seed = crate::write(&dir, "seed.scene", "terrain = flat\nfluid.preset = seed\n");
    let scene = Scene::from_scene_file(&seed).unwrap();
    let blob = scene.blob().unwrap();
    assert!(blob.stable_dt() > 2.0 * scene.dt, "{}", blob.stable_dt());
    // The check itself, on both sides of the bound.
    let p = FluidParams::seed();
    assert!(p.check_stiffness(0.02, 1.0 / 60.0).is_ok());
    assert!(p.check_stiffness(0.01, 1.0 / 60.0).is_err());
    assert!(p.check_stiffness(Real::NAN, 1.0 / 60.0).is_err());
}

/// `report_interval = 1e-12` looped 1.7e10 times a frame, `dt = 1e-30` asked for 2e29 steps,
/// `max_substep = 1e-30` kept simulated time at 0: each is refused, naming its line.
#[test]
fn tiny_intervals_and_steps_are_refused() {
    for (text, key, line) in [
        (
            "duration = 1\nreport_interval = 1e-12\n",
            "report_interval",
            2,
        ),
        ("dt = 1e-30\n", "dt", 1),
        (
            "terrain = flat\nfluid.max_substep = 1e-30\n",
            "max_substep",
            2,
        ),
    ] {
        let (e, _) = scene_error(key, text);
        assert!(
            e.contains(&format!("{key}.scene:{line}")) && e.contains(key),
            "{e}"
        );
    }
    // The bounds the runner's own flags use.
    assert!(DT_RANGE.check("--dt", 1e-30).is_err());
    assert!(DT_RANGE.check("--dt", 1.0 / 60.0).is_ok());
    assert!(REPORT_INTERVAL_RANGE.check("--interval", 1e-12).is_err());
    assert!(REPORT_INTERVAL_RANGE.check("--interval", 0.25).is_ok());
}

/// `cap.rings = 1e12` and `cap.control_rings = 1e11` aborted out of memory, `cap.points =
/// 1e12` spun, `cap.points = 1e8` aborted after 42 s: now each is refused at once.
#[test]
fn huge_sizes_are_refused_at_once() {
    for (key, value) in [
        ("cap.rings", "1000000000000"),
        ("cap.control_rings", "100000000000"),
        ("cap.points", "1000000000000"),
        ("cap.points", "100000000"),
        ("cap.control_points", "100000000"),
    ] {
        let (e, t) = scene_error("size", &format!("terrain = flat\n{key} = {value}\n"));
        assert!(e.contains("size.scene:2") && e.contains(key), "{e}");
        assert!(t < Duration::from_secs(1), "{key}: {t:?}");
    }
}

/// A 1 MB unknown key took 8-14 s to report (the "did you mean" distance over every key):
/// it is now reported in well under a second, and quoted, not echoed whole.
#[test]
fn a_huge_unknown_key_is_reported_at_once() {
    let key = "x".repeat(1 << 20);
    let (e, t) = scene_error("key", &format!("{key} = 1\n"));
    assert!(t < Duration::from_secs(1), "{t:?}");
    assert!(
        e.contains("key.scene:1") && e.contains("unknown parameter"),
        "{}",
        &e[..200]
    );
    assert!(e.len() < 400, "{} bytes", e.len());
}

/// `velocity = 1e20`, `point_mass = 3e38` and `gravity = 1e20` gave null speeds and energies
/// or a negative volume: out of their physical ranges, each is refused naming its key.
#[test]
fn huge_values_are_refused_naming_the_key() {
    for (text, key) in [
        ("blob.velocity = 1e20, 0, 0\n", "blob.velocity"),
        ("fluid.point_mass = 3e38\n", "point_mass"),
        ("fluid.material = honey\ngravity = 1e20\n", "gravity"),
        ("fluid.density = 1e30\n", "density"),
        ("blob.position = 0, 1e30, 0\n", "blob.position"),
    ] {
        let (e, _) = scene_error("huge", text);
        assert!(e.contains(&format!("`{key}`")), "{e}");
    }
}

/// Files saved on Windows (a byte-order mark, CR LF) or old Macs (CR alone) read as the
/// Unix file does; the BOM used to make the first key unknown ("did you mean `adhesion`?")
/// and CR alone made the file one comment line.
#[test]
fn bom_and_every_line_ending_read_like_unix_files() {
    let dir = crate::scratch("inputs-bom");
    let unix = "# lava\nadhesion = 0.8\nkernel = smooth\n";
    let want = read_fluid_params(
        &crate::write(&dir, "unix.info", unix),
        &FluidParams::default(),
    )
    .unwrap();
    assert_eq!(want.adhesion, 0.8);
    for (name, text) in [
        ("bom.info", format!("\u{feff}{unix}")),
        (
            "crlf.info",
            format!("\u{feff}{}", unix.replace('\n', "\r\n")),
        ),
        ("cr.info", unix.replace('\n', "\r")),
    ] {
        let p = crate::write(&dir, name, &text);
        assert_eq!(
            read_fluid_params(&p, &FluidParams::default()).unwrap(),
            want,
            "{name}"
        );
    }
    // An OBJ whose first line is a vertex, behind a BOM, with CR line endings.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n";
    let want = load_obj_mesh(&crate::write(&dir, "unix.obj", obj)).unwrap();
    for (name, text) in [
        ("bom.obj", format!("\u{feff}{obj}")),
        ("crlf.obj", format!("\u{feff}{}", obj.replace('\n', "\r\n"))),
        ("cr.obj", obj.replace('\n', "\r")),
    ] {
        let got = load_obj_mesh(&crate::write(&dir, name, &text)).unwrap();
        assert_eq!(got.positions, want.positions, "{name}");
        assert_eq!(got.triangles, want.triangles, "{name}");
        assert_eq!(
            got.source, want.source,
            "{name}: the lines are counted alike"
        );
    }
    // A scene file with CR endings keeps its keys.
    let p = crate::write(&dir, "cr.scene", "terrain = flat\rfluid.adhesion = 0.7\r");
    assert_eq!(Scene::from_scene_file(&p).unwrap().params.adhesion, 0.7);
}

/// tobj's OBJ errors named no line, bad UTF-8 named no line, and a config without `fluid`
/// was reported at line 0.
#[test]
fn messages_name_the_line_at_fault() {
    let dir = crate::scratch("inputs-lines");
    let p = crate::write(
        &dir,
        "bad.obj",
        "# a triangle\nv 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\nv 1 oops 2\nf 1 2 4\n",
    );
    let e = load_obj_mesh(&p).unwrap_err().to_string();
    assert!(
        e.contains("bad.obj") && e.contains("line 6") && e.contains("oops"),
        "{e}"
    );

    let p = crate::write(&dir, "far.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 9\n");
    let e = load_obj_mesh(&p).unwrap_err().to_string();
    assert!(e.contains("line 4"), "{e}");

    let p = crate::write(&dir, "inf.obj", "v 0 0 0\nv 1e39 0 0\nv 0 0 1\nf 1 2 3\n");
    let e = load_obj_mesh(&p).unwrap_err().to_string();
    assert!(e.contains("line 2") && e.contains("finite"), "{e}");

    let p = dir.join("latin1.info");
    std::fs::write(&p, b"adhesion = 0.9\r\n# caf\xe9\r\nkernel = linear\r\n").unwrap();
    let e = read_fluid_params(&p, &FluidParams::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("latin1.info:2") && e.contains("UTF-8"), "{e}");

    let p = crate::write(&dir, "config.txt", "terrain = terreno.obj\n");
    let e = Scene::from_config(&p).map(|_| ()).unwrap_err().to_string();
    assert!(
        e.contains("config.txt: `fluid` is not set") && !e.contains(":0"),
        "{e}"
    );
}
