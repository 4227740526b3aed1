//! The reference scenes and the configurations of the knobs the trade table runs them in.

use frf::io::scene::Scene;
use frf::params::{NeighbourSearch, SlopeSampling};
use frf::*;
use std::path::Path;
use std::sync::Arc;

/// A reference scene: its ground, blob and length.
pub struct SceneDef {
    pub name: &'static str,
    pub what: &'static str,
    pub ground: ParrySurface,
    pub rest: Arc<RestShape>,
    pub base: FluidParams,
    pub position: Vector,
    pub duration: Real,
    /// The run-out: how far the centroid went along this horizontal direction, m (None: the
    /// footprint radius, for the spreading scene).
    pub along: Option<Vector>,
}

pub fn seed_rest() -> Arc<RestShape> {
    Arc::new(RestShape::cap(1.0, 0.5, 7, 201).expect("seed cap"))
}

/// A 30-degree incline (downhill +x) blending into flat ground at x = 0 (a 2 m fillet).
pub fn runout_ground() -> ParrySurface {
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

/// The reference scenes; the volcano's from `config` (the paper's `Data/config.txt`). `smoke`
/// shortens every run to 1 s.
pub fn scenes(smoke: bool, config: &Path) -> Result<Vec<SceneDef>, String> {
    let short = |d: Real| if smoke { 1.0 } else { d };
    let volcano = Scene::load(config).map_err(|e| e.to_string())?;
    Ok(vec![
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
        SceneDef {
            name: "volcano",
            what: "the paper's volcano scene (Data/config.txt, TriMesh)",
            ground: volcano.surface,
            rest: volcano.rest,
            base: volcano.params,
            position: volcano.position,
            duration: short(volcano.duration.min(20.0)),
            along: Some(Vector::ZERO),
        },
    ])
}

/// One setting of the knobs.
#[derive(Clone)]
pub struct Config {
    pub name: &'static str,
    pub what: &'static str,
    /// The frame step the scene is run at, s.
    pub frame: Real,
    pub parallel: bool,
    pub apply: fn(&mut FluidParams),
}

pub fn configs() -> Vec<Config> {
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
pub const COARSE_SC: &str = "coarse-sc-";

/// The rest shape a configuration runs a scene with.
pub fn rest_for(scene: &SceneDef, config: &Config) -> Arc<RestShape> {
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
