//! The builder that spawns a blob into a rapier scene.

use crate::{AdhesionLaw, BlobBuilder, FluidParams, Pose, RedistributionLaw, RepulsionKernel};
use crate::{RestShape, Vector};
use std::sync::Arc;

/// Spawns a blob into a rapier scene: its rest mesh, parameters, pose and velocity.
///
/// The blob's shape, parameters, laws and pose are a core [`BlobBuilder`]'s (used again when
/// the blob lands); this adds only the rigid body's velocities for the flight.
#[must_use]
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FluidBlobBuilder {
    pub(crate) core: BlobBuilder,
    pub(crate) linvel: Vector,
    pub(crate) angvel: Vector,
}

impl FluidBlobBuilder {
    /// A blob of this rest shape, default parameters, at the origin, at rest.
    pub fn new(rest: Arc<RestShape>) -> Self {
        Self {
            core: BlobBuilder::new(rest),
            linvel: Vector::ZERO,
            angvel: Vector::ZERO,
        }
    }

    /// The model's parameters (`density` gives the body's mass).
    pub fn params(mut self, params: FluidParams) -> Self {
        self.core = self.core.params(params);
        self
    }

    /// The rest shape's pose (its base plane's centre and orientation), m.
    pub fn pose(mut self, pose: Pose) -> Self {
        self.core = self.core.pose(pose);
        self
    }

    /// The rest shape's position (its base plane's centre), m.
    pub fn translation(mut self, translation: Vector) -> Self {
        self.core = self.core.position(translation);
        self
    }

    /// The initial linear velocity, m/s.
    pub fn linvel(mut self, linvel: Vector) -> Self {
        self.linvel = linvel;
        self
    }

    /// The initial angular velocity, rad/s.
    pub fn angvel(mut self, angvel: Vector) -> Self {
        self.angvel = angvel;
        self
    }

    /// A repulsion kernel instead of the parameters' (see [`BlobBuilder::kernel`]).
    pub fn kernel(mut self, kernel: Arc<dyn RepulsionKernel>) -> Self {
        self.core = self.core.kernel(kernel);
        self
    }

    /// An adhesion law instead of the paper's.
    pub fn adhesion_law(mut self, law: Arc<dyn AdhesionLaw>) -> Self {
        self.core = self.core.adhesion_law(law);
        self
    }

    /// A redistribution law instead of the paper's.
    pub fn redistribution_law(mut self, law: Arc<dyn RedistributionLaw>) -> Self {
        self.core = self.core.redistribution_law(law);
        self
    }
}
