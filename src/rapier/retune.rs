//! Changing a running blob's parameters: the new ones are checked as the model would check
//! them at a landing (a blob is built with them on a plane, then dropped), and only then put
//! in, with what derives from them (the repulsion kernel, the adhesion and redistribution
//! laws, the slope sampler, the stable step); the flying body's mass follows the density.
//! On error nothing changes.

use super::blob_set::{BlobHandle, BlobSet};
use super::builder::FluidBlobBuilder;
use super::fluid_blob::State;
use crate::blob::Blob;
use crate::error::{BlobError, ParamError};
use crate::math::UP;
use crate::params::FluidParams;
use crate::{ParrySurface, Pose};
use rapier3d::parry::shape::SharedShape;
use rapier3d::prelude::ColliderSet;

/// Why [`BlobSet::set_params`] refused new parameters. Nothing was changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetParamsError {
    /// No blob has this handle (removed, or never in this set).
    #[error("no blob with handle {0:?} in the set")]
    NoBlob(BlobHandle),
    /// The model refuses the parameters (the error names the parameter).
    #[error("BlobSet::set_params: {0}")]
    Blob(#[from] BlobError),
}

/// A blob built from `spec` on a plane under its pose: the parameters checked as at a landing,
/// and the laws and derived values a running blob of this spec has.
pub(super) fn built_like(spec: &FluidBlobBuilder) -> Result<Blob, BlobError> {
    let plane = ParrySurface::new(
        SharedShape::halfspace(UP),
        Pose::from_translation(spec.core.pose.translation),
    );
    spec.core.clone().build(&plane)
}

impl BlobSet {
    /// Gives a blob new parameters while it runs (flying or sliding). They are validated
    /// first, as at a landing; a sliding blob keeps its model (`model` cannot change once it
    /// slides: its state is the model's) and is woken, so a thinner fluid starts to flow. A
    /// flying blob's body gets the mass of the new density. On error nothing changes.
    pub fn set_params(
        &mut self,
        handle: BlobHandle,
        params: FluidParams,
        colliders: &mut ColliderSet,
    ) -> Result<(), SetParamsError> {
        let blob = self.get_mut(handle).ok_or(SetParamsError::NoBlob(handle))?;
        let spec = blob.spec.clone().params(params.clone());
        let built = built_like(&spec)?;
        match &mut blob.state {
            State::Flying { collider, .. } => {
                if let Some(co) = colliders.get_mut(*collider) {
                    co.set_mass(params.density * spec.core.rest.volume());
                }
            }
            State::Sliding(s) => {
                if s.params.model != params.model {
                    let e = ParamError::new(
                        "model",
                        params.get("model").unwrap_or_default(),
                        format!(
                            "cannot change while the blob slides (it runs the {} model)",
                            s.params.get("model").unwrap_or_default()
                        ),
                    );
                    return Err(BlobError::from(e).into());
                }
                s.params = built.params;
                s.kernel = built.kernel;
                s.adhesion = built.adhesion;
                s.redistribution = built.redistribution;
                s.sampler = built.sampler;
                s.d_zero = built.d_zero;
                s.stable_dt = built.stable_dt;
                // Sampled again with the new sampler at the next step.
                s.ground_revision = None;
                s.wake();
            }
        }
        blob.spec = spec;
        Ok(())
    }
}
