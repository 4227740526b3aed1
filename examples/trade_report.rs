//! The speed/accuracy trade report (issue 5), one command:
//!
//! ```text
//! cargo run --release --example trade_report                      # the full report (minutes)
//! cargo run --release --example trade_report --features parallel  # with the parallel rows
//! cargo run --release --example trade_report -- --smoke           # CI: short runs, seconds
//! ```
//!
//! It runs the fixed reference scenes (spreading on flat ground, the run-out down a 30-degree
//! incline onto flat ground, the paper's volcano scene) under each configuration of the knobs
//! (neighbour search, slope sampling, sub-steps, frame rate, the seed-faithful model, sleeping,
//! threads) and prints one table: cost (median microseconds per step, milliseconds per
//! simulated second) against the error relative to a converged reference run (centroid path,
//! footprint, run-out distance, SV vertex RMS, volume drift). It writes the table as CSV and a
//! cost-against-error plot as PNG (`--out DIR`, default `target/trade`).
//!
//! Then the side-by-side with salva3d 0.11 (dimforge's SPH on the same rapier 0.36): the same
//! 1 m^3 lava-like drop on flat ground and down 30 degrees, FRF through `frf::rapier` and
//! salva's DFSPH at a comparable surface resolution, in this same process: both costs per
//! simulated second, their ratio, whether each stayed stable (and what salva needed), and
//! both run-outs and footprints (`--no-salva` skips it, `--salva-only` runs only it).
//!
//! Between the two, the calibrated mode's section (`--no-calibrated` skips it): the closed-form
//! references (Huppert's spreading radius, the film law's sheet speed, Bingham's stopping
//! thickness) with error columns for the paper's mode (default and seed) and the calibrated
//! mode side by side, and every material preset's sub-steps and cost at 1/60 s at 201 and 3000
//! points.

use frf::io::scene::Scene;
use frf::params::{NeighbourSearch, SlopeSampling};
use frf::rapier::{BlobSet, FluidBlobBuilder, FluidPipeline};
use frf::*;
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

const G: Vector = Vector::new(0.0, -9.81, 0.0);

/// This thread's CPU time so far, s (`CLOCK_THREAD_CPUTIME_ID`): the cost of a serial run even
/// on a machine other processes share (wall time counts their turns too).
fn cpu_s() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    if unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } != 0 {
        return f64::NAN;
    }
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

// ------------------------------------------------------------------------------------------
// Scenes and configurations.

/// A reference scene: its ground, blob and length.
struct SceneDef {
    name: &'static str,
    what: &'static str,
    ground: ParrySurface,
    rest: Arc<RestShape>,
    base: FluidParams,
    position: Vector,
    duration: Real,
    /// The run-out: how far the centroid went along this horizontal direction, m (None: the
    /// footprint radius, for the spreading scene).
    along: Option<Vector>,
}

fn seed_rest() -> Arc<RestShape> {
    Arc::new(RestShape::cap(1.0, 0.5, 7, 201).expect("seed cap"))
}

/// A 30-degree incline (downhill +x) blending into flat ground at x = 0 (a 2 m fillet).
fn runout_ground() -> ParrySurface {
    let t = 30f32.to_radians().tan();
    let w = 2.0;
    ParrySurface::heightfield(
        terrain::heightfield_from_fn(40.0, 16.0, 161, 65, move |x, _| {
            if x >= 0.0 {
                0.0
            } else if x > -w {
                t * x * x / (2.0 * w)
            } else {
                t * (-x - 0.5 * w)
            }
        })
        .expect("run-out ground"),
    )
}

fn scenes(smoke: bool) -> Vec<SceneDef> {
    let short = |d: Real| if smoke { 1.0 } else { d };
    let mut out = vec![
        SceneDef {
            name: "spread",
            what: "seed blob spreading on flat ground",
            ground: ParrySurface::heightfield(terrain::flat(40.0, 40.0, 0.0).expect("flat")),
            rest: seed_rest(),
            base: FluidParams::default(),
            position: Vector::new(0.0, 5.0, 0.0),
            duration: short(10.0),
            along: None,
        },
        SceneDef {
            name: "runout",
            what: "run-out down 30 degrees onto flat ground",
            ground: runout_ground(),
            rest: seed_rest(),
            base: FluidParams::default(),
            position: Vector::new(-6.0, 10.0, 0.0),
            duration: short(15.0),
            along: Some(Vector::X),
        },
    ];
    match Scene::load(Path::new("Data/config.txt")) {
        Ok(s) => out.push(SceneDef {
            name: "volcano",
            what: "the paper's volcano scene (Data/config.txt, TriMesh)",
            ground: s.surface,
            rest: s.rest,
            base: s.params,
            position: s.position,
            duration: short(s.duration.min(20.0)),
            along: Some(Vector::ZERO),
        }),
        Err(e) => eprintln!("trade_report: no volcano scene ({e}); run from the crate root"),
    }
    out
}

/// One setting of the knobs.
#[derive(Clone)]
struct Config {
    name: &'static str,
    what: &'static str,
    /// The frame step the scene is run at, s.
    frame: Real,
    parallel: bool,
    apply: fn(&mut FluidParams),
}

fn configs() -> Vec<Config> {
    #[allow(unused_mut)]
    let mut c = vec![
        Config {
            name: "reference",
            what: "converged: ring of 16, sub-steps of 1/960 s",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |p| {
                p.sample_count = 16;
                p.max_substep = 1.0 / 960.0;
                p.max_substeps = 100_000;
            },
        },
        Config {
            name: "default",
            what: "grid, ring of 8, 60 Hz",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |_| {},
        },
        Config {
            name: "all-pairs",
            what: "the paper's O(n^2) search (same forces as the grid)",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |p| p.neighbour_search = NeighbourSearch::AllPairs,
        },
        Config {
            name: "ring-4",
            what: "ring of 4 rays",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |p| p.sample_count = 4,
        },
        Config {
            name: "single-ray",
            what: "one ray per point, the hit normal",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |p| p.sampling = SlopeSampling::SingleRay,
        },
        Config {
            name: "ray-30hz",
            what: "one ray, 30 Hz frames (one step each)",
            frame: 1.0 / 30.0,
            parallel: false,
            apply: |p| {
                p.sampling = SlopeSampling::SingleRay;
                p.max_substep = 1.0 / 30.0;
            },
        },
        Config {
            name: "substep-240",
            what: "ring of 8, sub-steps of 1/240 s",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |p| p.max_substep = 1.0 / 240.0,
        },
        Config {
            name: "no-sleep",
            what: "default with sleeping off",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |p| p.sleep_speed = 0.0,
        },
        Config {
            name: "seed",
            what: "the paper's model whole (preset = seed)",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |p| {
                let (density, viscosity) = (p.density, p.viscosity);
                *p = FluidParams::seed();
                p.density = density;
                p.viscosity = viscosity;
            },
        },
        Config {
            name: "coarse-sc-121",
            what: "a coarser SC: 121 control points (5 rings) driving the scene's SV",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |_| {},
        },
        Config {
            name: "coarse-sc-61",
            what: "a coarser SC: 61 control points (4 rings) driving the scene's SV",
            frame: 1.0 / 60.0,
            parallel: false,
            apply: |_| {},
        },
    ];
    #[cfg(feature = "parallel")]
    c.push(Config {
        name: "parallel",
        what: "default on rayon's threads (same bits)",
        frame: 1.0 / 60.0,
        parallel: true,
        apply: |_| {},
    });
    c
}

/// The configurations `coarse-sc-N` change the rest shape, not the parameters: the scene's SV
/// (the same vertices, so its SV RMS is against the reference run's SV) driven by a cap of N
/// control points of the same radius and height.
const COARSE_SC: &str = "coarse-sc-";

/// The rest shape a configuration runs a scene with.
fn rest_for(scene: &SceneDef, config: &Config) -> Arc<RestShape> {
    let Some(n) = config
        .name
        .strip_prefix(COARSE_SC)
        .and_then(|n| n.parse::<usize>().ok())
    else {
        return scene.rest.clone();
    };
    let rest = &scene.rest;
    let height = rest
        .surface_thickness()
        .iter()
        .copied()
        .fold(0.0, Real::max);
    // The seed's ring spacing: 7 rings for 201 points.
    let rings = ((7.0 * (n as f64 / 201.0).sqrt()).round() as usize).max(1);
    let c = generate::cap_mesh(rest.radius(), height, rings, n);
    let control: Vec<Vector> = c
        .positions
        .iter()
        .map(|p| Vector::new(p[0], p[1], p[2]))
        .collect();
    let uvs = rest.surface_uvs().map(|u| u.to_vec());
    Arc::new(
        RestShape::from_meshes(
            &control,
            &c.triangles,
            rest.surface_vertices(),
            rest.surface_triangles(),
            uvs,
        )
        .expect("a coarser cap drives the scene's SV"),
    )
}

// ------------------------------------------------------------------------------------------
// Running and measuring.

/// What one run produced.
struct Run {
    /// The centroid every 0.5 s of simulated time, m.
    path: Vec<Vector>,
    footprint: Real,
    runout: Real,
    surface: Vec<Vector>,
    /// Largest |V/V0 - 1| over the run.
    volume_drift: Real,
    median_us: f64,
    /// Wall time per simulated second, ms.
    ms_per_s: f64,
    /// This thread's CPU time per simulated second, ms, from the median step's CPU time (robust
    /// to the turns other processes take on a shared machine; the other threads' work is not
    /// in it).
    cpu_ms_per_s: f64,
    steps: usize,
    frozen: bool,
    asleep_at: Option<f64>,
}

fn run(scene: &SceneDef, config: &Config) -> Run {
    let mut params = scene.base.clone();
    (config.apply)(&mut params);
    let mut blob = BlobBuilder::new(rest_for(scene, config))
        .params(params)
        .position(scene.position)
        .build(&scene.ground)
        .expect("scene blob builds");
    let start = blob.centroid();
    let mut pipe = FrfPipeline::new();
    let frames = (scene.duration / config.frame).round() as usize;
    // Every 0.5 s of simulated time: a whole number of frames at 30 and 60 Hz alike.
    let sample_every = (0.5 / config.frame).round().max(1.0) as usize;
    let (mut path, mut times) = (vec![start], Vec::with_capacity(frames));
    let mut drift: Real = 0.0;
    let mut asleep_at = None;
    let v0 = blob.rest().volume();
    let mut cpu_steps = Vec::with_capacity(frames);
    for k in 1..=frames {
        let t = Instant::now();
        let c = cpu_s();
        if config.parallel {
            #[cfg(feature = "parallel")]
            pipe.step_parallel(&mut blob, &scene.ground, G, config.frame);
        } else {
            pipe.step(&mut blob, &scene.ground, G, config.frame);
        }
        cpu_steps.push(cpu_s() - c);
        times.push(t.elapsed().as_secs_f64() * 1e6);
        drift = drift.max((blob.volume() / v0 - 1.0).abs());
        if k % sample_every == 0 {
            path.push(blob.centroid());
        }
        if asleep_at.is_none() && blob.is_asleep() {
            asleep_at = Some(blob.time());
        }
    }
    cpu_steps.sort_by(f64::total_cmp);
    let cpu_median = cpu_steps[cpu_steps.len() / 2];
    let total: f64 = times.iter().sum();
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let runout = match scene.along {
        None => blob.footprint_radius(),
        Some(d) if d == Vector::ZERO => {
            let m = blob.centroid() - start;
            Vector::new(m.x, 0.0, m.z).length()
        }
        Some(d) => blob.centroid().dot(d),
    };
    Run {
        path,
        footprint: blob.footprint_radius(),
        runout,
        surface: blob.surface_vertices().to_vec(),
        volume_drift: drift,
        median_us: sorted[sorted.len() / 2],
        ms_per_s: total / 1000.0 / scene.duration as f64,
        cpu_ms_per_s: cpu_median * 1000.0 / config.frame as f64,
        steps: frames,
        frozen: !matches!(blob.status(), BlobStatus::Active),
        asleep_at,
    }
}

/// Errors of a run against the reference.
struct Errors {
    path_rms: f64,
    footprint_pct: f64,
    runout_m: f64,
    sv_rms: f64,
}

fn rms(a: &[Vector], b: &[Vector]) -> f64 {
    let n = a.len().min(b.len()).max(1);
    (a.iter()
        .zip(b)
        .map(|(p, q)| p.distance_squared(*q) as f64)
        .sum::<f64>()
        / n as f64)
        .sqrt()
}

fn errors(r: &Run, reference: &Run) -> Errors {
    Errors {
        path_rms: rms(&r.path, &reference.path),
        footprint_pct: 100.0 * ((r.footprint / reference.footprint) as f64 - 1.0).abs(),
        runout_m: (r.runout - reference.runout).abs() as f64,
        sv_rms: rms(&r.surface, &reference.surface),
    }
}

// ------------------------------------------------------------------------------------------
// The plot: a small PNG rasteriser with a 5 x 7 font (no plotting dependency).

const FONT: &[(char, [u8; 7])] = &[
    ('A', [14, 17, 17, 31, 17, 17, 17]),
    ('B', [30, 17, 17, 30, 17, 17, 30]),
    ('C', [14, 17, 16, 16, 16, 17, 14]),
    ('D', [30, 17, 17, 17, 17, 17, 30]),
    ('E', [31, 16, 16, 30, 16, 16, 31]),
    ('F', [31, 16, 16, 30, 16, 16, 16]),
    ('G', [14, 17, 16, 23, 17, 17, 15]),
    ('H', [17, 17, 17, 31, 17, 17, 17]),
    ('I', [14, 4, 4, 4, 4, 4, 14]),
    ('J', [7, 2, 2, 2, 2, 18, 12]),
    ('K', [17, 18, 20, 24, 20, 18, 17]),
    ('L', [16, 16, 16, 16, 16, 16, 31]),
    ('M', [17, 27, 21, 21, 17, 17, 17]),
    ('N', [17, 17, 25, 21, 19, 17, 17]),
    ('O', [14, 17, 17, 17, 17, 17, 14]),
    ('P', [30, 17, 17, 30, 16, 16, 16]),
    ('Q', [14, 17, 17, 17, 21, 18, 13]),
    ('R', [30, 17, 17, 30, 20, 18, 17]),
    ('S', [15, 16, 16, 14, 1, 1, 30]),
    ('T', [31, 4, 4, 4, 4, 4, 4]),
    ('U', [17, 17, 17, 17, 17, 17, 14]),
    ('V', [17, 17, 17, 17, 17, 10, 4]),
    ('W', [17, 17, 17, 21, 21, 21, 10]),
    ('X', [17, 17, 10, 4, 10, 17, 17]),
    ('Y', [17, 17, 10, 4, 4, 4, 4]),
    ('Z', [31, 1, 2, 4, 8, 16, 31]),
    ('0', [14, 17, 19, 21, 25, 17, 14]),
    ('1', [4, 12, 4, 4, 4, 4, 14]),
    ('2', [14, 17, 1, 2, 4, 8, 31]),
    ('3', [31, 2, 4, 2, 1, 17, 14]),
    ('4', [2, 6, 10, 18, 31, 2, 2]),
    ('5', [31, 16, 30, 1, 1, 17, 14]),
    ('6', [6, 8, 16, 30, 17, 17, 14]),
    ('7', [31, 1, 2, 4, 8, 8, 8]),
    ('8', [14, 17, 17, 14, 17, 17, 14]),
    ('9', [14, 17, 17, 15, 1, 2, 12]),
    ('.', [0, 0, 0, 0, 0, 12, 12]),
    ('-', [0, 0, 0, 31, 0, 0, 0]),
    ('+', [0, 4, 4, 31, 4, 4, 0]),
    ('/', [0, 1, 2, 4, 8, 16, 0]),
    ('(', [2, 4, 8, 8, 8, 4, 2]),
    (')', [8, 4, 2, 2, 2, 4, 8]),
    (',', [0, 0, 0, 0, 12, 4, 8]),
    ('%', [24, 25, 2, 4, 8, 19, 3]),
    ('=', [0, 0, 31, 0, 31, 0, 0]),
    (':', [0, 12, 12, 0, 12, 12, 0]),
];

struct Canvas {
    w: usize,
    h: usize,
    px: Vec<[u8; 3]>,
}

impl Canvas {
    fn new(w: usize, h: usize) -> Self {
        Self {
            w,
            h,
            px: vec![[255; 3]; w * h],
        }
    }
    fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            self.px[y as usize * self.w + x as usize] = c;
        }
    }
    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: [u8; 3]) {
        for y in y0..=y1 {
            for x in x0..=x1 {
                self.set(x, y, c);
            }
        }
    }
    fn line(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: [u8; 3]) {
        let n = (x1 - x0).abs().max((y1 - y0).abs()).max(1);
        for k in 0..=n {
            self.set(x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, c);
        }
    }
    /// Text at (x, y) (top left), `scale` pixels per font pixel, upper case.
    fn text(&mut self, x: i64, y: i64, s: &str, scale: i64, c: [u8; 3]) {
        for (k, ch) in s.chars().enumerate() {
            let ch = ch.to_ascii_uppercase();
            if let Some((_, rows)) = FONT.iter().find(|(f, _)| *f == ch) {
                for (r, bits) in rows.iter().enumerate() {
                    for col in 0..5 {
                        if bits & (16 >> col) != 0 {
                            let (px, py) = (x + (k as i64 * 6 + col) * scale, y + r as i64 * scale);
                            self.rect(px, py, px + scale - 1, py + scale - 1, c);
                        }
                    }
                }
            }
        }
    }
    /// A marker: 0 square, 1 diamond, 2 triangle, 3 cross.
    fn marker(&mut self, x: i64, y: i64, shape: usize, c: [u8; 3]) {
        let r: i64 = 6;
        for dy in -r..=r {
            for dx in -r..=r {
                let inside = match shape % 4 {
                    0 => dx.abs() < r && dy.abs() < r,
                    1 => dx.abs() + dy.abs() <= r,
                    2 => dy > -r && dy < r && 2 * dx.abs() <= dy + r,
                    _ => (dx - dy).abs() <= 1 || (dx + dy).abs() <= 1,
                };
                if inside {
                    self.set(x + dx, y + dy, c);
                }
            }
        }
    }
    fn save(&self, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut enc = png::Encoder::new(file, self.w as u32, self.h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        let data: Vec<u8> = self.px.iter().flatten().copied().collect();
        writer.write_image_data(&data)?;
        Ok(())
    }
}

const COLOURS: &[[u8; 3]] = &[
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

/// Cost (ms per simulated s) against error (SV vertex RMS, m), log-log: one marker per scene
/// and configuration (colour: configuration, shape: scene).
fn plot(
    rows: &[(usize, usize, f64, f64)],
    configs: &[Config],
    scenes: &[SceneDef],
    path: &Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let (w, h) = (1000usize, 640usize);
    let (l, r, t, b) = (90i64, 700i64, 50i64, 570i64);
    let mut c = Canvas::new(w, h);
    let pts: Vec<_> = rows.iter().filter(|r| r.2 > 0.0 && r.3 > 0.0).collect();
    let span = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
        (
            lo.log10().floor(),
            hi.log10().ceil().max(lo.log10().floor() + 1.0),
        )
    };
    let (x0, x1) = span(&mut pts.iter().map(|p| p.2));
    let (y0, y1) = span(&mut pts.iter().map(|p| p.3));
    let fx = |v: f64| l + ((v.log10() - x0) / (x1 - x0) * (r - l) as f64) as i64;
    let fy = |v: f64| b - ((v.log10() - y0) / (y1 - y0) * (b - t) as f64) as i64;
    let grey = [200, 200, 200];
    let black = [0, 0, 0];
    for d in x0 as i64..=x1 as i64 {
        let x = fx(10f64.powi(d as i32));
        c.line(x, t, x, b, grey);
        c.text(x - 15, b + 8, &format!("1E{d}"), 2, black);
    }
    for d in y0 as i64..=y1 as i64 {
        let y = fy(10f64.powi(d as i32));
        c.line(l, y, r, y, grey);
        c.text(l - 70, y - 7, &format!("1E{d}"), 2, black);
    }
    c.line(l, b, r, b, black);
    c.line(l, t, l, b, black);
    c.text(l, 4, "COST AGAINST ERROR (FRF TRADE REPORT)", 2, black);
    c.text(
        l + 60,
        b + 40,
        "COST: CPU MS PER SIMULATED SECOND",
        2,
        black,
    );
    c.text(l - 80, t - 27, "ERROR: SV VERTEX RMS (M)", 2, black);
    for &&(si, ci, x, y) in &pts {
        c.marker(fx(x), fy(y), si, COLOURS[ci % COLOURS.len()]);
    }
    let mut y = t;
    for (ci, cfg) in configs.iter().enumerate().skip(1) {
        c.rect(r + 20, y, r + 32, y + 12, COLOURS[ci % COLOURS.len()]);
        c.text(r + 40, y, cfg.name, 2, black);
        y += 24;
    }
    y += 12;
    for (si, s) in scenes.iter().enumerate() {
        c.marker(r + 26, y + 6, si, black);
        c.text(r + 40, y, s.name, 2, black);
        y += 24;
    }
    c.save(path)
}

// ------------------------------------------------------------------------------------------
// The side by side with salva3d.

mod sph {
    use super::*;
    use salva3d::integrations::rapier::{ColliderSampling, FluidsPipeline};
    use salva3d::object::interaction_groups::InteractionGroups;
    use salva3d::object::{Boundary, Fluid};
    use salva3d::solver::{DFSPHViscosity, XSPHViscosity};

    type SVec = salva3d::math::Vector<f32>;

    /// The ground: a fixed box whose top face passes through the origin, tilted `deg` degrees
    /// about z (downhill +x).
    pub fn ground_world(deg: Real) -> PhysicsWorld {
        let mut world = PhysicsWorld::default();
        let rot = frf::math::Rotation::from_rotation_z(-deg.to_radians());
        let centre = rot * Vector::new(0.0, -1.0, 0.0);
        world.insert_collider(
            ColliderBuilder::cuboid(40.0, 1.0, 15.0)
                .translation(centre)
                .rotation(rot.to_scaled_axis()),
            None,
        );
        world
    }

    /// The height of the tilted ground at x, and its upward normal.
    pub fn ground_at(deg: Real, x: Real) -> (Real, Vector) {
        let a = deg.to_radians();
        (-a.tan() * x, Vector::new(a.sin(), a.cos(), 0.0))
    }

    pub struct Outcome {
        /// Wall time per simulated second, ms.
        pub ms_per_s: f64,
        /// This thread's CPU time per simulated second, ms.
        pub cpu_ms_per_s: f64,
        pub stable: bool,
        pub note: String,
        pub runout: Real,
        pub footprint: Real,
        pub count: usize,
        /// The numbers went non-finite.
        pub broke: bool,
    }

    /// FRF: the seed blob (1.0 m^3) flying as a rapier body, dropped with its base 1 m above
    /// the ground at x = -5, handed off at impact, sliding for `secs`.
    pub fn frf_drop(deg: Real, secs: Real, params: FluidParams) -> Outcome {
        let mut world = ground_world(deg);
        let mut blobs = BlobSet::new();
        let mut fluid = FluidPipeline::new();
        let (y, _) = ground_at(deg, -5.0);
        blobs
            .insert(
                FluidBlobBuilder::new(seed_rest())
                    .params(params)
                    .translation(Vector::new(-5.0, y + 1.0, 0.0)),
                &mut world,
            )
            .expect("a valid blob");
        let start = Vector::new(-5.0, 0.0, 0.0);
        let dt = world.integration_parameters.dt;
        let steps = (secs / dt).round() as usize;
        let (t, c) = (Instant::now(), cpu_s());
        for _ in 0..steps {
            fluid.step(&mut world, &mut blobs);
        }
        let (wall, cpu) = (t.elapsed().as_secs_f64(), cpu_s() - c);
        let (_, b) = blobs.iter().next().expect("the blob");
        let (runout, footprint, stable) = match b.sliding() {
            Some(s) => (
                s.centroid().x - start.x,
                s.footprint_radius(),
                matches!(s.status(), BlobStatus::Active),
            ),
            None => (0.0, 0.0, false),
        };
        Outcome {
            ms_per_s: wall * 1000.0 / secs as f64,
            cpu_ms_per_s: cpu * 1000.0 / secs as f64,
            stable,
            note: format!("{} control points, dt {dt:.4} s", b.rest().len()),
            runout,
            footprint,
            count: b.rest().len(),
            broke: !stable,
        }
    }

    /// salva's viscosity models tried.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub enum Viscosity {
        /// DFSPH's implicit viscosity (strain-based), plus XSPH with the ground only.
        Dfsph,
        /// XSPH: fluid 0.5, ground 0.5.
        Xsph,
    }

    /// salva: particles of radius `r` filling the same cap (radius 1 m, height 0.5 m), base 1 m
    /// above the ground at x = -5, DFSPH pressure with `viscosity`, at `density` kg/m^3,
    /// frames of `dt` for `secs`.
    pub fn salva_drop(
        deg: Real,
        secs: Real,
        r: Real,
        density: Real,
        dt: Real,
        viscosity: Viscosity,
    ) -> Outcome {
        let mut world = ground_world(deg);
        let mut fluids = FluidsPipeline::new(r, 2.0);
        let (y0, normal) = ground_at(deg, -5.0);
        let d = 2.0 * r;
        let mut pts = Vec::new();
        let n = (1.0 / d).ceil() as i32;
        for i in -n..=n {
            for j in 0..=(0.5 / d).ceil() as i32 {
                for k in -n..=n {
                    let (x, yy, z) = (i as Real * d, (j as Real + 0.5) * d, k as Real * d);
                    if x * x + z * z + yy * yy / 0.25 <= 1.0 {
                        pts.push(SVec::new(x - 5.0, y0 + 1.0 + yy, z));
                    }
                }
            }
        }
        let count = pts.len();
        let mut fluid = Fluid::new(pts, r, density, InteractionGroups::default());
        match viscosity {
            Viscosity::Dfsph => {
                fluid
                    .nonpressure_forces
                    .push(Box::new(DFSPHViscosity::new(0.5)));
                fluid
                    .nonpressure_forces
                    .push(Box::new(XSPHViscosity::new(0.0, 0.5)));
            }
            Viscosity::Xsph => fluid
                .nonpressure_forces
                .push(Box::new(XSPHViscosity::new(0.5, 0.5))),
        }
        let _ = fluids.liquid_world.add_fluid(fluid);
        let boundary = fluids
            .liquid_world
            .add_boundary(Boundary::new(Vec::new(), InteractionGroups::default()));
        let ground = world.colliders.iter().next().expect("ground").0;
        let _ = fluids.coupling.register_coupling(
            boundary,
            ground,
            ColliderSampling::DynamicContactSampling,
        );
        world.integration_parameters.dt = dt;
        let steps = (secs / dt).round() as usize;
        let mut broke = None;
        let (t, c) = (Instant::now(), cpu_s());
        for k in 0..steps {
            world.step();
            fluids.step(&world.gravity, dt, &world.colliders, &mut world.bodies);
            let f = &fluids.liquid_world.fluids().iter().next().expect("fluid").1;
            if f.positions.iter().any(|p| !p.iter().all(|c| c.is_finite())) {
                broke = Some(k as Real * dt);
                break;
            }
        }
        let (wall, cpu) = (t.elapsed().as_secs_f64(), cpu_s() - c);
        let simulated = broke.unwrap_or(secs);
        let f = &fluids.liquid_world.fluids().iter().next().expect("fluid").1;
        let pos: Vec<Vector> = f
            .positions
            .iter()
            .map(|p| Vector::new(p.x, p.y, p.z))
            .filter(|p| p.is_finite())
            .collect();
        // Particles more than a radius below the ground went through it.
        let leaked = pos
            .iter()
            .filter(|p| (**p - Vector::new(0.0, 0.0, 0.0)).dot(normal) < -r)
            .count();
        let kept: Vec<Vector> = pos
            .iter()
            .copied()
            .filter(|p| p.dot(normal) >= -r)
            .collect();
        let mean = kept.iter().copied().sum::<Vector>() / kept.len().max(1) as Real;
        let footprint = kept
            .iter()
            .map(|p| Vector::new(p.x - mean.x, 0.0, p.z - mean.z).length())
            .fold(0.0, Real::max);
        let stable = broke.is_none() && leaked == 0;
        let note = match broke {
            Some(t) => format!("non-finite at t = {t:.3} s"),
            None if leaked > 0 => {
                format!("{leaked} of {count} particles leaked through the ground")
            }
            None => "stable".to_string(),
        };
        Outcome {
            ms_per_s: wall * 1000.0 / simulated.max(dt) as f64,
            cpu_ms_per_s: cpu * 1000.0 / simulated.max(dt) as f64,
            stable,
            note,
            runout: mean.x - (-5.0),
            footprint,
            count,
            broke: broke.is_some(),
        }
    }
}

/// A length for the table, or "-" for a run whose numbers broke.
fn shown(x: Real, broke: bool) -> String {
    if broke || !x.is_finite() {
        "-".to_string()
    } else {
        format!("{x:.2}")
    }
}

fn salva_section(smoke: bool, out: &mut String) {
    let secs = if smoke { 0.5 } else { 6.0 };
    // About 370 particles of 0.07 m: 0.14 m apart, the spacing of the FRF cap's 201 SV
    // vertices over its surface (~3.8 m^2 / 201 = (0.14 m)^2).
    let r: Real = 0.07;
    let particle_volume = 6.4 * r * r * r;
    let light = 0.1 / particle_volume;
    let _ = writeln!(
        out,
        "\n## Side by side with salva3d 0.11 (same process, same rapier 0.36)\n\n\
         The same 1 m^3 drop (cap of radius 1 m, height 0.5 m, base 1 m above the ground, \
         {secs} s simulated). FRF: the seed blob (201 control points) through `frf::rapier`, \
         60 Hz. salva: DFSPH, XSPH viscosity 0.5 (fluid and ground), particle radius {r} m; \
         first at the real lava density, then (only if that failed) at the density that makes \
         a particle 0.1 kg, then (only if that failed too) at 240 Hz.\n"
    );
    let _ = writeln!(
        out,
        "| ground | model | particles / points | density kg/m^3 | dt s | CPU ms per simulated s | wall ms per simulated s | stable | run-out m | footprint m |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    let mut verdicts = Vec::new();
    for (deg, ground) in [(0.0, "flat"), (30.0, "30 degrees")] {
        let mut frf = Vec::new();
        for (name, sampling) in [
            ("FRF (default: ring)", SlopeSampling::Ring),
            ("FRF (single ray)", SlopeSampling::SingleRay),
        ] {
            let params = FluidParams {
                sampling,
                ..FluidParams::default()
            };
            let f = sph::frf_drop(deg, secs, params);
            let _ = writeln!(
                out,
                "| {ground} | {name} | {} | 2600 | 1/60 | {:.2} | {:.2} | {} | {:.2} | {:.2} |",
                f.count,
                f.cpu_ms_per_s,
                f.ms_per_s,
                if f.stable { "yes" } else { "no" },
                f.runout,
                f.footprint
            );
            frf.push((name, f.cpu_ms_per_s));
        }
        // DFSPH's own viscosity at a real lava density (known to diverge), then XSPH at the
        // real density; the lighter particles and 240 Hz only while the ones before failed.
        use sph::Viscosity::{Dfsph, Xsph};
        let mut best: Option<sph::Outcome> = None;
        for (k, (density, dt, visc)) in [
            (2600.0, 1.0 / 60.0, Dfsph),
            (2600.0, 1.0 / 60.0, Xsph),
            (light, 1.0 / 60.0, Xsph),
            (light, 1.0 / 240.0, Xsph),
        ]
        .into_iter()
        .enumerate()
        {
            if best.is_some() {
                break;
            }
            let s = sph::salva_drop(deg, secs, r, density, dt, visc);
            let _ = writeln!(
                out,
                "| {ground} | salva3d ({}) | {} | {density:.0} | 1/{:.0} | {:.1} | {:.1} | {} | {} | {} |",
                match visc {
                    Dfsph => "DFSPH viscosity",
                    Xsph => "XSPH viscosity",
                },
                s.count,
                1.0 / dt,
                s.cpu_ms_per_s,
                s.ms_per_s,
                if s.stable {
                    "yes".to_string()
                } else {
                    format!("no: {}", s.note)
                },
                shown(s.runout, s.broke),
                shown(s.footprint, s.broke)
            );
            if s.stable && k > 0 {
                best = Some(s);
            }
        }
        match best {
            Some(s) => {
                for (name, ms) in &frf {
                    let ratio = s.cpu_ms_per_s / ms;
                    let _ = writeln!(
                        out,
                        "| {ground} | **salva / {name}** | | | | **{ratio:.0}x** | | | | |"
                    );
                    verdicts.push(format!(
                        "{ground}, {name}: salva costs {ratio:.0}x FRF (CPU per simulated second): {}",
                        if ratio >= 100.0 {
                            "target >= 100x MET".to_string()
                        } else {
                            format!(
                                "target >= 100x MISSED by {:.0} %",
                                100.0 * (1.0 - ratio / 100.0)
                            )
                        }
                    ));
                }
            }
            None => {
                let _ = writeln!(
                    out,
                    "| {ground} | salva never stable here | | | | | | | | |"
                );
            }
        }
    }
    let _ = writeln!(out);
    for v in verdicts {
        let _ = writeln!(out, "- {v}");
    }
}

// ------------------------------------------------------------------------------------------
// The closed-form references (issue 6): the paper's mode against the calibrated mode, and
// every material preset's cost at game time steps.

/// The model a reference scene is run in.
#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// The paper's model with this crate's defaults (`FluidParams::default()`).
    PaperDefault,
    /// The paper's model whole (`FluidParams::seed()`).
    PaperSeed,
    /// `model = calibrated` (the material's preset).
    Calibrated,
}

impl Mode {
    const ALL: [Mode; 3] = [Mode::PaperDefault, Mode::PaperSeed, Mode::Calibrated];

    fn name(self) -> &'static str {
        match self {
            Mode::PaperDefault => "paper's mode (default)",
            Mode::PaperSeed => "paper's mode (seed)",
            Mode::Calibrated => "calibrated",
        }
    }

    /// The parameters for `material`: the paper's modes get its density, viscosity and yield
    /// stress too (they use none of them for the flow: that is what "uncalibrated" means).
    fn params(self, material: Material) -> FluidParams {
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
fn sheet(lx: Real, lz: Real, s: Real, h0: Real) -> Arc<RestShape> {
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
fn point_volumes(blob: &Blob) -> Vec<f64> {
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
fn point_thickness(blob: &Blob) -> Vec<Real> {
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
fn second_moment_radius(blob: &Blob) -> f64 {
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
struct Measured {
    /// The measured quantity (m or m/s).
    value: f64,
    /// Huppert only: the fitted exponent of `r_N(t)` over the last decade.
    exponent: Option<f64>,
    cpu_ms_per_s: f64,
    broke: bool,
}

/// Steps `blob` at 1/60 s until `until` s, calling `each` after every frame; returns this
/// thread's CPU time of the steps, s.
fn run_until(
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
fn huppert(mode: Mode, t_end: f64) -> Measured {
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
fn film(mode: Mode, spin_up: f64, measure: f64) -> Measured {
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
fn bingham(mode: Mode, t_end: f64) -> Measured {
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
fn against(m: &Measured, want: f64, scale: f64, digits: usize, unit: &str) -> String {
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

fn references_section(smoke: bool, out: &mut String) {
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

/// Every preset in the calibrated mode at 1/60 s frames: sub-steps, cost, dropped time.
fn presets_section(smoke: bool, out: &mut String) {
    let secs: Real = if smoke { 0.1 } else { 10.0 };
    let _ = writeln!(
        out,
        "\n### Every material preset in the calibrated mode at 1/60 s\n\n\
         The seed cap (1 m^3, radius 1 m, 0.5 m thick) of each preset, laid at rest, for \
         {secs} s of 1/60 s frames with the default `max_substeps` ({}), at 201 points (the \
         seed's) and 3000 (the same cap finer); flat ground and 30 degrees. CPU: this thread's \
         time per simulated second over the whole run (mean); worst frame: the most CPU one \
         frame took.\n",
        FluidParams::default().max_substeps
    );
    let _ = writeln!(
        out,
        "| material | points | ground | sub-steps: first frame / mean / most | CPU ms per simulated s | worst frame ms | time dropped s | largest Re | folded triangles |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|");
    let flat = ParrySurface::heightfield(terrain::flat(80.0, 80.0, 0.0).expect("flat"));
    let slope = ParrySurface::heightfield(terrain::incline(160.0, 30.0, 0.0).expect("incline"));
    let grounds = [
        ("flat", &flat, Vector::ZERO),
        ("30 deg", &slope, Vector::new(-60.0, 0.0, 0.0)),
    ];
    for m in Material::ALL {
        for n in [201usize, 3000] {
            let rest = Arc::new(
                RestShape::cap(
                    1.0,
                    0.5,
                    ((n as f64 / 4.1).sqrt().round() as usize).max(3),
                    n,
                )
                .expect("cap"),
            );
            for (gname, ground, at) in grounds {
                let mut blob = BlobBuilder::new(rest.clone())
                    .params(FluidParams::preset(m))
                    .position(at)
                    .build(ground)
                    .expect("cap");
                let mut pipe = FrfPipeline::new();
                let frames = (secs * 60.0).round() as usize;
                let (mut first, mut most, mut total, mut dropped) = (0u32, 0u32, 0u64, 0.0f64);
                let (mut cpu, mut worst, mut re) = (0.0f64, 0.0f64, 0.0f32);
                for f in 0..frames {
                    let c = cpu_s();
                    let s = pipe.step(&mut blob, ground, G, 1.0 / 60.0).clone();
                    let took = cpu_s() - c;
                    cpu += took;
                    worst = worst.max(took);
                    if f == 0 {
                        first = s.substeps;
                    }
                    most = most.max(s.substeps);
                    total += s.substeps as u64;
                    dropped += s.dropped_time as f64;
                    re = re.max(blob.calibrated().map_or(0.0, |c| c.reynolds_number()));
                }
                let p = blob.control_points();
                let folded = blob
                    .triangles()
                    .iter()
                    .filter(|t| {
                        let [a, b, c] = t.map(|i| p[i as usize]);
                        (b - a).cross(c - a).y <= 0.0
                    })
                    .count();
                let _ = writeln!(
                    out,
                    "| {} | {} | {gname} | {first} / {:.2} / {most} | {:.1} | {:.2} | {} | {:.3} | {folded}{} |",
                    m.name(),
                    blob.len(),
                    total as f64 / frames as f64,
                    cpu * 1000.0 / secs as f64,
                    worst * 1000.0,
                    if dropped > 0.0 { format!("{dropped:.3}") } else { "0".into() },
                    re,
                    if matches!(blob.status(), BlobStatus::Active) { "" } else { " (frozen)" }
                );
            }
        }
    }
}

// ------------------------------------------------------------------------------------------

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let smoke = args.iter().any(|a| a == "--smoke");
    let salva = !args.iter().any(|a| a == "--no-salva");
    if args.iter().any(|a| a == "--salva-only") {
        // Only the side by side with salva3d (a minute or two, not the whole report).
        let mut table = String::new();
        salva_section(smoke, &mut table);
        print!("{table}");
        return Ok(());
    }
    let calibrated = !args.iter().any(|a| a == "--no-calibrated");
    let out_dir = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|k| args.get(k + 1))
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target/trade"));
    std::fs::create_dir_all(&out_dir)?;
    let scenes = scenes(smoke);
    let mut configs = configs();
    if smoke {
        configs.retain(|c| ["reference", "default", "single-ray", "seed"].contains(&c.name));
    }
    let mut table = String::new();
    let _ = writeln!(
        table,
        "Made by `cargo run --release --example trade_report{}{}` ({} build, {} cores).\n",
        if cfg!(feature = "parallel") {
            " --features parallel"
        } else {
            ""
        },
        if smoke { " -- --smoke" } else { "" },
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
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
        eprintln!("trade_report: {} ({})", scene.name, scene.what);
        let reference = run(scene, &configs[0]);
        for (ci, config) in configs.iter().enumerate() {
            let r = if ci == 0 {
                None
            } else {
                Some(run(scene, config))
            };
            let r = r.as_ref().unwrap_or(&reference);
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
                let cost = if config.parallel {
                    r.ms_per_s
                } else {
                    r.cpu_ms_per_s
                };
                points.push((si, ci, cost, e.sv_rms));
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
    if calibrated {
        eprintln!("trade_report: closed-form references and the material presets");
        references_section(smoke, &mut table);
        presets_section(smoke, &mut table);
    }
    if salva {
        salva_section(smoke, &mut table);
    }
    print!("{table}");
    std::fs::write(out_dir.join("trade.csv"), csv)?;
    std::fs::write(out_dir.join("trade.md"), &table)?;
    plot(&points, &configs, &scenes, &out_dir.join("trade.png"))?;
    eprintln!(
        "trade_report: wrote {}, {} and {}",
        out_dir.join("trade.md").display(),
        out_dir.join("trade.csv").display(),
        out_dir.join("trade.png").display()
    );
    Ok(())
}
