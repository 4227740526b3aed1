//! One run of a scene in a configuration, timed, and its errors against the reference run.

use crate::scenes::{rest_for, Config, SceneDef};
use frf::*;
use std::time::Instant;

pub const G: Vector = Vector::new(0.0, -9.81, 0.0);

/// This thread's CPU time so far, s (`CLOCK_THREAD_CPUTIME_ID`): the cost of a serial run even
/// on a machine other processes share (wall time counts their turns too).
pub fn cpu_s() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    if unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } != 0 {
        return f64::NAN;
    }
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// What one run produced.
pub struct Run {
    /// The centroid every 0.5 s of simulated time, m.
    pub path: Vec<Vector>,
    pub footprint: Real,
    pub runout: Real,
    pub surface: Vec<Vector>,
    /// Largest |V/V0 - 1| over the run.
    pub volume_drift: Real,
    pub median_us: f64,
    /// Wall time per simulated second, ms.
    pub ms_per_s: f64,
    /// This thread's CPU time per simulated second, ms, from the median step's CPU time (robust
    /// to the turns other processes take on a shared machine; the other threads' work is not
    /// in it).
    pub cpu_ms_per_s: f64,
    pub steps: usize,
    pub frozen: bool,
    pub asleep_at: Option<f64>,
}

pub fn run(scene: &SceneDef, config: &Config) -> Run {
    let mut params = scene.base.clone();
    (config.apply)(&mut params);
    let mut blob = BlobBuilder::new(rest_for(scene, config))
        .params(params)
        .position(scene.position)
        .build(&scene.ground)
        .expect("scene blob builds");
    let start = blob.centroid();
    let mut pipe = FrfPipeline::new();
    let frames = (scene.duration / config.frame).round() as usize;
    // Every 0.5 s of simulated time: a whole number of frames at 30 and 60 Hz alike.
    let sample_every = (0.5 / config.frame).round().max(1.0) as usize;
    let (mut path, mut times) = (vec![start], Vec::with_capacity(frames));
    let mut drift: Real = 0.0;
    let mut asleep_at = None;
    let v0 = blob.rest().volume();
    let mut cpu_steps = Vec::with_capacity(frames);
    for k in 1..=frames {
        let t = Instant::now();
        let c = cpu_s();
        if config.parallel {
            #[cfg(feature = "parallel")]
            pipe.step_parallel(&mut blob, &scene.ground, G, config.frame);
        } else {
            pipe.step(&mut blob, &scene.ground, G, config.frame);
        }
        cpu_steps.push(cpu_s() - c);
        times.push(t.elapsed().as_secs_f64() * 1e6);
        drift = drift.max((blob.volume() / v0 - 1.0).abs());
        if k % sample_every == 0 {
            path.push(blob.centroid());
        }
        if asleep_at.is_none() && blob.is_asleep() {
            asleep_at = Some(blob.time());
        }
    }
    cpu_steps.sort_by(f64::total_cmp);
    let cpu_median = cpu_steps[cpu_steps.len() / 2];
    let total: f64 = times.iter().sum();
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let runout = match scene.along {
        None => blob.footprint_radius(),
        Some(d) if d == Vector::ZERO => {
            let m = blob.centroid() - start;
            Vector::new(m.x, 0.0, m.z).length()
        }
        Some(d) => blob.centroid().dot(d),
    };
    Run {
        path,
        footprint: blob.footprint_radius(),
        runout,
        surface: blob.surface_vertices().to_vec(),
        volume_drift: drift,
        median_us: sorted[sorted.len() / 2],
        ms_per_s: total / 1000.0 / scene.duration as f64,
        cpu_ms_per_s: cpu_median * 1000.0 / config.frame as f64,
        steps: frames,
        frozen: !matches!(blob.status(), BlobStatus::Active),
        asleep_at,
    }
}

/// Errors of a run against the reference.
pub struct Errors {
    pub path_rms: f64,
    pub footprint_pct: f64,
    pub runout_m: f64,
    pub sv_rms: f64,
}

pub fn rms(a: &[Vector], b: &[Vector]) -> f64 {
    let n = a.len().min(b.len()).max(1);
    (a.iter()
        .zip(b)
        .map(|(p, q)| p.distance_squared(*q) as f64)
        .sum::<f64>()
        / n as f64)
        .sqrt()
}

pub fn errors(r: &Run, reference: &Run) -> Errors {
    Errors {
        path_rms: rms(&r.path, &reference.path),
        footprint_pct: 100.0 * ((r.footprint / reference.footprint) as f64 - 1.0).abs(),
        runout_m: (r.runout - reference.runout).abs() as f64,
        sv_rms: rms(&r.surface, &reference.surface),
    }
}
