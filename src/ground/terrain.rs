//! Terrain builders: the paper's parametric heightmap, analytic test terrains, and a terrain
//! loaded from OBJ.
//!
//! Heightfields are centred on the origin: x runs over `[-size_x/2, size_x/2]`, z over
//! `[-size_z/2, size_z/2]`, heights are metres. parry's rows run along z, columns along x.

use crate::error::{MeshFileError, TerrainError};
use crate::math::{Real, Vector};
use parry3d::shape::{HeightField, HeightFieldFlags, TriMesh, TriMeshFlags};
use parry3d::utils::Array2;
use std::path::Path;

/// Samples per side used by the analytic builders (`flat`, `incline`, ...).
pub const DEFAULT_SAMPLES: usize = 129;

/// A heightfield of `nx` x `nz` samples over `size_x` x `size_z` metres, height `f(x, z)` m.
pub fn heightfield_from_fn(
    size_x: Real,
    size_z: Real,
    nx: usize,
    nz: usize,
    f: impl Fn(Real, Real) -> Real,
) -> Result<HeightField, TerrainError> {
    let param = |key, value: Real, reason: &str| TerrainError::Param {
        key,
        value: value.to_string(),
        reason: reason.to_string(),
    };
    if !(size_x > 0.0 && size_x.is_finite()) {
        return Err(param("size_x", size_x, "must be > 0"));
    }
    if !(size_z > 0.0 && size_z.is_finite()) {
        return Err(param("size_z", size_z, "must be > 0"));
    }
    if !(2..=8193).contains(&nx) {
        return Err(param("samples_x", nx as Real, "must be in 2 to 8193"));
    }
    if !(2..=8193).contains(&nz) {
        return Err(param("samples_z", nz as Real, "must be in 2 to 8193"));
    }
    let mut data = Vec::with_capacity(nx * nz);
    // Array2 is column-major: data[i + j * nrows], row i along z, column j along x.
    for j in 0..nx {
        let x = -0.5 * size_x + size_x * j as Real / (nx - 1) as Real;
        for i in 0..nz {
            let z = -0.5 * size_z + size_z * i as Real / (nz - 1) as Real;
            let h = f(x, z);
            if !h.is_finite() {
                return Err(TerrainError::NonFinite { row: i, col: j });
            }
            data.push(h);
        }
    }
    let heights = Array2::new(nz, nx, data);
    Ok(HeightField::with_flags(
        heights,
        Vector::new(size_x, 1.0, size_z),
        HeightFieldFlags::FIX_INTERNAL_EDGES,
    ))
}

/// A horizontal plane at height `y` m.
pub fn flat(size_x: Real, size_z: Real, y: Real) -> Result<HeightField, TerrainError> {
    heightfield_from_fn(size_x, size_z, 9, 9, |_, _| y)
}

/// A plane through the origin inclined by `angle_deg` degrees, falling towards the horizontal
/// direction at `fall_deg` degrees from +x towards +z (0: downhill is +x).
pub fn incline(size: Real, angle_deg: Real, fall_deg: Real) -> Result<HeightField, TerrainError> {
    let t = angle_deg.to_radians().tan();
    let (s, c) = fall_deg.to_radians().sin_cos();
    heightfield_from_fn(size, size, 9, 9, move |x, z| -t * (x * c + z * s))
}

/// A paraboloid bowl, lowest (y = 0) at the origin, `y = curvature * r^2 / 2` (curvature 1/m).
pub fn bowl(size: Real, curvature: Real) -> Result<HeightField, TerrainError> {
    heightfield_from_fn(size, size, DEFAULT_SAMPLES, DEFAULT_SAMPLES, move |x, z| {
        0.5 * curvature * (x * x + z * z)
    })
}

/// A Gaussian hump of `height` m and standard width `width` m at the origin, on flat y = 0.
pub fn hump(size: Real, height: Real, width: Real) -> Result<HeightField, TerrainError> {
    heightfield_from_fn(size, size, DEFAULT_SAMPLES, DEFAULT_SAMPLES, move |x, z| {
        height * (-(x * x + z * z) / (2.0 * width * width)).exp()
    })
}

/// How the paper's parametric heightmap combines its X and Z waves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaveCombine {
    /// `h = offset + a_x cos(f_x x + p_x) + a_z cos(f_z z + p_z)`: ridges and valleys.
    Sum,
    /// `h = offset + a_x a_z cos(f_x x + p_x) cos(f_z z + p_z)`: one hill per period, a
    /// volcano-like mountain with half a period over the terrain.
    Product,
}

/// The paper's parametric heightmap (`NJ_OGL_HEIGHTMAP_PARAMETRICA`): a trigonometric formula
/// with amplitude, frequency and phase on both X and Z.
#[derive(Debug, Clone, PartialEq)]
pub struct ParametricHeightmap {
    /// Extent along x, m.
    pub size_x: Real,
    /// Extent along z, m.
    pub size_z: Real,
    /// Samples along x (2 to 8193).
    pub samples_x: usize,
    /// Samples along z (2 to 8193).
    pub samples_z: usize,
    /// Amplitude of the x wave, m (with `Product`, the two amplitudes multiply: m^2 / m).
    pub amplitude_x: Real,
    /// Angular frequency of the x wave, rad/m.
    pub frequency_x: Real,
    /// Phase of the x wave, rad.
    pub phase_x: Real,
    /// Amplitude of the z wave, m (1 with `Product` leaves `amplitude_x` as the height).
    pub amplitude_z: Real,
    /// Angular frequency of the z wave, rad/m.
    pub frequency_z: Real,
    /// Phase of the z wave, rad.
    pub phase_z: Real,
    /// Height added everywhere, m.
    pub offset: Real,
    /// How the waves combine.
    pub combine: WaveCombine,
}

impl Default for ParametricHeightmap {
    /// The paper's volcano: one 30 m hill over a 200 m square, half a period each way.
    fn default() -> Self {
        let f = std::f32::consts::PI / 200.0;
        Self {
            size_x: 200.0,
            size_z: 200.0,
            samples_x: 129,
            samples_z: 129,
            amplitude_x: 30.0,
            frequency_x: f,
            phase_x: 0.0,
            amplitude_z: 1.0,
            frequency_z: f,
            phase_z: 0.0,
            offset: 0.0,
            combine: WaveCombine::Product,
        }
    }
}

impl ParametricHeightmap {
    /// The height at (x, z), m.
    pub fn height(&self, x: Real, z: Real) -> Real {
        let wx = (self.frequency_x * x + self.phase_x).cos();
        let wz = (self.frequency_z * z + self.phase_z).cos();
        self.offset
            + match self.combine {
                WaveCombine::Sum => self.amplitude_x * wx + self.amplitude_z * wz,
                WaveCombine::Product => self.amplitude_x * self.amplitude_z * wx * wz,
            }
    }

    /// Builds the heightfield.
    pub fn build(&self) -> Result<HeightField, TerrainError> {
        heightfield_from_fn(
            self.size_x,
            self.size_z,
            self.samples_x,
            self.samples_z,
            |x, z| self.height(x, z),
        )
    }
}

/// A triangle-mesh terrain from vertices and triangles.
pub fn trimesh(vertices: Vec<Vector>, triangles: Vec<[u32; 3]>) -> Result<TriMesh, TerrainError> {
    if let Some(i) = vertices.iter().position(|v| !crate::math::is_finite(*v)) {
        return Err(TerrainError::Mesh(format!("vertex {i} is not finite")));
    }
    TriMesh::with_flags(vertices, triangles, TriMeshFlags::FIX_INTERNAL_EDGES)
        .map_err(|e| TerrainError::Mesh(e.to_string()))
}

/// A triangle-mesh terrain loaded from an OBJ file (every object in it, merged).
pub fn trimesh_from_obj(path: &Path) -> Result<TriMesh, MeshFileError> {
    let mesh = crate::io::obj::load_obj_mesh(path)?;
    trimesh(mesh.positions, mesh.triangles).map_err(|e| MeshFileError::Terrain {
        file: path.to_path_buf(),
        message: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::surface::{ParrySurface, SlidingSurface};

    #[test]
    fn incline_falls_towards_its_fall_direction() {
        let s = ParrySurface::heightfield(incline(40.0, 30.0, 90.0).unwrap());
        let a = s.cast_down(Vector::new(0.3, 20.0, 0.0), 50.0).unwrap();
        let b = s.cast_down(Vector::new(0.3, 20.0, 1.0), 50.0).unwrap();
        let drop = a.point.y - b.point.y;
        assert!(
            (drop - 30f32.to_radians().tan()).abs() < 1e-4,
            "drop {drop}"
        );
        assert!(a.normal.z > 0.49 && a.normal.y > 0.86, "{:?}", a.normal);
    }

    #[test]
    fn parametric_default_is_a_hill_at_the_origin() {
        let p = ParametricHeightmap::default();
        assert!((p.height(0.0, 0.0) - 30.0).abs() < 1e-4);
        assert!(p.height(100.0, 0.0).abs() < 1e-3);
        let s = ParrySurface::heightfield(p.build().unwrap());
        let top = s.cast_down(Vector::new(0.0, 100.0, 0.0), 200.0).unwrap();
        assert!((top.point.y - 30.0).abs() < 0.05);
    }

    #[test]
    fn bad_sizes_are_named() {
        let e = heightfield_from_fn(0.0, 1.0, 3, 3, |_, _| 0.0).unwrap_err();
        assert!(e.to_string().contains("size_x"));
        let e = heightfield_from_fn(1.0, 1.0, 1, 3, |_, _| 0.0).unwrap_err();
        assert!(e.to_string().contains("samples_x"));
        let e = heightfield_from_fn(1.0, 1.0, 3, 3, |_, _| Real::NAN).unwrap_err();
        assert!(matches!(e, TerrainError::NonFinite { .. }));
    }
}
