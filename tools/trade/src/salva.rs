//! The side by side with salva3d 0.11 (dimforge's SPH on the same rapier 0.36): the same
//! lava-like drop on flat ground and down 30 degrees, FRF through `frf::rapier` and salva's
//! DFSPH at a matched surface resolution, in this same process, on a ground sized to the scene.
//!
//! What is compared, and why so: salva samples its boundary over every cell of the collider it
//! is coupled to, so an oversized ground box measures that scan rather than the fluid (an
//! 80 m x 30 m box cost it 12 times more on flat ground and 75 times more at 30 degrees than a
//! 10 m one); XSPH is velocity smoothing, not viscosity; salva's viscous setting (DFSPH's
//! viscosity) needs its own, shorter time step and a particle mass it survives. So every salva
//! row says its viscosity, density and step, and the ratios say which rows they divide.

use crate::measure::cpu_s;
use crate::scenes::seed_rest;
use frf::params::SlopeSampling;
use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline};
use frf::*;
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld};
use salva3d::integrations::rapier::{ColliderSampling, FluidsPipeline};
use salva3d::object::interaction_groups::InteractionGroups;
use salva3d::object::{Boundary, Fluid};
use salva3d::solver::{DFSPHViscosity, XSPHViscosity};
use std::fmt::Write as _;
use std::time::Instant;

pub type SVec = salva3d::math::Vector<f32>;

/// Where the drop starts along the slope, m (its base 1 m above the ground there).
const START_X: Real = -3.0;

/// The ground: a fixed 10 m x 10 m box, 1 m thick, whose top face passes through the origin,
/// tilted `deg` degrees about z (downhill +x): sized to the scene (the drop starts at x = -3 m
/// and runs at most 4 m in the 6 s simulated).
pub fn ground_world(deg: Real) -> PhysicsWorld {
    let mut world = PhysicsWorld::default();
    let rot = frf::math::Rotation::from_rotation_z(-deg.to_radians());
    let centre = rot * Vector::new(0.0, -0.5, 0.0);
    world.insert_collider(
        ColliderBuilder::cuboid(5.0, 0.5, 5.0)
            .translation(centre)
            .rotation(rot.to_scaled_axis()),
        None,
    );
    world
}

/// The height of the tilted ground at x, and its upward normal.
pub fn ground_at(deg: Real, x: Real) -> (Real, Vector) {
    let a = deg.to_radians();
    (-a.tan() * x, Vector::new(a.sin(), a.cos(), 0.0))
}

pub struct Outcome {
    /// Wall time per simulated second, ms.
    pub ms_per_s: f64,
    /// This thread's CPU time per simulated second, ms.
    pub cpu_ms_per_s: f64,
    pub stable: bool,
    pub note: String,
    pub runout: Real,
    pub footprint: Real,
    pub count: usize,
    /// The numbers went non-finite.
    pub broke: bool,
}

/// FRF: the seed blob (1.0 m^3) flying as a rapier body, dropped with its base 1 m above
/// the ground at x = [`START_X`], handed off at impact, sliding for `secs`.
pub fn frf_drop(deg: Real, secs: Real, params: FluidParams) -> Outcome {
    let mut world = ground_world(deg);
    let mut blobs = BlobSet::new();
    let mut fluid = FluidPipeline::new();
    let (y, _) = ground_at(deg, START_X);
    blobs
        .insert(
            FluidBlobBuilder::new(seed_rest())
                .params(params)
                .translation(Vector::new(START_X, y + 1.0, 0.0)),
            &mut world,
        )
        .expect("a valid blob");
    let start = Vector::new(START_X, 0.0, 0.0);
    let dt = world.integration_parameters.dt;
    let steps = (secs / dt).round() as usize;
    let (t, c) = (Instant::now(), cpu_s());
    for _ in 0..steps {
        fluid.step(&mut world, &mut blobs);
    }
    let (wall, cpu) = (t.elapsed().as_secs_f64(), cpu_s() - c);
    let (_, b) = blobs.iter().next().expect("the blob");
    let (runout, footprint, stable) = match b.sliding() {
        Some(s) => (
            s.centroid().x - start.x,
            s.footprint_radius(),
            matches!(s.status(), BlobStatus::Active),
        ),
        None => (0.0, 0.0, false),
    };
    Outcome {
        ms_per_s: wall * 1000.0 / secs as f64,
        cpu_ms_per_s: cpu * 1000.0 / secs as f64,
        stable,
        note: format!("{} control points, dt {dt:.4} s", b.rest().len()),
        runout,
        footprint,
        count: b.rest().len(),
        broke: !stable,
    }
}

/// salva's viscosity models tried.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Viscosity {
    /// DFSPH's implicit viscosity (strain-based), plus XSPH with the ground only.
    Dfsph,
    /// XSPH: fluid 0.5, ground 0.5.
    Xsph,
}

/// salva: particles of radius `r` filling the same cap (radius 1 m, height 0.5 m), base 1 m
/// above the ground at x = [`START_X`], DFSPH pressure with `viscosity`, at `density`
/// kg/m^3, frames of `dt` for `secs`.
pub fn salva_drop(
    deg: Real,
    secs: Real,
    r: Real,
    density: Real,
    dt: Real,
    viscosity: Viscosity,
) -> Outcome {
    let mut world = ground_world(deg);
    let mut fluids = FluidsPipeline::new(r, 2.0);
    let (y0, normal) = ground_at(deg, START_X);
    let d = 2.0 * r;
    let mut pts = Vec::new();
    let n = (1.0 / d).ceil() as i32;
    for i in -n..=n {
        for j in 0..=(0.5 / d).ceil() as i32 {
            for k in -n..=n {
                let (x, yy, z) = (i as Real * d, (j as Real + 0.5) * d, k as Real * d);
                if x * x + z * z + yy * yy / 0.25 <= 1.0 {
                    pts.push(SVec::new(x + START_X, y0 + 1.0 + yy, z));
                }
            }
        }
    }
    let count = pts.len();
    let mut fluid = Fluid::new(pts, r, density, InteractionGroups::default());
    match viscosity {
        Viscosity::Dfsph => {
            fluid
                .nonpressure_forces
                .push(Box::new(DFSPHViscosity::new(0.5)));
            fluid
                .nonpressure_forces
                .push(Box::new(XSPHViscosity::new(0.0, 0.5)));
        }
        Viscosity::Xsph => fluid
            .nonpressure_forces
            .push(Box::new(XSPHViscosity::new(0.5, 0.5))),
    }
    let _ = fluids.liquid_world.add_fluid(fluid);
    let boundary = fluids
        .liquid_world
        .add_boundary(Boundary::new(Vec::new(), InteractionGroups::default()));
    let ground = world.colliders.iter().next().expect("ground").0;
    let _ = fluids.coupling.register_coupling(
        boundary,
        ground,
        ColliderSampling::DynamicContactSampling,
    );
    world.integration_parameters.dt = dt;
    let steps = (secs / dt).round() as usize;
    let mut broke = None;
    let (t, c) = (Instant::now(), cpu_s());
    for k in 0..steps {
        world.step();
        fluids.step(&world.gravity, dt, &world.colliders, &mut world.bodies);
        let f = &fluids.liquid_world.fluids().iter().next().expect("fluid").1;
        if f.positions.iter().any(|p| !p.iter().all(|c| c.is_finite())) {
            broke = Some(k as Real * dt);
            break;
        }
    }
    let (wall, cpu) = (t.elapsed().as_secs_f64(), cpu_s() - c);
    let simulated = broke.unwrap_or(secs);
    let f = &fluids.liquid_world.fluids().iter().next().expect("fluid").1;
    let pos: Vec<Vector> = f
        .positions
        .iter()
        .map(|p| Vector::new(p.x, p.y, p.z))
        .filter(|p| p.is_finite())
        .collect();
    // Particles more than a radius below the ground went through it.
    let leaked = pos
        .iter()
        .filter(|p| (**p - Vector::new(0.0, 0.0, 0.0)).dot(normal) < -r)
        .count();
    let kept: Vec<Vector> = pos
        .iter()
        .copied()
        .filter(|p| p.dot(normal) >= -r)
        .collect();
    let mean = kept.iter().copied().sum::<Vector>() / kept.len().max(1) as Real;
    let footprint = kept
        .iter()
        .map(|p| Vector::new(p.x - mean.x, 0.0, p.z - mean.z).length())
        .fold(0.0, Real::max);
    let stable = broke.is_none() && leaked == 0;
    let note = match broke {
        Some(t) => format!("non-finite at t = {t:.3} s"),
        None if leaked > 0 => {
            format!("{leaked} of {count} particles leaked through the ground")
        }
        None => "stable".to_string(),
    };
    Outcome {
        ms_per_s: wall * 1000.0 / simulated.max(dt) as f64,
        cpu_ms_per_s: cpu * 1000.0 / simulated.max(dt) as f64,
        stable,
        note,
        runout: mean.x - START_X,
        footprint,
        count,
        broke: broke.is_some(),
    }
}

/// A length for the table, or "-" for a run whose numbers broke.
pub fn shown(x: Real, broke: bool) -> String {
    if broke || !x.is_finite() {
        "-".to_string()
    } else {
        format!("{x:.2}")
    }
}

/// One salva setting of the side by side.
struct Setting {
    viscosity: Viscosity,
    /// kg/m^3, or `None` for the light particles (0.1 kg each).
    density: Option<Real>,
    /// Frames per second.
    hz: Real,
    /// Divided by FRF's cost in the ratios (viscous settings only).
    compared: bool,
}

pub fn salva_section(smoke: bool, out: &mut String) {
    let secs = if smoke { 0.5 } else { 6.0 };
    // 307 particles of 0.075 m (0.15 m apart) fill the cap: the matched resolution of the
    // FRF cap's 201 SV vertices over its ~3.8 m^2 surface, (0.14 m)^2 each.
    let r: Real = 0.075;
    let particle_volume = 6.4 * r * r * r;
    let light = 0.1 / particle_volume;
    let _ = writeln!(
        out,
        "\n## Side by side with salva3d 0.11 (same process, same rapier 0.36)\n\n\
         The same drop (a cap of radius 1 m and height 0.5 m, 0.85 m^3, base 1 m above the \
         ground, {secs} s simulated) on a 10 m x 10 m ground box (salva scans every cell of \
         the box it is coupled to: the box is sized to the scene). FRF: the seed blob (201 \
         control points, 201 SV vertices) through `frf::rapier` at 60 Hz. salva: DFSPH \
         pressure, particle radius {r} m (the matched surface resolution), with DFSPH's \
         viscosity 0.5 (its viscous setting) at the real lava density and at particles of \
         0.1 kg ({light:.0} kg/m^3), each at FRF's 60 Hz and at its own 240 Hz; and, for the \
         record, XSPH 0.5 (velocity smoothing, not viscosity) at 60 Hz. The ratios divide the \
         CPU time per simulated second of a stable viscous salva row by FRF's on the same \
         ground.\n"
    );
    let _ = writeln!(
        out,
        "| ground | model | particles / points | density kg/m^3 | dt s | CPU ms per simulated s | wall ms per simulated s | stable | run-out m | footprint m |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    use Viscosity::{Dfsph, Xsph};
    let settings = [
        (Dfsph, Some(2600.0), 60.0, true),
        (Dfsph, None, 60.0, true),
        (Dfsph, Some(2600.0), 240.0, true),
        (Dfsph, None, 240.0, true),
        (Xsph, Some(2600.0), 60.0, false),
    ]
    .map(|(viscosity, density, hz, compared)| Setting {
        viscosity,
        density,
        hz,
        compared,
    });
    let mut ratios = Vec::new();
    for (deg, ground) in [(0.0, "flat"), (30.0, "30 degrees")] {
        let mut frf = Vec::new();
        for (name, sampling) in [
            ("FRF (default: ring)", SlopeSampling::Ring),
            ("FRF (single ray)", SlopeSampling::SingleRay),
        ] {
            let params = FluidParams {
                sampling,
                ..FluidParams::default()
            };
            let f = frf_drop(deg, secs, params);
            let _ = writeln!(
                out,
                "| {ground} | {name} | {} | 2600 | 1/60 | {:.2} | {:.2} | {} | {:.2} | {:.2} |",
                f.count,
                f.cpu_ms_per_s,
                f.ms_per_s,
                if f.stable { "yes" } else { "no" },
                f.runout,
                f.footprint
            );
            frf.push((name, f.cpu_ms_per_s, f.runout));
        }
        for set in &settings {
            let density = set.density.unwrap_or(light);
            let s = salva_drop(deg, secs, r, density, 1.0 / set.hz, set.viscosity);
            let label = match set.viscosity {
                Dfsph => "salva3d (DFSPH viscosity)",
                Xsph => "salva3d (XSPH smoothing)",
            };
            let _ = writeln!(
                out,
                "| {ground} | {label} | {} | {density:.0} | 1/{:.0} | {:.1} | {:.1} | {} | {} | {} |",
                s.count,
                set.hz,
                s.cpu_ms_per_s,
                s.ms_per_s,
                if s.stable {
                    "yes".to_string()
                } else {
                    format!("no: {}", s.note)
                },
                shown(s.runout, s.broke),
                shown(s.footprint, s.broke)
            );
            if s.stable && set.compared {
                for (name, ms, runout) in &frf {
                    ratios.push(format!(
                        "{ground}: salva3d (DFSPH viscosity, {density:.0} kg/m^3, 1/{:.0} s) / \
                         {name} at 1/60 s: **{:.0}x** (CPU per simulated second; run-outs \
                         {} and {:.2} m)",
                        set.hz,
                        s.cpu_ms_per_s / ms,
                        shown(s.runout, s.broke),
                        runout,
                    ));
                }
            }
        }
    }
    let _ = writeln!(out);
    if ratios.is_empty() {
        let _ = writeln!(out, "- no viscous salva setting stayed stable: no ratio");
    }
    for v in ratios {
        let _ = writeln!(out, "- {v}");
    }
}
