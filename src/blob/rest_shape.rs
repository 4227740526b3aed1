//! The inverse setup (§11): from the rest mesh SV to control points P and rest thicknesses CV.
//!
//! The rest mesh sits on a horizontal base plane through its lowest vertex. Each vertex V_i
//! projected straight down onto that plane is its control point P_i, and `CV_i = |V_i - P_i|`
//! is its rest thickness. A mesh whose projection is not one-to-one is not a cap and is
//! refused, with the offending vertices named.
//!
//! A rest shape may also carry a finer surface mesh driven by a coarser control mesh
//! ([`RestShape::from_meshes`], [`RestShape::coarse_cap`]): fewer control points than SV
//! vertices, each SV vertex following the control points of one control triangle by fixed
//! barycentric weights (see [`SurfaceDriver`]).

use super::rest_mesh::{
    boundary_edges, check_cap, check_distinct_projections, footprint_within, frame, locate,
    nearest_neighbour_stats, orient_upwards,
};
use crate::error::{MeshFileError, SetupError};
use crate::math::{Real, Vector, UP};
use std::path::Path;
use std::sync::OnceLock;

/// A blob's rest shape: everything the inverse setup derives once and every blob built from it
/// shares (behind an `Arc`).
///
/// ```
/// use frf::RestShape;
/// let cap = RestShape::cap(1.0, 0.5, 7, 201).unwrap();
/// assert_eq!(cap.len(), 201);
/// assert!((cap.volume() - 1.0).abs() < 0.06); // 2/3 pi R^2 h = 1.047 m^3, less the facets
/// ```
#[derive(Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RestShape {
    vertices: Vec<Vector>,
    base: Vec<Vector>,
    thickness: Vec<Real>,
    triangles: Vec<[u32; 3]>,
    uvs: Option<Vec<[f32; 2]>>,
    boundary: Vec<[u32; 2]>,
    volume: Real,
    min_distance: Real,
    spacing: Real,
    radius: Real,
    #[cfg_attr(feature = "serde", serde(skip))]
    mean_distance: OnceLock<Real>,
    /// The finer SV the control mesh drives, if there is one.
    surface: Option<SurfaceMesh>,
}

/// How one vertex of a finer SV follows the control points: its base point is
/// `sum weights[k] P[points[k]]`, its normal the same blend of the control points' normals.
/// The weights are the barycentric coordinates of the vertex's rest projection in the control
/// triangle under it; a vertex just outside the control footprint (a control rim polygon
/// inscribed in a finer rim) takes the nearest control triangle's coordinates extended past its
/// edge (one weight negative), which still reproduce its rest projection exactly and keep it on
/// any plane the three control points lie on.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SurfaceDriver {
    /// The control triangle's three control points.
    pub points: [u32; 3],
    /// Their weights (summing to 1; dimensionless).
    pub weights: [Real; 3],
    /// How far outside the control footprint the vertex's rest projection lies (0 inside), m.
    pub outside: Real,
}

/// A finer SV than the control mesh, with what the inverse setup derived for it.
#[derive(Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct SurfaceMesh {
    vertices: Vec<Vector>,
    thickness: Vec<Real>,
    triangles: Vec<[u32; 3]>,
    uvs: Option<Vec<[f32; 2]>>,
    boundary: Vec<[u32; 2]>,
    drivers: Vec<SurfaceDriver>,
}

impl RestShape {
    /// The inverse setup of a rest mesh (positions in m, triangles as vertex indices, optional
    /// per-vertex UVs). The mesh may sit anywhere: it is moved so its base plane is y = 0 and
    /// its footprint's centre is at x = z = 0. Triangles may be wound either way, but all the
    /// same way seen from above.
    pub fn from_mesh(
        positions: &[Vector],
        triangles: &[[u32; 3]],
        uvs: Option<Vec<[f32; 2]>>,
    ) -> Result<Self, SetupError> {
        Self::setup(positions, triangles, uvs, frame(positions))
    }

    /// The inverse setup of a rest mesh in the frame whose origin is `centre` (m).
    fn setup(
        positions: &[Vector],
        triangles: &[[u32; 3]],
        uvs: Option<Vec<[f32; 2]>>,
        centre: Vector,
    ) -> Result<Self, SetupError> {
        let n = positions.len();
        if n < 3 || triangles.is_empty() {
            return Err(SetupError::Empty {
                vertices: n,
                triangles: triangles.len(),
            });
        }
        let bad: Vec<usize> = (0..n)
            .filter(|&i| !crate::math::is_finite(positions[i]))
            .collect();
        if !bad.is_empty() {
            return Err(SetupError::NonFinite { vertices: bad });
        }
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&v) = tri.iter().find(|&&v| v as usize >= n) {
                return Err(SetupError::BadIndex {
                    triangle: t,
                    vertex: v,
                    count: n,
                });
            }
        }
        let uvs = uvs.filter(|u| u.len() == n);
        let (mut lo, mut hi) = (
            Vector::splat(Real::INFINITY),
            Vector::splat(-Real::INFINITY),
        );
        for p in positions {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let vertices: Vec<Vector> = positions.iter().map(|p| *p - centre).collect();
        let base: Vec<Vector> = vertices
            .iter()
            .map(|v| Vector::new(v.x, 0.0, v.z))
            .collect();
        let thickness: Vec<Real> = vertices.iter().map(|v| v.y.max(0.0)).collect();
        if thickness.iter().all(|&t| t <= 0.0) {
            return Err(SetupError::Flat);
        }
        let extent = (hi - lo).max_element().max(1e-6);
        check_distinct_projections(&base, 1e-6 * extent)?;
        let triangles = orient_upwards(&vertices, triangles)?;
        let boundary = boundary_edges(&triangles);
        let (min_distance, spacing) = nearest_neighbour_stats(&base);
        let radius = base.iter().map(|p| p.length()).fold(0.0, Real::max);

        let offsets: Vec<Vector> = thickness.iter().map(|&t| t * UP).collect();
        let poly =
            crate::blob::volume::thickness_polynomial(&base, &offsets, &triangles, &boundary);
        let volume = crate::blob::volume::eval(&poly, 1.0) as Real;
        Ok(Self {
            vertices,
            base,
            thickness,
            triangles,
            uvs,
            boundary,
            volume,
            min_distance,
            spacing,
            radius,
            mean_distance: OnceLock::new(),
            surface: None,
        })
    }

    /// The inverse setup of a coarse control mesh driving a finer surface mesh (positions in m,
    /// triangles as vertex indices, optional UVs of the surface mesh): the blob's control
    /// points are the control mesh's, its visible SV the surface mesh's, each SV vertex
    /// following the control triangle under it (see [`SurfaceDriver`]). Both must be caps;
    /// they are moved together so the lower of their base planes is y = 0 and their joint
    /// footprint is centred on the origin. The surface mesh's rest positions give its rest
    /// thicknesses, and the rest volume is the surface mesh's.
    ///
    /// The footprints must match: no surface vertex may lie farther outside the control
    /// footprint, and no control point farther outside the surface footprint, than the
    /// control points' mean spacing ([`SetupError::FootprintMismatch`] names the first
    /// that does). Errors in the surface mesh itself come as [`SetupError::SurfaceMesh`].
    ///
    /// ```
    /// use frf::{generate::cap_mesh, RestShape, Vector};
    /// let to_v = |m: &frf::generate::GeneratedMesh| -> Vec<Vector> {
    ///     m.positions.iter().map(|p| Vector::new(p[0], p[1], p[2])).collect()
    /// };
    /// let (coarse, fine) = (cap_mesh(1.0, 0.5, 4, 61), cap_mesh(1.0, 0.5, 14, 801));
    /// let rest = RestShape::from_meshes(
    ///     &to_v(&coarse), &coarse.triangles, &to_v(&fine), &fine.triangles, Some(fine.uvs),
    /// )
    /// .unwrap();
    /// assert_eq!((rest.len(), rest.surface_len()), (61, 801));
    /// ```
    pub fn from_meshes(
        control_positions: &[Vector],
        control_triangles: &[[u32; 3]],
        surface_positions: &[Vector],
        surface_triangles: &[[u32; 3]],
        surface_uvs: Option<Vec<[f32; 2]>>,
    ) -> Result<Self, SetupError> {
        let all: Vec<Vector> = control_positions
            .iter()
            .chain(surface_positions)
            .copied()
            .filter(|p| crate::math::is_finite(*p))
            .collect();
        let centre = frame(&all);
        let mut rest = Self::setup(control_positions, control_triangles, None, centre)?;
        let fine = Self::setup(surface_positions, surface_triangles, surface_uvs, centre)
            .map_err(|e| SetupError::SurfaceMesh(Box::new(e)))?;
        let limit = rest.spacing;
        let drivers = locate(&fine.base, &rest.base, &rest.triangles);
        footprint_within(&drivers, limit, "surface")?;
        let back = locate(&rest.base, &fine.base, &fine.triangles);
        footprint_within(&back, limit, "control")?;
        rest.volume = fine.volume;
        rest.surface = Some(SurfaceMesh {
            vertices: fine.vertices,
            thickness: fine.thickness,
            triangles: fine.triangles,
            uvs: fine.uvs,
            boundary: fine.boundary,
            drivers,
        });
        Ok(rest)
    }

    /// The inverse setup of the mesh in an OBJ file (every object merged).
    pub fn from_obj(path: &Path) -> Result<Self, MeshFileError> {
        let mesh = crate::io::obj::load_obj_mesh(path)?;
        Self::from_mesh(&mesh.positions, &mesh.triangles, mesh.uvs.clone()).map_err(|source| {
            MeshFileError::Setup {
                file: path.to_path_buf(),
                locations: mesh.locate(&source.vertices()),
                source,
            }
        })
    }

    /// [`RestShape::from_meshes`] of a control mesh and a surface mesh in OBJ files (each
    /// with every object merged; the surface mesh's UVs are kept). An error names the file
    /// whose vertices it names, with their OBJ lines.
    pub fn from_objs(control: &Path, surface: &Path) -> Result<Self, MeshFileError> {
        let c = crate::io::obj::load_obj_mesh(control)?;
        let s = crate::io::obj::load_obj_mesh(surface)?;
        Self::from_meshes(
            &c.positions,
            &c.triangles,
            &s.positions,
            &s.triangles,
            s.uvs.clone(),
        )
        .map_err(|source| {
            let on_surface = matches!(
                source,
                SetupError::SurfaceMesh(_)
                    | SetupError::FootprintMismatch {
                        mesh: "surface",
                        ..
                    }
            );
            let (file, mesh) = if on_surface {
                (surface, &s)
            } else {
                (control, &c)
            };
            MeshFileError::Setup {
                file: file.to_path_buf(),
                locations: mesh.locate(&source.vertices()),
                source,
            }
        })
    }

    /// An ellipsoidal cap of `radius` and `height` m with `rings` rings holding vertex counts
    /// in proportion to their radius, `vertex_count` vertices in all (the seed's `fluido.obj`
    /// is `cap(1.0, 0.5, 7, 201)`). Sizes that make no cap are a [`SetupError::CapSize`].
    pub fn cap(
        radius: Real,
        height: Real,
        rings: usize,
        vertex_count: usize,
    ) -> Result<Self, SetupError> {
        check_cap(radius, height, rings, vertex_count)?;
        let m = crate::generate::cap_mesh(radius, height, rings, vertex_count);
        let pos: Vec<Vector> = m
            .positions
            .iter()
            .map(|p| Vector::new(p[0], p[1], p[2]))
            .collect();
        Self::from_mesh(&pos, &m.triangles, Some(m.uvs))
    }

    /// The cap of [`RestShape::cap`]`(radius, height, rings, vertex_count)` as the visible SV,
    /// driven by the coarser cap of `control_rings` rings and `control_points` points (same
    /// radius and height): the speed knob of fewer control points than SV vertices. The control
    /// rim polygon is inscribed in the finer rim; the SV vertices just outside it follow the
    /// nearest control triangle (see [`SurfaceDriver`]).
    ///
    /// ```
    /// use frf::RestShape;
    /// let rest = RestShape::coarse_cap(1.0, 0.5, 20, 1501, 7, 201).unwrap();
    /// assert_eq!((rest.len(), rest.surface_len()), (201, 1501));
    /// let fine = RestShape::cap(1.0, 0.5, 20, 1501).unwrap();
    /// assert_eq!(rest.volume(), fine.volume()); // the rest volume is the SV's
    /// ```
    pub fn coarse_cap(
        radius: Real,
        height: Real,
        rings: usize,
        vertex_count: usize,
        control_rings: usize,
        control_points: usize,
    ) -> Result<Self, SetupError> {
        let to_v = |m: &crate::generate::GeneratedMesh| -> Vec<Vector> {
            m.positions
                .iter()
                .map(|p| Vector::new(p[0], p[1], p[2]))
                .collect()
        };
        check_cap(radius, height, rings, vertex_count)?;
        check_cap(radius, height, control_rings, control_points)?;
        let fine = crate::generate::cap_mesh(radius, height, rings, vertex_count);
        let coarse = crate::generate::cap_mesh(radius, height, control_rings, control_points);
        Self::from_meshes(
            &to_v(&coarse),
            &coarse.triangles,
            &to_v(&fine),
            &fine.triangles,
            Some(fine.uvs),
        )
    }

    /// Number of control points (= SV vertices, unless a finer surface mesh is driven; see
    /// [`RestShape::surface_len`]).
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a rest shape has at least three vertices.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// The control mesh at rest (SV itself unless a finer surface mesh is driven), base plane
    /// at y = 0, footprint centred on the origin, m.
    pub fn vertices(&self) -> &[Vector] {
        &self.vertices
    }

    /// The rest control points P (the vertices projected onto y = 0), m.
    pub fn base_points(&self) -> &[Vector] {
        &self.base
    }

    /// The rest thicknesses `CV_i`, m (0 on the rim).
    pub fn thickness(&self) -> &[Real] {
        &self.thickness
    }

    /// The control mesh's triangles over the control points, counter-clockwise seen from
    /// above (SV's, unless a finer surface mesh is driven). SC uses them reversed.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The control mesh's per-vertex texture coordinates, if it had them (see
    /// [`RestShape::surface_uvs`] for SV's).
    pub fn uvs(&self) -> Option<&[[f32; 2]]> {
        self.uvs.as_deref()
    }

    /// Number of SV vertices: the surface mesh's, or the control points' without one.
    pub fn surface_len(&self) -> usize {
        self.surface
            .as_ref()
            .map_or(self.vertices.len(), |s| s.vertices.len())
    }

    /// SV at rest (the surface mesh's vertices, or the control mesh's without one), in the
    /// frame of [`RestShape::vertices`], m.
    pub fn surface_vertices(&self) -> &[Vector] {
        self.surface
            .as_ref()
            .map_or(&self.vertices, |s| &s.vertices)
    }

    /// SV's rest thicknesses (the surface mesh's vertex heights above the base plane), m.
    pub fn surface_thickness(&self) -> &[Real] {
        self.surface
            .as_ref()
            .map_or(&self.thickness, |s| &s.thickness)
    }

    /// SV's triangles over its vertices, counter-clockwise seen from above.
    pub fn surface_triangles(&self) -> &[[u32; 3]] {
        self.surface
            .as_ref()
            .map_or(&self.triangles, |s| &s.triangles)
    }

    /// SV's boundary edges (its rim), oriented as in its triangles.
    pub fn surface_boundary(&self) -> &[[u32; 2]] {
        self.surface
            .as_ref()
            .map_or(&self.boundary, |s| &s.boundary)
    }

    /// SV's per-vertex texture coordinates, if its mesh had them.
    pub fn surface_uvs(&self) -> Option<&[[f32; 2]]> {
        match &self.surface {
            Some(s) => s.uvs.as_deref(),
            None => self.uvs.as_deref(),
        }
    }

    /// How each SV vertex follows the control points, when a finer surface mesh is driven by
    /// the control mesh; `None` when SV's vertices are the control points' own.
    pub fn drivers(&self) -> Option<&[SurfaceDriver]> {
        self.surface.as_ref().map(|s| s.drivers.as_slice())
    }

    /// The control mesh's boundary edges (its rim), oriented as in its triangles. Where a rim
    /// vertex has a thickness above zero, a skirt along the rim closes SV and SC.
    pub fn boundary(&self) -> &[[u32; 2]] {
        &self.boundary
    }

    /// The volume enclosed by SV and SC at rest (the surface mesh's, when one is driven), m^3.
    pub fn volume(&self) -> Real {
        self.volume
    }

    /// The smallest distance between two control points at rest (the paper's distance of
    /// maximum repulsion, `d_min`), m.
    pub fn min_distance(&self) -> Real {
        self.min_distance
    }

    /// The mean nearest-neighbour distance between control points at rest, m.
    pub fn spacing(&self) -> Real {
        self.spacing
    }

    /// The footprint's radius at rest (farthest control point from the centre), m.
    pub fn radius(&self) -> Real {
        self.radius
    }

    /// The mean distance over all pairs of control points at rest (the paper's distance of
    /// zero repulsion), m. O(n^2), computed on first use.
    pub fn mean_distance(&self) -> Real {
        *self.mean_distance.get_or_init(|| {
            let n = self.base.len();
            let mut sum = 0.0f64;
            for i in 0..n {
                for j in i + 1..n {
                    sum += self.base[i].distance(self.base[j]) as f64;
                }
            }
            (sum / (n * (n - 1) / 2).max(1) as f64) as Real
        })
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    fn square_cap() -> (Vec<Vector>, Vec<[u32; 3]>) {
        // A pyramid: four rim vertices and an apex.
        let v = vec![
            Vector::new(-1.0, 0.0, -1.0),
            Vector::new(1.0, 0.0, -1.0),
            Vector::new(1.0, 0.0, 1.0),
            Vector::new(-1.0, 0.0, 1.0),
            Vector::new(0.1, 1.0, 0.05),
        ];
        // Counter-clockwise seen from above (+y): normal.y > 0.
        let t = vec![[0, 4, 1], [1, 4, 2], [2, 4, 3], [3, 4, 0]];
        (v, t)
    }

    #[test]
    fn a_pyramid_has_the_pyramid_volume() {
        let (v, t) = square_cap();
        let r = RestShape::from_mesh(&v, &t, None).unwrap();
        assert!((r.volume() - 4.0 / 3.0).abs() < 1e-5, "{}", r.volume());
        assert_eq!(r.boundary().len(), 4);
        assert_eq!(r.thickness()[4], 1.0);
        // Wound the other way, it is flipped and gives the same volume.
        let flipped: Vec<[u32; 3]> = t.iter().map(|t| [t[0], t[2], t[1]]).collect();
        let r2 = RestShape::from_mesh(&v, &flipped, None).unwrap();
        assert_eq!(r.volume(), r2.volume());
    }

    #[test]
    fn a_lifted_rim_is_closed_by_the_skirt() {
        // A box-like cap: a 2 x 2 square whose vertices all sit 0.5 m up, plus one lower vertex
        // in the middle so the base plane is below the rim.
        let v = vec![
            Vector::new(-1.0, 0.5, -1.0),
            Vector::new(1.0, 0.5, -1.0),
            Vector::new(1.0, 0.5, 1.0),
            Vector::new(-1.0, 0.5, 1.0),
            Vector::new(0.1, 0.0, 0.05),
        ];
        let t = vec![[0, 4, 1], [1, 4, 2], [2, 4, 3], [3, 4, 0]];
        let r = RestShape::from_mesh(&v, &t, None).unwrap();
        // A 2x2x0.5 prism less the inverted pyramid of height 0.5: 2 - 4/3 * 0.5.
        assert!(
            (r.volume() - (2.0 - 2.0 / 3.0)).abs() < 1e-5,
            "{}",
            r.volume()
        );
    }

    #[test]
    fn refusals_name_the_vertices() {
        let (mut v, t) = square_cap();
        v[4] = Vector::new(1.0, 1.0, 1.0); // the apex above rim vertex 2
        let e = RestShape::from_mesh(&v, &t, None).unwrap_err();
        assert_eq!(
            e,
            SetupError::CoincidentProjection {
                a: 2,
                b: 4,
                x: 1.0,
                z: 1.0
            }
        );
        assert!(e.to_string().contains("vertices 2 and 4"));

        let (mut v, t) = square_cap();
        v[1].x = Real::NAN;
        assert_eq!(
            RestShape::from_mesh(&v, &t, None).unwrap_err(),
            SetupError::NonFinite { vertices: vec![1] }
        );

        let (v, mut t) = square_cap();
        t[2] = [2, 3, 4]; // wound the other way: folds
        assert!(matches!(
            RestShape::from_mesh(&v, &t, None).unwrap_err(),
            SetupError::Folded { triangle: 2, .. }
        ));

        let (v, _) = square_cap();
        assert!(matches!(
            RestShape::from_mesh(&v, &[], None).unwrap_err(),
            SetupError::Empty { .. }
        ));
        let (v, mut t) = square_cap();
        t[0] = [0, 9, 1];
        assert!(matches!(
            RestShape::from_mesh(&v, &t, None).unwrap_err(),
            SetupError::BadIndex { vertex: 9, .. }
        ));
        let (mut v, t) = square_cap();
        v[4].y = 0.0;
        assert_eq!(
            RestShape::from_mesh(&v, &t, None).unwrap_err(),
            SetupError::Flat
        );
    }

    #[test]
    fn distances_are_measured() {
        let (v, t) = square_cap();
        let r = RestShape::from_mesh(&v, &t, None).unwrap();
        let apex = Vector::new(0.1, 0.0, 0.05);
        let nearest = apex
            .distance(Vector::new(1.0, 0.0, 1.0))
            .min(apex.distance(Vector::new(1.0, 0.0, -1.0)));
        assert!((r.min_distance() - nearest).abs() < 1e-6);
        assert!(r.mean_distance() > r.min_distance());
    }
    /// A point inside a control triangle gets its barycentric weights; one on an edge shared by
    /// two triangles one of them (both give it back); one outside the footprint the nearest triangle's weights
    /// extended past its edge (one negative), which still give back its position, and its
    /// distance outside.
    #[test]
    fn surface_vertices_are_located_in_their_control_triangles() {
        let (v, t) = square_cap();
        let base: Vec<Vector> = v.iter().map(|p| Vector::new(p.x, 0.0, p.z)).collect();
        let tris = orient_upwards(&v, &t).unwrap();
        let q = [
            Vector::new(0.5, 0.0, -0.6),
            Vector::new(0.55, 0.0, -0.475), // halfway from the apex to vertex 1
            Vector::new(0.0, 0.0, -1.25),
        ];
        let d = locate(&q, &base, &tris);
        for (k, (q, d)) in q.iter().zip(&d).enumerate() {
            let w = d.weights;
            let back: Vector = (0..3).map(|j| base[d.points[j] as usize] * w[j]).sum();
            assert!(back.distance(*q) < 1e-6, "{k}: {back:?}");
            assert!((w.iter().sum::<Real>() - 1.0).abs() < 1e-6);
        }
        assert_eq!(d[0].outside, 0.0);
        assert!(d[0].weights.iter().all(|&w| w > 0.0));
        assert_eq!(d[1].outside, 0.0);
        assert!(d[1].points.contains(&1) && d[1].points.contains(&4));
        assert!((d[2].outside - 0.25).abs() < 1e-6, "{}", d[2].outside);
        assert!(d[2].weights.iter().any(|&w| w < 0.0));
    }
}
