//! OBJ meshes in (through tobj) and the visible surface SV out.

use crate::error::MeshFileError;
use crate::math::Vector;
use std::fmt::Write as _;
use std::path::Path;

/// A triangle mesh read from an OBJ file, every object merged into one.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObjMesh {
    /// Vertex positions, m.
    pub positions: Vec<Vector>,
    /// Texture coordinates, one per vertex, when the file has them for every vertex.
    pub uvs: Option<Vec<[f32; 2]>>,
    /// Triangles, indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
    /// For each vertex, its `v` number in the file (1-based, as OBJ counts) and its line.
    pub source: Vec<(usize, usize)>,
}

impl ObjMesh {
    /// " (OBJ vertex 4 on line 7, ...)" for vertices in load order, or "" for none.
    pub fn locate(&self, vertices: &[usize]) -> String {
        let parts: Vec<String> = vertices
            .iter()
            .filter_map(|&v| self.source.get(v))
            .map(|(n, line)| format!("OBJ vertex {n} on line {line}"))
            .collect();
        if parts.is_empty() {
            String::new()
        } else {
            format!(" ({})", parts.join(", "))
        }
    }
}

/// The largest coordinate an OBJ vertex may have, m: squared distances stay well inside
/// `f32`, and a centimetre is still resolved.
pub const MAX_COORDINATE: f32 = 1e6;

/// Where each loaded vertex stands in the file: tobj renumbers vertices in the order faces
/// use them, so the file's `v` lines are matched by their exact coordinates.
fn source_lines(text: &str, positions: &[Vector]) -> Vec<(usize, usize)> {
    let mut by_bits: Vec<([u32; 3], usize, usize)> = Vec::new();
    for (line, l) in text.lines().enumerate() {
        let mut it = l.split_whitespace();
        if it.next() != Some("v") {
            continue;
        }
        let c: Vec<f32> = it.take(3).filter_map(|s| s.parse().ok()).collect();
        if c.len() == 3 {
            let n = by_bits.len() + 1;
            by_bits.push((
                [c[0].to_bits(), c[1].to_bits(), c[2].to_bits()],
                n,
                line + 1,
            ));
        }
    }
    let mut sorted = by_bits.clone();
    sorted.sort_by_key(|e| (e.0, e.1));
    positions
        .iter()
        .map(|p| {
            let key = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
            let i = sorted.partition_point(|e| e.0 < key);
            sorted
                .get(i)
                .filter(|e| e.0 == key)
                .map(|e| (e.1, e.2))
                .unwrap_or((0, 0))
        })
        .collect()
}

/// tobj on text (materials are not wanted: the loader refuses every `mtllib`).
fn parse_obj(text: &str) -> tobj::LoadResult {
    tobj::load_obj_buf(&mut text.as_bytes(), &tobj::GPU_LOAD_OPTIONS, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
}

/// The 1-based line tobj stops at. tobj's errors name no line, but it parses line by line
/// and stops at the first bad one, so the shortest failing prefix ends on it (found by
/// bisection: about log2(lines) parses).
fn failing_line(text: &str) -> Option<usize> {
    let ends: Vec<usize> = text
        .match_indices('\n')
        .map(|(i, _)| i + 1)
        .chain((!text.ends_with('\n')).then_some(text.len()))
        .collect();
    let fails = |k: usize| parse_obj(&text[..ends[k - 1]]).is_err();
    let (mut lo, mut hi) = (1, ends.len());
    if hi == 0 || !fails(hi) {
        return None;
    }
    while lo < hi {
        let mid = (lo + hi) / 2;
        if fails(mid) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    Some(lo)
}

/// Loads every object of an OBJ file as one triangulated mesh (one index per vertex).
///
/// The file may start with a byte-order mark and end its lines in any style; errors name the
/// line at fault. Coordinates must be finite and within [`MAX_COORDINATE`].
pub fn load_obj_mesh(path: &Path) -> Result<ObjMesh, MeshFileError> {
    let load_error = |message: String| MeshFileError::Load {
        file: path.to_path_buf(),
        message,
    };
    let text = crate::io::text::read_text(path).map_err(|e| load_error(e.to_string()))?;
    let (models, _materials) = parse_obj(&text).map_err(|e| {
        load_error(match failing_line(&text) {
            Some(n) => {
                let line = text.lines().nth(n - 1).unwrap_or("");
                format!(
                    "line {n}: {e}: `{}`",
                    crate::io::text::clip(line.trim(), 80)
                )
            }
            None => e.to_string(),
        })
    })?;
    let mut out = ObjMesh::default();
    let mut uvs = Vec::new();
    let mut all_uvs = true;
    for model in &models {
        let m = &model.mesh;
        let base = out.positions.len() as u32;
        out.positions.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| Vector::new(p[0], p[1], p[2])),
        );
        let n = m.positions.len() / 3;
        if m.texcoords.len() == 2 * n {
            uvs.extend(m.texcoords.chunks_exact(2).map(|t| [t[0], t[1]]));
        } else {
            all_uvs = false;
        }
        out.triangles.extend(
            m.indices
                .chunks_exact(3)
                .map(|t| [base + t[0], base + t[1], base + t[2]]),
        );
    }
    if out.triangles.is_empty() {
        return Err(MeshFileError::NoTriangles {
            file: path.to_path_buf(),
        });
    }
    if all_uvs && !uvs.is_empty() {
        out.uvs = Some(uvs);
    }
    out.source = source_lines(&text, &out.positions);
    let bad = out
        .positions
        .iter()
        .position(|p| !p.is_finite() || p.abs().max_element() > MAX_COORDINATE);
    if let Some(v) = bad {
        return Err(load_error(format!(
            "vertex coordinates must be finite and within {MAX_COORDINATE:e} m{}",
            out.locate(&[v])
        )));
    }
    Ok(out)
}

/// Wavefront OBJ text of a triangle mesh (with UVs when given), one object named `name`.
pub fn obj_text(
    name: &str,
    positions: &[Vector],
    uvs: Option<&[[f32; 2]]>,
    triangles: &[[u32; 3]],
) -> String {
    let mut s = String::with_capacity(positions.len() * 40 + triangles.len() * 24);
    let _ = writeln!(s, "# written by the frf crate\no {name}");
    for p in positions {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    if let Some(uvs) = uvs {
        for t in uvs {
            let _ = writeln!(s, "vt {} {}", t[0], t[1]);
        }
    }
    for t in triangles {
        let (a, b, c) = (t[0] + 1, t[1] + 1, t[2] + 1);
        if uvs.is_some() {
            let _ = writeln!(s, "f {a}/{a} {b}/{b} {c}/{c}");
        } else {
            let _ = writeln!(s, "f {a} {b} {c}");
        }
    }
    s
}

/// Writes [`obj_text`] to a file.
pub fn write_obj(
    path: &Path,
    name: &str,
    positions: &[Vector],
    uvs: Option<&[[f32; 2]]>,
    triangles: &[[u32; 3]],
) -> Result<(), MeshFileError> {
    std::fs::write(path, obj_text(name, positions, uvs, triangles)).map_err(|source| {
        MeshFileError::Write {
            file: path.to_path_buf(),
            source,
        }
    })
}
