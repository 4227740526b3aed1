//! Steps 1, 2 and 9: what the ground looks like around a control point.
//!
//! A ring of downward rays (or one ray) is fitted with a least-squares plane, which gives the
//! continuous downhill direction and the normal; the paper's lowest-sample direction and
//! two-sample cross product are kept beside it for the seed-faithful rules.

use crate::ground::surface::{SlidingSurface, SurfaceHit};
use crate::math::{Real, Vector, UP};
use crate::params::{FluidParams, SlopeSampling};

/// What was sampled of the ground under one control point.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Ground {
    /// The fitted plane's unit normal, up (the ray's hit normal with one ray).
    pub plane_normal: Vector,
    /// The paper's `(B - P) x (A - P)` from the first two ring samples, unit.
    pub cross_normal: Vector,
    /// The paper's S = P_min - P towards the lowest sample (zero if none is lower).
    pub lowest: Vector,
}

/// Ray geometry shared by every point of a blob.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Sampler {
    ring: Vec<(Real, Real)>,
    mode: SlopeSampling,
    probe_up: Real,
    probe_len: Real,
    /// The ring's radius, m.
    radius: Real,
    /// Place the ring on the ground's plane where the surface proves there is one
    /// ([`SlidingSurface::planar_below`]) instead of casting it.
    planar: bool,
}

/// How far inside the ray's reach a sample placed on the plane must be, m per metre of ray:
/// near either end the cast could hit or miss by rounding, so there the ray is cast.
const PLANE_GUARD: Real = 2e-4;

impl Sampler {
    pub(crate) fn new(p: &FluidParams) -> Self {
        let n = p.sample_count;
        let ring = (0..n)
            .map(|k| {
                let a = std::f32::consts::TAU * k as Real / n as Real;
                (p.sample_radius * a.cos(), p.sample_radius * a.sin())
            })
            .collect();
        Self {
            ring,
            mode: p.sampling,
            probe_up: p.probe_up,
            probe_len: p.probe_up + p.probe_down,
            radius: p.sample_radius.abs(),
            planar: true,
        }
    }

    /// The same sampler casting every ray of the ring (the planar shortcut off), to compare.
    #[cfg(test)]
    pub(crate) fn casting(mut self) -> Self {
        self.planar = false;
        self
    }

    /// Rays cast per point per sampling.
    pub(crate) fn rays_per_point(&self) -> usize {
        match self.mode {
            SlopeSampling::Ring => self.ring.len(),
            SlopeSampling::SingleRay => 0,
        }
    }

    /// The surface straight below `p` (from `probe_up` above it to `probe_down` below).
    #[inline]
    pub(crate) fn project<S: SlidingSurface + ?Sized>(
        &self,
        surface: &S,
        p: Vector,
    ) -> Option<SurfaceHit> {
        surface.cast_down(p + UP * self.probe_up, self.probe_len)
    }

    /// The sample below `q` on the plane `c` (a hit and its normal) where `q`'s ray surely
    /// reaches it, as the cast would find it (see [`SlidingSurface::planar_below`]); `None`
    /// where that is in doubt (the ray is then cast).
    #[inline]
    fn on_plane(&self, c: &SurfaceHit, q: Vector) -> Option<SurfaceHit> {
        let origin = q + UP * self.probe_up;
        let n = c.normal;
        let y = c.point.y - (n.x * (origin.x - c.point.x) + n.z * (origin.z - c.point.z)) / n.y;
        let toi = origin.y - y;
        // Away from both ends of the ray, where rounding alone could make it miss.
        let guard = PLANE_GUARD * (1.0 + self.probe_len);
        ((guard..=self.probe_len - guard).contains(&toi) && y.is_finite()).then_some(SurfaceHit {
            point: Vector::new(origin.x, y, origin.z),
            normal: n,
        })
    }

    /// Samples the ground around `p`, which lies on the surface with normal `hit_normal`.
    pub(crate) fn sample<S: SlidingSurface + ?Sized>(
        &self,
        surface: &S,
        p: Vector,
        hit_normal: Vector,
    ) -> Ground {
        if self.mode == SlopeSampling::SingleRay || self.ring.is_empty() {
            return Ground {
                plane_normal: hit_normal,
                cross_normal: hit_normal,
                lowest: Vector::ZERO,
            };
        }
        // Least squares y = a dx + b dz + c over P and the ring hits, in P's frame.
        let (mut sxx, mut sxz, mut szz, mut sx, mut sz, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let (mut sxy, mut szy, mut sy) = (0.0, 0.0, 0.0);
        let mut lowest = Vector::ZERO;
        let mut lowest_y = 0.0;
        let mut first_two = [None, None];
        let plane = self
            .planar
            .then(|| surface.planar_below(p + UP * self.probe_up, self.probe_len, self.radius))
            .flatten();
        for (k, &(ox, oz)) in self.ring.iter().enumerate() {
            let q = p + Vector::new(ox, 0.0, oz);
            let hit = plane.and_then(|c| self.on_plane(&c, q));
            let Some(hit) = hit.or_else(|| self.project(surface, q)) else {
                continue;
            };
            let d = hit.point - p;
            if k < 2 {
                first_two[k] = Some(d);
            }
            if d.y < lowest_y {
                lowest_y = d.y;
                lowest = d;
            }
            sxx += d.x * d.x;
            sxz += d.x * d.z;
            szz += d.z * d.z;
            sx += d.x;
            sz += d.z;
            n += 1.0;
            sxy += d.x * d.y;
            szy += d.z * d.y;
            sy += d.y;
        }
        // Cramer's rule on the 3x3 normal equations.
        let det =
            sxx * (szz * n - sz * sz) - sxz * (sxz * n - sz * sx) + sx * (sxz * sz - szz * sx);
        let scale = sxx + szz;
        let plane_normal = if n >= 4.0 && det.abs() > 1e-6 * scale * scale * scale.max(1e-12) {
            let a = (sxy * (szz * n - sz * sz) - sxz * (szy * n - sz * sy)
                + sx * (szy * sz - szz * sy))
                / det;
            let b = (sxx * (szy * n - sy * sz) - sxy * (sxz * n - sz * sx)
                + sx * (sxz * sy - szy * sx))
                / det;
            let nrm = Vector::new(-a, 1.0, -b).normalize_or_zero();
            if crate::math::is_finite(nrm) && nrm != Vector::ZERO {
                nrm
            } else {
                hit_normal
            }
        } else {
            hit_normal
        };
        let cross_normal = match first_two {
            [Some(a), Some(b)] => {
                let c = b.cross(a).normalize_or_zero();
                if c == Vector::ZERO {
                    plane_normal
                } else {
                    c
                }
            }
            _ => plane_normal,
        };
        Ground {
            plane_normal,
            cross_normal,
            lowest,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::surface::ParrySurface;
    use crate::math::Pose;
    use parry3d::shape::{Cuboid, HalfSpace, SharedShape};

    /// A bumpy grid of `n` x `n` cells over 16 m, as a heightfield and as a triangle mesh of
    /// the same triangles.
    fn terrains(n: usize) -> (ParrySurface, ParrySurface) {
        let f = |x: Real, z: Real| (0.7 * x).sin() + 0.3 * (1.3 * z).cos() + 0.05 * x;
        let hf = crate::terrain::heightfield_from_fn(16.0, 16.0, n + 1, n + 1, f).unwrap();
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        let cell = 16.0 / n as Real;
        for i in 0..=n {
            for j in 0..=n {
                let (x, z) = (-8.0 + j as Real * cell, -8.0 + i as Real * cell);
                vertices.push(Vector::new(x, f(x, z), z));
            }
        }
        let at = |i: usize, j: usize| (i * (n + 1) + j) as u32;
        for i in 0..n {
            for j in 0..n {
                triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
        let tm = crate::terrain::trimesh(vertices, triangles).unwrap();
        (ParrySurface::heightfield(hf), ParrySurface::trimesh(tm))
    }

    /// The ground sampled with the ring placed on the proven plane equals the cast ring: the
    /// fitted normal within 1e-5 (as unit vectors: the cast ring's own f32 heights, rounded
    /// by ~1e-7 m over a 0.05 m ring, tilt its fit by ~2e-6), the cross normal of two samples
    /// within 1e-4 (each is ~3e-5 off the plane, on the tilted box), the lowest sample's drop within
    /// 1e-5 m (its direction too, where it is lower than the ring's other samples by more than
    /// that), at 3000 scattered points on a heightfield, the same triangles as a mesh (cells of
    /// 0.5 m, rings of 0.05 to 0.3 m: many rings straddle an edge), a translated cuboid top, a
    /// cuboid tilted 29 degrees and turned, and a tilted half-space; and the shortcut is taken at hundreds of them (a 0.05 m ring fits
    /// inside a 0.5 m cell's triangle about half the time, wider rings rarely).
    #[test]
    fn planar_ring_equals_the_cast_ring() {
        let (hf, tm) = terrains(32);
        let cuboid = ParrySurface::new(
            SharedShape::new(Cuboid::new(Vector::new(6.0, 0.5, 5.0))),
            Pose::from_translation(Vector::new(0.5, -0.5, -0.25)),
        );
        let tilted = ParrySurface::new(
            SharedShape::new(Cuboid::new(Vector::new(6.0, 0.5, 5.0))),
            Pose::from_parts(
                Vector::new(0.3, -0.5, 0.2),
                crate::math::Rotation::from_rotation_y(0.4)
                    * crate::math::Rotation::from_rotation_z(-0.5),
            ),
        );
        let plane = ParrySurface::new(
            SharedShape::new(HalfSpace::new(Vector::new(0.2, 1.0, -0.1).normalize())),
            Pose::IDENTITY,
        );
        for (name, surface) in [
            ("heightfield", hf),
            ("trimesh", tm),
            ("cuboid", cuboid),
            ("tilted cuboid", tilted),
            ("half-space", plane),
        ] {
            let mut planar = 0;
            for k in 0..3000u32 {
                let radius = [0.05, 0.12, 0.3][k as usize % 3];
                let params = FluidParams {
                    sample_radius: radius,
                    ..FluidParams::default()
                };
                let fast = Sampler::new(&params);
                let cast = Sampler::new(&params).casting();
                let fx = ((k as Real) * 0.618_034).fract();
                let fz = ((k as Real) * 0.754_878).fract();
                let q = Vector::new(-7.0 + 14.0 * fx, 3.0, -7.0 + 14.0 * fz);
                let Some(hit) = cast.project(&surface, q) else {
                    continue;
                };
                let p = hit.point;
                if surface
                    .planar_below(p + UP * fast.probe_up, fast.probe_len, radius)
                    .is_some()
                {
                    planar += 1;
                }
                let (a, b) = (
                    fast.sample(&surface, p, hit.normal),
                    cast.sample(&surface, p, hit.normal),
                );
                let near = |u: Vector, v: Vector| (u - v).length() < 1e-5;
                assert!(
                    near(a.plane_normal, b.plane_normal),
                    "{name} {p:?}: {a:?} {b:?}"
                );
                assert!(
                    (a.cross_normal - b.cross_normal).length() < 1e-4,
                    "{name} {p:?}: {a:?} {b:?}"
                );
                assert!(
                    (a.lowest.y - b.lowest.y).abs() < 1e-5,
                    "{name} {p:?}: {a:?} {b:?}"
                );
                if b.lowest.y < -1e-4 && a.lowest.y < -1e-4 {
                    // A tie within rounding may pick another sample of the same height.
                    let ring = cast.ring.iter().map(|&(x, z)| {
                        cast.project(&surface, p + Vector::new(x, 0.0, z))
                            .map_or(0.0, |h| h.point.y - p.y)
                    });
                    let ties = ring.filter(|y| (y - b.lowest.y).abs() < 1e-5).count();
                    assert!(
                        ties > 1 || (a.lowest - b.lowest).length() < 1e-5,
                        "{name} {p:?}: {a:?} {b:?}"
                    );
                }
            }
            eprintln!("{name}: planar at {planar} of 3000 points");
            assert!(
                planar > 300,
                "{name}: the shortcut taken at only {planar} points"
            );
        }
    }
}
