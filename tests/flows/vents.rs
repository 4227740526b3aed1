//! Vents: the fluid's volume is what the vents gave, to 1e-9 relative, at every frame, for
//! constant rates over four decades and for a schedule; what they gave is the integral of
//! their rate; points are added at the vent as the fluid flows away from it; bad vents are
//! refused with the field named.

use crate::*;
use frf::flow::{Flows, Vent, VentRate};
use frf::{FluidParams, Material, ParrySurface};

fn flat() -> ParrySurface {
    ParrySurface::heightfield(frf::terrain::flat(40.0, 40.0, 0.0).unwrap())
}

fn incline() -> ParrySurface {
    ParrySurface::heightfield(frf::terrain::incline(40.0, 20.0, 0.0).unwrap())
}

/// Runs one vent for `frames` frames of 1/60 s, asserting at every frame that the fluid
/// holds what the vent gave (1e-9 relative) and that the vent gave its rate's integral
/// (1e-12 relative, f64 rounding of the frames' sum). Returns (points at the start, at the
/// end, the fluid volume).
fn check_vent(ground: &ParrySurface, vent: Vent, frames: usize) -> (usize, usize, f64) {
    let rate = vent.volume_rate().clone();
    let mut flows = Flows::new();
    let id = flows.add_vent(vent).unwrap();
    let mut pipeline = FrfPipeline::new();
    let mut first = 0;
    let mut worst: f64 = 0.0;
    run_flows(&mut pipeline, &mut flows, ground, 1.0 / 60.0, frames, |f| {
        let given = f.given_volume();
        let fluid = f.fluid_volume();
        let err = (fluid / given - 1.0).abs();
        worst = worst.max(err);
        assert!(
            err < 1e-9,
            "t = {}: fluid {fluid} m^3, given {given} m^3",
            f.time()
        );
        let want = rate.volume_until(f.time());
        assert!(
            (given / want - 1.0).abs() < 1e-12,
            "given {given}, integral {want}"
        );
        if first == 0 {
            first = f.point_count();
        }
    });
    let blob = flows.blob_of(id).unwrap();
    eprintln!(
        "vent {rate:?}: {first} -> {} points, fluid {:.6e} m^3, worst relative error {worst:.1e}",
        blob.len(),
        flows.fluid_volume()
    );
    (first, blob.len(), flows.fluid_volume())
}

#[test]
fn the_fluid_holds_what_constant_vents_gave_at_every_frame() {
    // Four decades of rate, three materials, flat ground and an incline.
    let cases = [
        (
            flat(),
            Vent::new(Vector::ZERO, 1e-4)
                .material(Material::GoldenSyrup)
                .radius(0.1),
        ),
        (
            flat(),
            Vent::new(Vector::ZERO, 0.01)
                .material(Material::Honey)
                .radius(0.2),
        ),
        (
            incline(),
            Vent::new(Vector::new(-5.0, 3.0, 0.0), 0.05)
                .radius(0.4)
                .spacing(0.1),
        ),
        (
            flat(),
            Vent::new(Vector::ZERO, 1.0)
                .radius(1.0)
                .exit_velocity(Vector::new(1.0, 2.0, 0.0)),
        ),
    ];
    for (k, (ground, vent)) in cases.into_iter().enumerate() {
        let (first, last, fluid) = check_vent(&ground, vent, 300);
        assert!(fluid > 0.0);
        // The fluid flowed away from the vent and points were added there (all but the
        // syrup at 0.1 l/s, whose rim moves less than the 0.6 spacings of a vacant site).
        assert!(last > first || k == 0, "{first} -> {last} points");
    }
}

#[test]
fn the_fluid_holds_what_a_scheduled_vent_gave() {
    // A ramp up, a plateau, a step down, a pause and a restart.
    let schedule = VentRate::Schedule(vec![
        (0.0, 0.0),
        (1.0, 0.02),
        (2.0, 0.02),
        (2.0, 0.005),
        (3.0, 0.005),
        (3.0, 0.0),
        (3.5, 0.0),
        (3.5, 0.01),
    ]);
    let vent = Vent::new(Vector::ZERO, 0.0)
        .rate(schedule)
        .material(Material::Honey)
        .radius(0.2);
    let (_, _, fluid) = check_vent(&flat(), vent, 300);
    // 0.01 (ramp) + 0.02 + 0.005 + 0 + 1.5 * 0.01 = 0.05 m^3 over 5 s.
    assert!((fluid - 0.05).abs() < 1e-6, "{fluid}");
}

#[test]
fn a_schedule_gives_the_integral_of_its_rate() {
    let s = VentRate::Schedule(vec![(1.0, 2.0), (3.0, 4.0), (3.0, 1.0), (5.0, 1.0)]);
    // The rate: 2 until 1 s, 2 -> 4 linearly until 3 s, 1 after.
    assert_eq!(s.at(0.5), 2.0);
    assert_eq!(s.at(2.0), 3.0);
    assert_eq!(s.at(3.0), 1.0);
    assert_eq!(s.at(9.0), 1.0);
    // Closed form: 2 * 1 + (2 + 4) / 2 * 2 + 1 * (t - 3).
    for (t, want) in [(0.5, 1.0), (1.0, 2.0), (2.0, 4.5), (3.0, 8.0), (6.0, 11.0)] {
        assert!(
            (s.volume_until(t) - want).abs() < 1e-12,
            "{t}: {}",
            s.volume_until(t)
        );
    }
    // And against a midpoint sum of the rate.
    let n = 200_000;
    let dt = 6.0 / n as f64;
    let sum: f64 = (0..n).map(|k| s.at((k as f64 + 0.5) * dt) * dt).sum();
    assert!((sum - s.volume_until(6.0)).abs() < 1e-4, "{sum}");
}

#[test]
fn bad_vents_are_refused_naming_the_field() {
    let key = |v: Vent| Flows::new().add_vent(v).unwrap_err().key;
    let at = Vector::ZERO;
    assert_eq!(key(Vent::new(at, -1.0)), "vent.rate");
    assert_eq!(key(Vent::new(at, f64::NAN)), "vent.rate");
    assert_eq!(key(Vent::new(at, 1e9)), "vent.rate");
    assert_eq!(
        key(Vent::new(Vector::new(f32::NAN, 0.0, 0.0), 1.0)),
        "vent.position"
    );
    assert_eq!(key(Vent::new(at, 1.0).radius(0.0)), "vent.radius");
    assert_eq!(
        key(Vent::new(at, 1.0).radius(1.0).spacing(2.0)),
        "vent.spacing"
    );
    assert_eq!(
        key(Vent::new(at, 1.0).radius(1.0).spacing(0.01)),
        "vent.spacing"
    );
    assert_eq!(
        key(Vent::new(at, 1.0).temperature(-5.0)),
        "vent.temperature"
    );
    assert_eq!(
        key(Vent::new(at, 1.0).exit_velocity(Vector::new(0.0, 500.0, 0.0))),
        "vent.velocity"
    );
    let back = VentRate::Schedule(vec![(2.0, 1.0), (1.0, 1.0)]);
    assert_eq!(key(Vent::new(at, 1.0).rate(back)), "vent.schedule");
    assert_eq!(
        key(Vent::new(at, 1.0).rate(VentRate::Schedule(vec![]))),
        "vent.schedule"
    );
    // The paper's model cannot take fluid in: refused, and the reason says why.
    let err = Flows::new()
        .add_vent(Vent::new(at, 1.0).params(FluidParams::default()))
        .unwrap_err();
    assert_eq!(err.key, "model");
    assert!(err.reason.contains("calibrated"), "{}", err.reason);
}

#[test]
fn a_vent_with_no_ground_under_it_gives_nothing() {
    let mut flows = Flows::new();
    flows
        .add_vent(Vent::new(Vector::new(100.0, 0.0, 0.0), 0.1))
        .unwrap();
    let mut pipeline = FrfPipeline::new();
    run_flows(&mut pipeline, &mut flows, &flat(), 1.0 / 60.0, 10, |_| {});
    assert_eq!(flows.given_volume(), 0.0);
    assert_eq!(flows.fluid_volume(), 0.0);
    assert!(flows.blobs().is_empty());
}
