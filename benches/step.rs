//! Step-cost benchmarks (a bench binary, `harness = false`; run it on a quiet machine):
//!
//! 1. the seed's 201-point blob sliding down 30 degrees, per configuration (neighbour search
//!    x slope sampling), per stage: medians of the wall time per step;
//! 2. scaling over 201, 1 000, 10 000 and 100 000 control points in total, as one large blob
//!    and as many blobs of 200 points, with the measured growth exponents (and, with
//!    `--features parallel`, the same on rayon's threads);
//! 3. sleeping: what a step of a sleeping blob costs against an awake one;
//! 4. a coarser SC driving a finer SV: a 3000-vertex SV driven by 201 or 801 control points
//!    against 3000 control points of its own.
//!
//! The targets of issue 5 are judged at the end (MET / MISSED by how much).
//!
//! `cargo bench --bench step` runs it all (a few minutes); `-- --quick` is the CI smoke (a few
//! steps of each case, up to 10 000 points, nothing judged); `-- seed`, `-- scaling`,
//! `-- sleep` or `-- coarse` run one part. Timing on a shared machine: each case runs in several batches
//! (a fresh blob each) and reports the median step of the quietest batch.

use frf::params::{NeighbourSearch, SlopeSampling};
use frf::*;
use std::sync::Arc;
use std::time::Instant;

mod common;
use common::*;

const G: Vector = Vector::new(0.0, -9.81, 0.0);
const DT: Real = 1.0 / 60.0;

/// The configurations of the speed/accuracy knobs on the seed blob.
fn config(name: &str) -> FluidParams {
    let with = |search, sampling| FluidParams {
        neighbour_search: search,
        sampling,
        sleep_speed: 0.0,
        ..FluidParams::default()
    };
    match name {
        "grid+ray" => with(NeighbourSearch::Grid, SlopeSampling::SingleRay),
        "grid+ring" => with(NeighbourSearch::Grid, SlopeSampling::Ring),
        "pairs+ring" => with(NeighbourSearch::AllPairs, SlopeSampling::Ring),
        "seed" => FluidParams::seed(),
        _ => unreachable!("{name}"),
    }
}

fn seed_rest() -> Arc<RestShape> {
    Arc::new(RestShape::cap(1.0, 0.5, 7, 201).expect("seed cap"))
}

/// Part 1: the seed blob, sliding down 30 degrees (every point moving every step).
fn seed_part(quick: bool, verdicts: &mut Vec<Verdict>) {
    println!(
        "\n## The seed blob (201 points) sliding down a bumpy 30-degree heightfield, per step"
    );
    println!("| configuration | median us/step | CPU us/step (mean) | sampling | repulsion | slide | rebuild | rays/step | ms per simulated s |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let ground = ParrySurface::heightfield(bumpy_incline(60.0));
    let (batches, steps) = if quick { (1, 10) } else { (7, 400) };
    for name in ["grid+ray", "grid+ring", "pairs+ring", "seed"] {
        let t = time_batches(
            batches,
            if quick { 2 } else { 60 },
            steps,
            || {
                let blob = BlobBuilder::new(seed_rest())
                    .params(config(name))
                    .position(Vector::new(-12.0, 30.0, 0.0))
                    .build(&ground)
                    .unwrap();
                (blob, FrfPipeline::new())
            },
            |(blob, pipe)| pipe.step(blob, &ground, G, DT).clone(),
        );
        println!(
            "| {name} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {:.2} |",
            t.median_us,
            t.cpu_us,
            t.stages[0],
            t.stages[1],
            t.stages[2],
            t.stages[3],
            t.rays,
            t.median_us * 60.0 / 1000.0
        );
        match name {
            "grid+ray" => verdicts.push(Verdict {
                what: "201 points, grid + one ray, one core".into(),
                measured: t.median_us,
                limit: 50.0,
                unit: "us",
                why: "the volume rebuild (two f64 passes over the triangles) and the adhesion \
                      law's exp per point are left; see docs/TRADE.md",
            }),
            "seed" => verdicts.push(Verdict {
                what: "201 points, seed-faithful (all pairs, ring), one core".into(),
                measured: t.median_us,
                limit: 400.0,
                unit: "us",
                why: "ray casts dominate",
            }),
            _ => {}
        }
    }
}

/// A 30-degree incline (downhill +x) large enough for `n` points: every point slides every
/// step, so every step pays for every point.
fn incline_for(n: usize) -> ParrySurface {
    let side = (6.0 * (n as Real / 201.0).sqrt()).max(30.0) + 30.0;
    ParrySurface::heightfield(bumpy_incline(side))
}

/// `n / 200` blobs of 200 points, 4 m apart on a square grid (201 points: one seed blob).
fn many_blobs(n: usize, params: &FluidParams, ground: &ParrySurface) -> Vec<Blob> {
    if n < 400 {
        return one_blob(n, params, ground);
    }
    let rest = Arc::new(RestShape::cap(1.0, 0.5, 7, 200).expect("cap"));
    let count = n / 200;
    let side = (count as Real).sqrt().ceil() as usize;
    (0..count)
        .map(|k| {
            let (i, j) = ((k % side) as Real, (k / side) as Real);
            let c = 4.0 * (side as Real - 1.0) / 2.0;
            BlobBuilder::new(rest.clone())
                .params(params.clone())
                .position(Vector::new(4.0 * i - c, 100.0, 4.0 * j - c))
                .build(ground)
                .unwrap()
        })
        .collect()
}

fn steps_for(n: usize, quick: bool) -> (usize, usize) {
    if quick {
        return (1, 2);
    }
    match n {
        0..=500 => (7, 100),
        501..=5000 => (5, 50),
        5001..=50_000 => (3, 20),
        _ => (3, 10),
    }
}

/// Part 2: scaling.
fn scaling_part(quick: bool, verdicts: &mut Vec<Verdict>) {
    let params = config("grid+ray");
    let sizes: &[usize] = if quick {
        &[201, 1000, 10_000]
    } else {
        &[201, 1000, 10_000, 100_000]
    };
    #[allow(unused_mut)]
    let mut modes: Vec<&str> = vec!["one blob", "many blobs"];
    #[cfg(feature = "parallel")]
    {
        modes.push("one blob, parallel");
        modes.push("many blobs, parallel");
    }
    #[cfg(feature = "parallel")]
    println!(
        "\n(parallel: rayon on {} threads)",
        rayon::current_num_threads()
    );
    println!("\n## Scaling: grid + one ray, sliding down 30 degrees (every point moving)");
    println!("| layout | points | blobs | median ms/step | CPU ms/step (mean, serial) | us per point | exponent vs previous (CPU when serial) |");
    println!("|---|---|---|---|---|---|---|");
    for mode in modes {
        let mut prev: Option<(usize, f64)> = None;
        let mut exps = Vec::new();
        let mut fit: Vec<(f64, f64)> = Vec::new();
        for &n in sizes {
            let ground = incline_for(n);
            let (batches, steps) = steps_for(n, quick);
            let many = mode.starts_with("many");
            let parallel = mode.ends_with("parallel");
            let make = || {
                let blobs = if many {
                    many_blobs(n, &params, &ground)
                } else {
                    one_blob(n, &params, &ground)
                };
                (blobs, FrfPipeline::new())
            };
            let count = make().0.len();
            let points: usize = make().0.iter().map(|b| b.len()).sum();
            let t = time_batches(batches, 10, steps, make, |(blobs, pipe)| {
                if parallel {
                    #[cfg(feature = "parallel")]
                    return pipe.step_all_parallel(blobs, &ground, G, DT);
                }
                pipe.step_all(blobs, &ground, G, DT)
            });
            let ms = t.median_us / 1000.0;
            // The growth is taken on this thread's CPU time when serial (the wall time of a
            // shared machine counts other processes' turns), on wall time when parallel.
            let cost = if parallel { ms } else { t.cpu_us / 1000.0 };
            fit.push(((points as f64).ln(), cost.ln()));
            let e = prev.map(|(pn, pt)| (cost / pt).ln() / (points as f64 / pn as f64).ln());
            if let Some(e) = e {
                exps.push(e);
            }
            println!(
                "| {mode} | {points} | {count} | {ms:.3} | {} | {:.3} | {} |",
                if parallel {
                    format!("({:.2} cores busy)", t.cores)
                } else {
                    format!("{:.3}", t.cpu_us / 1000.0)
                },
                t.median_us / points as f64,
                e.map_or("-".to_string(), |e| format!("{e:.3}"))
            );
            if parallel && !many && n == 100_000 {
                verdicts.push(Verdict {
                    what: "100 000 points as one blob, grid + one ray, parallel".into(),
                    measured: ms,
                    limit: 16.0,
                    unit: "ms",
                    why: "on two cores at best half the serial ~27 ms; the grid build and the \
                          checks stay serial, and waking the second thread at each of the \
                          step's ~10 parallel stages costs",
                });
            }
            prev = Some((points, cost));
        }
        // The least-squares exponent over all sizes, and the worst step between two sizes.
        let k = fit.len() as f64;
        let (mx, my) = (
            fit.iter().map(|p| p.0).sum::<f64>() / k,
            fit.iter().map(|p| p.1).sum::<f64>() / k,
        );
        let slope = fit.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
            / fit.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
        println!("| {mode} | fitted exponent over all sizes: {slope:.3} | | | | | |");
        if let Some(worst) = exps.iter().copied().reduce(f64::max) {
            if sizes.len() > 3 && !mode.ends_with("parallel") {
                verdicts.push(Verdict {
                    what: format!("growth exponent, {mode}, worst step (10x points <= 12x time)"),
                    measured: worst,
                    limit: (12f64).log10(),
                    unit: "",
                    why: "the per-point cost rises once the blob's arrays outgrow the L2 cache",
                });
                verdicts.push(Verdict {
                    what: format!("growth exponent, {mode}, fitted over 201 to 100 000"),
                    measured: slope,
                    limit: (12f64).log10(),
                    unit: "",
                    why: "the per-point cost rises once the blob's arrays outgrow the L2 cache",
                });
            }
        }
    }
}

/// Part 4: fewer control points than SV vertices. The same 3000-vertex SV (the seed's point
/// density, radius sqrt(3000/201) m), driven by its own 3000 control points or by a coarser
/// cap's 801 or 201, sliding down 30 degrees.
fn coarse_part(quick: bool) {
    println!("\n## A coarser SC driving a 3000-vertex SV, grid + one ray, sliding down 30 degrees");
    println!("| control points | SV vertices | median us/step | CPU us/step (mean) | sampling | repulsion | slide | rebuild | rays/step |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let ground = incline_for(3000);
    let params = config("grid+ray");
    let s: Real = (3000.0_f32 / 201.0).sqrt();
    let (r, h, rings) = (s, 0.5 * s.sqrt(), ((7.0 * s).round() as usize).max(2));
    let (batches, steps) = if quick { (1, 2) } else { (5, 100) };
    for control in [3000usize, 801, 201] {
        let rest = Arc::new(if control == 3000 {
            RestShape::cap(r, h, rings, 3000).expect("cap")
        } else {
            let c_rings =
                ((rings as f64 * (control as f64 / 3000.0).sqrt()).round() as usize).max(1);
            RestShape::coarse_cap(r, h, rings, 3000, c_rings, control).expect("coarse cap")
        });
        let t = time_batches(
            batches,
            if quick { 1 } else { 10 },
            steps,
            || {
                let blob = BlobBuilder::new(rest.clone())
                    .params(params.clone())
                    .position(Vector::new(0.0, 100.0, 0.0))
                    .build(&ground)
                    .unwrap();
                (blob, FrfPipeline::new())
            },
            |(blob, pipe)| pipe.step(blob, &ground, G, DT).clone(),
        );
        println!(
            "| {control} | {} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} |",
            rest.surface_len(),
            t.median_us,
            t.cpu_us,
            t.stages[0],
            t.stages[1],
            t.stages[2],
            t.stages[3],
            t.rays
        );
    }
}

/// Part 3: a sleeping blob against an awake one at the same rest state.
fn sleep_part(quick: bool, verdicts: &mut Vec<Verdict>) {
    let ground = ParrySurface::heightfield(terrain::flat(40.0, 40.0, 0.0).unwrap());
    let params = FluidParams {
        sampling: SlopeSampling::Ring,
        ..FluidParams::default()
    };
    let mut blob = BlobBuilder::new(seed_rest())
        .params(params)
        .build(&ground)
        .unwrap();
    let mut pipe = FrfPipeline::new();
    let mut t = 0.0;
    while !blob.is_asleep() && t < 120.0 {
        pipe.step(&mut blob, &ground, G, DT);
        t += DT;
    }
    let steps = if quick { 20 } else { 3000 };
    let asleep_at = t;
    let mut awake = blob.clone();
    awake.wake();
    let mut asleep = Vec::new();
    let mut woke = Vec::new();
    for _ in 0..steps {
        let a = Instant::now();
        pipe.step(&mut blob, &ground, G, DT);
        asleep.push(a.elapsed().as_secs_f64() * 1e6);
        // The same blob kept awake (woken before each step) at the same rest state.
        awake.wake();
        let a = Instant::now();
        pipe.step(&mut awake, &ground, G, DT);
        woke.push(a.elapsed().as_secs_f64() * 1e6);
    }
    let (s, w) = (median(&asleep), median(&woke));
    println!("\n## Sleeping (201 points, default model, flat ground)");
    println!(
        "fell asleep after {asleep_at:.2} s; a sleeping step {s:.3} us, the same blob awake \
         {w:.1} us: {:.3} %",
        100.0 * s / w
    );
    verdicts.push(Verdict {
        what: "a sleeping blob's step over an awake one's".into(),
        measured: 100.0 * s / w,
        limit: 1.0,
        unit: "%",
        why: "timer resolution",
    });
}

const USAGE: &str = "usage: cargo bench --bench step [-- [--quick] [PART]...]

PART         seed, scaling, sleep or coarse (default: all four); profile: 100 000 points in one
             blob for a profiler, 40 steps, nothing else
--quick      a few steps of each case, nothing judged (the CI smoke)
-h, --help   this text";

/// The parts of the report.
const PARTS: [&str; 5] = ["seed", "scaling", "sleep", "coarse", "profile"];

fn main() {
    let (quick, parts) = args_or_exit("step", USAGE, &PARTS);
    let run = |p: &str| parts.is_empty() || parts.contains(&p);
    println!(
        "# frf step benchmarks ({}, {} build)",
        if cfg!(feature = "parallel") {
            "with `parallel`"
        } else {
            "serial"
        },
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    let mut verdicts = Vec::new();
    if run("seed") {
        seed_part(quick, &mut verdicts);
    }
    if run("scaling") {
        scaling_part(quick, &mut verdicts);
    }
    if run("sleep") {
        sleep_part(quick, &mut verdicts);
    }
    if run("coarse") {
        coarse_part(quick);
    }
    if parts.contains(&"profile") {
        // Not part of the report: 100 000 points in one blob for a profiler, 40 steps.
        let ground = incline_for(100_000);
        let mut blobs = one_blob(100_000, &config("grid+ray"), &ground);
        let mut pipe = FrfPipeline::new();
        for _ in 0..40 {
            let s = pipe.step_all(&mut blobs, &ground, G, DT);
            println!(
                "sampling {:.0} repulsion {:.0} slide {:.0} rebuild {:.0} total {:.0} us",
                s.sampling_us, s.repulsion_us, s.slide_us, s.rebuild_us, s.total_us
            );
        }
        return;
    }
    if quick {
        println!("\n(quick run: no target judged)");
        return;
    }
    println!("\n## Targets");
    for v in &verdicts {
        println!("{}", judge(v));
    }
}
