//! Files in and out: the paper's `parameter=value` config files, and OBJ meshes.

pub mod bounds;
pub mod config;
pub mod obj;
pub mod report;
pub mod scene;
pub mod text;
pub(crate) mod vents;
