//! A coarser SC driving a finer SV (`RestShape::coarse_cap`, `RestShape::from_meshes`): the
//! fine surface keeps the rest volume, follows the control points, stays on the ground at its
//! rim, equals the plain blob when the fine mesh is the control mesh, and bad meshes are
//! refused with their vertices named.

use crate::common::*;
use frf::*;
use std::sync::{Arc, OnceLock};

/// The seed's 201 control points (7 rings) driving an 801-vertex SV (14 rings) of the same
/// cap, built once and shared.
fn coarse() -> Arc<RestShape> {
    static REST: OnceLock<Arc<RestShape>> = OnceLock::new();
    REST.get_or_init(|| {
        Arc::new(RestShape::coarse_cap(1.0, 0.5, 14, 801, 7, 201).expect("coarse cap"))
    })
    .clone()
}

/// A blob of `rest` centred above `position` on `ground` (dropped from 3 m above it).
fn blob_of(rest: Arc<RestShape>, ground: &ParrySurface, position: Vector) -> Blob {
    let y = ground_y(ground, position.x, position.z);
    BlobBuilder::new(rest)
        .position(Vector::new(position.x, y + 3.0, position.z))
        .build(ground)
        .expect("blob builds")
}

fn to_v(m: &generate::GeneratedMesh) -> Vec<Vector> {
    m.positions
        .iter()
        .map(|p| Vector::new(p[0], p[1], p[2]))
        .collect()
}

/// The volume correction solves the cubic of the volume over the fine SV, its interpolated
/// base and the skirt on its rim, so with 201 control points driving 801 SV vertices the
/// volume stays at the (fine mesh's) rest volume within 0.1 % after every step (the bound of
/// `volume::volume_stays_at_the_rest_volume_on_every_terrain`) on a 30-degree incline (5 s),
/// in a bowl and over a hump (5 s each), with the scale strictly inside its clamp.
#[test]
fn coarse_sc_keeps_the_rest_volume_on_every_terrain() {
    let rest = coarse();
    assert_eq!((rest.len(), rest.surface_len()), (201, 801));
    let scenes = [
        (
            "incline",
            incline(60.0, 30.0, 0.0),
            Vector::new(-10.0, 0.0, 0.0),
        ),
        (
            "bowl",
            hf(terrain::bowl(16.0, 0.3).expect("bowl")),
            Vector::new(2.0, 0.0, 0.7),
        ),
        (
            "hump",
            hf(terrain::hump(30.0, 0.8, 1.0).expect("hump")),
            Vector::ZERO,
        ),
    ];
    for (name, ground, at) in scenes {
        let blob = blob_of(rest.clone(), &ground, at);
        let mut s = Scene::from_blob(ground, blob);
        let v0 = rest.volume();
        let (mut worst, mut smin, mut smax) = (0.0_f32, Real::INFINITY, 0.0_f32);
        s.run_with(5.0, DT, |b| {
            assert_eq!(b.surface_vertices().len(), 801);
            worst = worst.max((b.volume() / v0 - 1.0).abs());
            smin = smin.min(b.thickness_scale());
            smax = smax.max(b.thickness_scale());
        });
        println!("{name}: worst |V/V0 - 1| = {worst:.2e}, scale in [{smin:.3}, {smax:.3}]");
        assert!(worst < 1e-3, "{name}: volume off by {worst}");
        assert!(smin > 0.05 && smax < 20.0, "{name}: scale clamped");
    }
}

/// The fine SV is the control points' motion, interpolated: down a 30-degree incline (4 s)
/// the fine blob's volume centroid stays within 3 cm of the plain 201-point blob's (the same
/// control points; the two differ only by the finer rest shape; measured 9 mm), the fine rim
/// (rest thickness 0) stays on the plane (affine weights keep it on the control points' plane:
/// within 0.1 mm, measured 2e-6 m), and every fine base point stays within 1 cm of its control
/// triangle (at rest the farthest is the rim's gap between the 7-ring and 14-ring rim
/// polygons, 2 mm; measured 2.8 mm while sliding).
#[test]
fn the_fine_sv_follows_the_coarse_points_down_an_incline() {
    let ground = incline(60.0, 30.0, 0.0);
    let at = Vector::new(-10.0, 0.0, 0.0);
    let rest = coarse();
    let gap = rest
        .drivers()
        .expect("a driven SV")
        .iter()
        .map(|d| d.outside)
        .fold(0.0, Real::max);
    let mut fine = Scene::from_blob(ground.clone(), blob_of(rest.clone(), &ground, at));
    let mut plain = Scene::from_blob(ground.clone(), blob_of(crate::common::rest(), &ground, at));
    let (mut worst_rim, mut worst_far, mut worst_centroid) = (0.0_f32, 0.0_f32, 0.0_f32);
    let rim: Vec<usize> = rest
        .surface_boundary()
        .iter()
        .map(|e| e[0] as usize)
        .collect();
    for _ in 0..240 {
        fine.step(DT);
        plain.step(DT);
        let b = &fine.blob;
        worst_centroid = worst_centroid.max(b.centroid().distance(plain.blob.centroid()));
        for &f in &rim {
            let v = b.surface_vertices()[f];
            worst_rim = worst_rim.max((v.y - ground_y(&ground, v.x, v.z)).abs());
        }
        for (q, d) in b.surface_base().iter().zip(rest.drivers().unwrap()) {
            let [p0, p1, p2] = d.points.map(|i| b.control_points()[i as usize]);
            worst_far = worst_far.max(triangle_distance(*q, p0, p1, p2));
        }
    }
    let moved = fine.moved().x;
    println!(
        "moved {moved:.3} m; centroid gap {worst_centroid:.4} m, rim off the plane \
         {worst_rim:.2e} m, farthest from its triangle {worst_far:.4} m (rest {gap:.4} m)"
    );
    assert!(moved > 0.5, "the fine blob did not slide: {moved} m");
    assert!(
        worst_centroid < 0.03,
        "centroids apart by {worst_centroid} m"
    );
    assert!(
        worst_rim < 1e-4,
        "the fine rim left the ground by {worst_rim} m"
    );
    assert!(
        gap < 5e-3 && worst_far < 0.01,
        "{worst_far} m from its triangle"
    );
}

/// Distance from q to the triangle (a, b, c), m.
fn triangle_distance(q: Vector, a: Vector, b: Vector, c: Vector) -> Real {
    let n = (b - a).cross(c - a).normalize();
    let h = (q - a).dot(n);
    let p = q - n * h;
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|(u, v)| (*v - *u).cross(p - *u).dot(n) >= 0.0);
    let seg = |u: Vector, v: Vector| {
        let t = ((q - u).dot(v - u) / (v - u).length_squared()).clamp(0.0, 1.0);
        q.distance(u + (v - u) * t)
    };
    if inside {
        h.abs()
    } else {
        seg(a, b).min(seg(b, c)).min(seg(c, a))
    }
}

/// A surface mesh identical to the control mesh drives every SV vertex by itself (weight 1):
/// the control points move bitwise as the plain blob's (SV never feeds back into them) and
/// SV, volume and centroid agree within float rounding (the interpolated normal is normalised
/// once more: 1e-5 m, 1e-5 relative; measured 2.5e-7 m) over 2 s on a bumpy slope.
#[test]
fn a_surface_mesh_equal_to_the_control_mesh_gives_the_plain_blob() {
    let m = generate::cap_mesh(1.0, 0.5, 7, 201);
    let v = to_v(&m);
    let plain = Arc::new(RestShape::from_mesh(&v, &m.triangles, Some(m.uvs.clone())).unwrap());
    let both = Arc::new(
        RestShape::from_meshes(&v, &m.triangles, &v, &m.triangles, Some(m.uvs.clone())).unwrap(),
    );
    assert_eq!(plain.volume(), both.volume());
    assert!(both.drivers().unwrap().iter().all(|d| d.outside == 0.0));
    let ground = hf(terrain::heightfield_from_fn(40.0, 40.0, 81, 81, |x, z| {
        -0.5 * x + 0.3 * (0.7 * z).sin()
    })
    .unwrap());
    let mut a = Scene::from_blob(ground.clone(), blob_of(plain, &ground, Vector::ZERO));
    let mut b = Scene::from_blob(ground.clone(), blob_of(both, &ground, Vector::ZERO));
    let mut worst: Real = 0.0;
    for _ in 0..120 {
        a.step(DT);
        b.step(DT);
        assert_eq!(a.blob.control_points(), b.blob.control_points());
        for (x, y) in a
            .blob
            .surface_vertices()
            .iter()
            .zip(b.blob.surface_vertices())
        {
            worst = worst.max(x.distance(*y));
        }
        assert!((a.blob.volume() / b.blob.volume() - 1.0).abs() < 1e-5);
        assert!(a.blob.centroid().distance(b.blob.centroid()) < 1e-5);
    }
    println!("largest SV difference {worst:.2e} m");
    assert!(worst < 1e-5, "SV differs by {worst} m");
}

/// Bad input is refused with typed errors naming the vertex: a surface mesh that is not a
/// cap (two vertices over one base point), a surface mesh wider than the control footprint
/// (by up to 0.5 m, beyond the control points' spacing), a control mesh wider than the surface footprint, and
/// the calibrated model on a driven SV (its shares live on the control mesh).
#[test]
fn bad_surface_meshes_are_refused_naming_vertices() {
    let c = generate::cap_mesh(1.0, 0.5, 7, 201);
    let f = generate::cap_mesh(1.0, 0.5, 14, 801);
    let (cv, mut fv) = (to_v(&c), to_v(&f));
    fv[5] = Vector::new(fv[9].x, fv[5].y, fv[9].z);
    match RestShape::from_meshes(&cv, &c.triangles, &fv, &f.triangles, None) {
        Err(SetupError::SurfaceMesh(e)) => {
            assert_eq!(e.vertices(), vec![5, 9]);
            assert!(e.to_string().contains("vertices 5 and 9"), "{e}");
        }
        other => panic!("expected a surface-mesh error, got {other:?}"),
    }

    let wide = generate::cap_mesh(1.5, 0.5, 14, 801);
    let e =
        RestShape::from_meshes(&cv, &c.triangles, &to_v(&wide), &wide.triangles, None).unwrap_err();
    let SetupError::FootprintMismatch {
        mesh,
        vertex,
        distance,
        limit,
    } = e
    else {
        panic!("expected a footprint mismatch, got {e:?}");
    };
    assert_eq!(mesh, "surface");
    assert!(
        distance > limit && distance <= 0.51,
        "{distance} m, limit {limit} m"
    );
    assert!(e.to_string().contains(&format!("vertex {vertex}")), "{e}");
    // The vertex named lies that far outside the 1 m control footprint.
    let named = wide.positions[vertex];
    let r = (named[0] * named[0] + named[2] * named[2]).sqrt();
    assert!(
        r > 1.0 + limit && (r - 1.0 - distance).abs() < 0.01,
        "radius {r} m"
    );

    let wide_control = generate::cap_mesh(1.5, 0.5, 7, 201);
    let e = RestShape::from_meshes(
        &to_v(&wide_control),
        &wide_control.triangles,
        &to_v(&f),
        &f.triangles,
        None,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            SetupError::FootprintMismatch {
                mesh: "control",
                ..
            }
        ),
        "{e:?}"
    );

    let calibrated = FluidParams {
        model: params::ModelKind::Calibrated,
        ..FluidParams::default()
    };
    let e = BlobBuilder::new(coarse())
        .params(calibrated)
        .build(&flat())
        .unwrap_err();
    assert!(e.to_string().contains("`model`"), "{e}");
}
