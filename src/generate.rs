//! Procedural mesh generators for the demo assets in `Data/`.
//!
//! Everything here is deterministic and dependency-free: plain `[f32; 3]`,
//! `[f32; 2]` and `[u32; 3]` arrays, no math crate. The generated meshes are
//! written to Wavefront OBJ by [`write_obj`]; the `gen_assets` example
//! (`cargo run --example gen_assets`) uses these functions to (re)build the
//! files in `Data/`.
//!
//! Conventions: Y is up, all lengths are in metres, and a triangle is
//! "counter-clockwise seen from above" when its geometric normal
//! `(b - a) x (c - a)` has a positive Y component.

use std::f32::consts::{PI, TAU};
use std::fmt::Write as _;

/// A triangle mesh with one position, texture coordinate and normal per
/// vertex (all three arrays have the same length and share indices).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GeneratedMesh {
    /// Vertex positions, in metres.
    pub positions: Vec<[f32; 3]>,
    /// Texture coordinates `(u, v)`, one per vertex (dimensionless).
    pub uvs: Vec<[f32; 2]>,
    /// Unit vertex normals, one per vertex.
    pub normals: Vec<[f32; 3]>,
    /// Triangles as 0-based vertex indices, counter-clockwise seen from the
    /// side the surface faces (outside / above; inside for the sky dome).
    pub triangles: Vec<[u32; 3]>,
}

impl GeneratedMesh {
    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    fn push(&mut self, p: [f32; 3], uv: [f32; 2], n: [f32; 3]) -> u32 {
        let index = self.positions.len() as u32;
        self.positions.push(p);
        self.uvs.push(uv);
        self.normals.push(n);
        index
    }
}

fn normalize(v: [f32; 3]) -> [f32; 3] {
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if len > 0.0 {
        [v[0] / len, v[1] / len, v[2] / len]
    } else {
        [0.0, 1.0, 0.0]
    }
}

/// Vertex counts of the rings of [`cap_mesh`], innermost first.
///
/// `vertex_count - 1` vertices (all but the apex) are spread over `rings`
/// rings proportionally to the ring index `k` (uniform point density):
/// ring `k` gets `round(c * k)` with `c = (vertex_count - 1) / (rings (rings + 1) / 2)`,
/// and the outermost ring absorbs the rounding residue so the total is exact.
///
/// # Panics
/// If `rings == 0`, or if some ring would get fewer than 3 vertices
/// (`vertex_count` too small for `rings`).
pub fn cap_ring_counts(rings: usize, vertex_count: usize) -> Vec<usize> {
    assert!(
        cap_fits(rings, vertex_count),
        "cap_mesh: vertex_count {vertex_count} is too small for {rings} rings"
    );
    ring_counts(rings, vertex_count)
}

/// Whether [`cap_ring_counts`] can give `rings` rings of at least 3 vertices from
/// `vertex_count` vertices.
pub fn cap_fits(rings: usize, vertex_count: usize) -> bool {
    rings >= 1 && vertex_count >= 1 && ring_counts(rings, vertex_count).iter().all(|&n| n >= 3)
}

fn ring_counts(rings: usize, vertex_count: usize) -> Vec<usize> {
    assert!(rings >= 1, "cap_mesh needs at least one ring");
    assert!(vertex_count >= 1, "cap_mesh needs at least the apex vertex");
    let rest = (vertex_count - 1) as f64;
    let c = rest / (rings * (rings + 1) / 2) as f64;
    let mut counts: Vec<i64> = (1..=rings).map(|k| (c * k as f64).round() as i64).collect();
    let sum: i64 = counts.iter().sum();
    let residue = rest as i64 - sum;
    *counts.last_mut().expect("rings >= 1") += residue;
    counts.into_iter().map(|n| n.max(0) as usize).collect()
}

/// Angular offset, as a fraction of one angular step, of ring `k` holding `n`
/// vertices: golden-ratio based so neighbouring rings do not line up, then
/// nudged so that no vertex lies on (or within ~0.03 rad of) the X or Z axis.
fn ring_phase(k: usize, n: usize) -> f64 {
    const GOLDEN: f64 = 0.618_033_988_749_895;
    let base = 0.5 * (k % 2) as f64 + 0.25 + GOLDEN * k as f64;
    let axis_clearance = |phase: f64| -> f64 {
        (0..n)
            .map(|j| {
                // distance of the angle to the nearest multiple of pi/2, in radians
                let quarter_turns = 4.0 * (j as f64 + phase) / n as f64;
                (quarter_turns - quarter_turns.round()).abs() * std::f64::consts::FRAC_PI_2
            })
            .fold(f64::INFINITY, f64::min)
    };
    let step_rad = std::f64::consts::TAU / n as f64;
    let wanted = (0.03_f64).min(0.25 * step_rad);
    let mut phase = base.fract();
    for _ in 0..64 {
        if axis_clearance(phase) >= wanted {
            break;
        }
        phase = (phase + 0.0137).fract();
    }
    phase
}

/// An ellipsoidal cap ("polpetta"): the upper half of an ellipsoid with
/// horizontal semi-axis `radius` and vertical semi-axis `height` (metres),
/// `y = height * sqrt(1 - (r / radius)^2)`, base disc at `y = 0`, centred on
/// the origin.
///
/// Vertex layout: vertex 0 is the apex `(0, height, 0)`, followed by `rings`
/// concentric rings at horizontal radius `radius * k / rings`
/// (`k = 1..=rings`, innermost first). The last ring is the rim, at exactly
/// `y = 0`. Ring sizes come from [`cap_ring_counts`] (proportional to `k`, so
/// the point density is roughly uniform); the total is exactly
/// `vertex_count`. Each ring is rotated by a small deterministic offset so
/// neighbouring rings do not line up and no vertex except the apex lies on the
/// X or Z axis; all vertices have distinct `(x, z)` projections.
///
/// Triangulation: a fan from the apex to ring 1, then a "zip" between each
/// pair of consecutive rings. Every triangle is counter-clockwise seen from
/// above and the XZ projection is a valid triangulation of the rim polygon.
/// UVs are planar (`u = 0.5 + x / (2 radius)`, `v = 0.5 + z / (2 radius)`),
/// normals are the ellipsoid's analytic normals (horizontal on the rim).
///
/// For `cap_mesh(1.0, 0.5, 7, 201)` the rings hold 7, 14, 21, 29, 36, 43 and
/// 50 vertices, giving 350 triangles.
///
/// # Panics
/// If `radius` or `height` is not positive, `rings == 0`, or `vertex_count`
/// is too small to give every ring at least 3 vertices.
pub fn cap_mesh(radius: f32, height: f32, rings: usize, vertex_count: usize) -> GeneratedMesh {
    assert!(
        radius > 0.0 && height > 0.0,
        "cap_mesh needs positive radius and height"
    );
    let counts = cap_ring_counts(rings, vertex_count);
    let mut mesh = GeneratedMesh::default();

    let inv_r2 = 1.0 / (radius * radius);
    let inv_h2 = 1.0 / (height * height);
    let ellipsoid_normal = |x: f32, y: f32, z: f32| normalize([x * inv_r2, y * inv_h2, z * inv_r2]);
    let uv = |x: f32, z: f32| [0.5 + x / (2.0 * radius), 0.5 + z / (2.0 * radius)];

    mesh.push([0.0, height, 0.0], uv(0.0, 0.0), [0.0, 1.0, 0.0]);

    // Angle theta grows counter-clockwise seen from above (+Y): x = r cos, z = -r sin.
    // (ring start index, count, phase) for the triangulation below.
    let mut ring_info: Vec<(u32, usize, f64)> = Vec::with_capacity(rings);
    for (ring_index, &n) in counts.iter().enumerate() {
        let k = ring_index + 1;
        let phase = ring_phase(k, n);
        let start = mesh.positions.len() as u32;
        let r = radius * (k as f32 / rings as f32);
        let s = (k as f32 / rings as f32).min(1.0);
        let y = if k == rings {
            0.0
        } else {
            height * (1.0 - s * s).max(0.0).sqrt()
        };
        for j in 0..n {
            let theta = std::f64::consts::TAU * (j as f64 + phase) / n as f64;
            let x = r * theta.cos() as f32;
            let z = -r * theta.sin() as f32;
            mesh.push([x, y, z], uv(x, z), ellipsoid_normal(x, y, z));
        }
        ring_info.push((start, n, phase));
    }

    // Fan from the apex to ring 1 (increasing theta = CCW from above).
    let (start1, n1, _) = ring_info[0];
    for j in 0..n1 {
        let a = start1 + j as u32;
        let b = start1 + ((j + 1) % n1) as u32;
        mesh.triangles.push([0, a, b]);
    }

    // Zip consecutive rings.
    for pair in ring_info.windows(2) {
        let (sa, na, pa) = pair[0];
        let (sb, nb, pb) = pair[1];
        // Unwrapped angle, in turns, of the m-th step on a ring starting at index i0.
        let angle = |i0: usize, m: usize, n: usize, phase: f64| {
            (i0 + m) as f64 / n as f64 + phase / n as f64
        };
        // Start on inner vertex 0 and the outer vertex closest in angle to it.
        let a0_turns = pa / na as f64;
        let j0 = (0..nb)
            .min_by(|&p, &q| {
                let dp = circular_distance(a0_turns, (p as f64 + pb) / nb as f64);
                let dq = circular_distance(a0_turns, (q as f64 + pb) / nb as f64);
                dp.total_cmp(&dq)
            })
            .expect("nb >= 3");
        // Unwrap the outer start angle to within half a turn of the inner one.
        let mut b_offset = 0.0;
        let b0 = angle(j0, 0, nb, pb);
        if b0 - a0_turns > 0.5 {
            b_offset = -1.0;
        } else if a0_turns - b0 > 0.5 {
            b_offset = 1.0;
        }
        let (mut ia, mut jb) = (0usize, 0usize);
        let inner = |m: usize| sa + (m % na) as u32;
        let outer = |m: usize| sb + ((j0 + m) % nb) as u32;
        while ia < na || jb < nb {
            let advance_inner = if ia == na {
                false
            } else if jb == nb {
                true
            } else {
                let next_a = angle(0, ia + 1, na, pa);
                let next_b = angle(j0, jb + 1, nb, pb) + b_offset;
                next_a < next_b
            };
            if advance_inner {
                mesh.triangles.push([inner(ia), outer(jb), inner(ia + 1)]);
                ia += 1;
            } else {
                mesh.triangles.push([inner(ia), outer(jb), outer(jb + 1)]);
                jb += 1;
            }
        }
    }
    mesh
}

/// Distance between two angles given in turns, on the circle (0..=0.5).
fn circular_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(1.0);
    d.min(1.0 - d)
}

fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    let t = ((x - edge0) / (edge1 - edge0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The shape of the demo's volcano (all lengths in metres): a cone with concave flanks and a
/// crater, standing in a shallow ring-shaped moat, on land that rises gently outward from the
/// moat and undulates further out. See [`VolcanoShape::height`] for the profile and
/// [`VolcanoShape::mesh`] for the triangle mesh (`Data/terreno.obj`).
///
/// The moat is what makes the demo end: a mass sliding down the flank runs into ground that
/// flattens and then rises, and there (where the downhill pull drops below what the fluid's
/// adhesion holds) it stops, instead of creeping on over a long, gently sloping plain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VolcanoShape {
    /// Side of the square terrain, m (it spans `[-size/2, size/2]` in X and Z).
    pub size: f32,
    /// Height of the crater rim above the foot, m.
    pub height: f32,
    /// Radius of the crater rim, m.
    pub crater_radius: f32,
    /// Depth of the crater floor below the rim, m.
    pub crater_depth: f32,
    /// Radius of the foot of the flank (the bottom of the moat), m; more than `crater_radius`.
    pub foot_radius: f32,
    /// Width of the moat's level floor, from the foot outwards, m.
    pub moat_floor: f32,
    /// How much the moat's outer side rises, from the floor to the land beyond, m.
    pub moat_rise: f32,
    /// Width of the moat's outer side, from the floor to the level land beyond, m.
    pub moat_width: f32,
}

impl Default for VolcanoShape {
    /// The demo's volcano (`Data/terreno.obj`): 200 m of land, a 30 m cone with an 8 m
    /// crater 6 m deep, its foot 40 m from the centre, in a moat with an 8 m level floor whose
    /// outer side rises 1.5 m over 10 m.
    fn default() -> Self {
        Self {
            size: 200.0,
            height: 30.0,
            crater_radius: 8.0,
            crater_depth: 6.0,
            foot_radius: 40.0,
            moat_floor: 8.0,
            moat_rise: 1.5,
            moat_width: 10.0,
        }
    }
}

impl VolcanoShape {
    /// `b` of the flank profile `(t + b t^2) / (1 + b)`, `t = 1 - s`: the flank is concave,
    /// `1 + 2b` times steeper below the rim than at the foot, where it still has a third of
    /// its mean slope, so a sliding mass keeps its pace down to the foot and stops on the
    /// level moat floor right after it, instead of creeping over ever gentler ground.
    const FLANK_CONCAVITY: f32 = 1.0;
    /// Number of radial gullies around the cone.
    const GULLIES: f32 = 9.0;
    /// Width, as a fraction of the flank, over which the rim is rounded (zero slope at the rim).
    const RIM_ROUNDING: f32 = 0.1;

    /// Height (m) of the terrain at horizontal position `(x, z)` (m).
    ///
    /// With `r` the distance from the axis and `s = (r - crater_radius) / (foot_radius -
    /// crater_radius)` clamped to `[0, 1]` and `t = 1 - s'`, `s'` being `s` with the rim
    /// rounded off (zero slope at the rim): the flank is `height (t + t^2) / 2`, concave, three
    /// times steeper under the rim than at the foot, lightly furrowed by radial gullies; inside
    /// the rim, a flat-bottomed crater `crater_depth` deep, with zero slope at the rim; outside
    /// the foot, the moat's level floor (height 0) for `moat_floor`, then its outer side rising
    /// by `moat_rise` over `moat_width` (a smoothstep, level at both ends), and beyond that the
    /// land undulates by well under a metre, flattening out towards the borders.
    pub fn height(&self, x: f32, z: f32) -> f32 {
        let r = (x * x + z * z).sqrt();
        let (rc, rf) = (
            self.crater_radius,
            self.foot_radius.max(self.crater_radius + 1e-3),
        );
        let s = ((r - rc) / (rf - rc)).clamp(0.0, 1.0);
        let e = Self::RIM_ROUNDING;
        let rounded = ((s * s + e * e).sqrt() - e) / ((1.0 + e * e).sqrt() - e);
        let t = (1.0 - rounded).max(0.0);
        let flank = (t + Self::FLANK_CONCAVITY * t * t) / (1.0 + Self::FLANK_CONCAVITY);
        // Radial gullies on the flanks, faded in away from the crater rim and out at the foot.
        let azimuth = z.atan2(x);
        let gully_weight = smoothstep(rc, 2.5 * rc, r) * flank;
        let gully_phase = Self::GULLIES * azimuth + 0.04 * r;
        let gullies = 1.0 + 0.05 * gully_weight * gully_phase.sin();
        let mountain = self.height * flank * gullies;
        // Crater: smooth dip, flat-bottomed, zero slope at the rim.
        let crater = if rc > 0.0 && r < rc {
            let w = 1.0 - (r / rc) * (r / rc);
            self.crater_depth * w * w
        } else {
            0.0
        };
        // The moat: a level floor, then its outer side rising to the land beyond.
        let outer = rf + self.moat_floor;
        let moat = self.moat_rise * smoothstep(outer, outer + self.moat_width, r);
        // Gentle undulation of the land beyond the moat, fading out at the borders.
        let half = 0.5 * self.size;
        let border = 1.0
            - smoothstep(
                0.35 * self.size,
                0.5 * self.size,
                x.abs().max(z.abs()).min(half),
            );
        let land = smoothstep(
            outer + 0.5 * self.moat_width,
            outer + 1.5 * self.moat_width,
            r,
        ) * (0.4 + 0.6 * border);
        let k = TAU / self.size;
        let undulation = 0.6 * (3.0 * k * x + 0.7).sin() * (2.0 * k * z + 1.3).cos()
            + 0.35 * (5.0 * k * (x + 0.6 * z) + 2.1).sin()
            + 0.2 * (7.0 * k * (0.8 * x - z) + 0.4).cos();
        mountain - crater + moat + land * undulation
    }

    /// The terrain as `cells x cells` quads over `[-size/2, size/2]^2` (X and Z), heights from
    /// [`VolcanoShape::height`].
    ///
    /// Vertex `(i, j)` (i along X, j along Z) has index `i + j * (cells + 1)`; there are
    /// `(cells + 1)^2` vertices and `2 cells^2` triangles, counter-clockwise seen from above.
    /// UVs tile 8 times across the terrain (`u = (x / size + 0.5) * 8`, same for `v` with
    /// `z`), meant for a repeating texture. Normals come from central differences of the
    /// height function.
    ///
    /// # Panics
    /// If `cells == 0` or `size` is not positive.
    pub fn mesh(&self, cells: usize) -> GeneratedMesh {
        assert!(cells >= 1, "VolcanoShape::mesh needs at least one cell");
        assert!(self.size > 0.0, "VolcanoShape::mesh needs a positive size");
        const UV_REPEAT: f32 = 8.0;
        let size = self.size;
        let h = |x: f32, z: f32| self.height(x, z);
        let step = size / cells as f32;
        let eps = 0.5 * step;
        let mut mesh = GeneratedMesh::default();
        for j in 0..=cells {
            for i in 0..=cells {
                let x = -0.5 * size + i as f32 * step;
                let z = -0.5 * size + j as f32 * step;
                let y = h(x, z);
                let dhdx = (h(x + eps, z) - h(x - eps, z)) / (2.0 * eps);
                let dhdz = (h(x, z + eps) - h(x, z - eps)) / (2.0 * eps);
                let n = normalize([-dhdx, 1.0, -dhdz]);
                let uv = [(x / size + 0.5) * UV_REPEAT, (z / size + 0.5) * UV_REPEAT];
                mesh.push([x, y, z], uv, n);
            }
        }
        let row = (cells + 1) as u32;
        for j in 0..cells as u32 {
            for i in 0..cells as u32 {
                let p00 = i + j * row;
                let p10 = p00 + 1;
                let p01 = p00 + row;
                let p11 = p01 + 1;
                mesh.triangles.push([p00, p01, p10]);
                mesh.triangles.push([p10, p01, p11]);
            }
        }
        mesh
    }
}

/// A sky dome: a hemisphere of `radius` metres centred on the origin, seen
/// from INSIDE (triangles counter-clockwise seen from the centre, normals
/// pointing inwards), with a short skirt dipping 0.15 rad below the horizon
/// so no gap shows over an uneven horizon.
///
/// `rings` bands of elevation between horizon and zenith and `segments`
/// columns of azimuth. The seam column is duplicated so `u` runs from 0 to 1;
/// the zenith is one vertex per segment (`u` at the segment centre).
/// UVs: `u = azimuth / (2 pi)`, `v = elevation / (pi / 2)`, so `v = 0` on the
/// horizon (and on the skirt) and `v = 1` at the zenith. In OBJ convention
/// `v = 0` is the bottom row of the image, so a sky texture has its zenith
/// colour on the top row.
///
/// # Panics
/// If `rings == 0`, `segments < 3` or `radius` is not positive.
pub fn sky_dome_mesh(radius: f32, rings: usize, segments: usize) -> GeneratedMesh {
    assert!(
        rings >= 1 && segments >= 3,
        "sky_dome_mesh needs rings >= 1 and segments >= 3"
    );
    assert!(radius > 0.0, "sky_dome_mesh needs a positive radius");
    const SKIRT_ELEVATION: f32 = -0.15;
    let mut mesh = GeneratedMesh::default();
    let columns = segments + 1;
    let add_ring = |mesh: &mut GeneratedMesh, elevation: f32, v: f32| {
        for s in 0..columns {
            let u = s as f32 / segments as f32;
            let azimuth = u * TAU;
            let (se, ce) = elevation.sin_cos();
            let dir = [ce * azimuth.cos(), se, ce * azimuth.sin()];
            let p = [radius * dir[0], radius * dir[1], radius * dir[2]];
            mesh.push(p, [u, v], [-dir[0], -dir[1], -dir[2]]);
        }
    };
    // Ring 0: skirt, ring 1: horizon, rings 2..=rings: up to just below the zenith.
    add_ring(&mut mesh, SKIRT_ELEVATION, 0.0);
    for i in 0..rings {
        let v = i as f32 / rings as f32;
        add_ring(&mut mesh, v * 0.5 * PI, v);
    }
    let ring_rows = rings + 1;
    // Quads between consecutive rings.
    for row in 0..ring_rows - 1 {
        for s in 0..segments {
            let p00 = (row * columns + s) as u32;
            let p01 = p00 + 1; // next azimuth
            let p10 = p00 + columns as u32; // next elevation
            let p11 = p10 + 1;
            mesh.triangles.push([p00, p01, p10]);
            mesh.triangles.push([p01, p11, p10]);
        }
    }
    // Zenith cap: one pole vertex per segment.
    let top_row = ((ring_rows - 1) * columns) as u32;
    for s in 0..segments {
        let u = (s as f32 + 0.5) / segments as f32;
        let pole = mesh.push([0.0, radius, 0.0], [u, 1.0], [0.0, -1.0, 0.0]);
        let a = top_row + s as u32;
        mesh.triangles.push([a, a + 1, pole]);
    }
    mesh
}

fn push_float(out: &mut String, value: f32) {
    // Avoid "-0.000000" for tiny negative values.
    let rounded = (value as f64 * 1e6).round() / 1e6;
    let rounded = if rounded == 0.0 { 0.0 } else { rounded };
    let _ = write!(out, "{rounded:.6}");
}

/// Wavefront OBJ text for `mesh`: a header comment, `mtllib` (when
/// `mtl_file` is given), `o object_name`, then `v`, `vt` and `vn` lines (one
/// per vertex, positions in metres), `usemtl` (when `material` is given) and
/// one `f a/a/a b/b/b c/c/c` line per triangle (1-based, vertex, texture
/// coordinate and normal share the index). Numbers have 6 decimals.
pub fn write_obj(
    mesh: &GeneratedMesh,
    object_name: &str,
    mtl_file: Option<&str>,
    material: Option<&str>,
) -> String {
    let mut out = String::with_capacity(64 * (mesh.positions.len() + mesh.triangles.len()) + 256);
    out.push_str(
        "# Generated by `cargo run --example gen_assets` (frf::generate); do not edit by hand.\n",
    );
    let _ = writeln!(
        out,
        "# {} vertices, {} triangles; units: metres, +Y up",
        mesh.positions.len(),
        mesh.triangles.len()
    );
    if let Some(mtl) = mtl_file {
        let _ = writeln!(out, "mtllib {mtl}");
    }
    let _ = writeln!(out, "o {object_name}");
    let line3 = |out: &mut String, tag: &str, v: &[f32]| {
        out.push_str(tag);
        for &c in v {
            out.push(' ');
            push_float(out, c);
        }
        out.push('\n');
    };
    for p in &mesh.positions {
        line3(&mut out, "v", p);
    }
    for t in &mesh.uvs {
        line3(&mut out, "vt", t);
    }
    for n in &mesh.normals {
        line3(&mut out, "vn", n);
    }
    if let Some(mat) = material {
        let _ = writeln!(out, "usemtl {mat}");
    }
    out.push_str("s 1\n");
    for tri in &mesh.triangles {
        let [a, b, c] = tri.map(|i| i + 1);
        let _ = writeln!(out, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
    }
    out
}

#[cfg(test)]
mod tests {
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
}
