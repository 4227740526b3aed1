//! The models: how a blob's control points move over the ground, and SV over them.
//!
//! Two models share the blob's data ([`crate::Blob`]: points P, velocities H, normals N, SV)
//! and the pipeline's guards ([`crate::FrfPipeline`]: sleeping, the freeze on non-finite
//! numbers), and differ only in their laws:
//!
//! - [`paper`]: the paper's model (repulsion, adhesion, redistribution), its eleven steps as
//!   named stages;
//! - [`calibrated`]: the same points moved by lubrication theory in SI units, for real
//!   materials ([`crate::Material`]).
//!
//! What both need is written once here:
//!
//! - `motion.rs`: how one point meets the ground (flying, landing, walls, obstacles, edges);
//! - `stats.rs`: [`StepStats`] and the pushes on obstacles ([`ObstacleImpulse`]);
//! - `exec.rs`: the per-point stages serially or on rayon's threads, with the same bits;
//! - the volume between SV and SC and the thickness scale that keeps it are the blob's
//!   geometry (`blob/volume.rs`), used by both models.
//!
//! A model implements the crate-internal `Model` trait: `advance` moves an awake, active
//! blob over one frame; `recover` rebuilds SV after the pipeline put back the state from
//! before a step that broke.

pub mod calibrated;
pub(crate) mod exec;
pub(crate) mod motion;
pub mod paper;
pub(crate) mod stats;

pub use stats::{ObstacleImpulse, StepStats};

use crate::blob::Blob;
use crate::ground::surface::SlidingSurface;
use crate::math::{Real, Vector};
use exec::Exec;
use stats::StepReport;

/// What a frame gives every model: gravity, its length, and the other blobs near by.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame<'a> {
    /// m/s^2, finite.
    pub gravity: Vector,
    /// s, positive and finite.
    pub dt: Real,
    /// Other blobs' control points near by, m (held fixed over the frame).
    pub others: &'a [Vector],
    /// Their velocities, m/s.
    pub others_velocity: &'a [Vector],
}

/// One model's laws: the pipeline checks the frame, wakes or skips a sleeping blob and keeps
/// a backup; the model moves the blob.
pub(crate) trait Model {
    /// Appended to the reason a blob of this model froze.
    const LABEL: &'static str;

    /// Moves an active, awake blob over `frame` on `surface`: its sub-steps, then SV. Fills
    /// `out` (sub-steps, rays, pairs, stage times, obstacle pushes).
    fn advance<S: SlidingSurface + ?Sized, E: Exec<S> + Exec<()>>(
        &mut self,
        blob: &mut Blob,
        surface: &S,
        frame: &Frame,
        out: &mut StepReport,
    );

    /// Rebuilds SV, volume and centroid (all finite) after the pipeline put the points,
    /// velocities and normals back to their state before a step that broke.
    fn recover(&mut self, blob: &mut Blob);
}
