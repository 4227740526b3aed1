//! Repulsion kernels: the force between two control points as a function of their distance.
//!
//! The paper's points repel only (§12): attraction is implicit in the mesh that keeps them
//! together. A kernel is pluggable: implement [`RepulsionKernel`] and give it to
//! [`crate::BlobBuilder::kernel`].

use crate::math::Real;
use std::fmt::Debug;

/// A repulsion law between two control points.
pub trait RepulsionKernel: Debug + Send + Sync {
    /// The repulsive force's magnitude at distance `d` m, N (never negative).
    fn force(&self, d: Real) -> Real;
    /// The distance at and beyond which the force is zero, m. The neighbour grid uses it as its
    /// cell size, so it must be exact, not an estimate.
    fn reach(&self) -> Real;
    /// The largest force the kernel gives, N (for the stability bound).
    fn max_force(&self) -> Real;
    /// The steepest fall of the force with distance, N/m (for the stability bound).
    fn max_stiffness(&self) -> Real;
}

/// The paper's linear kernel: `F_max` at `d_min` and closer, falling linearly to zero at `d0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearKernel {
    /// `F_max`, N.
    pub max_force: Real,
    /// Distance of maximum repulsion, m.
    pub d_min: Real,
    /// Distance of zero repulsion, m (> `d_min`).
    pub d_zero: Real,
}

impl RepulsionKernel for LinearKernel {
    #[inline]
    fn force(&self, d: Real) -> Real {
        self.max_force * ((self.d_zero - d) / (self.d_zero - self.d_min)).clamp(0.0, 1.0)
    }
    fn reach(&self) -> Real {
        self.d_zero
    }
    fn max_force(&self) -> Real {
        self.max_force
    }
    fn max_stiffness(&self) -> Real {
        self.max_force / (self.d_zero - self.d_min)
    }
}

/// `F_max` at `d_min` and closer, a smoothstep down to zero at `d0` (no kinks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothKernel {
    /// `F_max`, N.
    pub max_force: Real,
    /// Distance of maximum repulsion, m.
    pub d_min: Real,
    /// Distance of zero repulsion, m (> `d_min`).
    pub d_zero: Real,
}

impl RepulsionKernel for SmoothKernel {
    #[inline]
    fn force(&self, d: Real) -> Real {
        let s = ((self.d_zero - d) / (self.d_zero - self.d_min)).clamp(0.0, 1.0);
        self.max_force * s * s * (3.0 - 2.0 * s)
    }
    fn reach(&self) -> Real {
        self.d_zero
    }
    fn max_force(&self) -> Real {
        self.max_force
    }
    fn max_stiffness(&self) -> Real {
        1.5 * self.max_force / (self.d_zero - self.d_min)
    }
}
