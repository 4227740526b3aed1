//! Stability at the extremes (issue 5): time steps from 1e-5 s to a 0.5 s frame hitch, B = 0
//! and B = 1, zero and huge repulsion, lambda at its limits, 3 to 100 000 control points,
//! coincident points, walls, holes and terrain edges, zero gravity, a blob spawned inside
//! the terrain, numbers that break (frozen, never spread), sleeping, the fixed-step
//! accumulator, and (with `--features parallel`) the parallel path's bits.
//!
//! Every scene steps through `common::Watch`, which checks after every step that nothing is
//! non-finite, that no control point moves faster than free fall from the scene's height
//! allows (plus what the repulsion can give), and, where the scene keeps every point on the
//! ground, that the volume stays within 1 % of the rest volume. Deterministic: no timing is
//! asserted here (costs are measured by `cargo bench --bench step`).

mod accumulator;
mod common;
mod containment;
mod parallel;
mod params;
mod points;
mod sizes;
mod sleep;
mod terrain;
mod timestep;
