//! What a scene or config file may hold: the bounds of its run settings, sizes and shapes
//! (each keeps memory and the time per step bounded and the arithmetic finite in `f32`), and
//! the readers of one bounded value from a [`ConfigLine`], whose errors name the file, the
//! line and the key.

use crate::error::ConfigError;
use crate::io::config::{ConfigFile, ConfigLine};
use crate::math::{Real, Vector};
use crate::params::Range;

/// The frame step `dt`, s: from a 100 kHz step to one step a second. The runner's `--dt`
/// takes the same range.
pub const DT_RANGE: Range = Range::closed(1e-5, 1.0);
/// How long a run lasts (`duration`), s: up to a day.
pub const DURATION_RANGE: Range = Range::closed(0.0, 86_400.0);
/// How often a run reports (`report_interval`, and the runner's `--interval`), s: at least
/// 0.1 ms, so one frame of at most 1 s holds at most 10 000 reports.
pub const REPORT_INTERVAL_RANGE: Range = Range::closed(1e-4, 86_400.0);
/// Gravity's magnitude (`gravity`), m/s^2: up to 100 g.
pub const GRAVITY_RANGE: Range = Range::closed(0.0, 1e3);
/// Each coordinate of a position (`blob.position`, `launch_position`), m: where `f32` still
/// resolves a centimetre.
pub const POSITION_RANGE: Range = Range::closed(-1e5, 1e5);
/// Each component of a velocity (`blob.velocity`, `launch_velocity`), m/s: about three times
/// the speed of sound in air, far beyond any flow.
pub const VELOCITY_RANGE: Range = Range::closed(-1e3, 1e3);
/// A length of the scene's shapes (`terrain.size`, `cap.radius`, `cap.height`,
/// `terrain.width`, a terrain `.info`'s `size_x` / `size_z`), m.
pub const LENGTH_RANGE: Range = Range::closed(1e-3, 1e5);
/// Any other real of a scene or terrain file (heights, curvatures, amplitudes, frequencies,
/// phases, offsets, the fall direction): finite, and small enough that the terrain it shapes
/// stays finite in `f32`.
pub const REAL_RANGE: Range = Range::closed(-1e4, 1e4);
/// The most control points or SV vertices a blob read from a file may have (`cap.points`,
/// `cap.control_points`, an OBJ fluid mesh's vertices): the one bound on a blob's size,
/// [`crate::blob::MAX_BLOB_POINTS`], here as the file's count.
pub const MAX_BLOB_POINTS: u64 = crate::blob::MAX_BLOB_POINTS as u64;
/// A cap's vertex count (`cap.points`; `cap.control_points` may also be 0, "as many").
pub const CAP_POINTS_RANGE: Range = Range::whole(4, MAX_BLOB_POINTS);
/// A cap's ring count (`cap.rings`, `cap.control_rings`): at most
/// [`crate::generate::MAX_CAP_RINGS`], the most rings [`MAX_BLOB_POINTS`] fill.
pub const CAP_RINGS_RANGE: Range = Range::whole(1, crate::generate::MAX_CAP_RINGS as u64);

/// A parametric terrain's samples per side (a terrain `.info`'s `samples_x`, `samples_z`):
/// 2049 x 2049 heights are 16 MB, and the terrain builder's limit of 8193 would be 268 MB.
pub const TERRAIN_SAMPLES_RANGE: Range = Range::whole(2, 2049);

/// One bounded setting or size of a scene, config or terrain file.
#[derive(Debug, Clone, Copy)]
pub struct FileBound {
    /// The key (or keys) it is read from.
    pub keys: &'static str,
    /// The unit, or "-".
    pub unit: &'static str,
    /// The allowed values.
    pub range: Range,
    /// What the bound keeps finite.
    pub keeps: &'static str,
}

/// Every bound on what a scene, config or terrain file sets besides the fluid parameters (whose
/// ranges are [`crate::params::PARAM_SPECS`]'s), with what each keeps bounded: the table
/// [`markdown_table`] prints.
pub const FILE_BOUNDS: &[FileBound] = &[
    FileBound {
        keys: "dt",
        unit: "s",
        range: DT_RANGE,
        keeps: "at most 1e5 frames per simulated second",
    },
    FileBound {
        keys: "duration",
        unit: "s",
        range: DURATION_RANGE,
        keeps: "a run ends within a simulated day",
    },
    FileBound {
        keys: "report_interval",
        unit: "s",
        range: REPORT_INTERVAL_RANGE,
        keeps: "at most 10 000 reports per frame",
    },
    FileBound {
        keys: "gravity",
        unit: "m/s^2",
        range: GRAVITY_RANGE,
        keeps: "speeds and energies finite in f32",
    },
    FileBound {
        keys: "blob.position, launch_position (each of x, y, z)",
        unit: "m",
        range: POSITION_RANGE,
        keeps: "f32 still resolves a centimetre",
    },
    FileBound {
        keys: "blob.velocity, launch_velocity (each of x, y, z)",
        unit: "m/s",
        range: VELOCITY_RANGE,
        keeps: "speeds and energies finite in f32",
    },
    FileBound {
        keys: "terrain.size, terrain.width, cap.radius, cap.height, size_x, size_z",
        unit: "m",
        range: LENGTH_RANGE,
        keeps: "shapes finite in f32",
    },
    FileBound {
        keys: "other terrain reals (heights, curvatures, amplitudes, ...)",
        unit: "-",
        range: REAL_RANGE,
        keeps: "terrain heights finite in f32",
    },
    FileBound {
        keys: "cap.points, cap.control_points, an OBJ fluid mesh's vertices",
        unit: "-",
        range: CAP_POINTS_RANGE,
        keeps: "memory (30 MB a blob in the paper's model, 70 MB in the calibrated) and a step's time (O(n) with the grid)",
    },
    FileBound {
        keys: "cap.rings, cap.control_rings",
        unit: "-",
        range: CAP_RINGS_RANGE,
        keeps: "the most rings that many points fill",
    },
    FileBound {
        keys: "samples_x, samples_z (a parametric terrain)",
        unit: "-",
        range: TERRAIN_SAMPLES_RANGE,
        keeps: "at most 16 MB of heights",
    },
    FileBound {
        keys: "any text file (config, .info, .scene, OBJ)",
        unit: "bytes",
        range: Range::whole(0, crate::io::text::MAX_TEXT_BYTES),
        keeps: "a file is read in bounded memory and time",
    },
];

/// [`FILE_BOUNDS`] as a Markdown table (keys, unit, range, what the bound keeps bounded).
pub fn markdown_table() -> String {
    let mut out = String::from("| keys | unit | range | keeps |\n|---|---|---|---|\n");
    for b in FILE_BOUNDS {
        out.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            b.keys, b.unit, b.range, b.keeps
        ));
    }
    out
}

/// A number in `range`; `1/60` style fractions are accepted.
pub(crate) fn bounded(f: &ConfigFile, l: &ConfigLine, range: Range) -> Result<Real, ConfigError> {
    let v = real(f, l)?;
    range
        .check(&l.key, v as f64)
        .map_err(|e| value_error(f, l, &e.reason))?;
    Ok(v)
}

/// A whole number in `range`.
pub(crate) fn count_in(f: &ConfigFile, l: &ConfigLine, range: Range) -> Result<usize, ConfigError> {
    let n = count(f, l)?;
    range
        .check(&l.key, n as f64)
        .map_err(|e| value_error(f, l, &e.reason))?;
    Ok(n)
}

/// An error about the file as a whole (`l` is `None`) or about one of its lines.
pub(crate) fn line_error(f: &ConfigFile, l: Option<&ConfigLine>, message: String) -> ConfigError {
    match l {
        Some(l) => reference_error(f, l, message),
        None => ConfigError::Text {
            file: f.path.clone(),
            line: None,
            reason: message,
        },
    }
}

pub(crate) fn value_error(f: &ConfigFile, l: &ConfigLine, reason: &str) -> ConfigError {
    ConfigError::Value {
        file: f.path.clone(),
        line: l.line,
        source: crate::error::ParamError::new(&l.key, &l.value, reason),
    }
}

pub(crate) fn reference_error(f: &ConfigFile, l: &ConfigLine, message: String) -> ConfigError {
    ConfigError::Reference {
        file: f.path.clone(),
        line: l.line,
        message,
    }
}

/// A number; `1/60` style fractions are accepted.
pub(crate) fn real(f: &ConfigFile, l: &ConfigLine) -> Result<Real, ConfigError> {
    crate::params::parse_real(&l.key, &l.value).map_err(|source| ConfigError::Value {
        file: f.path.clone(),
        line: l.line,
        source,
    })
}

/// A length, m ([`LENGTH_RANGE`]).
pub(crate) fn length(f: &ConfigFile, l: &ConfigLine) -> Result<Real, ConfigError> {
    bounded(f, l, LENGTH_RANGE)
}

/// Any other real ([`REAL_RANGE`]).
pub(crate) fn plain(f: &ConfigFile, l: &ConfigLine) -> Result<Real, ConfigError> {
    bounded(f, l, REAL_RANGE)
}

/// `x, y, z`, each component in `range`.
pub(crate) fn vector(f: &ConfigFile, l: &ConfigLine, range: Range) -> Result<Vector, ConfigError> {
    let parts: Vec<Option<Real>> = l
        .value
        .split(',')
        .map(|s| s.trim().parse::<Real>().ok().filter(|v| v.is_finite()))
        .collect();
    let [Some(x), Some(y), Some(z)] = parts.as_slice() else {
        return Err(value_error(f, l, "expected three finite numbers `x, y, z`"));
    };
    if [x, y, z].iter().any(|c| !range.contains(**c as f64)) {
        return Err(value_error(
            f,
            l,
            &format!("each of `x, y, z` must be in {range}"),
        ));
    }
    Ok(Vector::new(*x, *y, *z))
}

pub(crate) fn count(f: &ConfigFile, l: &ConfigLine) -> Result<usize, ConfigError> {
    l.value
        .parse::<usize>()
        .map_err(|_| value_error(f, l, "expected a whole number"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every file bound is finite at both ends (a value past it is refused), and the table
    /// has one row per bound.
    #[test]
    fn every_file_bound_is_finite() {
        for b in FILE_BOUNDS {
            for far in [1e30, -1e30] {
                assert!(!b.range.contains(far), "{} accepts {far}", b.keys);
            }
        }
        assert_eq!(markdown_table().lines().count(), FILE_BOUNDS.len() + 2);
    }

    /// The README's table of file bounds is the one the code enforces.
    #[test]
    fn the_readme_bounds_are_current() {
        let readme = include_str!("../../README.md");
        assert!(
            readme.contains(&markdown_table()),
            "README.md's file-bounds table is stale: paste the second table of `cargo run --bin frf-run -- --params`"
        );
    }
}
