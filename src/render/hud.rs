//! The overlay text: the status (simulated time, time per step, control points, each blob's
//! state on its own line) and the key help.

use super::{Color, FluidFrame};
use crate::{Blob, BlobStatus};
use kiss3d::prelude::*;
use std::sync::Arc;

/// The key help, one line per key group (the paper's keys, plus the demo's).
pub const HELP: &[&str] = &[
    "Q textured   A wireframe   Z vertices",
    "W/S control points (untextured modes)   E/D SC normals",
    "T/G terrain face normals   R/F terrain vertex normals",
    "mouse drag: turn   arrows: move   PgUp/PgDn: up/down   C: follow the lava",
    "Space/L relaunch   P pause   H help   Esc quit",
];

/// Below this mean control-point speed, m/s, a sliding blob is shown "at rest": 5 cm/s, a
/// blob creeping that slowly moves less than its own size in a minute.
pub const REST_SPEED: f32 = 0.05;

/// What the status text reports besides the blobs themselves.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Status {
    /// Frames per second (wall clock), in a window; `None` headless, where it says nothing.
    pub fps: Option<f32>,
    /// The fluid's time per step, microseconds: the FRF stages of the last step
    /// (`FrfPipeline::stats().total_us`, `FluidPipeline::frf_time_us`).
    pub step_us: f64,
    /// The whole last step's time (rigid bodies and fluid), microseconds, if measured.
    pub total_us: Option<f64>,
    /// Whether the simulation is paused.
    pub paused: bool,
    /// Simulated time, s.
    pub time: f64,
    /// The current render mode's name.
    pub mode: &'static str,
    /// Phases to show instead of the frames' own, one per blob; empty to keep theirs.
    pub phases: Vec<String>,
}

/// A blob's mean control-point speed, m/s: how fast the mass as a whole moves (the fastest
/// point of a resting blob may still jitter).
pub fn mean_speed(blob: &Blob) -> f32 {
    let v = blob.velocities();
    if v.is_empty() {
        return 0.0;
    }
    v.iter().map(|v| v.length()).sum::<f32>() / v.len() as f32
}

/// A blob's phase as the FRF core alone can tell it: `frozen` (numbers broke), `sliding`, or
/// `at rest` (asleep, or its [`mean_speed`] under [`REST_SPEED`]).
pub fn fluid_phase(blob: &Blob) -> &'static str {
    match blob.status() {
        BlobStatus::Frozen { .. } => "frozen",
        BlobStatus::Active if blob.is_asleep() || mean_speed(blob) < REST_SPEED => "at rest",
        BlobStatus::Active => "sliding",
    }
}

/// The status text's lines for sliding blobs.
pub fn status_lines(status: &Status, blobs: &[&Blob]) -> Vec<String> {
    let fluids: Vec<FluidFrame> = blobs.iter().map(|b| FluidFrame::sliding(b)).collect();
    fluids_status_lines(status, &fluids)
}

/// The status text's lines for fluids that may be flying: first the time, the step's cost
/// and the control points, then one line per blob (its phase and speed). The phases are the
/// frames' own unless [`Status::phases`] gives them.
pub fn fluids_status_lines(status: &Status, fluids: &[FluidFrame]) -> Vec<String> {
    let points: usize = fluids
        .iter()
        .filter_map(|f| f.blob)
        .map(|b| b.control_points().len())
        .sum();
    let sliding = fluids.iter().any(|f| f.blob.is_some());
    let cost = match (sliding, status.total_us) {
        (true, Some(total)) => format!(
            "fluid {:.0} us/step (whole step {total:.0} us)",
            status.step_us
        ),
        (true, None) => format!("fluid {:.0} us/step", status.step_us),
        (false, Some(total)) => format!("in flight: rigid bodies only, {total:.0} us/step"),
        (false, None) => "in flight: rigid bodies only".to_string(),
    };
    let mut head = format!(
        "t = {:.1} s simulated | {cost} | {points} control points | {}",
        status.time, status.mode
    );
    if let Some(fps) = status.fps {
        head += &format!(" | {fps:.0} FPS");
    }
    if status.paused {
        head += " | PAUSED";
    }
    let mut lines = vec![head];
    for (i, f) in fluids.iter().enumerate() {
        let phase = status.phases.get(i).map(String::as_str).unwrap_or(f.phase);
        lines.push(match phase {
            "at rest" => format!(
                "blob {i}: at rest ({:.2} m/s, under {REST_SPEED} m/s)",
                f.speed
            ),
            _ => format!("blob {i}: {phase}, {:.2} m/s", f.speed),
        });
    }
    lines
}

/// Text drawing with a one-pixel shadow, sized to the window.
pub struct Hud {
    font: Arc<Font>,
}

impl Default for Hud {
    fn default() -> Self {
        Self::new()
    }
}

impl Hud {
    /// The default font.
    pub fn new() -> Self {
        Self {
            font: Font::default(),
        }
    }

    fn text(&self, window: &mut Window, text: &str, at: Vec2, size: f32, color: Color) {
        let shadow = Color::new(0.0, 0.0, 0.0, 0.85);
        window.draw_text(text, at + Vec2::splat(1.0), size, &self.font, shadow);
        window.draw_text(text, at, size, &self.font, color);
    }

    /// Text size for the window: about 1/40 of its height, at least 10 px.
    pub fn size(window: &Window) -> f32 {
        (window.height() as f32 / 40.0).max(10.0)
    }

    /// Draws the status text at the top left, one line under the other; returns its height,
    /// pixels.
    pub fn draw_status(&self, window: &mut Window, status: &Status, fluids: &[FluidFrame]) -> f32 {
        let size = Self::size(window);
        let lines = fluids_status_lines(status, fluids);
        let color = Color::new(1.0, 1.0, 1.0, 1.0);
        for (k, line) in lines.iter().enumerate() {
            let at = Vec2::new(8.0, 6.0 + k as f32 * size * 1.15);
            self.text(window, line, at, size, color);
        }
        lines.len() as f32 * size * 1.15
    }

    /// Draws the key help `top` pixels below the status text's top (its height, or 0).
    pub fn draw_help(&self, window: &mut Window, top: f32) {
        let size = Self::size(window) * 0.85;
        let color = Color::new(0.92, 0.92, 0.95, 1.0);
        let top = 6.0 + top + Self::size(window) * 0.5;
        self.text(window, &HELP.join("\n"), Vec2::new(8.0, top), size, color);
    }
}
