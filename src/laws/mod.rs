//! The laws that act on the control points, in the layer below the blob that holds them:
//! the repulsion kernel ([`kernel`]), and the two laws a later calibration replaces: how
//! adhesion damps a point's sliding, and how the thickness is redistributed from high points
//! to low ones.
//!
//! All are traits, so a blob can be given another law (see [`crate::BlobBuilder`]). The
//! defaults are the paper's, with the fixes of the model page.

pub mod kernel;

use crate::math::{Real, Vector};
use crate::params::{DampingRule, FluidParams, RedistributionRule};
use std::fmt::Debug;

/// How a point's velocity H responds to its driving acceleration L on the surface.
pub trait AdhesionLaw: Debug + Send + Sync {
    /// What is left of the downhill gravity pull (m/s^2) once adhesion has held its share.
    fn hold(&self, pull: Vector) -> Vector;
    /// The velocity after `dt` s from velocity `h` (m/s) under acceleration `l` (m/s^2).
    fn integrate(&self, h: Vector, l: Vector, dt: Real) -> Vector;
}

/// The paper's adhesion B, applied by a [`DampingRule`], with a threshold pull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperAdhesion {
    /// B in [0, 1] per `reference_dt`.
    pub adhesion: Real,
    /// s.
    pub reference_dt: Real,
    /// How B is applied.
    pub rule: DampingRule,
    /// m/s^2 of pull held by adhesion.
    pub threshold: Real,
}

impl PaperAdhesion {
    /// From the parameters.
    pub fn from_params(p: &FluidParams) -> Self {
        Self {
            adhesion: p.adhesion,
            reference_dt: p.reference_dt,
            rule: p.damping,
            threshold: p.adhesion_threshold,
        }
    }
}

impl AdhesionLaw for PaperAdhesion {
    fn hold(&self, pull: Vector) -> Vector {
        let g = pull.length();
        if g <= self.threshold || g == 0.0 {
            Vector::ZERO
        } else {
            pull * ((g - self.threshold) / g)
        }
    }

    fn integrate(&self, h: Vector, l: Vector, dt: Real) -> Vector {
        let b = self.adhesion;
        match self.rule {
            DampingRule::Exact => {
                if b <= 0.0 {
                    return Vector::ZERO;
                }
                if b >= 1.0 {
                    return h + l * dt;
                }
                // k = -ln(B)/dt_ref; H <- e^(-k dt) H + L (1 - e^(-k dt))/k.
                let k = -b.ln() / self.reference_dt;
                let decay = (-k * dt).exp();
                // (1 - e^(-x))/k = dt (1 - e^(-x))/x, written to stay accurate as x -> 0.
                let x = k * dt;
                let gain = if x < 1e-4 {
                    dt * (1.0 - 0.5 * x)
                } else {
                    -(-x).exp_m1() / k
                };
                h * decay + l * gain
            }
            DampingRule::PowerOfDt => (h + l * dt) * b.powf(dt / self.reference_dt),
            DampingRule::PerFrame => (h + l * dt) * b,
        }
    }
}

/// The redistribution function `lambda = r(dy, y_P)` of step 10.
pub trait RedistributionLaw: Debug + Send + Sync {
    /// lambda for a control point at height `y` m, the blob's control points spanning
    /// `[y_min, y_max]` m.
    fn lambda(&self, y: Real, y_min: Real, y_max: Real) -> Real;
}

/// `lambda = lambda_min + (1 + cos(pi (y - y_min)/dy))/2`: `lambda_max` at the lowest point,
/// `lambda_min` at the highest; with a blend, `lambda -> 1` smoothly as `dy -> 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CosineRedistribution {
    /// lambda at the highest point; the lowest gets `lambda_min + 1`.
    pub lambda_min: Real,
    /// The height span (m) over which the curve blends in from 1, or `None` for the paper's
    /// sharp curve.
    pub blend: Option<Real>,
}

impl CosineRedistribution {
    /// From the parameters.
    pub fn from_params(p: &FluidParams) -> Self {
        Self {
            lambda_min: p.lambda_min,
            blend: match p.redistribution {
                RedistributionRule::Blended => Some(p.redistribution_blend),
                RedistributionRule::Sharp => None,
            },
        }
    }
}

impl RedistributionLaw for CosineRedistribution {
    fn lambda(&self, y: Real, y_min: Real, y_max: Real) -> Real {
        let dy = y_max - y_min;
        if dy <= 1e-9 || !dy.is_finite() {
            // The dy = 0 branch: every point at one height keeps its rest thickness.
            return 1.0;
        }
        let s = ((y - y_min) / dy).clamp(0.0, 1.0);
        let curve = self.lambda_min + 0.5 * (1.0 + (std::f32::consts::PI * s).cos());
        match self.blend {
            None => curve,
            Some(b) => {
                let w = 1.0 - (-(dy / b) * (dy / b)).exp();
                1.0 + w * (curve - 1.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(rule: DampingRule) -> PaperAdhesion {
        PaperAdhesion {
            adhesion: 0.9,
            reference_dt: 1.0 / 60.0,
            rule,
            threshold: 0.0,
        }
    }

    #[test]
    fn exact_damping_does_not_depend_on_the_step() {
        let l = Vector::new(1.0, 0.0, 0.0);
        let a = law(DampingRule::Exact);
        let mut h1 = Vector::ZERO;
        let mut h2 = Vector::ZERO;
        for _ in 0..60 {
            h1 = a.integrate(h1, l, 1.0 / 60.0);
        }
        for _ in 0..240 {
            h2 = a.integrate(h2, l, 1.0 / 240.0);
        }
        assert!((h1.x - h2.x).abs() < 1e-5 * h1.x, "{} {}", h1.x, h2.x);
        // Terminal speed L / k.
        let k = -(0.9f32).ln() * 60.0;
        assert!((h1.x - 1.0 / k).abs() < 1e-3, "{}", h1.x);
        // The paper's rule: terminal speed B L dt / (1 - B).
        let s = law(DampingRule::PerFrame);
        let mut h = Vector::ZERO;
        for _ in 0..600 {
            h = s.integrate(h, l, 1.0 / 60.0);
        }
        assert!((h.x - 0.9 / 60.0 / 0.1).abs() < 1e-4);
    }

    #[test]
    fn b_zero_sticks_and_the_threshold_holds() {
        let a = PaperAdhesion {
            adhesion: 0.0,
            ..law(DampingRule::Exact)
        };
        assert_eq!(a.integrate(Vector::X, Vector::X, 0.1), Vector::ZERO);
        let t = PaperAdhesion {
            threshold: 1.0,
            ..law(DampingRule::Exact)
        };
        assert_eq!(t.hold(Vector::new(0.5, 0.0, 0.0)), Vector::ZERO);
        assert!((t.hold(Vector::new(3.0, 0.0, 0.0)).x - 2.0).abs() < 1e-6);
    }

    #[test]
    fn redistribution_is_smooth_and_in_range() {
        let r = CosineRedistribution {
            lambda_min: 0.25,
            blend: Some(0.1),
        };
        assert_eq!(r.lambda(0.0, 0.0, 0.0), 1.0);
        assert!((r.lambda(0.0, 0.0, 10.0) - 1.25).abs() < 1e-5);
        assert!((r.lambda(10.0, 0.0, 10.0) - 0.25).abs() < 1e-5);
        // Nearly flat: nearly 1.
        assert!((r.lambda(0.0, 0.0, 0.001) - 1.0).abs() < 1e-3);
        let sharp = CosineRedistribution {
            lambda_min: 0.25,
            blend: None,
        };
        assert!((sharp.lambda(0.0, 0.0, 0.001) - 1.25).abs() < 1e-5);
    }
}
