//! The generators' meshes: sizes, orientation, normals and the OBJ text.

use super::*;
use std::collections::HashMap;

/// Y component of `(b - a) x (c - a)`: twice the signed area of the XZ
/// projection, positive when CCW seen from above (+Y).
fn up_cross(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> f64 {
    let (e1x, e1z) = ((b[0] - a[0]) as f64, (b[2] - a[2]) as f64);
    let (e2x, e2z) = ((c[0] - a[0]) as f64, (c[2] - a[2]) as f64);
    e1z * e2x - e1x * e2z
}

fn cross(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> [f64; 3] {
    let e1 = [
        (b[0] - a[0]) as f64,
        (b[1] - a[1]) as f64,
        (b[2] - a[2]) as f64,
    ];
    let e2 = [
        (c[0] - a[0]) as f64,
        (c[1] - a[1]) as f64,
        (c[2] - a[2]) as f64,
    ];
    [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ]
}

fn edge_uses(mesh: &GeneratedMesh) -> HashMap<(u32, u32), usize> {
    let mut uses = HashMap::new();
    for t in &mesh.triangles {
        for e in 0..3 {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            *uses.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    uses
}

#[test]
fn ring_counts_for_the_default_cap() {
    assert_eq!(cap_ring_counts(7, 201), vec![7, 14, 21, 29, 36, 43, 50]);
}

#[test]
fn cap_mesh_is_a_valid_disc_triangulation() {
    let radius = 1.0;
    let mesh = cap_mesh(radius, 0.5, 7, 201);
    assert_eq!(mesh.vertex_count(), 201);
    assert_eq!(mesh.uvs.len(), 201);
    assert_eq!(mesh.normals.len(), 201);
    assert_eq!(mesh.positions[0], [0.0, 0.5, 0.0]);
    // Euler: a disc with V vertices and B boundary vertices has 2V - B - 2 triangles.
    assert_eq!(mesh.triangle_count(), 2 * 201 - 50 - 2);

    // Rim: the last 50 vertices, at y == 0 exactly, and only those.
    let rim: Vec<usize> = (0..mesh.vertex_count())
        .filter(|&i| mesh.positions[i][1] == 0.0)
        .collect();
    assert_eq!(rim.len(), 50);
    assert_eq!(rim, (151..201).collect::<Vec<_>>());
    for &i in &rim {
        let p = mesh.positions[i];
        let r = (p[0] * p[0] + p[2] * p[2]).sqrt();
        assert!((r - radius).abs() < 1e-5);
    }

    // All triangles CCW seen from above, none degenerate.
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        assert!(
            up_cross(a, b, c) > 1e-6,
            "triangle {t:?} is not CCW from above"
        );
        assert!(cross(a, b, c)[1] > 0.0);
    }

    // Distinct projections, nothing on the axes except the apex.
    for i in 0..mesh.vertex_count() {
        let p = mesh.positions[i];
        if i > 0 {
            assert!(
                p[0].abs() > 1e-4 && p[2].abs() > 1e-4,
                "vertex {i} {p:?} lies on an axis"
            );
        }
        for q in &mesh.positions[i + 1..] {
            let d = ((p[0] - q[0]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
            assert!(
                d > 1e-4,
                "vertices {p:?} and {q:?} share their XZ projection"
            );
        }
    }

    // Projected areas add up to the rim polygon's area: no overlap, no hole.
    let triangles_area: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            0.5 * up_cross(a, b, c)
        })
        .sum();
    let rim_area: f64 = 0.5
        * (0..rim.len())
            .map(|k| {
                let p = mesh.positions[rim[k]];
                let q = mesh.positions[rim[(k + 1) % rim.len()]];
                // Signed area with the same (CCW-from-above) sign convention as up_cross.
                (p[2] as f64) * (q[0] as f64) - (p[0] as f64) * (q[2] as f64)
            })
            .sum::<f64>();
    assert!(rim_area > 3.0, "rim polygon area {rim_area}");
    assert!(
        (triangles_area - rim_area).abs() < 1e-4,
        "triangles cover {triangles_area}, rim polygon is {rim_area}"
    );

    // Boundary edges (used by one triangle) are exactly the 50 rim edges; others are shared by two.
    let uses = edge_uses(&mesh);
    assert!(uses.values().all(|&n| n == 1 || n == 2));
    let mut boundary: Vec<(u32, u32)> = uses
        .iter()
        .filter(|(_, &n)| n == 1)
        .map(|(&e, _)| e)
        .collect();
    boundary.sort_unstable();
    let mut rim_edges: Vec<(u32, u32)> = (0..50u32)
        .map(|k| {
            let (a, b) = (151 + k, 151 + (k + 1) % 50);
            (a.min(b), a.max(b))
        })
        .collect();
    rim_edges.sort_unstable();
    assert_eq!(boundary, rim_edges);

    // Surface: apex on top, points on the ellipsoid, normals outward and unit length.
    for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
        let f = (p[0] * p[0] + p[2] * p[2]) / (radius * radius) + p[1] * p[1] / 0.25;
        assert!((f - 1.0).abs() < 1e-4, "{p:?} is off the ellipsoid");
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-5);
        assert!(n[0] * p[0] + n[1] * p[1] + n[2] * p[2] > 0.0);
    }
    for (p, uv) in mesh.positions.iter().zip(&mesh.uvs) {
        assert!((uv[0] - (0.5 + p[0] / 2.0)).abs() < 1e-6);
        assert!((uv[1] - (0.5 + p[2] / 2.0)).abs() < 1e-6);
        assert!((0.0..=1.0).contains(&uv[0]) && (0.0..=1.0).contains(&uv[1]));
    }
}

#[test]
fn cap_mesh_other_parameters_stay_valid() {
    for &(rings, count) in &[(1usize, 9usize), (3, 40), (5, 120), (10, 600), (12, 1000)] {
        let mesh = cap_mesh(0.3, 0.1, rings, count);
        assert_eq!(mesh.vertex_count(), count);
        let counts = cap_ring_counts(rings, count);
        let outer = *counts.last().unwrap();
        assert_eq!(mesh.triangle_count(), 2 * count - outer - 2);
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            assert!(
                up_cross(a, b, c) > 0.0,
                "rings {rings} count {count}: {t:?}"
            );
        }
        let boundary = edge_uses(&mesh).values().filter(|&&n| n == 1).count();
        assert_eq!(boundary, outer);
        for p in &mesh.positions[1..] {
            assert!(p[0].abs() > 1e-5 && p[2].abs() > 1e-5);
        }
    }
}

/// The demo's volcano: crater floor and rim where asked, a flank falling monotonically
/// from the rim to the foot and still sloping there (at least 10 degrees, so a mass keeps
/// its pace down to it), a level moat floor (slope 0) just beyond the foot, an outer side
/// that rises, flat-ish borders, and a mesh facing up.
#[test]
fn volcano_mesh_shape() {
    let v = VolcanoShape::default();
    let cells = 64;
    let mesh = v.mesh(cells);
    assert_eq!(mesh.vertex_count(), (cells + 1) * (cells + 1));
    assert_eq!(mesh.triangle_count(), 2 * cells * cells);
    let max_y = mesh.positions.iter().map(|p| p[1]).fold(f32::MIN, f32::max);
    let centre = v.height(0.0, 0.0);
    assert!(
        (centre - (v.height - v.crater_depth)).abs() < 1e-3,
        "crater floor at {centre}"
    );
    // The highest point is the crater rim, about `height`, above the crater floor.
    assert!(max_y <= v.height + 0.5, "max height {max_y}");
    assert!(max_y > v.height - v.crater_depth, "max height {max_y}");
    let rim = v.height(v.crater_radius, 0.0);
    assert!((rim - v.height).abs() < 0.1, "crater rim at {rim}");
    // Along a ray between gullies: down all the way to the foot, sloping at the foot.
    let along = |r: f32| v.height(r * 0.3f32.cos(), r * 0.3f32.sin());
    let mut last = along(v.crater_radius + 0.5);
    let mut r = v.crater_radius + 1.0;
    while r <= v.foot_radius {
        let h = along(r);
        assert!(h < last, "the flank rises at r = {r}: {h} after {last}");
        last = h;
        r += 0.5;
    }
    let foot_slope = (along(v.foot_radius - 0.5) - along(v.foot_radius)) / 0.5;
    assert!(
        foot_slope > 10f32.to_radians().tan(),
        "foot slope {foot_slope}"
    );
    for d in [0.1, 2.0, 4.0, v.moat_floor - 0.1] {
        let h = along(v.foot_radius + d);
        assert!(h.abs() < 1e-4, "moat floor at {d} m beyond the foot: {h}");
    }
    let outer = along(v.foot_radius + v.moat_floor + v.moat_width);
    assert!(
        (outer - v.moat_rise).abs() < 0.5,
        "outer side tops at {outer}"
    );
    // Flat-ish borders.
    for p in &mesh.positions {
        if p[0].abs() >= 0.5 * v.size - 1e-3 || p[2].abs() >= 0.5 * v.size - 1e-3 {
            assert!(p[1].abs() < 3.0, "border vertex {p:?} is not flat-ish");
        }
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        assert!(cross(a, b, c)[1] > 0.0);
    }
    assert!(mesh.normals.iter().all(|n| n[1] > 0.0));
}

#[test]
fn sky_dome_faces_inwards() {
    let mesh = sky_dome_mesh(500.0, 16, 48);
    assert_eq!(mesh.vertex_count(), 17 * 49 + 48);
    assert_eq!(mesh.triangle_count(), 2 * 16 * 48 + 48);
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let n = cross(a, b, c);
        let centroid = [
            (a[0] + b[0] + c[0]) as f64 / 3.0,
            (a[1] + b[1] + c[1]) as f64 / 3.0,
            (a[2] + b[2] + c[2]) as f64 / 3.0,
        ];
        let facing = n[0] * centroid[0] + n[1] * centroid[1] + n[2] * centroid[2];
        assert!(facing < 0.0, "triangle {t:?} does not face the centre");
    }
    for (p, uv) in mesh.positions.iter().zip(&mesh.uvs) {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!((r - 500.0).abs() < 1e-2);
        assert!((0.0..=1.0).contains(&uv[0]) && (0.0..=1.0).contains(&uv[1]));
        if p[1] >= 0.0 {
            let elevation = (p[1] / r).asin();
            assert!((uv[1] - elevation / (0.5 * PI)).abs() < 1e-4);
        }
    }
}

#[test]
fn write_obj_round_trips() {
    let mesh = cap_mesh(1.0, 0.5, 7, 201);
    let text = write_obj(&mesh, "fluido", Some("fluido.mtl"), Some("lava"));
    assert!(text.starts_with("# Generated by `cargo run --example gen_assets`"));
    assert!(text.contains("\nmtllib fluido.mtl\n"));
    assert!(text.contains("\nusemtl lava\n"));
    assert!(!text.contains("-0.000000"));
    let count = |prefix: &str| text.lines().filter(|l| l.starts_with(prefix)).count();
    assert_eq!(count("v "), 201);
    assert_eq!(count("vt "), 201);
    assert_eq!(count("vn "), 201);
    assert_eq!(count("f "), mesh.triangle_count());

    let (models, _) = tobj::load_obj_buf(
        &mut text.as_bytes(),
        &tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ..Default::default()
        },
        |_| Err(tobj::LoadError::OpenFileFailed),
    )
    .expect("generated OBJ parses");
    assert_eq!(models.len(), 1);
    let m = &models[0].mesh;
    assert_eq!(models[0].name, "fluido");
    assert_eq!(m.positions.len(), 3 * 201);
    assert_eq!(m.indices.len(), 3 * mesh.triangle_count());
    // tobj renumbers vertices in order of first use: compare through the faces.
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for (corner, &v) in tri.iter().enumerate() {
            let parsed = m.indices[3 * t + corner] as usize;
            for c in 0..3 {
                let expected = mesh.positions[v as usize][c];
                assert!((m.positions[3 * parsed + c] - expected).abs() < 1e-5);
            }
        }
    }

    let plain = write_obj(&sky_dome_mesh(10.0, 2, 3), "sky", None, None);
    assert!(!plain.contains("mtllib") && !plain.contains("usemtl"));
}
