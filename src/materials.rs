//! Real materials in SI units, for the calibrated model ([`crate::params::ModelKind::Calibrated`]).
//!
//! Each [`Material`] is a density (kg/m^3), a dynamic viscosity (Pa s) and a Bingham yield
//! stress (Pa) taken from the literature. Natural materials vary a lot (a lava's viscosity
//! changes by orders of magnitude as it cools and crystallises, honey's with its water content
//! and temperature, mud's with its sediment fraction): each value below is one representative
//! point, and its documentation says where it comes from and how wide the real range is.
//!
//! ```
//! use frf::{FluidParams, Material};
//! let honey = FluidParams::preset(Material::Honey);
//! assert_eq!(honey.viscosity, 19.0);
//! assert_eq!(honey.model, frf::params::ModelKind::Calibrated);
//! // The same from a config file: `material = honey`.
//! let mut p = FluidParams::default();
//! p.set("material", "honey").unwrap();
//! assert_eq!(p, honey);
//! ```
//!
//! What the numbers mean at game scale (a blob 0.5 m thick, on a 30-degree slope, as the film
//! law `u = rho g sin(theta) h^2 / (3 mu)` and the yield thickness
//! `h_c = tau_y / (rho g sin(theta))` give them) is tabulated in `docs/CALIBRATED.md`, with the
//! Reynolds numbers that say where lubrication theory stops holding.

use crate::math::Real;
use crate::params::Choice;

/// A material with measured properties. See each variant for its source.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Material {
    /// Basaltic lava, as it flows in a channel some way from the vent: density 2600 kg/m^3,
    /// viscosity 1000 Pa s, yield stress 100 Pa.
    ///
    /// - Density: Hawaiian tholeiitic basalt has a specific gravity of about 2.73 below the
    ///   level of vesiculation (Macdonald 1963, "Physical properties of erupting Hawaiian
    ///   magmas", GSA Bulletin 74(8):1071); vesicular flows are lighter, 2210-2425 kg/m^3 on
    ///   Etna's 1974 flows (Lormand et al. 2020, Frontiers in Earth Science 8:590411). 2600 is
    ///   a mildly vesicular flow (range 2200-2800).
    /// - Viscosity: erupting Hawaiian basalt is 200-400 Pa s at 1050-1200 C (Macdonald 1963,
    ///   2-4 x 10^3 poise); Etna's 1974 lavas were about 10^3 Pa s at 1080 C and about 10^5 Pa s
    ///   at 1030 C (Lormand et al. 2020). 1000 Pa s is a flow that has cooled a little (range
    ///   10^2-10^4 Pa s, more as it crystallises).
    /// - Yield stress: field measurements in the Makaopuhi lava lake found a Bingham yield
    ///   strength of order 10^2 Pa (Shaw, Wright, Peck & Okamura 1968, American Journal of
    ///   Science 266:225; quoted from the literature, not re-checked against the paper here);
    ///   yield strengths of 10^2-10^4 Pa are common for cooling flows (the project's reference
    ///   notes, after Hulme 1974, Geophys. J. R. astr. Soc. 39:361, who estimated them from
    ///   levee widths). 100 Pa is the hot end.
    BasalticLava,
    /// Andesitic lava: density 2500 kg/m^3, viscosity 10^6 Pa s, yield stress 10^4 Pa.
    ///
    /// Order-of-magnitude values, not one measured flow (and not re-checked against a stored
    /// source here): silicic lavas span 10^4-10^6 Pa s and andesite flows commonly 10^5-10^7
    /// Pa s; yield strengths estimated from flow dimensions by Hulme's (1974) levee-width
    /// method are of order 10^4-10^5 Pa for such lavas; density 2300-2600 kg/m^3. With `h_c = tau_y / (rho g sin(theta))` of 0.8 m on 30 degrees, a metre-sized
    /// blob of it hardly moves: andesite flows are tens of metres thick.
    AndesiticLava,
    /// Honey (clover, 16 % water, 20 C): density 1420 kg/m^3, viscosity 19 Pa s, no yield
    /// stress (Newtonian).
    ///
    /// Viscosity 190 poise at 20 C for a 16 %-water clover honey, falling to 65 poise at 30 C
    /// and rising to 600 poise at 14 C; a 20 %-water honey is about 20 poise at 25 C (the
    /// classic table of Munro 1943 as given in S. Bogdanov, "Book of Honey", ch. 4, Physical
    /// properties). Specific gravity 1.417-1.423 for 15-18 % water at 20 C (same source).
    /// Range: 2-60 Pa s at room temperatures.
    Honey,
    /// Golden syrup at 20 C: density 1440 kg/m^3, viscosity 72 Pa s (kinematic viscosity
    /// 5 x 10^-2 m^2/s), Newtonian.
    ///
    /// The kinematic viscosity of golden syrup at 20 C is about 500 cm^2/s (M. G. Worster,
    /// "Understanding Fluid Flow", Cambridge 2009, ch. 3, where it is the fluid of the
    /// viscous gravity-current experiment); the density, about 1.44 g/cm^3, is the usual
    /// handbook value for a sugar syrup of about 80 % solids. Strongly temperature dependent:
    /// roughly 50-100 Pa s between 25 and 15 C.
    GoldenSyrup,
    /// Wet mud, a mudflow matrix of silt and clay at a volumetric sediment concentration of
    /// 0.35: density 1580 kg/m^3, viscosity 8.2 Pa s, yield stress 146 Pa (Bingham).
    ///
    /// O'Brien & Julien 1988 ("Laboratory analysis of mudflow properties", J. Hydraulic
    /// Engineering 114(8):877), Table 2, the Aspen pit 1 sample: `tau_y = 0.181
    /// exp(25.7 C_v)` dyn/cm^2 and `eta = 0.0360 exp(22.1 C_v)` poise, here at `C_v` = 0.35.
    /// Density `1000 + C_v (2650 - 1000)` kg/m^3 for quartz-density sediment. Both the yield
    /// stress and the viscosity rise by about three orders of magnitude between `C_v` = 0.10
    /// and 0.40 (same source): mud ranges from a runny slurry to a paste.
    WetMud,
    /// PVA (white or yellow wood) glue: density 1100 kg/m^3, viscosity 4 Pa s, treated as
    /// Newtonian.
    ///
    /// Typical manufacturers' data-sheet values for polyvinyl-acetate wood glues: Brookfield
    /// viscosities of about 3-10 Pa s and specific gravities of about 1.05-1.1 (not checked
    /// against a stored source here). The real glue is shear-thinning with a small apparent
    /// yield stress; this preset keeps only its viscosity.
    PvaGlue,
}

/// A material's SI properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialProperties {
    /// Density, kg/m^3.
    pub density: Real,
    /// Dynamic viscosity, Pa s (for a Bingham fluid, its plastic viscosity).
    pub viscosity: Real,
    /// Bingham yield stress, Pa (0: Newtonian).
    pub yield_stress: Real,
}

impl Material {
    /// Every material, in the order of the documentation.
    pub const ALL: [Material; 6] = [
        Material::BasalticLava,
        Material::AndesiticLava,
        Material::Honey,
        Material::GoldenSyrup,
        Material::WetMud,
        Material::PvaGlue,
    ];

    /// Its name in config files (`material = basaltic_lava`).
    pub fn name(self) -> &'static str {
        Choice::name(self)
    }

    /// The material of a config-file name, if it is one.
    pub fn from_name(name: &str) -> Option<Material> {
        <Self as Choice>::from_name(name)
    }

    /// Its density, viscosity and yield stress (sources in the variant's documentation).
    pub fn properties(self) -> MaterialProperties {
        let (density, viscosity, yield_stress) = match self {
            Material::BasalticLava => (2600.0, 1000.0, 100.0),
            Material::AndesiticLava => (2500.0, 1.0e6, 1.0e4),
            Material::Honey => (1420.0, 19.0, 0.0),
            Material::GoldenSyrup => (1440.0, 72.0, 0.0),
            Material::WetMud => (1580.0, 8.2, 146.0),
            Material::PvaGlue => (1100.0, 4.0, 0.0),
        };
        MaterialProperties {
            density,
            viscosity,
            yield_stress,
        }
    }
}

// The names in config files, in the order of `Material::ALL`.
impl Choice for Material {
    const NAMES: &'static [&'static str] = &[
        "basaltic_lava",
        "andesitic_lava",
        "honey",
        "golden_syrup",
        "wet_mud",
        "pva_glue",
    ];
    const ALL: &'static [Self] = &Material::ALL;
}
crate::params::value::choice_value!(Material);

impl std::fmt::Display for Material {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in Material::ALL {
            assert_eq!(Material::from_name(m.name()), Some(m));
            assert_eq!(Material::from_name(&m.name().to_uppercase()), Some(m));
        }
        assert_eq!(Material::from_name("lava"), None);
    }

    #[test]
    fn wet_mud_is_o_brien_and_julien_at_a_concentration_of_0_35() {
        // Table 2, Aspen pit 1: dyn/cm^2 and poise, 10x the SI units.
        let cv: f64 = 0.35;
        let tau = 0.181 * (25.7 * cv).exp() / 10.0;
        let eta = 0.0360 * (22.1 * cv).exp() / 10.0;
        let rho = 1000.0 + cv * (2650.0 - 1000.0);
        let p = Material::WetMud.properties();
        assert!((p.yield_stress as f64 / tau - 1.0).abs() < 0.01, "{tau}");
        assert!((p.viscosity as f64 / eta - 1.0).abs() < 0.01, "{eta}");
        assert!((p.density as f64 / rho - 1.0).abs() < 0.01, "{rho}");
    }

    #[test]
    fn every_material_lies_in_the_parameter_table_ranges() {
        // A preset the table would refuse could not be written back to a config file.
        for m in Material::ALL {
            let p = crate::FluidParams::preset(m);
            p.validate().unwrap();
            for key in ["density", "viscosity", "yield_stress"] {
                let mut q = crate::FluidParams::default();
                q.set("model", "calibrated").unwrap();
                q.set(key, &p.get(key).unwrap()).unwrap();
            }
        }
        assert_eq!(Material::NAMES.len(), Material::ALL.len());
    }

    #[test]
    fn golden_syrup_has_the_kinematic_viscosity_of_its_source() {
        let p = Material::GoldenSyrup.properties();
        assert!((p.viscosity / p.density - 0.05).abs() < 1e-3);
    }
}
