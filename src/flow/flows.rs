//! [`Flows`]: the vents of a scene and the blobs they feed (data; the stages are in
//! `emit.rs` and [`crate::FrfPipeline::step_flows`]).

use super::coarsen::Coarsening;
use super::merge::MergeReport;
use super::vent::Vent;
use crate::blob::Blob;
use crate::error::ParamError;

/// Which vent of a [`Flows`] (in the order they were added).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct VentId(pub usize);

/// One vent and what it gave.
#[derive(Debug, Clone)]
pub(crate) struct VentSlot {
    pub vent: Vent,
    /// The blob it feeds (an index into the blobs), once it has given fluid.
    pub blob: Option<usize>,
    /// The volume it gave, m^3 (f64: the fluid's volume is held to it).
    pub given: f64,
    /// It found no ground under it (warned once).
    pub warned: bool,
}

/// The vents of a scene and the blobs of the fluid they gave, stepped by
/// [`crate::FrfPipeline::step_flows`]. See [`Vent`] for an example.
#[derive(Debug, Clone, Default)]
pub struct Flows {
    pub(crate) vents: Vec<VentSlot>,
    pub(crate) blobs: Vec<Blob>,
    /// Time since the first step, s (f64, as the vents' schedules).
    pub(crate) time: f64,
    /// The merges of the last step.
    pub(crate) merges: Vec<MergeReport>,
    /// When the coarsen stage merges points.
    pub(crate) coarsening: Coarsening,
}

impl Flows {
    /// No vents, no fluid.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a vent (checked: [`Vent::validate`]); it gives fluid from the next step on.
    pub fn add_vent(&mut self, vent: Vent) -> Result<VentId, ParamError> {
        vent.validate()?;
        self.vents.push(VentSlot {
            vent,
            blob: None,
            given: 0.0,
            warned: false,
        });
        Ok(VentId(self.vents.len() - 1))
    }

    /// Adds a blob (of the calibrated model: the flows merge and feed only those; checked),
    /// stepped with the vents' fluid and merged with it where they touch. Returns its index
    /// among [`Flows::blobs`] (which merges change).
    pub fn add_blob(&mut self, blob: Blob) -> Result<usize, ParamError> {
        if blob.calibrated().is_none() {
            return Err(ParamError::new(
                "model",
                "paper",
                "a blob in flows needs the calibrated model (a material preset or model = \
                 calibrated): the paper's model keeps each point's rest thickness and its rest \
                 mesh, so blobs of it cannot merge",
            ));
        }
        self.blobs.push(blob);
        Ok(self.blobs.len() - 1)
    }

    /// Blob `j` was merged into blob `i < j` and removed: the vents follow.
    pub(crate) fn renumber_after_merge(&mut self, i: usize, j: usize) {
        for s in &mut self.vents {
            s.blob = s.blob.map(|b| match b.cmp(&j) {
                std::cmp::Ordering::Equal => i,
                std::cmp::Ordering::Greater => b - 1,
                std::cmp::Ordering::Less => b,
            });
        }
    }

    /// Blob `k` was split into itself and the blobs from `start` on: each vent that fed it
    /// feeds the part nearest to it.
    pub(crate) fn renumber_after_split(&mut self, k: usize, start: usize) {
        let blobs = &self.blobs;
        for s in &mut self.vents {
            if s.blob != Some(k) {
                continue;
            }
            let at = s.vent.position;
            let nearest = |b: usize| {
                blobs[b]
                    .points
                    .iter()
                    .map(|p| super::mesh::plane_distance(*p, at))
                    .fold(f64::INFINITY, f64::min)
            };
            let parts = std::iter::once(k).chain(start..blobs.len());
            s.blob = parts.min_by(|a, b| nearest(*a).total_cmp(&nearest(*b)));
        }
    }

    /// Sets when and how far thick, slow fluid is coarsened ([`Coarsening`]).
    #[must_use]
    pub fn coarsening(mut self, coarsening: Coarsening) -> Self {
        self.coarsening = coarsening;
        self
    }

    /// What the merges of the last step did.
    pub fn merges(&self) -> &[MergeReport] {
        &self.merges
    }

    /// The vents, in the order they were added.
    pub fn vents(&self) -> impl Iterator<Item = &Vent> {
        self.vents.iter().map(|s| &s.vent)
    }

    /// The blob vent `id` feeds (`None` before it gave fluid or for an unknown id).
    pub fn blob_of(&self, id: VentId) -> Option<&Blob> {
        self.blobs.get(self.vents.get(id.0)?.blob?)
    }

    /// The volume vent `id` gave, m^3 (0 for an unknown id).
    pub fn given_by(&self, id: VentId) -> f64 {
        self.vents.get(id.0).map_or(0.0, |s| s.given)
    }

    /// The blobs of the fluid.
    pub fn blobs(&self) -> &[Blob] {
        &self.blobs
    }

    /// The blobs, to change (a push from a game, [`Blob::add_velocity`]).
    pub fn blobs_mut(&mut self) -> &mut [Blob] {
        &mut self.blobs
    }

    /// Time since the first step, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The volume every vent gave, m^3: the integral of its rate over the steps it stood on
    /// ground (a vent with no ground under it gives nothing, with a warning).
    pub fn given_volume(&self) -> f64 {
        self.vents.iter().map(|s| s.given).sum()
    }

    /// The fluid's volume, m^3: the blobs' volume shares and what rounding them left to give
    /// with the next fluid (`CalibratedState::exact_volume`). Equal to
    /// [`Flows::given_volume`] to f64 rounding.
    pub fn fluid_volume(&self) -> f64 {
        self.blobs
            .iter()
            .filter_map(|b| b.calibrated())
            .map(|c| c.exact_volume())
            .sum()
    }

    /// The control points of every blob.
    pub fn point_count(&self) -> usize {
        self.blobs.iter().map(|b| b.len()).sum()
    }
}
