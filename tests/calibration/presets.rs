//! Every material preset at game time steps: the seed's 201-point cap (1 m^3, 0.5 m thick)
//! stepped at 1/60 s for 4 s on flat ground and on a 30-degree incline, with the default
//! `max_substeps` (240). No frame may run out of sub-steps, nothing may break, the shares keep
//! the volume exactly and SV encloses it within 1 %. The sub-steps each frame took are
//! printed (the table in `docs/CALIBRATED.md`).
//!
//! And what the numbers mean: on the incline the Newtonian fluids run out in the order of
//! their kinematic viscosities (honey, golden syrup, then basaltic lava), and andesitic lava,
//! whose yield thickness on 30 degrees (0.8 m) is more than the blob's, does not move at all.

use crate::*;
use frf::{BlobBuilder, FluidParams, Material, ParrySurface};
use std::sync::Arc;

/// Runs a preset; returns (most sub-steps in a frame, first frame's, mean, distance moved).
fn preset_run(m: Material, ground: &ParrySurface, at: frf::Vector) -> (u32, u32, f64, f32) {
    let mut blob = BlobBuilder::new(Arc::new(cap(201)))
        .params(FluidParams::preset(m))
        .position(at)
        .build(ground)
        .unwrap();
    let start = blob.mean_point();
    let mut pipeline = FrfPipeline::new();
    let (mut most, mut first, mut total, mut reynolds) = (0u32, 0u32, 0u64, 0.0f32);
    let frames = 240;
    for f in 0..frames {
        let s = pipeline.step(&mut blob, ground, gravity(), 1.0 / 60.0);
        assert_eq!(s.dropped_time, 0.0, "{m}: frame {f} ran out of sub-steps");
        if f == 0 {
            first = s.substeps;
        }
        most = most.max(s.substeps);
        total += s.substeps as u64;
        reynolds = reynolds.max(blob.calibrated().unwrap().reynolds_number());
    }
    assert_finite(&blob);
    let c = blob.calibrated().unwrap();
    assert!((c.volume() / blob.rest().volume() - 1.0).abs() < 1e-4);
    assert!(
        (blob.volume() / c.volume() - 1.0).abs() < 0.01,
        "{m}: SV encloses {} of {} m^3",
        blob.volume(),
        c.volume()
    );
    let moved = (blob.mean_point() - start).length();
    eprintln!(
        "{:15} sub-steps at 1/60 s: first frame {first}, most {most}, mean {:.2}; moved \
         {moved:.2} m, largest Reynolds number {reynolds:.2e}, {} folded",
        m.name(),
        total as f64 / frames as f64,
        folded(&blob)
    );
    (most, first, total as f64 / frames as f64, moved)
}

#[test]
fn every_preset_is_stable_at_game_steps_on_flat_ground() {
    let ground = ParrySurface::heightfield(frf::terrain::flat(40.0, 40.0, 0.0).unwrap());
    for m in Material::ALL {
        preset_run(m, &ground, frf::Vector::ZERO);
    }
}

#[test]
fn every_preset_is_stable_at_game_steps_on_a_slope_and_runs_out_by_its_viscosity() {
    let ground = ParrySurface::heightfield(frf::terrain::incline(120.0, 30.0, 0.0).unwrap());
    let at = frf::Vector::new(-40.0, 0.0, 0.0);
    let mut moved = Vec::new();
    for m in Material::ALL {
        moved.push((m, preset_run(m, &ground, at).3));
    }
    let d = |m: Material| moved.iter().find(|e| e.0 == m).unwrap().1;
    assert!(d(Material::Honey) > d(Material::GoldenSyrup));
    assert!(d(Material::GoldenSyrup) > d(Material::BasalticLava));
    assert!(d(Material::BasalticLava) > 0.2);
    assert_eq!(
        d(Material::AndesiticLava),
        0.0,
        "andesite is below its yield thickness"
    );
}

/// The same cap with 3000 points (the kernel 3.9 times finer) on flat ground, every preset,
/// the first second at 1/60 s with the default `max_substeps`: no frame drops time. The
/// explicit diffusion bound `0.1 H^2 3 nu / (g h^3)` asked 239-435 sub-steps of the first
/// frame of honey, mud and glue here; the bound of the layer with its momentum
/// (`flow::wave_step`) is the wave bound `~0.45 H / sqrt(g h)` for such thick runny layers.
#[test]
fn every_preset_steps_game_frames_at_3000_points_without_dropping_time() {
    let ground = ParrySurface::heightfield(frf::terrain::flat(40.0, 40.0, 0.0).unwrap());
    for m in Material::ALL {
        let mut blob = BlobBuilder::new(Arc::new(cap(3000)))
            .params(FluidParams::preset(m))
            .build(&ground)
            .unwrap();
        let mut pipeline = FrfPipeline::new();
        let (mut first, mut most, mut total) = (0, 0, 0u32);
        let frames = 60;
        for f in 0..frames {
            let s = pipeline.step(&mut blob, &ground, gravity(), 1.0 / 60.0);
            assert_eq!(s.dropped_time, 0.0, "{m}: frame {f} dropped time");
            if f == 0 {
                first = s.substeps;
            }
            most = most.max(s.substeps);
            total += s.substeps;
        }
        assert_finite(&blob);
        let c = blob.calibrated().unwrap();
        assert!((c.volume() / blob.rest().volume() - 1.0).abs() < 1e-4);
        eprintln!(
            "{:15} 3000 points, sub-steps at 1/60 s: first frame {first}, most {most}, mean \
             {:.2}, {} folded",
            m.name(),
            total as f64 / frames as f64,
            folded(&blob)
        );
        assert!(most <= 60, "{m}: {most} sub-steps in a frame");
    }
}
