//! Numbers that break: the blob is put back to its last finite state and frozen (like rapier's
//! quarantine), reported, and never spread to its neighbours or its outputs.

use crate::common::*;
use frf::*;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;

/// An adhesion law that works for `good` calls, then returns NaN.
#[derive(Debug)]
struct Breaks {
    good: u32,
    calls: AtomicU32,
    inner: PaperAdhesion,
}

impl AdhesionLaw for Breaks {
    fn hold(&self, pull: Vector) -> Vector {
        self.inner.hold(pull)
    }
    fn integrate(&self, h: Vector, l: Vector, dt: Real) -> Vector {
        if self.calls.fetch_add(1, Ordering::Relaxed) >= self.good {
            Vector::splat(Real::NAN)
        } else {
            self.inner.integrate(h, l, dt)
        }
    }
}

/// A law that breaks in frame 31: the blob freezes at the end of that frame with the state
/// it had before it (finite, the 30th frame's), says why, and further steps do nothing; a
/// second blob stepped against the frozen one's points stays finite and active.
#[test]
fn broken_numbers_freeze_the_blob_and_go_no_further() {
    let ground = incline(60.0, 30.0);
    let law = Arc::new(Breaks {
        good: 30 * 201,
        calls: AtomicU32::new(0),
        inner: PaperAdhesion::from_params(&FluidParams::default()),
    });
    let mut bad = BlobBuilder::new(rest())
        .adhesion_law(law)
        .position(Vector::new(0.0, 50.0, 0.0))
        .build(&ground)
        .unwrap();
    let mut other = blob(&ground, FluidParams::default(), Vector::new(0.0, 0.0, 1.5));
    let (mut pa, mut pb) = (FrfPipeline::new(), FrfPipeline::new());
    let mut before = Vec::new();
    for frame in 1..=60 {
        if frame == 31 {
            before = bad.control_points().to_vec();
        }
        pa.step(&mut bad, &ground, G, DT);
        let (xs, vs) = (bad.control_points().to_vec(), bad.velocities().to_vec());
        pb.step_among(&mut other, &ground, G, DT, &xs, &vs);
        assert_finite(&bad);
        assert_finite(&other);
        assert_eq!(other.status(), &BlobStatus::Active);
    }
    match bad.status() {
        BlobStatus::Frozen { reason, time } => {
            eprintln!("containment: frozen at t = {time:.4} s: {reason}");
            assert!(reason.contains("non-finite"), "{reason}");
            assert!((time - 31.0 / 60.0).abs() < 1e-3, "froze at {time}");
        }
        s => panic!("not frozen: {s:?}"),
    }
    assert_eq!(bad.control_points(), &before[..], "not put back");
    assert!(
        (bad.time() - 31.0 / 60.0).abs() < 1e-5,
        "time {}",
        bad.time()
    );
}

/// A surface whose heights turn non-finite past x = 1 (a corrupt terrain): the blob that slides
/// onto it freezes with its last finite state rather than carrying NaN on.
struct Corrupt(ParrySurface);

impl SlidingSurface for Corrupt {
    fn cast_down(&self, origin: Vector, max_dist: Real) -> Option<SurfaceHit> {
        let hit = self.0.cast_down(origin, max_dist)?;
        if origin.x > 1.0 {
            Some(SurfaceHit {
                point: Vector::new(origin.x, Real::NAN, origin.z),
                normal: hit.normal,
            })
        } else {
            Some(hit)
        }
    }
}

#[test]
fn a_corrupt_surface_freezes_the_blob() {
    let ground = Corrupt(incline(60.0, 30.0));
    let mut b = BlobBuilder::new(rest())
        .position(Vector::new(-2.5, 50.0, 0.0))
        .build(&ground)
        .unwrap();
    let mut pipe = FrfPipeline::new();
    for _ in 0..300 {
        pipe.step(&mut b, &ground, G, DT);
        assert_finite(&b);
    }
    assert!(
        matches!(b.status(), BlobStatus::Frozen { .. }),
        "{:?}",
        b.status()
    );
}

/// Huge values (issue 12): a blob launched at 1e20 m/s has finite velocities whose kinetic
/// energy and speeds overflow f32. The guard catches what the dynamics produce: the blob is
/// frozen with a reason naming the overflow, and every number it reports is finite, its
/// volume not negative.
#[test]
fn huge_velocity_freezes_with_an_overflow_reason() {
    let ground = flat();
    let mut b = BlobBuilder::new(rest())
        .velocity(Vector::new(1e20, 0.0, 0.0))
        .build(&ground)
        .unwrap();
    let mut pipeline = FrfPipeline::new();
    for _ in 0..3 {
        pipeline.step(&mut b, &ground, G, DT);
    }
    match b.status() {
        BlobStatus::Frozen { reason, .. } => assert!(
            reason.contains("overflow") || reason.contains("non-finite"),
            "{reason}"
        ),
        s => panic!("not frozen: {s:?}"),
    }
    assert!(b.kinetic_energy().is_finite(), "{}", b.kinetic_energy());
    assert!(b.max_speed().is_finite(), "{}", b.max_speed());
    assert!(
        b.volume().is_finite() && b.volume() >= 0.0,
        "{}",
        b.volume()
    );
    assert_finite(&b);
}

/// `FluidParams` written as a struct literal bypass the parameter table: a `point_mass` of
/// 3e38 kg is either refused at build with a typed error naming the parameter, or built and
/// then held by the guard: no step ever reports an energy that is not finite, and a blob
/// whose energy overflowed is frozen saying so.
#[test]
fn struct_literal_huge_point_mass_is_refused_or_held() {
    let ground = incline(60.0, 30.0);
    let params = FluidParams {
        point_mass: 3e38,
        ..FluidParams::default()
    };
    let mut b = match BlobBuilder::new(rest()).params(params).build(&ground) {
        Err(e) => return assert!(e.to_string().contains("point_mass"), "{e}"),
        Ok(b) => b,
    };
    let mut pipeline = FrfPipeline::new();
    for _ in 0..120 {
        pipeline.step(&mut b, &ground, G, DT);
        assert!(b.kinetic_energy().is_finite(), "{}", b.kinetic_energy());
        assert!(
            b.volume().is_finite() && b.volume() >= 0.0,
            "{}",
            b.volume()
        );
        assert_finite(&b);
    }
    // Sliding down 30 degrees, 3e38 kg points have an energy past f32: frozen, saying why.
    match b.status() {
        BlobStatus::Frozen { reason, .. } => assert!(reason.contains("overflow"), "{reason}"),
        s => panic!("not frozen: {s:?}"),
    }
}

/// Sizes in the builder (issue 12): a cap whose ring or point count would exhaust memory or
/// time is refused with a typed error at once, and the bounds themselves are accepted.
#[test]
fn cap_sizes_past_the_bounds_are_refused() {
    use frf::blob::MAX_BLOB_POINTS;
    use frf::generate::MAX_CAP_RINGS;
    let start = std::time::Instant::now();
    for (rings, points) in [
        (MAX_CAP_RINGS + 1, MAX_BLOB_POINTS),
        (7, MAX_BLOB_POINTS + 1),
        (usize::MAX, usize::MAX),
        (1 << 40, 201),
    ] {
        assert!(matches!(
            RestShape::cap(1.0, 0.5, rings, points),
            Err(SetupError::CapSize { .. })
        ));
        assert!(RestShape::coarse_cap(1.0, 0.5, rings, points, 7, 201).is_err());
        assert!(RestShape::coarse_cap(1.0, 0.5, 20, 1501, rings, points).is_err());
    }
    // Refused without building anything: well under a second in a debug build.
    assert!(start.elapsed().as_secs_f64() < 1.0);
    assert!(generate::cap_fits(MAX_CAP_RINGS / 2, MAX_BLOB_POINTS));
    // The ring bound is the most rings the point bound fills.
    assert!(generate::cap_fits(MAX_CAP_RINGS, MAX_BLOB_POINTS));
}

/// The one bound on a blob's size holds for a rest shape built from any mesh too: the builder
/// refuses a dome of 317 x 317 = 100 489 vertices (past `MAX_BLOB_POINTS`), naming the rest
/// shape and the bound.
#[test]
fn a_rest_shape_past_the_point_bound_is_refused_at_build() {
    let n = 317usize;
    let at = |i: usize| -1.0 + 2.0 * i as Real / (n - 1) as Real;
    let mut v = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let (x, z) = (at(i), at(j));
            v.push(Vector::new(x, 0.5 * (1.0 - 0.5 * (x * x + z * z)), z));
        }
    }
    let mut t = Vec::new();
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            let k = (i * n + j) as u32;
            let n = n as u32;
            t.extend([[k, k + 1, k + n], [k + 1, k + n + 1, k + n]]);
        }
    }
    let rest = std::sync::Arc::new(RestShape::from_mesh(&v, &t, None).expect("a dome"));
    assert!(rest.len() > frf::blob::MAX_BLOB_POINTS);
    let ground = ParrySurface::heightfield(terrain::flat(20.0, 20.0, 0.0).unwrap());
    let err = BlobBuilder::new(rest)
        .build(&ground)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("rest shape") && err.contains("100000"),
        "{err}"
    );
}
