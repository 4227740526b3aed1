//! Scenes for the headless runner and the demos: the paper's `Data/config.txt` with its
//! `.info` files, or a one-file scene description.
//!
//! `Data/config.txt` names the fluid mesh and the terrain; the fluid's parameters are in the
//! mesh's `.info` file (`fluido.obj.info`), the terrain's in its own (`terreno.obj.info`).
//! A scene file (`scenes/*.scene`) holds everything in one place, with prefixed keys:
//!
//! ```text
//! terrain = incline          # flat | incline | bowl | hump | parametric | a path to an OBJ
//! terrain.angle = 30         # degrees
//! fluid = cap                # cap, or a path to an OBJ rest mesh (its .info is read if present)
//! cap.control_points = 201   # fewer control points than SV vertices (0, the default: as many)
//! fluid.adhesion = 0.9       # any fluid parameter, prefixed with `fluid.`
//! blob.position = 0, 0, 0    # m
//! duration = 10              # s
//! vent.rate = 0.5            # a vent: m^3/s (vent.position, vent.schedule, vent.material...)
//! ```
//!
//! Vents (`vent.KEY`, `vent2.KEY` ... for more, in either file: [`crate::params::VENT_SPECS`])
//! are read into [`Scene::vents`]; a vent's fluid is the scene's with the fluid keys under
//! its prefix applied (`vent.material = basaltic_lava`).
//!
//! A coarser SC can drive a finer SV (the speed knob of [`RestShape::coarse_cap`]): in a scene
//! file, `cap.control_points` (and optionally `cap.control_rings`, by default the cap's rings
//! scaled by the square root of the point ratio) for a cap, or `control_mesh = PATH.obj` for an
//! OBJ fluid; in `Data/config.txt`, `control_mesh = PATH.obj` beside `fluid`. The control mesh
//! must be a cap covering the fluid mesh's footprint (see [`RestShape::from_meshes`]).

use crate::error::ConfigError;
use crate::io::bounds::{
    bounded, count, count_in, length, line_error, plain, real, reference_error, value_error,
    vector, CAP_POINTS_RANGE, CAP_RINGS_RANGE, DT_RANGE, DURATION_RANGE, GRAVITY_RANGE,
    MAX_BLOB_POINTS, POSITION_RANGE, REPORT_INTERVAL_RANGE, TERRAIN_SAMPLES_RANGE, VELOCITY_RANGE,
};
use crate::io::config::{ConfigFile, ConfigLine};
use crate::io::vents;
use crate::math::{Real, Vector};
use crate::params::FluidParams;
use crate::rest_shape::RestShape;
use crate::surface::ParrySurface;
use crate::terrain::{self, ParametricHeightmap, WaveCombine};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A terrain, as a scene names it.
#[derive(Debug, Clone, PartialEq)]
pub enum TerrainSpec {
    /// A horizontal plane of `size` m at height `y` m.
    Flat {
        /// Side, m.
        size: Real,
        /// Height, m.
        y: Real,
    },
    /// A plane inclined by `angle` degrees falling towards `fall` degrees (from +x to +z).
    Incline {
        /// Side, m.
        size: Real,
        /// Slope, degrees.
        angle: Real,
        /// Fall-line direction, degrees.
        fall: Real,
    },
    /// A paraboloid bowl `y = curvature r^2 / 2`.
    Bowl {
        /// Side, m.
        size: Real,
        /// 1/m.
        curvature: Real,
    },
    /// A Gaussian hump.
    Hump {
        /// Side, m.
        size: Real,
        /// m.
        height: Real,
        /// Standard width, m.
        width: Real,
    },
    /// The paper's parametric heightmap.
    Parametric(ParametricHeightmap),
    /// A triangle mesh from an OBJ file.
    Mesh(PathBuf),
}

impl TerrainSpec {
    /// Builds the sliding surface.
    pub fn build(&self) -> Result<ParrySurface, String> {
        let hf = |r: Result<_, crate::error::TerrainError>| {
            r.map(ParrySurface::heightfield).map_err(|e| e.to_string())
        };
        match self {
            TerrainSpec::Flat { size, y } => hf(terrain::flat(*size, *size, *y)),
            TerrainSpec::Incline { size, angle, fall } => {
                hf(terrain::incline(*size, *angle, *fall))
            }
            TerrainSpec::Bowl { size, curvature } => hf(terrain::bowl(*size, *curvature)),
            TerrainSpec::Hump {
                size,
                height,
                width,
            } => hf(terrain::hump(*size, *height, *width)),
            TerrainSpec::Parametric(p) => hf(p.build()),
            TerrainSpec::Mesh(path) => terrain::trimesh_from_obj(path)
                .map(ParrySurface::trimesh)
                .map_err(|e| e.to_string()),
        }
    }
}

/// Everything a headless run needs.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The terrain, as named.
    pub terrain: TerrainSpec,
    /// The terrain built as a sliding surface.
    pub surface: ParrySurface,
    /// The fluid's rest mesh file, if it came from one.
    pub fluid_mesh: Option<PathBuf>,
    /// The fluid's rest shape.
    pub rest: Arc<RestShape>,
    /// The fluid's parameters.
    pub params: FluidParams,
    /// Where the blob is dropped (its footprint centre), m.
    pub position: Vector,
    /// The blob's initial velocity, m/s (its part along the ground is kept).
    pub velocity: Vector,
    /// Gravity's magnitude, m/s^2, pointing down (-y).
    pub gravity: Real,
    /// The frame step, s.
    pub dt: Real,
    /// How long to run, s.
    pub duration: Real,
    /// How often to report, s.
    pub report_interval: Real,
    /// The vents (`vent.rate`, `vent.position`, ...: [`crate::params::VENT_SPECS`]), in
    /// number order; empty without vent keys.
    pub vents: Vec<crate::flow::Vent>,
}

/// The keys of `Data/config.txt`. The physics reads some; the demo reads the others.
pub const CONFIG_KEYS: &[&str] = &[
    "fluid",
    "terrain",
    "sky",
    "gravity",
    "launch_position",
    "launch_velocity",
    "control_mesh",
    "dt",
    "duration",
    "report_interval",
    "window_width",
    "window_height",
    "camera_position",
    "camera_target",
    "light_position",
];

/// The keys of a terrain's `.info` file.
pub const TERRAIN_INFO_KEYS: &[&str] = &[
    "source",
    "size_x",
    "size_z",
    "samples_x",
    "samples_z",
    "amplitude_x",
    "frequency_x",
    "phase_x",
    "amplitude_z",
    "frequency_z",
    "phase_z",
    "offset",
    "combine",
];

const SCENE_KEYS: &[&str] = &[
    "terrain",
    "terrain.size",
    "terrain.y",
    "terrain.angle",
    "terrain.fall",
    "terrain.curvature",
    "terrain.height",
    "terrain.width",
    "fluid",
    "cap.radius",
    "cap.height",
    "cap.rings",
    "cap.points",
    "cap.control_points",
    "cap.control_rings",
    "control_mesh",
    "blob.position",
    "blob.velocity",
    "gravity",
    "dt",
    "duration",
    "report_interval",
];

/// Run settings shared by both file kinds, with their defaults.
struct RunSettings {
    position: Vector,
    velocity: Vector,
    gravity: Real,
    dt: Real,
    duration: Real,
    report_interval: Real,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            position: Vector::ZERO,
            velocity: Vector::ZERO,
            gravity: 9.81,
            dt: 1.0 / 60.0,
            duration: 10.0,
            report_interval: 0.5,
        }
    }
}

impl RunSettings {
    /// The scene of these run settings.
    fn scene(
        self,
        terrain: TerrainSpec,
        surface: ParrySurface,
        fluid_mesh: Option<PathBuf>,
        rest: Arc<RestShape>,
        params: FluidParams,
    ) -> Scene {
        Scene {
            terrain,
            surface,
            fluid_mesh,
            rest,
            params,
            position: self.position,
            velocity: self.velocity,
            gravity: self.gravity,
            dt: self.dt,
            duration: self.duration,
            report_interval: self.report_interval,
            vents: Vec::new(),
        }
    }

    /// Reads a run key; false if `key` is not one.
    fn read(&mut self, f: &ConfigFile, l: &ConfigLine, key: &str) -> Result<bool, ConfigError> {
        match key {
            "gravity" => {
                self.gravity = bounded(f, l, GRAVITY_RANGE).map_err(|_| {
                    let why = format!("{} (it points down)", GRAVITY_RANGE.requirement());
                    value_error(f, l, &why)
                })?
            }
            "dt" => self.dt = bounded(f, l, DT_RANGE)?,
            "duration" => self.duration = bounded(f, l, DURATION_RANGE)?,
            "report_interval" => self.report_interval = bounded(f, l, REPORT_INTERVAL_RANGE)?,
            "blob.position" | "launch_position" => self.position = vector(f, l, POSITION_RANGE)?,
            "blob.velocity" | "launch_velocity" => self.velocity = vector(f, l, VELOCITY_RANGE)?,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

/// Reads a terrain `.info` file (the parametric heightmap, or `source = mesh` for the OBJ
/// beside it).
pub fn read_terrain_info(path: &Path, mesh: &Path) -> Result<TerrainSpec, ConfigError> {
    let f = ConfigFile::read(path)?;
    let mut p = ParametricHeightmap::default();
    let mut parametric = true;
    for l in &f.lines {
        match l.key.as_str() {
            "source" => match l.value.as_str() {
                "mesh" => parametric = false,
                "parametric" => parametric = true,
                _ => return Err(value_error(&f, l, "expected mesh or parametric")),
            },
            "size_x" => p.size_x = length(&f, l)?,
            "size_z" => p.size_z = length(&f, l)?,
            "samples_x" => p.samples_x = count_in(&f, l, TERRAIN_SAMPLES_RANGE)?,
            "samples_z" => p.samples_z = count_in(&f, l, TERRAIN_SAMPLES_RANGE)?,
            "amplitude_x" => p.amplitude_x = plain(&f, l)?,
            "frequency_x" => p.frequency_x = plain(&f, l)?,
            "phase_x" => p.phase_x = plain(&f, l)?,
            "amplitude_z" => p.amplitude_z = plain(&f, l)?,
            "frequency_z" => p.frequency_z = plain(&f, l)?,
            "phase_z" => p.phase_z = plain(&f, l)?,
            "offset" => p.offset = plain(&f, l)?,
            "combine" => {
                p.combine = match l.value.as_str() {
                    "sum" => WaveCombine::Sum,
                    "product" => WaveCombine::Product,
                    _ => return Err(value_error(&f, l, "expected sum or product")),
                }
            }
            _ => return Err(f.unknown(l, TERRAIN_INFO_KEYS)),
        }
    }
    if parametric {
        Ok(TerrainSpec::Parametric(p))
    } else {
        Ok(TerrainSpec::Mesh(mesh.to_path_buf()))
    }
}

/// The fluid's rest shape and parameters from an OBJ and its `.info` file (if present),
/// driven by the control mesh the `control` line names, if any.
fn fluid_from_mesh(
    f: &ConfigFile,
    l: &ConfigLine,
    control: Option<&ConfigLine>,
) -> Result<(PathBuf, Arc<RestShape>, FluidParams), ConfigError> {
    let mesh = f.resolve(&l.value);
    check_blob_mesh_size(f, l, &mesh)?;
    if let Some(c) = control {
        check_blob_mesh_size(f, c, &f.resolve(&c.value))?;
    }
    let rest = match control {
        Some(c) => RestShape::from_objs(&f.resolve(&c.value), &mesh)
            .map_err(|e| reference_error(f, c, e.to_string()))?,
        None => RestShape::from_obj(&mesh).map_err(|e| reference_error(f, l, e.to_string()))?,
    };
    let info = PathBuf::from(format!("{}.info", mesh.display()));
    let params = if info.exists() {
        crate::io::config::read_fluid_params(&info, &FluidParams::default())?
    } else {
        FluidParams::default()
    };
    Ok((mesh, Arc::new(rest), params))
}

/// Refuses a blob mesh of more than [`MAX_BLOB_POINTS`] vertices before it is built (the
/// setup's cost grows as the square of the count). An unreadable file is left to the loader,
/// which names the fault.
fn check_blob_mesh_size(f: &ConfigFile, l: &ConfigLine, mesh: &Path) -> Result<(), ConfigError> {
    let Ok(text) = crate::io::text::read_text(mesh) else {
        return Ok(());
    };
    let n = text
        .lines()
        .filter(|line| line.trim_start().starts_with("v "))
        .count() as u64;
    if n > MAX_BLOB_POINTS {
        return Err(reference_error(
            f,
            l,
            format!(
                "{}: {n} vertices, more than the {MAX_BLOB_POINTS} a blob may have",
                mesh.display()
            ),
        ));
    }
    Ok(())
}

impl Scene {
    /// Loads the paper's `Data/config.txt` and the `.info` files it implies.
    pub fn from_config(path: &Path) -> Result<Self, ConfigError> {
        let f = ConfigFile::read(path)?;
        let mut run = RunSettings::default();
        let (mut fluid, mut control) = (None, None);
        let mut terrain = None;
        for l in &f.lines {
            if run.read(&f, l, &l.key)? {
                continue;
            }
            match l.key.as_str() {
                "fluid" => fluid = Some(l),
                "control_mesh" => control = Some(l),
                "terrain" => {
                    let mesh = f.resolve(&l.value);
                    let info = PathBuf::from(format!("{}.info", mesh.display()));
                    terrain = Some(if info.exists() {
                        (read_terrain_info(&info, &mesh)?, l)
                    } else {
                        (TerrainSpec::Mesh(mesh), l)
                    });
                }
                k if CONFIG_KEYS.contains(&k) => {}
                k if vents::vent_key(k).is_some() => {}
                _ => {
                    let mut known: Vec<String> = vents::known_keys();
                    known.extend(CONFIG_KEYS.iter().map(|s| s.to_string()));
                    let known: Vec<&str> = known.iter().map(String::as_str).collect();
                    return Err(f.unknown(l, &known));
                }
            }
        }
        let missing = |key, example| ConfigError::Missing {
            file: f.path.clone(),
            key,
            example,
        };
        let fluid = fluid.ok_or_else(|| missing("fluid", "fluido.obj"))?;
        let (fluid_mesh, rest, params) = fluid_from_mesh(&f, fluid, control)?;
        let (terrain, line) = terrain.ok_or_else(|| missing("terrain", "terreno.obj"))?;
        let surface = terrain.build().map_err(|m| reference_error(&f, line, m))?;
        let vents = vents::read_vents(&f, &params)?;
        let mut scene = run.scene(terrain, surface, Some(fluid_mesh), rest, params);
        scene.vents = vents;
        Ok(scene)
    }

    /// Loads a one-file scene description (see the module docs).
    pub fn from_scene_file(path: &Path) -> Result<Self, ConfigError> {
        let f = ConfigFile::read(path)?;
        let mut run = RunSettings::default();
        let mut cap = (1.0, 0.5, 7usize, 201usize);
        let (mut control_points, mut control_rings) = (0usize, None);
        let (mut fluid_line, mut control) = (None, None);
        let (mut size, mut y, mut angle, mut fall) = (60.0, 0.0, 30.0, 0.0);
        let (mut curvature, mut height, mut width) = (0.2, 0.8, 1.0);
        let mut kind = None;
        for l in &f.lines {
            if run.read(&f, l, &l.key)? {
                continue;
            }
            match l.key.as_str() {
                "terrain" => kind = Some(l),
                "terrain.size" => size = length(&f, l)?,
                "terrain.y" => y = plain(&f, l)?,
                "terrain.angle" => angle = real(&f, l)?,
                "terrain.fall" => fall = plain(&f, l)?,
                "terrain.curvature" => curvature = plain(&f, l)?,
                "terrain.height" => height = plain(&f, l)?,
                "terrain.width" => width = length(&f, l)?,
                "fluid" => fluid_line = Some(l),
                "cap.radius" => cap.0 = length(&f, l)?,
                "cap.height" => cap.1 = length(&f, l)?,
                "cap.rings" => cap.2 = count_in(&f, l, CAP_RINGS_RANGE)?,
                "cap.points" => cap.3 = count_in(&f, l, CAP_POINTS_RANGE)?,
                "cap.control_points" => {
                    control_points = count(&f, l)?;
                    if control_points != 0 {
                        count_in(&f, l, CAP_POINTS_RANGE)?;
                    }
                }
                "cap.control_rings" => control_rings = Some(count_in(&f, l, CAP_RINGS_RANGE)?),
                "control_mesh" => control = Some(l),
                k if k.starts_with("fluid.") && FluidParams::is_key(&k[6..]) => {}
                k if vents::vent_key(k).is_some() => {}
                _ => {
                    let mut known: Vec<String> = SCENE_KEYS.iter().map(|s| s.to_string()).collect();
                    known.extend(vents::known_keys());
                    known.extend(
                        crate::params::PARAM_SPECS
                            .iter()
                            .map(|s| format!("fluid.{}", s.key)),
                    );
                    let known: Vec<&str> = known.iter().map(String::as_str).collect();
                    return Err(f.unknown(l, &known));
                }
            }
        }
        if !(-89.0..=89.0).contains(&angle) {
            let l = f.get("terrain.angle").expect("read from the file");
            return Err(value_error(&f, l, "must be in [-89, 89] degrees"));
        }
        let terrain = match kind.map(|l| (l, l.value.as_str())) {
            None | Some((_, "flat")) => TerrainSpec::Flat { size, y },
            Some((_, "incline")) => TerrainSpec::Incline { size, angle, fall },
            Some((_, "bowl")) => TerrainSpec::Bowl { size, curvature },
            Some((_, "hump")) => TerrainSpec::Hump {
                size,
                height,
                width,
            },
            Some((_, "parametric")) => TerrainSpec::Parametric(ParametricHeightmap::default()),
            Some((l, other)) => {
                let mesh = f.resolve(other);
                if !mesh.exists() {
                    return Err(value_error(
                        &f,
                        l,
                        "expected flat, incline, bowl, hump, parametric or an existing OBJ path",
                    ));
                }
                let info = PathBuf::from(format!("{}.info", mesh.display()));
                if info.exists() {
                    read_terrain_info(&info, &mesh)?
                } else {
                    TerrainSpec::Mesh(mesh)
                }
            }
        };
        let surface = terrain.build().map_err(|m| line_error(&f, kind, m))?;
        let (fluid_mesh, rest, base) = match fluid_line {
            Some(l) if l.value != "cap" => {
                let (m, r, p) = fluid_from_mesh(&f, l, control)?;
                (Some(m), r, p)
            }
            other => {
                if let Some(c) = control {
                    return Err(value_error(
                        &f,
                        c,
                        "drives an OBJ fluid mesh; for `fluid = cap` use `cap.control_points`",
                    ));
                }
                let (rings, points) = (cap.2.max(1), cap.3.max(4));
                let rest = if control_points > 0 {
                    let l = f.get("cap.control_points").expect("read from the file");
                    // The same ring spacing as the SV's, by default.
                    let ratio = (control_points as f64 / points as f64).sqrt();
                    let c_rings = control_rings
                        .unwrap_or(((rings as f64 * ratio).round() as usize).max(1))
                        .max(1);
                    RestShape::coarse_cap(cap.0, cap.1, rings, points, c_rings, control_points)
                        .map_err(|e| reference_error(&f, l, e.to_string()))?
                } else {
                    RestShape::cap(cap.0, cap.1, rings, points)
                        .map_err(|e| line_error(&f, other, e.to_string()))?
                };
                (None, Arc::new(rest), FluidParams::default())
            }
        };
        let params = f.fluid_params(&base, "fluid.", false)?;
        let vents = vents::read_vents(&f, &params)?;
        let mut scene = run.scene(terrain, surface, fluid_mesh, rest, params);
        scene.vents = vents;
        Ok(scene)
    }

    /// Loads either kind: a `.scene` file, or a `config.txt`.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        if path.extension().is_some_and(|e| e == "scene") {
            Self::from_scene_file(path)
        } else {
            Self::from_config(path)
        }
    }

    /// Builds the scene's blob on its surface, and checks that its repulsion is stable at the
    /// scene's frame step `dt` ([`FluidParams::check_stiffness`]: with `max_substep = 0`
    /// every frame is one step). A runner that steps at another `dt` sets it first.
    pub fn blob(&self) -> Result<crate::Blob, crate::BlobError> {
        let blob = crate::BlobBuilder::new(self.rest.clone())
            .params(self.params.clone())
            .position(self.position)
            .velocity(self.velocity)
            .build(&self.surface)?;
        self.params.check_stiffness(blob.stable_dt(), self.dt)?;
        Ok(blob)
    }

    /// Gravity as a vector, m/s^2.
    pub fn gravity_vector(&self) -> Vector {
        Vector::new(0.0, -self.gravity, 0.0)
    }
}
