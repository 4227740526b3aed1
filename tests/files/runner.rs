//! The headless runner, run as a user runs it.

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn frf_run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_frf-run"))
        .args(args)
        .current_dir(crate::root())
        .output()
        .unwrap()
}

/// A number field of a JSON line (the runner's output is flat enough for this).
fn field(line: &str, key: &str) -> f64 {
    let at = line
        .find(&format!("\"{key}\":"))
        .unwrap_or_else(|| panic!("{key} in {line}"));
    let rest = &line[at + key.len() + 3..];
    let end = rest.find([',', '}', ']']).unwrap();
    rest[..end].trim_start_matches('[').parse().unwrap()
}

/// One JSON line per interval, times increasing, every metric present and finite, volume kept.
#[test]
fn prints_one_json_line_per_interval() {
    let out = frf_run(&["scenes/flat.scene", "--duration", "1", "--interval", "0.25"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "silent unless asked");
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5, "t = 0, 0.25, 0.5, 0.75, 1: {text}");
    let mut last = -1.0;
    for l in &lines {
        assert!(l.starts_with('{') && l.ends_with('}'));
        for key in [
            "t",
            "volume",
            "volume_ratio",
            "centroid",
            "footprint_radius",
            "footprint_xz",
            "height",
            "max_speed",
            "kinetic_energy",
            "step_us",
            "steps",
        ] {
            assert!(field(l, key).is_finite(), "{key} in {l}");
        }
        assert!(l.contains("\"frozen\":null"));
        let t = field(l, "t");
        assert!(t > last);
        last = t;
        assert!((field(l, "volume_ratio") - 1.0).abs() < 0.01);
    }
    assert!((last - 1.0).abs() < 1e-3);
    assert!(field(lines[4], "footprint_radius") > field(lines[0], "footprint_radius"));
}

/// `--obj-at` writes SV at the asked times, as OBJ files that load back as the blob's mesh.
#[test]
fn writes_sv_as_obj_at_chosen_times() {
    let dir = crate::scratch("objs");
    let d = dir.to_str().unwrap();
    let out = frf_run(&[
        "scenes/incline30.scene",
        "--duration",
        "1",
        "--obj-at",
        "0,0.5",
        "--obj-dir",
        d,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert_eq!(files.len(), 2, "{files:?}");
    let a = frf::io::obj::load_obj_mesh(&files[0]).unwrap();
    let b = frf::io::obj::load_obj_mesh(&files[1]).unwrap();
    assert_eq!(a.positions.len(), 201);
    assert_eq!(a.triangles, b.triangles);
    // Half a second later, downhill (+x) on the 30-degree slope.
    let mean = |m: &frf::io::obj::ObjMesh| m.positions.iter().map(|p| p.x).sum::<f32>() / 201.0;
    assert!(mean(&b) > mean(&a) + 0.05, "{} {}", mean(&a), mean(&b));
}

/// An OBJ asked for after the run's end would never be written: the runner refuses it up front
/// (exit 2, naming the flag and the end time) instead of ending with fewer files than asked.
#[test]
fn obj_at_past_the_end_is_refused() {
    let dir = crate::scratch("objs-late");
    let d = dir.to_str().unwrap();
    let out = frf_run(&[
        "scenes/flat.scene",
        "--duration",
        "1",
        "--obj-at",
        "0.5,99",
        "--obj-dir",
        d,
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--obj-at 99") && err.contains("end at 1"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    // At the end exactly is written.
    let ok = frf_run(&[
        "scenes/flat.scene",
        "--duration",
        "1",
        "--obj-at",
        "1",
        "--obj-dir",
        d,
    ]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
}

/// `--set` and `--seed` change the model; `-v` logs to standard error.
#[test]
fn set_seed_and_verbose() {
    let out = frf_run(&[
        "scenes/flat.scene",
        "--duration",
        "2",
        "--interval",
        "2",
        "--seed",
        "-v",
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("[INFO]"));
    let text = String::from_utf8(out.stdout).unwrap();
    let end = text.lines().last().unwrap();
    assert!(
        field(end, "volume_ratio") > 1.5,
        "the paper's model grows: {end}"
    );

    let out = frf_run(&[
        "scenes/incline30.scene",
        "--duration",
        "1",
        "--set",
        "adhesion=0",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let end = text.lines().last().unwrap();
    assert_eq!(field(end, "max_speed"), 0.0, "B = 0 sticks");
}

/// Bad arguments and bad files fail with a message and a non-zero exit code, never a panic.
#[test]
fn bad_input_fails_cleanly() {
    let out = frf_run(&["--duration"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("missing argument") && err.contains("--duration"),
        "{err}"
    );

    let out = frf_run(&["--set", "adhesion=7", "scenes/flat.scene"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("adhesion") && err.contains("[0, 1]"), "{err}");

    let out = frf_run(&["scenes/missing.scene"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.scene"));
    assert!(out.stdout.is_empty());
}

/// A run's standard output, the run required to succeed.
fn stdout_of(args: &[&str]) -> String {
    let out = frf_run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Determinism: without wall times two runs of the same arguments print the same bytes, and
/// the wall time is gone from every line.
#[test]
fn no_wall_times_runs_are_identical() {
    let args = [
        "scenes/incline30.scene",
        "--duration",
        "1",
        "--interval",
        "0.1",
        "--no-wall-times",
    ];
    let a = stdout_of(&args);
    let b = stdout_of(&args);
    assert_eq!(a.lines().count(), 11, "t = 0, 0.1, ..., 1: {a}");
    assert!(!a.contains("step_us"), "{a}");
    assert!(a.lines().all(|l| l.contains("\"steps\":")), "{a}");
    assert_eq!(a, b, "two runs differ");
    // The blob moved: equal lines are not a frozen output.
    let lines: Vec<&str> = a.lines().collect();
    assert!(field(lines[10], "centroid") > field(lines[0], "centroid") + 0.05);
}

/// The parallel path gives the serial path's bits: `--threads 1`, `--threads 2` and no
/// `--threads` print the same bytes.
#[cfg(feature = "parallel")]
#[test]
fn threads_give_the_serial_bytes() {
    let args = |threads: Option<&'static str>| {
        let mut v = vec![
            "scenes/incline30.scene",
            "--duration",
            "1",
            "--interval",
            "0.25",
            "--no-wall-times",
        ];
        if let Some(n) = threads {
            v.extend(["--threads", n]);
        }
        v
    };
    let one = stdout_of(&args(Some("1")));
    let two = stdout_of(&args(Some("2")));
    assert_eq!(one.lines().count(), 5, "{one}");
    assert_eq!(one, two, "--threads 1 and --threads 2 differ");
    assert_eq!(one, stdout_of(&args(None)), "parallel and serial differ");
}

/// Without the `parallel` feature `--threads` is refused, saying what it needs.
#[cfg(not(feature = "parallel"))]
#[test]
fn threads_need_the_parallel_feature() {
    let out = frf_run(&["scenes/flat.scene", "--threads", "2"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--threads") && err.contains("parallel"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

/// Runs frf-run, failing the test if it takes over `secs` (a hang is killed, not waited on).
fn frf_run_within(args: &[&str], secs: u64) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_frf-run"))
        .args(args)
        .current_dir(crate::root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            panic!("frf-run {args:?} still running after {secs} s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Tiny or huge steps and intervals are refused at once, naming the flag, not run for ever.
#[test]
fn step_and_interval_bounds() {
    for (flag, value, says) in [
        ("--dt", "1e-9", "outside [0.00001, 1]"),
        ("--dt", "5", "outside [0.00001, 1]"),
        ("--interval", "1e-12", "below 0.0001"),
    ] {
        let out = frf_run_within(&["scenes/flat.scene", flag, value], 30);
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag) && err.contains(says), "{err}");
        assert!(out.stdout.is_empty());
    }
    // At the bounds it runs: 1e-4 s reports over 0.01 s of 1e-3 s steps, one line a step.
    let out = frf_run_within(
        &[
            "scenes/flat.scene",
            "--dt",
            "0.001",
            "--interval",
            "0.0001",
            "--duration",
            "0.01",
        ],
        60,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 11);
}

/// Unknown flags and stray words are refused with the flag named (and a near miss guessed);
/// `--help` lists what the runner guarantees.
#[test]
fn unknown_flags_and_help() {
    let out = frf_run(&["--durration", "1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown option --durration") && err.contains("did you mean --duration?"),
        "{err}"
    );
    let out = frf_run(&["scenes/flat.scene", "scenes/incline30.scene"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("incline30.scene"));

    let out = frf_run(&["--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    for want in [
        "--no-wall-times",
        "--threads",
        "Exit codes",
        "usage: frf-run",
    ] {
        assert!(help.contains(want), "{want} in {help}");
    }
}

/// A reader that stops early (`frf-run ... | head -n 1`) ends the run quietly with exit 0.
#[test]
fn closed_pipe_exits_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_frf-run"))
        .args([
            "scenes/flat.scene",
            "--duration",
            "10",
            "--interval",
            "0.01",
        ])
        .current_dir(crate::root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("{\"t\":0,"), "{first}");
    // The reader is dropped here: ~1000 lines of ~300 bytes cannot all fit in the pipe.
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(err.is_empty(), "{err}");
}

/// A full disk (Linux's /dev/full) is an error with a message and exit 1, not a panic.
#[cfg(target_os = "linux")]
#[test]
fn full_disk_is_an_error() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_frf-run"))
        .args(["scenes/flat.scene", "--duration", "0.5"])
        .current_dir(crate::root())
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("standard output") && err.contains("No space left"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
