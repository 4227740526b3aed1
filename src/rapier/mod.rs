//! The rapier layer (the `rapier` feature): blobs dropped into a rapier scene fly as rigid
//! bodies, hand off to the FRF model at their first contact with the ground, slide on any
//! collider the ground filter lets through, and push, float and drag the scene's props.
//!
//! ```
//! use rapier3d::prelude::*;
//! use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline, Phase};
//! use std::sync::Arc;
//!
//! let mut world = PhysicsWorld::default();
//! world.insert_collider(ColliderBuilder::cuboid(20.0, 0.5, 20.0).translation(Vector::new(0.0, -0.5, 0.0)), None);
//! let rest = Arc::new(frf::RestShape::cap(1.0, 0.5, 7, 201).unwrap());
//! let mut blobs = BlobSet::new();
//! let lava = blobs.insert(FluidBlobBuilder::new(rest).translation(Vector::new(0.0, 3.0, 0.0)), &mut world)?;
//! let mut fluid = FluidPipeline::new();
//! for _ in 0..120 {
//!     fluid.step(&mut world, &mut blobs); // runs rapier's step, then the fluid's
//! }
//! assert_eq!(blobs[lava].phase(), Phase::Sliding);
//! # Ok::<(), frf::rapier::InsertError>(())
//! ```

mod blob_set;
mod builder;
mod coupling;
mod fluid_blob;
mod ground_watch;
mod pipeline;
mod query_surface;
mod scene_world;
mod spawn;

pub use blob_set::{BlobHandle, BlobSet, WorldBound};
pub use builder::FluidBlobBuilder;
pub use coupling::PropForces;
pub use fluid_blob::{FluidBlob, Handoff, Phase};
pub use pipeline::{FluidPipeline, GroundFilter, LeftWorld};
pub use query_surface::QuerySurface;
pub use scene_world::SCENE_GROUND_FRICTION;
pub use spawn::InsertError;
