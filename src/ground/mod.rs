//! The ground layer: what the fluid slides on, and how a control point reads it.
//!
//! - [`surface`]: the [`SlidingSurface`](surface::SlidingSurface) trait and
//!   [`ParrySurface`](surface::ParrySurface) (any parry shape, with the planar shortcut);
//! - [`terrain`]: builders for heightfields and OBJ terrains;
//! - `sampler.rs`: steps 1, 2 and 9 of the paper, the ring of rays under a point;
//! - `placement.rs`: where a point dropped down a column lands (never inside a solid).
//!
//! Nothing here knows about blobs or models.

mod below;
mod placement;
mod planar;
mod sampler;
pub mod surface;
pub mod terrain;

pub(crate) use placement::land_column;
pub(crate) use sampler::{Ground, Sampler};
