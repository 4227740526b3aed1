//! Every material preset in the calibrated mode at game frame steps: sub-steps, cost, dropped time.

use crate::measure::{cpu_s, G};
use frf::*;
use std::fmt::Write as _;
use std::sync::Arc;

/// Every preset in the calibrated mode at 1/60 s frames: sub-steps, cost, dropped time.
pub fn presets_section(smoke: bool, out: &mut String) {
    let secs: Real = if smoke { 0.1 } else { 10.0 };
    let _ = writeln!(
        out,
        "\n### Every material preset in the calibrated mode at 1/60 s\n\n\
         The seed cap (1 m^3, radius 1 m, 0.5 m thick) of each preset, laid at rest, for \
         {secs} s of 1/60 s frames with the default `max_substeps` ({}), at 201 points (the \
         seed's) and 3000 (the same cap finer); flat ground and 30 degrees. CPU: this thread's \
         time per simulated second over the whole run (mean); worst frame: the most CPU one \
         frame took.\n",
        FluidParams::default().max_substeps
    );
    let _ = writeln!(
        out,
        "| material | points | ground | sub-steps: first frame / mean / most | CPU ms per simulated s | worst frame ms | time dropped s | largest Re | folded triangles |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|");
    let flat = ParrySurface::heightfield(terrain::flat(80.0, 80.0, 0.0).expect("flat"));
    let slope = ParrySurface::heightfield(terrain::incline(160.0, 30.0, 0.0).expect("incline"));
    let grounds = [
        ("flat", &flat, Vector::ZERO),
        ("30 deg", &slope, Vector::new(-60.0, 0.0, 0.0)),
    ];
    for m in Material::ALL {
        for n in [201usize, 3000] {
            let rest = Arc::new(
                RestShape::cap(
                    1.0,
                    0.5,
                    ((n as f64 / 4.1).sqrt().round() as usize).max(3),
                    n,
                )
                .expect("cap"),
            );
            for (gname, ground, at) in grounds {
                let mut blob = BlobBuilder::new(rest.clone())
                    .params(FluidParams::preset(m))
                    .position(at)
                    .build(ground)
                    .expect("cap");
                let mut pipe = FrfPipeline::new();
                let frames = (secs * 60.0).round() as usize;
                let (mut first, mut most, mut total, mut dropped) = (0u32, 0u32, 0u64, 0.0f64);
                let (mut cpu, mut worst, mut re) = (0.0f64, 0.0f64, 0.0f32);
                for f in 0..frames {
                    let c = cpu_s();
                    let s = pipe.step(&mut blob, ground, G, 1.0 / 60.0).clone();
                    let took = cpu_s() - c;
                    cpu += took;
                    worst = worst.max(took);
                    if f == 0 {
                        first = s.substeps;
                    }
                    most = most.max(s.substeps);
                    total += s.substeps as u64;
                    dropped += s.dropped_time as f64;
                    re = re.max(blob.calibrated().map_or(0.0, |c| c.reynolds_number()));
                }
                let p = blob.control_points();
                let folded = blob
                    .triangles()
                    .iter()
                    .filter(|t| {
                        let [a, b, c] = t.map(|i| p[i as usize]);
                        (b - a).cross(c - a).y <= 0.0
                    })
                    .count();
                let _ = writeln!(
                    out,
                    "| {} | {} | {gname} | {first} / {:.2} / {most} | {:.1} | {:.2} | {} | {:.3} | {folded}{} |",
                    m.name(),
                    blob.len(),
                    total as f64 / frames as f64,
                    cpu * 1000.0 / secs as f64,
                    worst * 1000.0,
                    if dropped > 0.0 { format!("{dropped:.3}") } else { "0".into() },
                    re,
                    if matches!(blob.status(), BlobStatus::Active) { "" } else { " (frozen)" }
                );
            }
        }
    }
}
