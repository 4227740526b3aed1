//! Vents from files: a scene file's `vent.*` keys give the vents, with every field read and
//! bounded; bad values are errors naming the file, the line and the key, with "did you mean"
//! for a misspelt key.

use frf::flow::VentRate;
use frf::io::scene::Scene;
use frf::{ConfigError, Vector};
use std::path::PathBuf;

fn scene_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("frf-flows-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.scene"));
    std::fs::write(&path, text).unwrap();
    path
}

fn error_line(name: &str, text: &str) -> (usize, String) {
    let err = Scene::load(&scene_file(name, text)).unwrap_err();
    let msg = err.to_string();
    let line = match &err {
        ConfigError::Value { line, .. } | ConfigError::UnknownKey { line, .. } => *line,
        other => panic!("{other:?}"),
    };
    (line, msg)
}

#[test]
fn a_scene_file_gives_its_vents() {
    let text = "terrain = flat\n\
                vent.rate = 0.5\n\
                vent.position = 1, 2, 3\n\
                vent.material = honey\n\
                vent.radius = 0.8\n\
                vent.spacing = 0.2\n\
                vent.temperature = 300\n\
                vent.velocity = 0, 1, 0\n\
                vent2.schedule = 0 0; 10 0.2; 10 0\n\
                vent2.material = golden_syrup\n";
    let scene = Scene::load(&scene_file("vents", text)).unwrap();
    assert_eq!(scene.vents.len(), 2);
    let (a, b) = (&scene.vents[0], &scene.vents[1]);
    assert_eq!(a.volume_rate(), &VentRate::Constant(0.5));
    assert_eq!(a.position(), Vector::new(1.0, 2.0, 3.0));
    assert_eq!(
        a.fluid().viscosity,
        frf::FluidParams::preset(frf::Material::Honey).viscosity
    );
    assert_eq!((a.disc_radius(), a.point_spacing()), (0.8, 0.2));
    assert_eq!(a.fluid_temperature(), 300.0);
    assert_eq!(a.velocity(), Vector::new(0.0, 1.0, 0.0));
    assert_eq!(
        b.volume_rate(),
        &VentRate::Schedule(vec![(0.0, 0.0), (10.0, 0.2), (10.0, 0.0)])
    );
    // 0.2 m^3/s ramped over 10 s: 1 m^3.
    assert!((b.volume_rate().volume_until(20.0) - 1.0).abs() < 1e-12);
    // A scene without vent keys has none.
    let plain = Scene::load(&scene_file("plain", "terrain = flat\n")).unwrap();
    assert!(plain.vents.is_empty());
}

#[test]
fn bad_vent_lines_are_named() {
    let head = "terrain = flat\nvent.material = honey\n";
    let cases = [
        ("rate", "vent.rate = -1\n", "vent.rate"),
        ("radius", "vent.rate = 1\nvent.radius = 0\n", "vent.radius"),
        (
            "spacing",
            "vent.rate = 1\nvent.radius = 1\nvent.spacing = 3\n",
            "vent.spacing",
        ),
        ("schedule", "vent.schedule = 0 1; 5\n", "vent.schedule"),
        ("backwards", "vent.schedule = 5 1; 2 1\n", "vent.schedule"),
        (
            "position",
            "vent.rate = 1\nvent.position = 1, 2\n",
            "vent.position",
        ),
        ("norate", "vent.radius = 1\n", "rate"),
    ];
    for (name, tail, key) in cases {
        let (line, msg) = error_line(name, &format!("{head}{tail}"));
        // The offending line: the last one (the one without a rate names the vent's first).
        let want = if name == "norate" {
            2
        } else {
            2 + tail.lines().count()
        };
        assert_eq!(line, want, "{name}: {msg}");
        assert!(msg.contains(key), "{name}: {msg}");
    }
    // A misspelt key is suggested.
    let (line, msg) = error_line("typo", "terrain = flat\nvent.rat = 1\n");
    assert_eq!(line, 2);
    assert!(msg.contains("did you mean `vent.rate`"), "{msg}");
    // The paper's model cannot take fluid in: the vent's model line is named, saying why.
    let (line, msg) = error_line("paper", "terrain = flat\nvent.rate = 1\n");
    assert_eq!(line, 2);
    assert!(msg.contains("calibrated"), "{msg}");
}
