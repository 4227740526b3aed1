//! What the bench binaries share: the timing (medians of batches, per-thread CPU clocks), the
//! verdicts on targets, and the benchmarks' ground, a real terrain.

// Each bench binary uses a part of this module.
#![allow(dead_code)]

use frf::*;
use std::sync::Arc;
use std::time::Instant;

pub fn median(v: &[f64]) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// This thread's CPU time so far, ns (`CLOCK_THREAD_CPUTIME_ID`): unlike wall time it does not
/// count the time other processes held the core.
pub fn cpu_ns() -> Option<u64> {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    ok.then(|| t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64)
}

/// The whole process's CPU time so far (every thread), ns.
pub fn process_cpu_ns() -> Option<u64> {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) } == 0;
    ok.then(|| t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64)
}

pub struct Timed {
    /// Median wall time per step, microseconds, of the quietest batch.
    pub median_us: f64,
    /// Mean CPU time of this thread per step, microseconds, over all batches (the serial cost
    /// on a busy machine; meaningless for the parallel runs, whose work is on other threads).
    pub cpu_us: f64,
    /// Mean CPU time of every thread per step over mean wall time per step: how many cores the
    /// step kept busy.
    pub cores: f64,
    /// The same batch's per-stage medians: sampling, repulsion, slide, rebuild.
    pub stages: [f64; 4],
    pub rays: usize,
}

/// Times `steps` steps of `step` after `warm` unmeasured ones, in `batches` batches each made
/// fresh by `make`; keeps the batch with the smallest median.
pub fn time_batches<T>(
    batches: usize,
    warm: usize,
    steps: usize,
    make: impl Fn() -> T,
    mut step: impl FnMut(&mut T) -> StepStats,
) -> Timed {
    let mut best: Option<Timed> = None;
    let (mut cpu, mut counted) = (0u64, 0usize);
    let (mut all_cpu, mut all_wall) = (0u64, 0f64);
    for _ in 0..batches {
        let mut state = make();
        for _ in 0..warm {
            step(&mut state);
        }
        let c0 = cpu_ns();
        let p0 = process_cpu_ns();
        let w0 = Instant::now();
        let (mut tot, mut st) = (Vec::new(), [vec![], vec![], vec![], vec![]]);
        let mut rays = 0;
        for _ in 0..steps {
            let t = Instant::now();
            let s = step(&mut state);
            tot.push(t.elapsed().as_secs_f64() * 1e6);
            for (v, x) in
                st.iter_mut()
                    .zip([s.sampling_us, s.repulsion_us, s.slide_us, s.rebuild_us])
            {
                v.push(x);
            }
            rays = s.rays;
        }
        if let (Some(a), Some(b)) = (c0, cpu_ns()) {
            cpu += b - a;
            counted += steps;
        }
        if let (Some(a), Some(b)) = (p0, process_cpu_ns()) {
            all_cpu += b - a;
            all_wall += w0.elapsed().as_secs_f64() * 1e9;
        }
        let m = median(&tot);
        if best.as_ref().is_none_or(|b| m < b.median_us) {
            best = Some(Timed {
                median_us: m,
                cpu_us: 0.0,
                cores: 0.0,
                stages: [
                    median(&st[0]),
                    median(&st[1]),
                    median(&st[2]),
                    median(&st[3]),
                ],
                rays,
            });
        }
    }
    let mut best = best.expect("at least one batch");
    best.cores = all_cpu as f64 / all_wall.max(1.0);
    best.cpu_us = if counted > 0 {
        cpu as f64 / 1000.0 / counted as f64
    } else {
        f64::NAN
    };
    best
}

pub struct Verdict {
    pub what: String,
    pub measured: f64,
    pub limit: f64,
    pub unit: &'static str,
    pub why: &'static str,
}

pub fn judge(v: &Verdict) -> String {
    if v.measured <= v.limit {
        format!(
            "MET     {}: {:.3} {} <= {} {}",
            v.what, v.measured, v.unit, v.limit, v.unit
        )
    } else {
        format!(
            "MISSED  {}: {:.3} {} > {} {} (by {:.0} %): {}",
            v.what,
            v.measured,
            v.unit,
            v.limit,
            v.unit,
            100.0 * (v.measured / v.limit - 1.0),
            v.why
        )
    }
}

/// The benchmarks' ground: a `size` m square heightfield falling 30 degrees towards +x, with
/// bumps of up to 0.3 m over wavelengths of 3.7-6.1 m (every point's ground differs from its
/// neighbours', as on a real slope, so no configuration is flattered by a ground that is one
/// plane), sampled every 0.25 m.
pub fn bumpy_incline(size: Real) -> parry3d::shape::HeightField {
    use std::f32::consts::TAU;
    let t = 30f32.to_radians().tan();
    let n = ((size / 0.25).round() as usize + 1).clamp(2, 8193);
    terrain::heightfield_from_fn(size, size, n, n, move |x, z| {
        -t * x
            + 0.15 * (TAU * x / 3.7).sin() * (TAU * z / 4.3).cos()
            + 0.1 * (TAU * (x + 0.6 * z) / 6.1).sin()
    })
    .expect("bench terrain")
}

/// One blob of `n` points at the seed's point density (radius sqrt(n/201) m).
pub fn one_blob(n: usize, params: &FluidParams, ground: &ParrySurface) -> Vec<Blob> {
    let s = (n as Real / 201.0).sqrt();
    let rings = ((7.0 * s).round() as usize).max(2);
    let rest = Arc::new(RestShape::cap(s, 0.5 * s.sqrt(), rings, n).expect("cap"));
    vec![BlobBuilder::new(rest)
        .params(params.clone())
        .position(Vector::new(0.0, 100.0, 0.0))
        .build(ground)
        .unwrap()]
}

/// `--quick` and the parts asked for (each one of `parts_known`), `None` for `--help`.
pub fn parse_args(
    parts_known: &[&'static str],
) -> Result<Option<(bool, Vec<&'static str>)>, String> {
    use lexopt::prelude::*;
    let (mut quick, mut parts) = (false, Vec::new());
    let mut p = lexopt::Parser::from_env();
    while let Some(arg) = p.next().map_err(|e| e.to_string())? {
        match arg {
            Short('h') | Long("help") => return Ok(None),
            Long("quick") => quick = true,
            // `cargo bench` passes `--bench` to a bench without the default harness.
            Long("bench") => {}
            Value(v) => {
                let v = v.to_string_lossy();
                let part = parts_known.iter().find(|p| **p == v).ok_or(format!(
                    "unknown part {v} (one of {})",
                    parts_known.join(", ")
                ))?;
                parts.push(*part);
            }
            _ => return Err(arg.unexpected().to_string()),
        }
    }
    Ok(Some((quick, parts)))
}

/// [`parse_args`], or the usage text and an exit: 0 for `--help`, 2 (with the error) for bad
/// arguments.
pub fn args_or_exit(
    name: &str,
    usage: &str,
    parts_known: &[&'static str],
) -> (bool, Vec<&'static str>) {
    match parse_args(parts_known) {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{usage}");
            std::process::exit(0);
        }
        Err(e) => {
            eprintln!("{name}: {e}\n\n{usage}");
            std::process::exit(2);
        }
    }
}
