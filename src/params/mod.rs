//! Every parameter of the FRF model: its unit, default, range and validation.
//!
//! [`FluidParams::default()`] is the crate's model, with each fix of the model page applied;
//! [`FluidParams::seed()`] is the paper's model whole. Each rule that departs from the paper is
//! an enum here, so any single departure can be switched back for comparison.
//!
//! Parameters are set from code (the fields are public, or [`FluidParams::set`] by name) and
//! from `parameter=value` files (see [`crate::io::config`]). [`FluidParams::validate`] checks
//! every range; a blob is only built from valid parameters.
//!
//! Each parameter is one row of a table (its name, type, default, the paper's value, unit,
//! range and effect), from which the struct, [`FluidParams::seed`], [`PARAM_SPECS`],
//! `set`, `get`, `validate`, the README's table (`frf-run --params`) and the range errors
//! are all generated, so they cannot drift apart.
//!
//! # What the readers guarantee
//!
//! - **Ranges.** Every range is finite ([`Range`]): a value outside it, NaN or infinite is a
//!   [`ParamError`] (`parameter `adhesion` = 1.5: must be in [0, 1]`), and nothing is
//!   changed. The bounds are physical (see the README's table) and keep the model's `f32`
//!   arithmetic finite. Relations between parameters (a positive viscosity in the
//!   calibrated model) are checked by [`FluidParams::validate`], and the repulsion's
//!   stability at the step actually taken by [`FluidParams::check_stiffness`].
//! - **Files** (`.info`, `config.txt`, `.scene`, OBJ) are UTF-8 with or without a
//!   byte-order mark, with `\n`, `\r\n` or `\r` line endings, at most
//!   [`MAX_TEXT_BYTES`](crate::io::text::MAX_TEXT_BYTES). Errors are
//!   [`ConfigError`](crate::error::ConfigError)s or
//!   [`MeshFileError`](crate::error::MeshFileError)s that name the file and the line
//!   (`fluido.obj.info:3: unknown parameter `adhesoin` (did you mean `adhesion`?)`), quote
//!   at most 80 characters of the input, and come in bounded time whatever the file holds.
//! - **Sizes and run settings** read from scene files have the bounds of
//!   [`crate::io::bounds`] ([`DT_RANGE`](crate::io::bounds::DT_RANGE),
//!   [`REPORT_INTERVAL_RANGE`](crate::io::bounds::REPORT_INTERVAL_RANGE),
//!   [`MAX_BLOB_POINTS`](crate::blob::MAX_BLOB_POINTS), ...; all listed with what each
//!   keeps bounded in [`FILE_BOUNDS`](crate::io::bounds::FILE_BOUNDS)): a blob has at most
//!   100 000 points whether read from a file, generated or built (30 to 70 MB, and a bounded
//!   time per step), a parametric terrain at
//!   most 2049 x 2049 samples (16 MB of heights), an OBJ vertex coordinates within
//!   [`MAX_COORDINATE`](crate::io::obj::MAX_COORDINATE).

mod table;
pub(crate) mod value;
mod vent_table;

pub use table::{FluidParams, ParamSpec, PARAM_SPECS};
pub(crate) use value::parse_real;
pub use value::{Choice, ParamValue, Range};
pub use vent_table::VENT_SPECS;

use crate::error::ParamError;
use crate::materials::Material;
use crate::math::Real;

/// The repulsion kernel's shape (the paper's figure 20 is the linear one).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum KernelShape {
    /// `F(d) = F_max clamp((d0 - d)/(d0 - d_min), 0, 1)`: the paper's `NJ_OGL_FLUIDO_LIN`.
    Linear,
    /// The same ends with a smoothstep in between (zero slope at `d_min` and `d0`).
    Smooth,
}

/// Where the repulsion falls to zero (`d0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ZeroRepulsion {
    /// `d0 = zero_repulsion_factor x` the mean nearest-neighbour spacing at rest: a local
    /// kernel, so the blob settles at a finite radius and a neighbour grid is exact and O(n).
    Local,
    /// `d0` = the mean distance over all pairs of control points at rest: the paper's rule
    /// (every blob spreads to about six times its rest radius).
    MeanDistance,
}

/// How the repulsion finds the pairs it sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum NeighbourSearch {
    /// Every pair, O(n^2): the paper's.
    AllPairs,
    /// A uniform grid with cells as large as the kernel's reach: O(n), and bitwise the same
    /// forces as [`NeighbourSearch::AllPairs`] (pairs are summed in the same order).
    Grid,
}

/// How the velocity H is damped by the adhesion B.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DampingRule {
    /// Exact exponential decay, `k = -ln(B)/reference_dt`:
    /// `H <- e^(-k dt) H + L (1 - e^(-k dt))/k`. The result does not depend on the frame rate.
    Exact,
    /// `H <- B^(dt/reference_dt) (H + L dt)`: the per-frame rule rescaled to dt (first order).
    PowerOfDt,
    /// `H <- B (H + L dt)` once per frame, whatever dt: the paper's rule (its own warning:
    /// "this method ignores the time step").
    PerFrame,
}

/// How the downhill direction S is taken from the ground samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SlopeRule {
    /// A least-squares plane through the samples; S is its steepest descent, zero where level.
    FittedPlane,
    /// `S = P_min - P` towards the lowest sample: the paper's (snaps to the sample directions).
    LowestSample,
}

/// How the SC normal N is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum NormalRule {
    /// The fitted plane's normal, oriented up, at the point's new position.
    FittedPlane,
    /// `N = (A - P) x (B - P)` from two ring samples taken before the move: the paper's.
    /// The two samples are taken in the order that points N up on flat ground (the literal
    /// order of the ring points it down, which would put SV under the ground).
    SampleCross,
}

/// How the ground around a point is sampled (steps 1 and 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum SlopeSampling {
    /// `sample_count` downward rays on a circle of `sample_radius`: the paper's.
    Ring,
    /// One downward ray, whose hit normal gives the slope: cheaper, blind to features smaller
    /// than the surface's triangles.
    SingleRay,
}

/// The shape of the redistribution function `lambda = r(dy, y_P)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RedistributionRule {
    /// The cosine curve, blended smoothly towards 1 as dy goes to 0 so a blob on flat ground
    /// keeps its rest shape.
    Blended,
    /// The cosine curve at every dy > 0 (lambda = 1 only at dy = 0 exactly): the paper's, as
    /// far as its lost formula can be read.
    Sharp,
}

/// Which model moves the control points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ModelKind {
    /// The FRF model: the paper's unitless laws (repulsion, adhesion B, redistribution lambda),
    /// with the crate's fixes (see the README).
    Paper,
    /// Lubrication theory in SI units (see [`crate::calibrated`] and `docs/CALIBRATED.md`):
    /// each point carries a fixed share of the volume, thickness comes from a kernel estimate,
    /// and points move with the viscous film law driven by the ground's slope and the free
    /// surface's, with `viscosity`, `density` and `yield_stress`. The paper's knobs
    /// (repulsion, adhesion, redistribution) are not used.
    Calibrated,
}

value::choices!(KernelShape { "linear" => Linear, "smooth" => Smooth });
value::choices!(ZeroRepulsion { "local" => Local, "mean_distance" => MeanDistance });
value::choices!(NeighbourSearch { "grid" => Grid, "all_pairs" => AllPairs });
value::choices!(DampingRule {
    "exact" => Exact,
    "power_of_dt" => PowerOfDt,
    "per_frame" => PerFrame,
});
value::choices!(SlopeRule { "fitted_plane" => FittedPlane, "lowest_sample" => LowestSample });
value::choices!(NormalRule { "fitted_plane" => FittedPlane, "sample_cross" => SampleCross });
value::choices!(SlopeSampling { "ring" => Ring, "single_ray" => SingleRay });
value::choices!(RedistributionRule { "blended" => Blended, "sharp" => Sharp });
value::choices!(ModelKind { "paper" => Paper, "calibrated" => Calibrated });

impl FluidParams {
    /// Sets one parameter by its config-file name. On error nothing changes.
    ///
    /// The value is checked on its own here; relations between parameters are checked by
    /// [`FluidParams::validate`].
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamError> {
        let mut next = self.clone();
        match key {
            "preset" => {
                next = match value.trim().to_ascii_lowercase().as_str() {
                    "default" => Self::default(),
                    "seed" => Self::seed(),
                    _ => {
                        let why = spec(key).map(|s| s.range.requirement());
                        return Err(ParamError::new(key, value, why.unwrap_or_default()));
                    }
                }
            }
            "material" => next.apply_material(<Material as ParamValue>::parse(key, value)?),
            _ => {
                let access = spec(key)
                    .and_then(|s| s.access)
                    .ok_or_else(|| ParamError::new(key, value, "unknown parameter"))?;
                (access.set)(&mut next, key, value)?;
                // Quoted as the user wrote it, not as f32 prints it (3e38, not 39 digits).
                next.check_one(key)
                    .map_err(|e| ParamError::new(key, value.trim(), e.reason))?;
            }
        }
        *self = next;
        Ok(())
    }

    /// The value of the parameter named `key`, as [`FluidParams::set`] reads it, or `None`
    /// for an unknown key (and for `preset` and `material`, which are not stored).
    pub fn get(&self, key: &str) -> Option<String> {
        spec(key).and_then(|s| s.access).map(|a| (a.get)(self))
    }

    /// The parameter table of the README: key, unit, range, default, paper's value, effect.
    pub fn markdown_table() -> String {
        let (d, s) = (Self::default(), Self::seed());
        let mut out = String::from(
            "| key | unit | range | default | `preset = seed` | effect |\n|---|---|---|---|---|---|\n",
        );
        for spec in PARAM_SPECS.iter().filter(|s| s.access.is_some()) {
            let dv = d.get(spec.key).unwrap_or_default();
            let sv = s.get(spec.key).unwrap_or_default();
            let sv = if sv == dv {
                "same".to_string()
            } else {
                format!("`{sv}`")
            };
            out.push_str(&format!(
                "| `{}` | {} | {} | `{}` | {} | {} |\n",
                spec.key, spec.unit, spec.range, dv, sv, spec.effect
            ));
        }
        out
    }

    /// True when `key` is a parameter name that [`FluidParams::set`] accepts.
    pub fn is_key(key: &str) -> bool {
        spec(key).is_some()
    }

    /// True for the keys that name one stored value (all but `preset` and `material`, which
    /// set several).
    pub fn is_stored(key: &str) -> bool {
        spec(key).is_some_and(|s| s.access.is_some())
    }

    /// The crate's default parameters with a material's measured density, viscosity and
    /// yield stress, in the calibrated model (`material = NAME` in a config file).
    pub fn preset(material: Material) -> Self {
        let mut p = Self::default();
        p.apply_material(material);
        p
    }

    /// Sets the material's density, viscosity and yield stress, and the calibrated model.
    pub fn apply_material(&mut self, material: Material) {
        let m = material.properties();
        self.density = m.density;
        self.viscosity = m.viscosity;
        self.yield_stress = m.yield_stress;
        self.model = ModelKind::Calibrated;
    }

    /// Checks the range of the parameter named `key`, and the relations it takes part in
    /// (the others are not looked at).
    fn check_one(&self, key: &str) -> Result<(), ParamError> {
        let Some((range, access)) = spec(key).and_then(|s| Some((s.range, s.access?))) else {
            return Ok(());
        };
        range.check(key, (access.number)(self)).map_err(|e| {
            // As `get` writes it, unless f32 would print dozens of digits (3e38).
            let shown = (access.get)(self);
            let shown = if shown.len() > 16 {
                format!("{:e}", (access.number)(self) as Real)
            } else {
                shown
            };
            ParamError::new(key, shown, e.reason)
        })?;
        // The film law divides by the viscosity.
        if key == "viscosity" && self.model == ModelKind::Calibrated && self.viscosity <= 0.0 {
            return Err(ParamError::new(
                key,
                self.viscosity,
                "must be > 0 in the calibrated model",
            ));
        }
        Ok(())
    }

    /// Checks every parameter's range. The first bad one is named in the error.
    pub fn validate(&self) -> Result<(), ParamError> {
        for spec in PARAM_SPECS {
            self.check_one(spec.key)?;
        }
        Ok(())
    }

    /// Checks that the repulsion is stable at the steps these parameters take, given the
    /// largest stable step `stable_dt` of a blob's repulsion ([`crate::Blob::stable_dt`]) and
    /// the frame step `frame_dt` it is stepped with, s.
    ///
    /// With sub-steps (`max_substep > 0`) a frame of `reference_dt` must fit in
    /// `max_substeps` stable steps; without (`max_substep = 0`, as `preset = seed` sets) every
    /// frame is one step, so `frame_dt` itself must be stable. Beyond the bound the explicit
    /// integration of the repulsion diverges: points fly off at thousands of m/s.
    pub fn check_stiffness(&self, stable_dt: Real, frame_dt: Real) -> Result<(), ParamError> {
        let too_stiff = |detail: String| {
            Err(ParamError::new(
                "max_repulsion",
                self.max_repulsion,
                format!("too stiff: a stable step is {stable_dt:.2e} s, {detail}"),
            ))
        };
        if self.max_substep > 0.0 {
            if stable_dt.is_nan() || stable_dt * (self.max_substeps as Real) < self.reference_dt {
                return too_stiff(format!(
                    "so one reference step of {:.4} s would need more than max_substeps = {} \
                     sub-steps",
                    self.reference_dt, self.max_substeps
                ));
            }
        } else if stable_dt.is_nan() || frame_dt.is_nan() || frame_dt > stable_dt {
            return too_stiff(format!(
                "but with max_substep = 0 every frame of {frame_dt:.4} s is one step: lower \
                 max_repulsion or set max_substep"
            ));
        }
        Ok(())
    }

    /// `lambda_max = lambda_min + 1`.
    pub fn lambda_max(&self) -> Real {
        self.lambda_min + 1.0
    }
}

/// The table's row for `key`.
fn spec(key: &str) -> Option<&'static ParamSpec> {
    PARAM_SPECS.iter().find(|s| s.key == key)
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_seed_are_valid() {
        FluidParams::default().validate().unwrap();
        FluidParams::seed().validate().unwrap();
    }

    #[test]
    fn every_range_is_finite_and_its_ends_hold() {
        // No key accepts a value that overflows f32 arithmetic; each range refuses just
        // beyond its ends and accepts its ends (or 0 for `0 or [lo, hi]`).
        for s in PARAM_SPECS.iter().filter(|s| s.access.is_some()) {
            let Range::Real { lo, hi, .. } = s.range else {
                continue;
            };
            assert!(lo.is_finite() && hi.is_finite() && hi <= 1e13, "{}", s.key);
            let mut p = FluidParams::default();
            assert!(
                p.set(s.key, &(hi * 10.0 + 1.0).to_string()).is_err(),
                "{}",
                s.key
            );
            assert!(p.set(s.key, &(lo - 1.0).to_string()).is_err(), "{}", s.key);
            assert!(p.set(s.key, &hi.to_string()).is_ok(), "{}", s.key);
        }
    }

    #[test]
    fn an_out_of_range_value_is_quoted_as_written() {
        let mut p = FluidParams::default();
        let e = p.set("point_mass", "3e38").unwrap_err();
        assert_eq!(
            e.to_string(),
            "parameter `point_mass` = 3e38: must be in [1e-6, 1e6]"
        );
        let e = p.set("max_substep", "1e-30").unwrap_err();
        assert_eq!(e.reason, "must be 0 or [1e-6, 1]");
        p.point_mass = 3e38;
        assert_eq!(p.validate().unwrap_err().value, "3e38");
        let e = p.set("max_substeps", "5000000000").unwrap_err();
        assert_eq!(e.reason, "must be in 1 to 100000");
    }

    #[test]
    fn every_spec_key_is_settable() {
        // Each listed key takes some value: the table and `set` cannot drift apart.
        let samples = [
            "default",
            "honey",
            "paper",
            "1",
            "linear",
            "local",
            "2",
            "grid",
            "exact",
            "fitted_plane",
            "ring",
            "true",
            "blended",
            "0.5",
            "8",
        ];
        for spec in PARAM_SPECS {
            let mut p = FluidParams::default();
            assert!(
                samples.iter().any(|v| p.set(spec.key, v).is_ok()),
                "no sample value accepted for {}",
                spec.key
            );
        }
    }

    #[test]
    fn a_bad_value_changes_nothing_and_names_the_key() {
        let mut p = FluidParams::default();
        let before = p.clone();
        let e = p.set("adhesion", "1.5").unwrap_err();
        assert_eq!(e.key, "adhesion");
        assert!(e.reason.contains("[0, 1]"));
        assert_eq!(p, before);
        assert_eq!(p.set("nope", "1").unwrap_err().reason, "unknown parameter");
        assert!(p.set("sample_count", "2").is_err());
        assert!(p
            .set("kernel", "cubic")
            .unwrap_err()
            .reason
            .contains("linear"));
        assert!(p.set("max_repulsion", "NaN").is_err());
    }

    #[test]
    fn get_reads_back_what_set_wrote() {
        for p in [FluidParams::default(), FluidParams::seed()] {
            let mut q = FluidParams::default();
            for spec in PARAM_SPECS.iter().filter(|s| FluidParams::is_stored(s.key)) {
                let v = p.get(spec.key).expect(spec.key);
                q.set(spec.key, &v).unwrap();
            }
            assert_eq!(p, q);
        }
    }

    #[test]
    fn the_readme_table_is_current() {
        let readme = include_str!("../../README.md");
        assert!(
            readme.contains(&FluidParams::markdown_table()),
            "README.md's parameter table is stale: paste `cargo run --bin frf-run -- --params`"
        );
    }

    #[test]
    fn a_material_sets_the_si_values_and_the_calibrated_model() {
        use crate::materials::Material;
        for m in Material::ALL {
            let mut p = FluidParams::default();
            p.set("material", m.name()).unwrap();
            assert_eq!(p, FluidParams::preset(m));
            assert_eq!(p.model, ModelKind::Calibrated);
            assert_eq!(p.viscosity, m.properties().viscosity);
            p.validate().unwrap();
        }
        let e = FluidParams::default().set("material", "lava").unwrap_err();
        assert!(e.reason.contains("basaltic_lava"), "{}", e.reason);
        assert!(FluidParams::default().get("material").is_none());
        let mut p = FluidParams::default();
        assert!(p.set("yield_stress", "-1").is_err());
        p.set("model", "calibrated").unwrap();
        assert_eq!(p.get("model").unwrap(), "calibrated");
        // The film law divides by the viscosity.
        assert!(p
            .set("viscosity", "0")
            .unwrap_err()
            .reason
            .contains("calibrated"));
        p.model = ModelKind::Paper;
        p.viscosity = 0.0;
        p.validate().unwrap();
        p.model = ModelKind::Calibrated;
        assert_eq!(p.validate().unwrap_err().key, "viscosity");
    }

    #[test]
    fn preset_seed_switches_every_departure() {
        let mut p = FluidParams::default();
        p.set("preset", "seed").unwrap();
        assert_eq!(p, FluidParams::seed());
        assert_eq!(p.damping, DampingRule::PerFrame);
        assert!(!p.volume_correction);
    }
}
