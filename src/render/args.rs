//! The command line every windowed example takes ([`RenderArgs`], read with `lexopt`) and what
//! a headless run renders ([`Demo`], [`HeadlessPlan`]).
//!
//! ```text
//! --headless            render off-screen (no display needed)
//! --frames N            render N frames, each one written as a PNG (default: the whole demo)
//! --steps-per-frame K   fixed physics steps between headless frames
//! --seconds S           stop after S s of simulated time (windowed or headless)
//! --out DIR             where the frames, stills and animation go (default ./frames)
//! --gif FILE            the animation's file (default DIR/NAME.gif)
//! --stills N            write N frames (first to last, evenly spaced) as PNG stills
//! --size WxH            frame size (default: the program's window size)
//! --mode M              textured | wireframe | vertices (the Q, A, Z keys)
//! --points, --normals, --face-normals, --vertex-normals   the debug views (W, E, T, R)
//! --camera C            follow (the camera tracks the lava, default) | config (fixed)
//! --eye X,Y,Z, --look X,Y,Z   the camera's eye and target, m (a fixed camera)
//! --no-hud, --no-help   no status text or help; no key help
//! --set KEY=VALUE       a fluid parameter of the program's blobs (repeatable)
//! -h, --help            the program's help
//! ```
//!
//! Headless with no `--frames`, a program renders its whole [`Demo`] (flight, landing, slide
//! and rest): a few dozen frames spread over its simulated seconds, written as one animation
//! and a handful of stills.

use super::{RenderMode, ViewSettings};
use lexopt::prelude::*;
use std::path::PathBuf;

/// Where headless frames go when `--out` is not given.
pub const DEFAULT_OUT: &str = "frames";
/// Stills written from a whole-demo run (first frame, last frame and evenly between).
pub const DEMO_STILLS: usize = 6;

/// The flags' help, for a program's `--help`.
pub const USAGE: &str = "\
  --headless            render off-screen (no display needed); with no --frames, the whole
                        demo as an animation (DIR/NAME.gif) and a few PNG stills
  --frames N            render N headless frames, each written as DIR/frame_NNNN.png
  --steps-per-frame K   fixed physics steps between headless frames
  --seconds S           stop after S s of simulated time (windowed or headless)
  --out DIR             where frames, stills and the animation go (default ./frames)
  --gif FILE            the animation's file (default DIR/NAME.gif)
  --stills N            write N frames (first to last, evenly spaced) as PNG stills
  --size WxH            frame size (default: the window size of the configuration)
  --mode M              textured | wireframe | vertices (the Q, A, Z keys)
  --points              control points on (W)
  --normals             SC normals on (E)
  --face-normals        terrain face normals on (T)
  --vertex-normals      terrain vertex normals on (R)
  --camera C            follow (tracks the lava, default) | config (fixed)
  --eye X,Y,Z           the camera's eye, m (a fixed camera)
  --look X,Y,Z          where the camera looks, m
  --no-hud              no status text or help
  --no-help             no key help (the status text stays)
  --set KEY=VALUE       a fluid parameter of the blobs, e.g. --set adhesion=0.95 (repeatable)
  -h, --help            this help";

/// Every long flag [`RenderArgs::parse`] knows, for "did you mean".
const FLAGS: &[&str] = &[
    "headless",
    "frames",
    "steps-per-frame",
    "seconds",
    "out",
    "gif",
    "stills",
    "size",
    "mode",
    "points",
    "normals",
    "face-normals",
    "vertex-normals",
    "camera",
    "eye",
    "look",
    "no-hud",
    "no-help",
    "set",
    "help",
];

/// Where the camera looks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CameraMode {
    /// Tracks the lava from the configured direction, close enough to see it well.
    #[default]
    Follow,
    /// Stays where the configuration puts it.
    Config,
}

/// A program's whole demo, what a headless run with no `--frames` renders: `seconds` of
/// simulated time shown in `frames` frames (so several physics steps per frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demo {
    /// Simulated time the demo needs to show everything (flight, landing, slide, rest), s.
    pub seconds: f64,
    /// Frames that show it (the animation's length).
    pub frames: usize,
}

impl Default for Demo {
    fn default() -> Self {
        Self {
            seconds: 20.0,
            frames: 80,
        }
    }
}

/// What a headless run renders, from [`RenderArgs::headless_plan`].
#[derive(Debug, Clone, PartialEq)]
pub struct HeadlessPlan {
    /// Frames to render.
    pub frames: usize,
    /// Physics steps between two frames.
    pub steps_per_frame: usize,
    /// The frames written as PNG stills (indices, increasing).
    pub stills: Vec<usize>,
    /// Whether this is the whole demo (no `--frames`).
    pub whole_demo: bool,
    /// Simulated time between two frames, s.
    pub frame_seconds: f64,
}

impl HeadlessPlan {
    /// How long the animation shows each frame, ms: the simulated time between frames, but
    /// at least 20 ms (GIF's floor) and at most 100 ms (a time-lapse of a long demo).
    pub fn frame_ms(&self) -> u32 {
        (self.frame_seconds * 1000.0).clamp(20.0, 100.0).round() as u32
    }
}

/// The options of a windowed example's command line.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderArgs {
    /// Render off-screen and write frames.
    pub headless: bool,
    /// Headless frames to render (`--frames`); `None`: the whole demo.
    pub frames: Option<usize>,
    /// Fixed physics steps between headless frames (`--steps-per-frame`); `None`: 1 with
    /// `--frames`, enough to cover the demo without.
    pub steps_per_frame: Option<usize>,
    /// Simulated time after which the program stops, s (`--seconds`; windowed or headless).
    pub seconds: Option<f64>,
    /// Where headless frames go.
    pub out: PathBuf,
    /// The animation's file (`--gif`); `None`: `out/NAME.gif`.
    pub gif: Option<PathBuf>,
    /// Frames written as PNG stills (`--stills`); `None`: every frame with `--frames`,
    /// [`DEMO_STILLS`] for the whole demo.
    pub stills: Option<usize>,
    /// Frame size, pixels, if given.
    pub size: Option<(u32, u32)>,
    /// The render mode and debug views to start with.
    pub settings: ViewSettings,
    /// Where the camera looks.
    pub camera: CameraMode,
    /// The camera's eye, m, instead of the program's (`--eye`; the camera is then fixed).
    pub eye: Option<[f32; 3]>,
    /// Where the camera looks, m, instead of the program's (`--look`).
    pub look: Option<[f32; 3]>,
    /// `--set KEY=VALUE` pairs, in order, for the program to apply to its blobs' parameters.
    pub sets: Vec<(String, String)>,
    /// `--help` or `-h` was given.
    pub help: bool,
    /// The positional arguments (e.g. a scene file), in order.
    pub rest: Vec<String>,
}

impl Default for RenderArgs {
    fn default() -> Self {
        Self {
            headless: false,
            frames: None,
            steps_per_frame: None,
            seconds: None,
            out: PathBuf::from(DEFAULT_OUT),
            gif: None,
            stills: None,
            size: None,
            settings: ViewSettings::default(),
            camera: CameraMode::default(),
            eye: None,
            look: None,
            sets: Vec::new(),
            help: false,
            rest: Vec::new(),
        }
    }
}

/// `value` read as a `T` accepted by `ok`, or an error naming `flag` and `what` it expects.
fn number<T: std::str::FromStr>(
    flag: &str,
    value: &str,
    what: &str,
    ok: impl Fn(&T) -> bool,
) -> Result<T, String> {
    value
        .trim()
        .parse::<T>()
        .ok()
        .filter(ok)
        .ok_or_else(|| format!("{flag}: `{value}` is not {what}"))
}

/// The error for an unknown flag, with the closest known one when it is near.
fn unknown_flag(flag: &str) -> String {
    let name = flag.trim_start_matches('-');
    match crate::io::config::suggest(name, FLAGS) {
        Some(s) => format!("unknown flag `{flag}` (did you mean `--{s}`?); see --help"),
        None => format!("unknown flag `{flag}`; see --help"),
    }
}

impl RenderArgs {
    /// Parses the flags above (not the program's name: pass `std::env::args().skip(1)`);
    /// positional arguments go to [`RenderArgs::rest`]. An unknown flag, a missing value or
    /// a bad one is an error naming the flag.
    pub fn parse<I: IntoIterator<Item = String>>(args: I) -> Result<Self, String> {
        let mut parser = lexopt::Parser::from_args(args);
        let mut a = Self::default();
        loop {
            let arg = match parser.next() {
                Ok(Some(arg)) => arg,
                Ok(None) => break,
                Err(e) => return Err(e.to_string()),
            };
            let flag = match arg {
                Long(f) => format!("--{f}"),
                Short(c) => format!("-{c}"),
                Value(v) => {
                    a.rest.push(v.to_string_lossy().into_owned());
                    continue;
                }
            };
            let mut value = || -> Result<String, String> {
                parser
                    .value()
                    .map(|v| v.to_string_lossy().into_owned())
                    .map_err(|_| format!("{flag} needs a value"))
            };
            match flag.as_str() {
                "--headless" => a.headless = true,
                "--frames" => {
                    let v = value()?;
                    a.frames = Some(number(&flag, &v, "a whole number of frames over 0", |n| {
                        *n > 0
                    })?);
                }
                "--steps-per-frame" => {
                    let v = value()?;
                    a.steps_per_frame =
                        Some(number(&flag, &v, "a whole number over 0", |n| *n > 0)?);
                }
                "--seconds" => {
                    let v = value()?;
                    a.seconds = Some(number(
                        &flag,
                        &v,
                        "a positive number of seconds",
                        |s: &f64| s.is_finite() && *s > 0.0,
                    )?);
                }
                "--stills" => {
                    let v = value()?;
                    a.stills = Some(number(&flag, &v, "a whole number", |_| true)?);
                }
                "--out" => a.out = PathBuf::from(value()?),
                "--gif" => a.gif = Some(PathBuf::from(value()?)),
                "--size" => {
                    let v = value()?;
                    a.size = Some(parse_size(&v).ok_or_else(|| {
                        format!("--size: `{v}` is not WIDTHxHEIGHT (e.g. 640x480)")
                    })?);
                }
                "--mode" => {
                    let v = value()?;
                    a.settings.mode = RenderMode::from_name(&v).ok_or_else(|| {
                        format!("--mode: `{v}` is not textured, wireframe or vertices")
                    })?;
                }
                "--points" => a.settings.debug.control_points = true,
                "--normals" => a.settings.debug.sc_normals = true,
                "--face-normals" => a.settings.debug.face_normals = true,
                "--vertex-normals" => a.settings.debug.vertex_normals = true,
                "--camera" => {
                    let v = value()?;
                    a.camera = match v.as_str() {
                        "follow" => CameraMode::Follow,
                        "config" | "fixed" => CameraMode::Config,
                        _ => return Err(format!("--camera: `{v}` is not follow or config")),
                    };
                }
                "--eye" | "--look" => {
                    let v = value()?;
                    let p = parse_point(&v)
                        .ok_or_else(|| format!("{flag}: `{v}` is not X,Y,Z (e.g. 30,30,25)"))?;
                    if flag == "--eye" {
                        a.eye = Some(p);
                        a.camera = CameraMode::Config;
                    } else {
                        a.look = Some(p);
                    }
                }
                "--no-help" => a.settings.help = false,
                "--no-hud" => {
                    a.settings.help = false;
                    a.settings.status = false;
                }
                "--set" => {
                    let v = value()?;
                    let (k, val) = v
                        .split_once('=')
                        .filter(|(k, _)| !k.trim().is_empty())
                        .ok_or_else(|| format!("--set `{v}`: expected KEY=VALUE"))?;
                    a.sets.push((k.trim().to_string(), val.trim().to_string()));
                }
                "--help" | "-h" => a.help = true,
                _ => return Err(unknown_flag(&flag)),
            }
        }
        Ok(a)
    }

    /// The first positional argument, or an error naming the extra ones: for programs that
    /// take at most one (e.g. a scene file).
    pub fn one_positional(&self) -> Result<Option<&str>, String> {
        match self.rest.as_slice() {
            [] => Ok(None),
            [one] => Ok(Some(one)),
            [_, extra, ..] => Err(format!("unexpected argument `{extra}`; see --help")),
        }
    }

    /// An error if any positional argument was given: for programs that take none.
    pub fn no_positional(&self) -> Result<(), String> {
        match self.rest.first() {
            None => Ok(()),
            Some(extra) => Err(format!("unexpected argument `{extra}`; see --help")),
        }
    }

    /// What a headless run renders with physics steps of `dt` s: with `--frames`, those
    /// frames at `--steps-per-frame` (default 1), every one a still unless `--stills`;
    /// without, `demo` (or `--seconds` of it) in `demo.frames` frames, [`DEMO_STILLS`] of
    /// them stills.
    pub fn headless_plan(&self, demo: Demo, dt: f32) -> HeadlessPlan {
        let dt = f64::from(dt.max(1e-6));
        let (frames, steps_per_frame) = match (self.frames, self.steps_per_frame) {
            (Some(f), s) => (f, s.unwrap_or(1)),
            (None, Some(s)) => {
                let seconds = self.seconds.unwrap_or(demo.seconds);
                let steps = (seconds / dt).ceil() as usize;
                (steps.div_ceil(s) + 1, s)
            }
            (None, None) => {
                let seconds = self.seconds.unwrap_or(demo.seconds);
                let intervals = demo.frames.max(2) - 1;
                let steps = (seconds / dt).ceil() as usize;
                (intervals + 1, steps.div_ceil(intervals).max(1))
            }
        };
        let whole_demo = self.frames.is_none();
        let stills = self
            .stills
            .unwrap_or(if whole_demo { DEMO_STILLS } else { frames });
        HeadlessPlan {
            frames,
            steps_per_frame,
            stills: spread(stills, frames),
            whole_demo,
            frame_seconds: steps_per_frame as f64 * dt,
        }
    }
}

/// `n` frame indices from 0 to `frames - 1`, evenly spread, first and last included.
fn spread(n: usize, frames: usize) -> Vec<usize> {
    match (n.min(frames), frames) {
        (0, _) => Vec::new(),
        (1, _) => vec![frames - 1],
        (n, _) => {
            let mut v: Vec<usize> = (0..n).map(|k| k * (frames - 1) / (n - 1)).collect();
            v.dedup();
            v
        }
    }
}

fn parse_point(s: &str) -> Option<[f32; 3]> {
    let v: Vec<f32> = s
        .split(',')
        .map(|c| c.trim().parse::<f32>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()?;
    v.try_into().ok()
}

fn parse_size(s: &str) -> Option<(u32, u32)> {
    let (w, h) = s.split_once(['x', 'X'])?;
    let (w, h): (u32, u32) = (w.trim().parse().ok()?, h.trim().parse().ok()?);
    (w > 0 && h > 0 && w <= 8192 && h <= 8192).then_some((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_covers_first_and_last() {
        assert_eq!(spread(6, 90), vec![0, 17, 35, 53, 71, 89]);
        assert_eq!(spread(3, 2), vec![0, 1]);
        assert_eq!(spread(0, 10), Vec::<usize>::new());
        assert_eq!(spread(5, 5), vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn the_whole_demo_spans_its_seconds() {
        let demo = Demo {
            seconds: 45.0,
            frames: 90,
        };
        let plan = RenderArgs::default().headless_plan(demo, 1.0 / 60.0);
        assert_eq!(plan.frames, 90);
        let shown = (plan.frames - 1) as f64 * plan.steps_per_frame as f64 / 60.0;
        assert!((45.0..46.0).contains(&shown), "{shown} s shown");
        assert_eq!(plan.stills.len(), DEMO_STILLS);
        assert!(plan.whole_demo);
    }
}
