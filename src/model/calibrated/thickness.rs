//! The local thickness h of the fluid at each control point, from the points' fixed volume
//! shares: a kernel estimate, Shepard-normalised, with a support radius recomputed every step.
//!
//! Each point i carries a volume `v_i` (m^3). With the 2D Wendland C2 kernel `W(r, H)`
//! (support radius H, unit integral over the plane), distances measured in 3D (so on a slope
//! they are distances in the surface and h is the thickness normal to it):
//!
//! - the raw estimate `h*_i = sum_j v_j W(r_ij, H)` (volume per area);
//! - the Shepard sum `S_i = sum_j (v_j / h*_j) W(r_ij, H)`, the kernel's partition of unity
//!   (1 inside the fluid, less at the rim where half the kernel is empty);
//! - the thickness `h_i = h*_i / S_i`. Without the normalisation the rim is half as thick as
//!   it should be, rim points lag, rings merge and triangles fold (the model page's prototype);
//! - the surface gradient `grad h*_i = sum_j v_j grad_i W(r_ij, H)`: the gradient of the
//!   smoothed thickness, and the symmetric SPH pressure force of a shallow layer (for the
//!   depth-integrated pressure `p = g h^2 / 2`, `p_i/h_i^2 + p_j/h_j^2 = g`), so it is
//!   antisymmetric between pairs and keeps the points evenly spaced;
//! - the support radius `H = 3 sqrt(median(v_i / h_i))`: three times the typical spacing
//!   (about 28 neighbours), recomputed every step as the fluid spreads. A radius frozen at
//!   setup over-estimates the thickness of a spread blob by 70-170 % (the prototype).

use super::neighbours::Pair;
use crate::math::{Real, Vector};

/// The support radius over the typical spacing `sqrt(v/h)`.
pub(crate) const SUPPORT_OVER_SPACING: Real = 3.0;

/// The 2D Wendland C2 kernel's normalisation, `7 / pi`, over `H^2`.
const NORM: Real = 7.0 / std::f32::consts::PI;

/// `W(r, H) = 7 / (pi H^2) (1 - q)^4 (1 + 4 q)`, `q = r / H < 1`.
#[inline]
pub(crate) fn wendland(r: Real, support: Real) -> Real {
    let q = r / support;
    if q >= 1.0 {
        return 0.0;
    }
    let a = 1.0 - q;
    NORM / (support * support) * a * a * a * a * (1.0 + 4.0 * q)
}

/// `dW/dr / r`, 1/m^4 (so `grad_i W_ij = (dW/dr / r) (P_i - P_j)`): `-20 q (1 - q)^3 / H`
/// times the normalisation, divided by r.
#[inline]
pub(crate) fn wendland_slope_over_r(r: Real, support: Real) -> Real {
    let q = r / support;
    if q >= 1.0 {
        return 0.0;
    }
    let a = 1.0 - q;
    // d/dq [(1-q)^4 (1+4q)] = -20 q (1-q)^3, and q / r = 1 / H.
    -20.0 * NORM / (support * support * support * support) * a * a * a
}

/// `H = 3 sqrt(median(v_i / h_i))`, m, from the last thicknesses; `scratch` is reused.
pub(crate) fn support_radius(shares: &[Real], thickness: &[Real], scratch: &mut Vec<Real>) -> Real {
    scratch.clear();
    scratch.extend(
        shares
            .iter()
            .zip(thickness)
            .filter(|(v, h)| **v > 0.0 && **h > 0.0)
            .map(|(v, h)| v / h),
    );
    if scratch.is_empty() {
        return 0.0;
    }
    let mid = scratch.len() / 2;
    let (_, median, _) = scratch.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    SUPPORT_OVER_SPACING * median.sqrt()
}

/// The kernel estimates at every point, over the pairs closer than `support`.
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Estimate {
    /// `h*_i`, m.
    pub raw: Vec<Real>,
    /// `h_i = h*_i / S_i`, m.
    pub thickness: Vec<Real>,
    /// `grad h*_i` (3D, not yet projected on the ground's tangent plane), unitless.
    pub gradient: Vec<Vector>,
    shepard: Vec<Real>,
    /// `W(r, H)` of each pair, in the pairs' order.
    pub weights: Vec<Real>,
}

impl Estimate {
    /// Fills every estimate from the shares, the pairs and the support radius.
    pub(crate) fn compute(&mut self, shares: &[Real], pairs: &[Pair], support: Real) {
        let n = shares.len();
        let w0 = wendland(0.0, support);
        self.raw.clear();
        self.raw.extend(shares.iter().map(|v| v * w0));
        self.gradient.clear();
        self.gradient.resize(n, Vector::ZERO);
        self.weights.clear();
        for p in pairs {
            let (i, j) = (p.i as usize, p.j as usize);
            let w = wendland(p.r, support);
            self.weights.push(w);
            self.raw[i] += shares[j] * w;
            self.raw[j] += shares[i] * w;
            let s = wendland_slope_over_r(p.r, support);
            self.gradient[i] += p.d * (shares[j] * s);
            self.gradient[j] -= p.d * (shares[i] * s);
        }
        self.shepard.clear();
        self.shepard
            .extend(
                shares
                    .iter()
                    .zip(&self.raw)
                    .map(|(v, h)| if *h > 0.0 { v / h * w0 } else { 0.0 }),
            );
        for (p, &w) in pairs.iter().zip(&self.weights) {
            let (i, j) = (p.i as usize, p.j as usize);
            if self.raw[j] > 0.0 {
                self.shepard[i] += shares[j] / self.raw[j] * w;
            }
            if self.raw[i] > 0.0 {
                self.shepard[j] += shares[i] / self.raw[i] * w;
            }
        }
        self.thickness.clear();
        self.thickness
            .extend(
                self.raw
                    .iter()
                    .zip(&self.shepard)
                    .map(|(h, s)| if *s > 0.0 { h / s } else { *h }),
            );
    }
}

#[cfg(test)]
mod tests {
    use super::super::neighbours::Grid;
    use super::*;

    #[test]
    fn the_kernel_has_unit_integral_and_its_slope_is_its_derivative() {
        let h = 0.8;
        let n = 4000;
        let dr = h / n as Real;
        let integral: Real = (0..n)
            .map(|k| {
                let r = (k as Real + 0.5) * dr;
                wendland(r, h) * std::f32::consts::TAU * r * dr
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-3, "{integral}");
        for r in [0.1, 0.3, 0.5, 0.7] {
            let e = 1e-3;
            let fd = (wendland(r + e, h) - wendland(r - e, h)) / (2.0 * e);
            let s = wendland_slope_over_r(r, h) * r;
            assert!(
                (fd - s).abs() < 1e-2 * s.abs().max(1e-3),
                "{r}: {fd} vs {s}"
            );
        }
    }

    /// A uniform sheet of thickness 0.3 m on a square lattice: h is 0.3 inside; at the edges
    /// the raw estimate falls to three quarters of it (a half at the corners), the
    /// Shepard-normalised one to about 0.82.
    #[test]
    fn a_uniform_sheet_has_uniform_thickness_to_its_edges() {
        let (s, h0, m) = (0.1, 0.3, 30);
        let mut pts = Vec::new();
        for a in 0..m {
            for b in 0..m {
                pts.push(Vector::new(a as Real * s, 0.0, b as Real * s));
            }
        }
        let shares = vec![s * s * h0; pts.len()];
        let support = support_radius(&shares, &vec![h0; pts.len()], &mut Vec::new());
        assert!((support - 3.0 * s).abs() < 1e-5);
        let mut pairs = Vec::new();
        Grid::default().pairs(&pts, support, &mut pairs);
        let mut e = Estimate::default();
        e.compute(&shares, &pairs, support);
        let centre = (m / 2) * m + m / 2;
        assert!((e.thickness[centre] / h0 - 1.0).abs() < 0.01);
        assert!(e.gradient[centre].length() < 1e-3);
        let corner_raw = e.raw[0] / h0;
        assert!(corner_raw < 0.6, "raw corner {corner_raw}");
        let edge = m / 2; // a = 0, the x = 0 edge
        let (raw, h) = (e.raw[edge] / h0, e.thickness[edge] / h0);
        assert!(
            (raw - 0.75).abs() < 0.03 && (h - 0.82).abs() < 0.03,
            "{raw} {h}"
        );
        for (k, h) in e.thickness.iter().enumerate() {
            assert!(*h > 0.6 * h0 && *h < 1.01 * h0, "point {k}: {h}"); // corners 0.66
        }
        // The raw gradient at an edge points inwards (towards the fluid).
        assert!(e.gradient[edge].x > 0.0, "{:?}", e.gradient[edge]);
    }
}
