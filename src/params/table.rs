//! The parameter table: one row per key, from which the [`FluidParams`] struct, its
//! [`Default`], [`FluidParams::seed`], [`PARAM_SPECS`] (and so `set`, `get`, `validate`, the
//! README's table and every range error) are generated.
//!
//! A row is the field's documentation, `name: type = default`, `seed VALUE` where the paper's
//! model differs, then `unit`, the range (omitted for enums and booleans, whose names are the
//! range) and the one-line effect of the README.
//!
//! Every range is finite: it keeps each value where the model's arithmetic stays finite in
//! `f32` (no speed, energy or volume overflows) and where a step costs bounded time. The
//! bounds are physical: masses and forces a game blob can have, SI material values spanning
//! the known fluids (densities of 1 to 1e5 kg/m^3, viscosities up to 1e13 Pa s, glacier ice),
//! times from a microsecond to an hour.

use super::value::{ParamValue, Range};
use super::{
    DampingRule, KernelShape, ModelKind, NeighbourSearch, NormalRule, RedistributionRule,
    SlopeRule, SlopeSampling, ZeroRepulsion,
};
use crate::error::ParamError;
use crate::materials::Material;
use crate::math::Real;

/// One parameter's name, unit, range and meaning, and how it is read and written.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    /// The key in config files.
    pub key: &'static str,
    /// The unit, or "-".
    pub unit: &'static str,
    /// The allowed values.
    pub range: Range,
    /// What it does.
    pub effect: &'static str,
    /// How the stored value is reached; `None` for `preset` and `material`, which set several.
    pub(crate) access: Option<Access>,
}

/// Reading, writing and range-checking one stored field.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Access {
    /// The value as [`FluidParams::set`] reads it.
    pub(crate) get: fn(&FluidParams) -> String,
    /// Parses and stores a value (its range is checked apart).
    pub(crate) set: fn(&mut FluidParams, &str, &str) -> Result<(), ParamError>,
    /// The value as a number, for [`Range::check`].
    pub(crate) number: fn(&FluidParams) -> f64,
}

/// `$a` if given, else `$b`.
macro_rules! given_or {
    (; $b:expr) => {
        $b
    };
    ($a:expr; $b:expr) => {
        $a
    };
}

macro_rules! param_table {
    (
        $(#[$smeta:meta])*
        pub struct FluidParams {
            $(
                $(#[$meta:meta])*
                $field:ident: $ty:ty = $default:expr $(, seed $seed:expr)?;
                $unit:literal $(, $range:expr)?; $effect:literal;
            )*
        }
    ) => {
        $(#[$smeta])*
        pub struct FluidParams {
            $( $(#[$meta])* pub $field: $ty, )*
        }

        impl Default for FluidParams {
            fn default() -> Self {
                Self { $( $field: $default, )* }
            }
        }

        impl FluidParams {
            /// The paper's model whole: every departure switched back to the seed's rule.
            ///
            /// All pairs with the mean-distance kernel (F_max = 1 N, since above about 2 N/kg
            /// that kernel scrambles the mesh), the lowest-sample slope, the cross-product
            /// normal, the per-frame B, no threshold, no tangent projection, the sharp
            /// redistribution curve, no volume correction and no sub-steps.
            pub fn seed() -> Self {
                Self { $( $field: given_or!($($seed)?; $default), )* }
            }
        }

        /// Every parameter that [`FluidParams::set`] and the `.info` files accept, in the
        /// README's order: `preset` and `material` (which set several values), then one row
        /// per field.
        pub const PARAM_SPECS: &[ParamSpec] = &[
            PRESET,
            MATERIAL,
            $(
                ParamSpec {
                    key: stringify!($field),
                    unit: $unit,
                    range: given_or!($($range)?; <$ty as ParamValue>::RANGE),
                    effect: $effect,
                    access: Some(Access {
                        get: |p| ParamValue::show(p.$field),
                        set: |p, key, text| {
                            p.$field = ParamValue::parse(key, text)?;
                            Ok(())
                        },
                        number: |p| ParamValue::number(p.$field),
                    }),
                },
            )*
        ];
    };
}

const PRESET: ParamSpec = ParamSpec {
    key: "preset",
    unit: "-",
    range: Range::Names(&["default", "seed"]),
    effect: "start from the crate's model or the paper's whole (applied before the other keys)",
    access: None,
};

const MATERIAL: ParamSpec = ParamSpec {
    key: "material",
    unit: "-",
    range: <Material as ParamValue>::RANGE,
    effect: "measured density, viscosity, yield_stress and model = calibrated (after preset, before the others)",
    access: None,
};

param_table! {
    /// All the model's parameters. Units are SI: metres, seconds, kilograms.
    ///
    /// ```
    /// use frf::FluidParams;
    /// let mut p = FluidParams::default();
    /// p.adhesion = 0.97; // a muddier, stickier mass
    /// p.validate().unwrap();
    /// p.set("max_repulsion", "3.0").unwrap();
    /// assert!(p.set("adhesion", "1.5").is_err()); // B lies in [0, 1]
    /// ```
    #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
    #[derive(Debug, Clone, PartialEq)]
    pub struct FluidParams {
        /// Which model moves the points: the paper's or the calibrated one.
        model: ModelKind = ModelKind::Paper;
            "-"; "the paper's unitless laws, or lubrication theory in SI units (docs/CALIBRATED.md)";
        /// `m`, the model mass of one control point, kg: only `max_repulsion / point_mass`
        /// matters to the sliding. (The physical mass of the blob comes from `density`.)
        point_mass: Real = 1.0;
            "kg", Range::closed(1e-6, 1e6); "m; only max_repulsion/point_mass matters";
        /// The fluid's density, kg/m^3: the blob's mass (density x rest volume) in flight, the
        /// momentum it gives to props it hits, and the buoyancy of props in it. 2600 is
        /// basaltic lava.
        density: Real = 2600.0;
            "kg/m^3", Range::closed(1.0, 1e5); "the blob's mass, the momentum it gives props, their buoyancy";
        /// The fluid's dynamic viscosity, Pa s: the drag on props moving through it (Stokes'
        /// law on the volume they displace) and, in the calibrated model, the flow itself.
        /// 1000 is a basaltic lava; honey is about 19 (see [`crate::Material`]).
        viscosity: Real = 1000.0;
            "Pa s", Range::closed(0.0, 1e13); "drag on props moving through the fluid; the calibrated model's flow";
        /// The Bingham yield stress `tau_y`, Pa (calibrated model): a layer thinner than
        /// `h_c = tau_y / (rho g sin(theta))` does not flow, and a thicker one flows slower by
        /// Hulme's factor. 0 is a Newtonian fluid. Mud and cooling lava have one.
        yield_stress: Real = 0.0;
            "Pa", Range::closed(0.0, 1e7); "calibrated: no flow thinner than h_c = yield_stress/(density g sin theta)";
        /// `F_max`, the repulsion at `d_min` and below, N. Higher spreads faster and wider.
        max_repulsion: Real = 5.0, seed 1.0;
            "N", Range::closed(0.0, 1e8); "F_max; spreads faster and, with the mean-distance rule, wider";
        /// The repulsion kernel's shape.
        kernel: KernelShape = KernelShape::Linear;
            "-"; "repulsion kernel shape";
        /// Where the repulsion falls to zero.
        zero_repulsion: ZeroRepulsion = ZeroRepulsion::Local, seed ZeroRepulsion::MeanDistance;
            "-"; "where repulsion ends: local (settles) or the paper's mean pair distance";
        /// With [`ZeroRepulsion::Local`], `d0` as a multiple of the rest nearest-neighbour
        /// spacing (unitless). The blob settles once its points sit about `d0` apart, so this
        /// sets how far it spreads: about this factor times its rest radius.
        zero_repulsion_factor: Real = 1.5;
            "-", Range::above(1.0, 100.0); "local d0 over rest spacing: final spread ~ this x rest radius";
        /// How the repulsion pairs are found.
        neighbour_search: NeighbourSearch = NeighbourSearch::Grid, seed NeighbourSearch::AllPairs;
            "-"; "grid is O(n) with the same forces; all_pairs is the paper's O(n^2)";
        /// `B`, the adhesion, in [0, 1], as the velocity kept over one `reference_dt`:
        /// 0 sticks, 1 slides without friction. 0.9 is lava-like (0.74 m/s on 30 degrees), 0.97
        /// mud-like.
        adhesion: Real = 0.9;
            "- per reference_dt", Range::closed(0.0, 1.0); "B: velocity kept per reference_dt; 0 sticks, 1 no friction";
        /// The time step over which `adhesion` is defined, s.
        reference_dt: Real = 1.0 / 60.0;
            "s", Range::closed(1e-6, 1.0); "the step over which B is defined";
        /// How B damps the velocity.
        damping: DampingRule = DampingRule::Exact, seed DampingRule::PerFrame;
            "-"; "how B is applied; exact is frame-rate independent";
        /// A point whose downhill gravity pull (m/s^2) is below this does not slide: the
        /// threshold is taken off the pull, like a yield stress. 0 is the paper's (everything
        /// slides).
        adhesion_threshold: Real = 0.3, seed 0.0;
            "m/s^2", Range::closed(0.0, 1e3); "downhill pull held by adhesion; gentler slopes do not slide";
        /// How the downhill direction is taken.
        slope: SlopeRule = SlopeRule::FittedPlane, seed SlopeRule::LowestSample;
            "-"; "downhill direction from a plane fit or the paper's lowest sample";
        /// How the SC normal is computed.
        normal: NormalRule = NormalRule::FittedPlane, seed NormalRule::SampleCross;
            "-"; "SC normal from the plane fit or the paper's cross product";
        /// How the ground is sampled.
        sampling: SlopeSampling = SlopeSampling::Ring;
            "-"; "ring of rays (paper) or one ray with the surface normal";
        /// `r_s`, the radius of the sampling ring, m.
        sample_radius: Real = 0.05;
            "m", Range::closed(1e-6, 100.0); "r_s, radius of the sampling ring";
        /// `n_s`, the number of samples on the ring (3 to 64).
        sample_count: usize = 8;
            "-", Range::whole(3, 64); "n_s, rays on the ring";
        /// Keep the velocity in the ground's tangent plane after the point is put back on the
        /// surface (the paper keeps any normal component, which chatters).
        tangent_velocity: bool = true, seed false;
            "-"; "keep H in the ground's tangent plane";
        /// Height above a point from which its downward rays start, m.
        probe_up: Real = 1.0;
            "m", Range::closed(1e-6, 1e4); "rays start this far above the point";
        /// How far below a point its downward rays look, m. A point that finds no surface
        /// within it has left the ground (over an edge) and falls freely until it lands.
        probe_down: Real = 10.0;
            "m", Range::closed(1e-6, 1e4); "rays look this far below the point";
        /// The steepest rise a point climbs, degrees: a steeper step up (a wall, a prop's side)
        /// stops the point and takes its velocity into the wall.
        max_climb_slope: Real = 60.0;
            "degrees", Range::above(0.0, 90.0); "steeper rises (walls, prop sides) stop a point";
        /// `lambda_min`; `lambda_max = lambda_min + 1` (unitless). The highest point keeps
        /// `lambda_min` of its rest thickness, the lowest `lambda_max`.
        lambda_min: Real = 0.25;
            "-", Range::closed(0.0, 10.0); "thickness kept at the highest point; lambda_max = lambda_min + 1";
        /// The shape of the redistribution function.
        redistribution: RedistributionRule = RedistributionRule::Blended, seed RedistributionRule::Sharp;
            "-"; "lambda blends to 1 on flat ground, or the paper's curve at any dy";
        /// With [`RedistributionRule::Blended`], the height span dy, m, over which lambda
        /// blends from 1 (flat ground) to the full cosine curve.
        redistribution_blend: Real = 0.1;
            "m", Range::closed(1e-6, 1e3); "height span over which lambda blends in";
        /// Rescale the thickness every step so the closed SV + SC surface keeps its rest
        /// volume.
        volume_correction: bool = true, seed false;
            "-"; "rescale thickness to keep the rest volume";
        /// The smallest thickness scale the volume correction may apply (unitless).
        volume_scale_min: Real = 0.05;
            "-", Range::above(0.0, 1.0); "smallest thickness scale of the volume correction";
        /// The largest thickness scale the volume correction may apply (unitless).
        volume_scale_max: Real = 20.0;
            "-", Range::closed(1.0, 1e3); "largest thickness scale of the volume correction";
        /// The largest internal time step, s: a longer frame is cut into equal sub-steps.
        /// 0 means one step per frame (the paper's).
        max_substep: Real = 1.0 / 60.0, seed 0.0;
            "s", Range::zero_or(1e-6, 1.0); "largest internal step; 0 = one step per frame";
        /// The most sub-steps one frame may take; simulated time beyond them is dropped (and
        /// reported in the step statistics).
        max_substeps: u32 = 240;
            "-", Range::whole(1, 100_000); "most sub-steps per frame";
        /// A blob whose every control point stays slower than this, m/s, for `sleep_time`
        /// falls asleep: its velocities are zeroed and its steps cost next to nothing until
        /// something touches it or its ground changes. 0 never sleeps.
        sleep_speed: Real = 5e-5, seed 0.0;
            "m/s", Range::closed(0.0, 1e3); "a blob slower than this for sleep_time sleeps (costs ~nothing); 0 never sleeps";
        /// How long a blob must stay below `sleep_speed` to fall asleep, s.
        sleep_time: Real = 2.0;
            "s", Range::closed(0.0, 3600.0); "how long a blob must stay below sleep_speed to fall asleep";
    }
}
