//! The closed-form references (issue 6): Huppert's spreading radius, the film law's sheet speed
//! and Bingham's stopping thickness, in the paper's mode and the calibrated mode side by side.

use crate::measure::{cpu_s, G};
use crate::scenes::seed_rest;
use frf::*;
use std::fmt::Write as _;
use std::sync::Arc;

/// The model a reference scene is run in.
#[derive(Clone, Copy, PartialEq)]
pub enum Mode {
    /// The paper's model with this crate's defaults (`FluidParams::default()`).
    PaperDefault,
    /// The paper's model whole (`FluidParams::seed()`).
    PaperSeed,
    /// `model = calibrated` (the material's preset).
    Calibrated,
}

impl Mode {
    pub const ALL: [Mode; 3] = [Mode::PaperDefault, Mode::PaperSeed, Mode::Calibrated];

    pub fn name(self) -> &'static str {
        match self {
            Mode::PaperDefault => "paper's mode (default)",
            Mode::PaperSeed => "paper's mode (seed)",
            Mode::Calibrated => "calibrated",
        }
    }

    /// The parameters for `material`: the paper's modes get its density, viscosity and yield
    /// stress too (they use none of them for the flow: that is what "uncalibrated" means).
    pub fn params(self, material: Material) -> FluidParams {
        let m = FluidParams::preset(material);
        let mut p = match self {
            Mode::Calibrated => return m,
            Mode::PaperDefault => FluidParams::default(),
            Mode::PaperSeed => FluidParams::seed(),
        };
        p.density = m.density;
        p.viscosity = m.viscosity;
        p.yield_stress = m.yield_stress;
        p
    }
}

/// A flat-topped sheet `lx` by `lz` m on a square lattice of spacing `s`, `h0` m thick, its rim
/// vertices at zero thickness (as `tests/calibration` lays it).
pub fn sheet(lx: Real, lz: Real, s: Real, h0: Real) -> Arc<RestShape> {
    let nx = (lx / s).round() as usize + 1;
    let nz = (lz / s).round() as usize + 1;
    let mut pos = Vec::with_capacity(nx * nz);
    for a in 0..nx {
        for b in 0..nz {
            let rim = a == 0 || b == 0 || a == nx - 1 || b == nz - 1;
            pos.push(Vector::new(
                a as Real * s,
                if rim { 0.0 } else { h0 },
                b as Real * s,
            ));
        }
    }
    let k = |a: usize, b: usize| (a * nz + b) as u32;
    let mut tris = Vec::new();
    for a in 0..nx - 1 {
        for b in 0..nz - 1 {
            tris.push([k(a, b), k(a + 1, b), k(a + 1, b + 1)]);
            tris.push([k(a, b), k(a + 1, b + 1), k(a, b + 1)]);
        }
    }
    Arc::new(RestShape::from_mesh(&pos, &tris, None).expect("sheet"))
}

/// The volume each control point carries, m^3: the calibrated mode's fixed shares, the paper's
/// mode's column (SV - SC thickness times the point's third of the SC triangles around it).
pub fn point_volumes(blob: &Blob) -> Vec<f64> {
    if let Some(c) = blob.calibrated() {
        return c.shares().iter().map(|v| *v as f64).collect();
    }
    let areas = blob.column_areas();
    blob.control_points()
        .iter()
        .zip(blob.surface_vertices())
        .zip(&areas)
        .map(|((p, v), a)| (v.distance(*p) * a) as f64)
        .collect()
}

/// The thickness at each control point, m (the calibrated mode's kernel estimate, the paper's
/// mode's SV - SC distance).
pub fn point_thickness(blob: &Blob) -> Vec<Real> {
    if let Some(c) = blob.calibrated() {
        return c.thicknesses().to_vec();
    }
    blob.control_points()
        .iter()
        .zip(blob.surface_vertices())
        .map(|(p, v)| v.distance(*p))
        .collect()
}

/// Huppert's `r_N` from the second moment of the volume about its centre (`3/7 r_N^2` for his
/// profile), m: the front of a discrete blob is blurred, its moment is not.
pub fn second_moment_radius(blob: &Blob) -> f64 {
    let v = point_volumes(blob);
    let total: f64 = v.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return f64::NAN;
    }
    let pts = blob.control_points();
    let (mut cx, mut cz) = (0.0, 0.0);
    for (p, w) in pts.iter().zip(&v) {
        cx += p.x as f64 * w / total;
        cz += p.z as f64 * w / total;
    }
    let m2: f64 = pts
        .iter()
        .zip(&v)
        .map(|(p, w)| ((p.x as f64 - cx).powi(2) + (p.z as f64 - cz).powi(2)) * w)
        .sum();
    (7.0 / 3.0 * m2 / total).sqrt()
}

/// One reference run's outcome in one mode.
pub struct Measured {
    /// The measured quantity (m or m/s).
    pub value: f64,
    /// Huppert only: the fitted exponent of `r_N(t)` over the last decade.
    pub exponent: Option<f64>,
    pub cpu_ms_per_s: f64,
    pub broke: bool,
}

/// Steps `blob` at 1/60 s until `until` s, calling `each` after every frame; returns this
/// thread's CPU time of the steps, s.
pub fn run_until(
    blob: &mut Blob,
    ground: &ParrySurface,
    until: f64,
    mut each: impl FnMut(&Blob),
) -> f64 {
    let mut pipe = FrfPipeline::new();
    let mut cpu = 0.0;
    while blob.time() < until - 1e-6 {
        let c = cpu_s();
        pipe.step(blob, ground, G, 1.0 / 60.0);
        cpu += cpu_s() - c;
        each(blob);
        if !matches!(blob.status(), BlobStatus::Active) {
            break;
        }
    }
    cpu
}

/// Huppert (1982): the seed cap (1 m^3) of basaltic lava without yield stress on flat ground;
/// `r_N` at `t_end` and the exponent of `r_N(t)` over its last decade.
pub fn huppert(mode: Mode, t_end: f64) -> Measured {
    let ground = ParrySurface::heightfield(terrain::flat(60.0, 60.0, 0.0).expect("flat"));
    let mut p = mode.params(Material::BasalticLava);
    p.yield_stress = 0.0;
    let mut blob = BlobBuilder::new(seed_rest())
        .params(p)
        .build(&ground)
        .expect("cap");
    let mut samples = Vec::new();
    let cpu = run_until(&mut blob, &ground, t_end, |b| {
        if b.time() >= t_end / 10.0 {
            samples.push((b.time().ln(), second_moment_radius(b).ln()));
        }
    });
    let n = samples.len() as f64;
    let (mx, my) = samples
        .iter()
        .fold((0.0, 0.0), |a, s| (a.0 + s.0 / n, a.1 + s.1 / n));
    let sxy: f64 = samples.iter().map(|s| (s.0 - mx) * (s.1 - my)).sum();
    let sxx: f64 = samples.iter().map(|s| (s.0 - mx).powi(2)).sum();
    Measured {
        value: second_moment_radius(&blob),
        exponent: (sxx > 0.0).then(|| sxy / sxx),
        cpu_ms_per_s: cpu * 1000.0 / blob.time(),
        broke: !matches!(blob.status(), BlobStatus::Active),
    }
}

/// The film law: an 8 x 6 m sheet 0.3 m thick (0.26 m normal to the ground) of basaltic lava
/// without yield stress on 30 degrees; the mean speed of its middle points over `measure` s
/// after `spin_up` s.
pub fn film(mode: Mode, spin_up: f64, measure: f64) -> Measured {
    let ground = ParrySurface::heightfield(terrain::incline(60.0, 30.0, 0.0).expect("incline"));
    let mut p = mode.params(Material::BasalticLava);
    p.yield_stress = 0.0;
    let mut blob = BlobBuilder::new(sheet(8.0, 6.0, 0.25, 0.3))
        .params(p)
        .build(&ground)
        .expect("sheet");
    let mut cpu = run_until(&mut blob, &ground, spin_up, |_| {});
    let t = 30f32.to_radians();
    let start = blob.control_points().to_vec();
    let centre = blob.mean_point();
    let middle: Vec<usize> = (0..start.len())
        .filter(|&i| {
            let d = start[i] - centre;
            (d.x / t.cos()).abs() < 0.25 * 8.0 && d.z.abs() < 0.2 * 6.0
        })
        .collect();
    let t0 = blob.time();
    cpu += run_until(&mut blob, &ground, spin_up + measure, |_| {});
    let travelled: f64 = middle
        .iter()
        .map(|&i| blob.control_points()[i].distance(start[i]) as f64)
        .sum::<f64>()
        / middle.len().max(1) as f64;
    Measured {
        value: travelled / (blob.time() - t0),
        exponent: None,
        cpu_ms_per_s: cpu * 1000.0 / blob.time(),
        broke: !matches!(blob.status(), BlobStatus::Active),
    }
}

/// Bingham stopping: a 3 m square sheet 0.12 m thick of wet mud on 10 degrees; the mean
/// thickness of the deposit's middle (within a fifth of its length and width of its centre)
/// after `t_end` s.
pub fn bingham(mode: Mode, t_end: f64) -> Measured {
    let ground = ParrySurface::heightfield(terrain::incline(60.0, 10.0, 0.0).expect("incline"));
    let mut blob = BlobBuilder::new(sheet(3.0, 3.0, 0.2, 0.12))
        .params(mode.params(Material::WetMud))
        .position(Vector::new(-2.0, 0.0, 0.0))
        .build(&ground)
        .expect("sheet");
    let cpu = run_until(&mut blob, &ground, t_end, |_| {});
    let h = point_thickness(&blob);
    let (lo, hi) = blob.footprint_bounds();
    let m = blob.mean_point();
    let middle: Vec<Real> = blob
        .control_points()
        .iter()
        .zip(&h)
        .filter(|(q, _)| {
            ((q.x - m.x) / (hi.x - lo.x)).abs() < 0.2 && ((q.z - m.z) / (hi.z - lo.z)).abs() < 0.2
        })
        .map(|(_, h)| *h)
        .collect();
    Measured {
        value: middle.iter().map(|h| *h as f64).sum::<f64>() / middle.len().max(1) as f64,
        exponent: None,
        cpu_ms_per_s: cpu * 1000.0 / blob.time(),
        broke: !matches!(blob.status(), BlobStatus::Active),
    }
}

/// A measured value and its error against the closed form, for the table.
pub fn against(m: &Measured, want: f64, scale: f64, digits: usize, unit: &str) -> String {
    if m.broke || !m.value.is_finite() {
        return "broke | -".into();
    }
    let exponent = m
        .exponent
        .map_or(String::new(), |e| format!(" (exponent {e:.4})"));
    format!(
        "{:.digits$} {unit}{exponent} | {:+.1} %",
        m.value * scale,
        100.0 * (m.value / want - 1.0),
        digits = digits
    )
}

pub fn references_section(smoke: bool, out: &mut String) {
    let g = 9.81f64;
    let lava = FluidParams::preset(Material::BasalticLava);
    let mud = FluidParams::preset(Material::WetMud);
    let nu = (lava.viscosity / lava.density) as f64;
    let (t_huppert, spin_up, measure, t_bingham) = if smoke {
        (2.0, 0.1, 0.2, 1.0)
    } else {
        (100.0, 0.5, 1.0, 200.0)
    };
    let r_huppert = 0.894 * (g * t_huppert / (3.0 * nu)).powf(0.125);
    let theta = 30f64.to_radians();
    let h_film = 0.3 * theta.cos();
    let u_film =
        lava.density as f64 * g * theta.sin() * h_film * h_film / (3.0 * lava.viscosity as f64);
    let h_c = mud.yield_stress as f64 / (mud.density as f64 * g * 10f64.to_radians().sin());
    let _ = writeln!(
        out,
        "\n### Closed-form references: the paper's mode and the calibrated mode\n\n\
         Each reference scene run at 1/60 s frames in three models: the paper's mode with this \
         crate's defaults, the paper's model whole (`preset = seed`), both given the material's \
         density, viscosity and yield stress (which their flow does not use: they have no \
         physical units, so their error is what \"uncalibrated\" loses when the same material is \
         asked for), and the calibrated mode (`model = calibrated`, the material's preset). The \
         same estimator for every mode: Huppert's `r_N` from the second moment of the volume \
         (`r_N^2 = 7/3 sum v_i |x_i - c|^2 / V`, the paper's mode's volume per point its SV - SC \
         column), the film speed as the mean speed of the middle points, the deposit's \
         thickness as the mean over its middle (SV - SC in the paper's mode). CPU: this thread's \
         time per simulated second of the run.\n"
    );
    let _ = writeln!(
        out,
        "| reference | scene | closed form | model | measured | error | CPU ms per simulated s |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|");
    for mode in Mode::ALL {
        let m = huppert(mode, t_huppert);
        let _ = writeln!(
            out,
            "| Huppert `r_N = 0.894 (g V^3 t / (3 nu))^(1/8)` (exponent 1/8 over the last decade) | 1 m^3 seed cap (201 points) of basaltic lava, yield 0, flat, t = {t_huppert} s | {r_huppert:.3} m | {} | {} | {:.2} |",
            mode.name(),
            against(&m, r_huppert, 1.0, 3, "m"),
            m.cpu_ms_per_s
        );
    }
    for mode in Mode::ALL {
        let m = film(mode, spin_up, measure);
        let _ = writeln!(
            out,
            "| film law `rho g sin(theta) h^2 / (3 mu)` | 8 x 6 m sheet of basaltic lava, yield 0, 0.26 m normal on 30 degrees, middle points over {spin_up:.1}-{:.1} s | {u_film:.4} m/s | {} | {} | {:.2} |",
            spin_up + measure,
            mode.name(),
            against(&m, u_film, 1.0, 4, "m/s"),
            m.cpu_ms_per_s
        );
    }
    for mode in Mode::ALL {
        let m = bingham(mode, t_bingham);
        let _ = writeln!(
            out,
            "| Bingham `h_c = tau_y / (rho g sin(theta))` | 3 m square sheet of wet mud 0.12 m thick on 10 degrees, the deposit's middle at t = {t_bingham} s | {:.1} mm | {} | {} | {:.2} |",
            1000.0 * h_c,
            mode.name(),
            against(&m, h_c, 1000.0, 1, "mm"),
            m.cpu_ms_per_s
        );
    }
}
