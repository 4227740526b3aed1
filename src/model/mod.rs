//! The models: how control points move over the ground, and SV over them.

pub mod calibrated;
pub mod paper;
pub(crate) mod volume;
