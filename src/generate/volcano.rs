//! The demo's volcano terrain (`Data/terreno.obj`): its height profile and its mesh.

use super::{normalize, smoothstep, GeneratedMesh};
use std::f32::consts::TAU;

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
