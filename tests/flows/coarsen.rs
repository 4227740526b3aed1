//! Coarsening: a vent pouring honey into a pool on flat ground for 60 s. With coarsening
//! (`Coarsening::POOLS`: points slower than 5 cm/s whose spacing is under twice their thickness merge
//! pairwise), the pool has fewer points than without, their count grows more slowly at the end,
//! and the fluid still holds what the vent gave to 1e-9 at every frame.

use crate::*;
use frf::flow::{Coarsening, Flows, Vent};
use frf::{Material, ParrySurface};

fn pour(coarsening: Coarsening) -> (usize, usize) {
    let ground = ParrySurface::heightfield(frf::terrain::flat(40.0, 40.0, 0.0).unwrap());
    let mut flows = Flows::new().coarsening(coarsening);
    flows
        .add_vent(
            Vent::new(Vector::ZERO, 0.01)
                .material(Material::Honey)
                .radius(0.2),
        )
        .unwrap();
    let mut pipeline = FrfPipeline::new();
    let mut at_half = 0;
    let frames = 60 * 20;
    run_flows(
        &mut pipeline,
        &mut flows,
        &ground,
        1.0 / 20.0,
        frames,
        |f| {
            let err = (f.fluid_volume() / f.given_volume() - 1.0).abs();
            assert!(err < 1e-9, "t = {}: {err:e}", f.time());
            if (f.time() - 30.0).abs() < 0.025 {
                at_half = f.point_count();
            }
        },
    );
    (at_half, flows.point_count())
}

#[test]
fn coarsening_bounds_the_points_of_a_pool_and_keeps_its_volume() {
    let (half_off, end_off) = pour(Coarsening::default());
    let (half_on, end_on) = pour(Coarsening::POOLS);
    eprintln!(
        "pool of honey, 60 s at 0.01 m^3/s: points at 30 s / 60 s: {half_off} / {end_off} \
         without coarsening, {half_on} / {end_on} with"
    );
    assert!(end_on < end_off, "{end_on} vs {end_off}");
    assert!(end_on - half_on < end_off - half_off);
}
