//! Fuzzing the readers as a test: the repository's own files (a fluid `.info`, a terrain
//! `.info`, the scenes, `config.txt`, the fluid OBJ), mutated by a seeded generator with byte
//! flips, truncations, huge and tiny numbers, NaN and infinities, byte-order marks, line-ending
//! changes, duplicated lines, unknown keys and stray bytes.
//!
//! Pass condition for every case: no panic; a typed error or a value that loads; loading in
//! under a second (debug build); nothing non-finite in what loads; and a scene that loads,
//! stepped a few frames, keeps every control point finite.

use frf::io::config::read_fluid_params;
use frf::io::obj::load_obj_mesh;
use frf::io::scene::{read_terrain_info, Scene, TerrainSpec};
use frf::params::PARAM_SPECS;
use frf::{FluidParams, FrfPipeline, RestShape};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Cases per target file: 6 targets, about 300 cases in all.
const CASES: u64 = 50;
/// The most a load may take, debug build.
const LOAD_LIMIT: Duration = Duration::from_secs(1);

/// xorshift64*: a fixed sequence for a fixed seed, so a failing case can be replayed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const NUMBERS: &[&str] = &[
    "1e30",
    "-1e30",
    "1e-30",
    "NaN",
    "inf",
    "-inf",
    "0",
    "-0",
    "1e12",
    "4294967296",
    "3e38",
    "-1",
    "1/0",
    "0/0",
    "99999999999999999999",
];

const LINES: &[&str] = &[
    "unknwon_key = 1",
    "adhesoin = 0.9",
    "fluid.nope = 2",
    "= 3",
    "no equals sign",
    "cap.points = 1e8",
    "dt = 1e-30",
    "report_interval = 1e-12",
];

/// One mutation of `bytes`.
fn mutate(rng: &mut Rng, bytes: &mut Vec<u8>) {
    let len = bytes.len();
    match rng.below(9) {
        0 if len > 0 => {
            let i = rng.below(len);
            bytes[i] ^= 1 << rng.below(8);
        }
        1 => bytes.truncate(rng.below(len + 1)),
        2 => {
            // A number replaced by an extreme one.
            let starts: Vec<usize> = (0..len)
                .filter(|&i| {
                    bytes[i].is_ascii_digit() && (i == 0 || !bytes[i - 1].is_ascii_digit())
                })
                .collect();
            if !starts.is_empty() {
                let s = starts[rng.below(starts.len())];
                let e = (s..len)
                    .find(|&i| !(bytes[i].is_ascii_digit() || bytes[i] == b'.'))
                    .unwrap_or(len);
                let n = NUMBERS[rng.below(NUMBERS.len())].as_bytes();
                bytes.splice(s..e, n.iter().copied());
            }
        }
        3 => bytes.splice(0..0, [0xEF, 0xBB, 0xBF]).for_each(drop),
        4 => {
            *bytes = String::from_utf8_lossy(bytes)
                .replace('\n', "\r\n")
                .into_bytes()
        }
        5 => {
            *bytes = String::from_utf8_lossy(bytes)
                .replace('\n', "\r")
                .into_bytes()
        }
        6 => {
            // A line duplicated.
            let text = String::from_utf8_lossy(bytes).into_owned();
            let lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let l = lines[rng.below(lines.len())];
                *bytes = format!("{text}\n{l}\n").into_bytes();
            }
        }
        7 => {
            let l = LINES[rng.below(LINES.len())];
            let at = rng.below(len + 1);
            let at = (0..at)
                .rev()
                .find(|&i| bytes[i] == b'\n')
                .map_or(0, |i| i + 1);
            bytes
                .splice(at..at, format!("{l}\n").into_bytes())
                .for_each(drop);
        }
        _ => {
            let at = rng.below(len + 1);
            let stray = [0xFF, 0xC3, 0x00, b'#', b'=', b'/'][rng.below(6)];
            bytes.insert(at, stray);
        }
    }
}

/// No stored parameter is non-finite (validated parameters are also in range).
fn check_params(p: &FluidParams, case: &str) {
    p.validate()
        .unwrap_or_else(|e| panic!("{case}: loaded invalid parameters: {e}"));
    for s in PARAM_SPECS {
        if let Some(v) = p.get(s.key).and_then(|v| v.parse::<f64>().ok()) {
            assert!(v.is_finite(), "{case}: {} = {v}", s.key);
        }
    }
}

fn check_rest(rest: &RestShape, case: &str) {
    assert!(
        rest.vertices().iter().all(|v| v.is_finite()) && rest.volume().is_finite(),
        "{case}: a non-finite rest shape"
    );
}

/// A loaded scene: finite everywhere, and still finite after a few frames.
fn check_scene(scene: &Scene, case: &str) {
    check_params(&scene.params, case);
    check_rest(&scene.rest, case);
    let runs = [
        scene.gravity,
        scene.dt,
        scene.duration,
        scene.report_interval,
    ];
    assert!(
        runs.iter().all(|v| v.is_finite())
            && scene.position.is_finite()
            && scene.velocity.is_finite(),
        "{case}: non-finite run settings"
    );
    let Ok(mut blob) = scene.blob() else {
        return; // a typed error is a pass
    };
    let mut pipeline = FrfPipeline::new();
    for _ in 0..3 {
        pipeline.step(&mut blob, &scene.surface, scene.gravity_vector(), scene.dt);
    }
    assert!(
        blob.control_points().iter().all(|p| p.is_finite()),
        "{case}: a control point went non-finite"
    );
}

/// The fuzzing folder: `Data/` with the fluid's files and a small flat terrain in place of
/// the 3 MB volcano (so a config case loads in milliseconds), and `scenes/`. One folder per
/// test (`seed`): the tests run side by side, and each clears its folder first.
fn sandbox(seed: u64) -> PathBuf {
    let dir = crate::scratch(&format!("fuzz-{seed}"));
    let data = dir.join("Data");
    std::fs::create_dir_all(&data).unwrap();
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    for f in ["fluido.obj", "fluido.obj.info", "terreno.obj.info"] {
        std::fs::copy(crate::root().join("Data").join(f), data.join(f)).unwrap();
    }
    crate::write(
        &data,
        "terreno.obj",
        "v -100 0 -100\nv 100 0 -100\nv 100 0 100\nv -100 0 100\nf 1 3 2\nf 1 4 3\n",
    );
    dir
}

/// Runs `load` on `CASES` mutations of `original`, written to `path` each time.
/// Each target must see both outcomes, or it tests nothing.
fn fuzz(seed: u64, original: &Path, path: &Path, load: &dyn Fn(&Path, &str) -> bool) {
    let base = std::fs::read(original).unwrap();
    let mut rng = Rng(seed);
    let mut loaded = 0;
    for case in 0..CASES {
        let mut bytes = base.clone();
        for _ in 0..=rng.below(3) {
            mutate(&mut rng, &mut bytes);
        }
        std::fs::write(path, &bytes).unwrap();
        let name = format!(
            "{} case {case} (seed {seed}): {:?}",
            original.display(),
            String::from_utf8_lossy(&bytes[..bytes.len().min(300)])
        );
        let t = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| load(path, &name)));
        let outcome = outcome.map(|ok| loaded += usize::from(ok));
        if let Err(panic) = outcome {
            let why = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{name}\npanicked: {why}");
        }
        assert!(t.elapsed() < LOAD_LIMIT, "{name}: took {:?}", t.elapsed());
    }
    let refused = CASES as usize - loaded;
    assert!(
        loaded > 0 && refused > 0,
        "{}: {loaded} loaded, {refused} refused",
        original.display()
    );
    eprintln!("{}: {loaded} loaded, {refused} refused", original.display());
}

#[test]
fn fuzzed_fluid_info_files_load_or_fail_cleanly() {
    let dir = sandbox(1);
    let original = crate::root().join("Data/fluido.obj.info");
    fuzz(1, &original, &dir.join("Data/case.info"), &|p, case| {
        read_fluid_params(p, &FluidParams::default())
            .map(|params| check_params(&params, case))
            .is_ok()
    });
}

#[test]
fn fuzzed_terrain_info_files_load_or_fail_cleanly() {
    let dir = sandbox(2);
    let original = crate::root().join("Data/terreno.obj.info");
    let mesh = dir.join("Data/terreno.obj");
    fuzz(2, &original, &dir.join("Data/case.info"), &|p, case| {
        let spec = read_terrain_info(p, &mesh);
        if let Ok(TerrainSpec::Parametric(h)) = &spec {
            let reals = [
                h.size_x,
                h.size_z,
                h.amplitude_x,
                h.frequency_x,
                h.phase_x,
                h.amplitude_z,
                h.frequency_z,
                h.phase_z,
                h.offset,
            ];
            assert!(reals.iter().all(|v| v.is_finite()), "{case}: {h:?}");
            assert!(h.samples_x <= 2049 && h.samples_z <= 2049, "{case}: {h:?}");
        }
        spec.is_ok()
    });
}

#[test]
fn fuzzed_scene_files_load_or_fail_cleanly() {
    let dir = sandbox(10);
    for (i, name) in ["flat", "honey_flat", "incline30", "bowl"]
        .iter()
        .enumerate()
    {
        let original = crate::root().join(format!("scenes/{name}.scene"));
        fuzz(
            10 + i as u64,
            &original,
            &dir.join("scenes/case.scene"),
            &|p, case| {
                Scene::from_scene_file(p)
                    .map(|scene| check_scene(&scene, case))
                    .is_ok()
            },
        );
    }
}

#[test]
fn fuzzed_configs_load_or_fail_cleanly() {
    let dir = sandbox(3);
    let original = crate::root().join("Data/config.txt");
    fuzz(3, &original, &dir.join("Data/config.txt"), &|p, case| {
        Scene::from_config(p)
            .map(|scene| check_scene(&scene, case))
            .is_ok()
    });
}

#[test]
fn fuzzed_objs_load_or_fail_cleanly() {
    let dir = sandbox(4);
    let original = crate::root().join("Data/fluido.obj");
    fuzz(4, &original, &dir.join("Data/case.obj"), &|p, case| {
        let Ok(mesh) = load_obj_mesh(p) else {
            return false;
        };
        assert!(mesh.positions.iter().all(|v| v.is_finite()), "{case}");
        if let Ok(rest) = RestShape::from_obj(p) {
            check_rest(&rest, case);
        }
        true
    });
}
