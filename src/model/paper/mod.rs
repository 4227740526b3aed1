//! The paper's model: control points pushed apart by a repulsion kernel, pulled downhill,
//! held by adhesion, with SV rebuilt above them by the redistribution law.

pub mod kernel;
pub mod laws;
pub(crate) mod repulsion;
