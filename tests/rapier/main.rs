//! Blobs in rapier scenes: flight, hand-off, sliding, props, many blobs, and scene edits.

mod common;
mod drag;
mod energy;
mod faults;
mod flight;
mod focus;
mod inside_solid;
mod lifecycle;
mod planar;
mod pool_floor;
mod props;
mod sliding;
