//! The trade table: every reference scene in every configuration, its cost against its errors,
//! as Markdown and CSV, and the points of the cost-against-error plot.

use crate::measure::{errors, run};
use crate::plot::Point;
use crate::scenes::{Config, SceneDef};
use std::fmt::Write as _;

/// The table's outputs.
pub struct Trade {
    /// Markdown.
    pub markdown: String,
    /// One row per scene and configuration.
    pub csv: String,
    /// Cost against SV error, every configuration but the reference.
    pub points: Vec<Point>,
}

/// Runs every scene in every configuration (the first is the reference the errors are against).
pub fn trade_table(scenes: &[SceneDef], configs: &[Config]) -> Trade {
    let mut table = String::new();
    let _ = writeln!(
        table,
        "| scene | configuration | us/step (median wall) | CPU ms per simulated s (median step) | centroid path RMS m | footprint error % | run-out m (error) | SV vertex RMS m | volume drift % |"
    );
    let _ = writeln!(table, "|---|---|---|---|---|---|---|---|---|");
    let mut csv = String::from(
        "scene,configuration,us_per_step_median,ms_per_simulated_s,cpu_ms_per_simulated_s,centroid_path_rms_m,footprint_error_pct,runout_m,runout_error_m,sv_vertex_rms_m,volume_drift_pct,steps,frozen,asleep_at_s\n",
    );
    let mut points = Vec::new();
    for (si, scene) in scenes.iter().enumerate() {
        eprintln!("frf-trade: {} ({})", scene.name, scene.what);
        let reference = run(scene, &configs[0]);
        for (ci, config) in configs.iter().enumerate() {
            let own = (ci > 0).then(|| run(scene, config));
            let r = own.as_ref().unwrap_or(&reference);
            let e = errors(r, &reference);
            let _ = writeln!(
                table,
                "| {} | {} | {:.1} | {} | {:.4} | {:.2} | {:.3} ({:.3}) | {:.4} | {:.3} |{}",
                scene.name,
                config.name,
                r.median_us,
                if config.parallel {
                    format!("{:.2} (wall)", r.ms_per_s)
                } else {
                    format!("{:.2}", r.cpu_ms_per_s)
                },
                e.path_rms,
                e.footprint_pct,
                r.runout,
                e.runout_m,
                e.sv_rms,
                100.0 * r.volume_drift,
                if r.frozen { " frozen" } else { "" }
            );
            let _ = writeln!(
                csv,
                "{},{},{:.3},{:.4},{:.4},{:.6},{:.4},{:.4},{:.4},{:.6},{:.5},{},{},{}",
                scene.name,
                config.name,
                r.median_us,
                r.ms_per_s,
                r.cpu_ms_per_s,
                e.path_rms,
                e.footprint_pct,
                r.runout,
                e.runout_m,
                e.sv_rms,
                100.0 * r.volume_drift,
                r.steps,
                r.frozen,
                r.asleep_at.map_or(String::new(), |t| format!("{t:.2}"))
            );
            if ci > 0 {
                // A parallel run's thread CPU time misses the other threads' work: wall time.
                let cost = if config.parallel {
                    r.ms_per_s
                } else {
                    r.cpu_ms_per_s
                };
                points.push(Point {
                    scene: si,
                    config: ci,
                    cost,
                    error: e.sv_rms,
                });
            }
        }
    }
    let _ = writeln!(
        table,
        "\nErrors are against the `reference` run of the same scene. Run-out: the footprint \
         radius (spread), the centroid's distance past the foot of the slope at x = 0 (runout), \
         the centroid's horizontal travel (volcano). Volume drift: the largest |V/V0 - 1| over \
         the run. Configurations: {}.",
        configs
            .iter()
            .map(|c| format!("`{}` {}", c.name, c.what))
            .collect::<Vec<_>>()
            .join("; ")
    );
    Trade {
        markdown: table,
        csv,
        points,
    }
}
