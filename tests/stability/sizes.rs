//! Blob sizes (issue 12): caps from 2 mm to 100 m keep their volume within 1e-3 in both
//! models; the calibrated model holds 1 mm too. A 1 mm cap of the paper's model with default
//! parameters spreads to 5.3 times its radius in 2 s and missed by 6.7 % (its thickness scale
//! at its floor), so the builder refuses paper blobs under `MIN_PAPER_RADIUS`, naming `model`.

use crate::common::*;
use frf::*;
use std::sync::Arc;

/// Worst |V/V0 - 1| over `seconds` of a cap of radius `r` (height r / 2, the seed's 201
/// points) on flat ground 40 r square.
fn worst_volume(r: Real, params: FluidParams, seconds: Real) -> Real {
    let ground = ParrySurface::heightfield(terrain::flat(40.0 * r, 40.0 * r, 0.0).unwrap());
    let rest = Arc::new(RestShape::cap(r, 0.5 * r, 7, 201).unwrap());
    let mut b = BlobBuilder::new(rest)
        .params(params)
        .build(&ground)
        .unwrap();
    let mut pipeline = FrfPipeline::new();
    let mut worst: Real = 0.0;
    for _ in 0..(seconds / DT) as usize {
        pipeline.step(&mut b, &ground, G, DT);
        assert_finite(&b);
        worst = worst.max((b.volume() / b.rest().volume() - 1.0).abs());
    }
    worst
}

/// The volume, the conserved quantity of an incompressible fluid, over five decades of size:
/// the paper's model (its thickness scale) and the calibrated model (its volume shares) each
/// keep it within 1e-3 over 2 s of spreading.
#[test]
fn volume_is_kept_from_2_mm_to_100_m() {
    for r in [2e-3, 1e-2, 0.1, 1.0, 10.0, 100.0] {
        for (name, p) in [
            ("paper", FluidParams::default()),
            ("honey", FluidParams::preset(Material::Honey)),
        ] {
            let worst = worst_volume(r, p, 2.0);
            assert!(worst < 1e-3, "r = {r} m, {name}: |V/V0 - 1| up to {worst}");
        }
    }
}

/// Under the paper model's smallest held size a blob is refused with a typed error naming the
/// parameter to change, never built to drift; the calibrated model builds and holds it.
#[test]
fn a_paper_blob_smaller_than_it_holds_is_refused_and_calibrated_holds_it() {
    let r = 1e-3;
    let ground = ParrySurface::heightfield(terrain::flat(40.0 * r, 40.0 * r, 0.0).unwrap());
    let rest = Arc::new(RestShape::cap(r, 0.5 * r, 7, 201).unwrap());
    match BlobBuilder::new(rest).build(&ground) {
        Err(BlobError::Param(e)) => assert_eq!(e.key, "model", "{e}"),
        other => panic!("a 1 mm paper blob must be refused naming `model`: {other:?}"),
    }
    let worst = worst_volume(r, FluidParams::preset(Material::Honey), 2.0);
    assert!(worst < 1e-3, "1 mm of honey: |V/V0 - 1| up to {worst}");
}
