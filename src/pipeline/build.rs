//! [`BlobBuilder::build`]: the blob's data from the blob layer, then its first SV (and the
//! calibrated model's volume shares) from the models, which the blob layer does not know.

use crate::blob::{Blob, BlobBuilder};
use crate::error::BlobError;
use crate::ground::surface::SlidingSurface;

impl BlobBuilder {
    /// Validates the parameters, places the control points on the surface and builds SV.
    pub fn build(self, surface: &dyn SlidingSurface) -> Result<Blob, BlobError> {
        let mut blob = self.assemble(surface)?;
        crate::model::paper::rebuild::rebuild_surface(&mut blob);
        crate::model::calibrated::init(&mut blob);
        blob.set_head();
        Ok(blob)
    }
}
