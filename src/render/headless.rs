//! Windowed or headless: the command line every windowed example takes, and [`Surface`], a
//! window or a kiss3d [`OffscreenSurface`] that writes each frame to `DIR/frame_0000.png`, ...
//!
//! ```text
//! --headless            render off-screen (no display needed) and write PNG frames
//! --frames N            frames to render headless (default 60)
//! --steps-per-frame K   fixed physics steps between headless frames (default 1; a time-lapse)
//! --seconds S           stop after S s of simulated time (windowed or headless)
//! --out DIR             where the frames go (default ./frames)
//! --size WxH            frame size (default: the program's window size)
//! --mode M              textured | wireframe | vertices (the Q, A, Z keys)
//! --points              control points on (W)       --normals         SC normals on (E)
//! --face-normals        terrain face normals (T)    --vertex-normals  terrain vertex normals (R)
//! --camera C            follow (the camera tracks the lava, default) | config (fixed)
//! --eye X,Y,Z           the camera's eye, m (fixed camera)  --look X,Y,Z  where it looks, m
//! --no-hud              no status line or help      --no-help         no help (status line kept)
//! ```
//!
//! Without a display (no `DISPLAY` nor `WAYLAND_DISPLAY`) and without `--headless`, or when
//! a display is set but no window can be opened on it (a dead X server, an Xvfb without GL,
//! no GPU adapter for the window), a program says so on stderr, with the reason, and renders
//! headless with the defaults.

use super::{RenderMode, ViewSettings};
use kiss3d::prelude::*;
use std::path::{Path, PathBuf};

/// Frames rendered headless when `--frames` is not given.
pub const DEFAULT_FRAMES: usize = 60;
/// Where headless frames go when `--out` is not given.
pub const DEFAULT_OUT: &str = "frames";

/// Where the camera looks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CameraMode {
    /// Tracks the lava from the configured direction, close enough to see it well.
    #[default]
    Follow,
    /// Stays where the configuration puts it.
    Config,
}

/// The rendering options of a windowed example's command line.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderArgs {
    /// Render off-screen and write frames.
    pub headless: bool,
    /// Headless frames to render.
    pub frames: usize,
    /// Fixed physics steps between headless frames.
    pub steps_per_frame: usize,
    /// Simulated time after which the program stops, s (`--seconds`; windowed or headless).
    pub seconds: Option<f64>,
    /// Where headless frames go.
    pub out: PathBuf,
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
    /// Arguments this parser does not know (e.g. a scene file), in order.
    pub rest: Vec<String>,
}

impl Default for RenderArgs {
    fn default() -> Self {
        Self {
            headless: false,
            frames: DEFAULT_FRAMES,
            steps_per_frame: 1,
            seconds: None,
            out: PathBuf::from(DEFAULT_OUT),
            size: None,
            settings: ViewSettings::default(),
            camera: CameraMode::default(),
            eye: None,
            look: None,
            rest: Vec::new(),
        }
    }
}

/// The flags' help, for a program's `--help`.
pub const USAGE: &str = "\
  --headless            render off-screen (no display needed) and write PNG frames
  --frames N            frames to render headless (default 60)
  --steps-per-frame K   fixed physics steps between headless frames (default 1)
  --seconds S           stop after S s of simulated time (windowed or headless)
  --out DIR             where the frames go (default ./frames)
  --size WxH            frame size (default: the window size of the configuration)
  --mode M              textured | wireframe | vertices (the Q, A, Z keys)
  --points              control points on (W)
  --normals             SC normals on (E)
  --face-normals        terrain face normals on (T)
  --vertex-normals      terrain vertex normals on (R)
  --camera C            follow (tracks the lava, default) | config (fixed)
  --eye X,Y,Z           the camera's eye, m (a fixed camera)
  --look X,Y,Z          where the camera looks, m
  --no-hud              no status line or help
  --no-help             no key help (the status line stays)";

impl RenderArgs {
    /// Parses the flags above; anything else goes to [`RenderArgs::rest`].
    pub fn parse<I: IntoIterator<Item = String>>(args: I) -> Result<Self, String> {
        let mut a = Self::default();
        let mut it = args.into_iter();
        while let Some(arg) = it.next() {
            let (flag, inline) = match arg.split_once('=') {
                Some((f, v)) if f.starts_with("--") => (f.to_string(), Some(v.to_string())),
                _ => (arg.clone(), None),
            };
            let mut value = |name: &str| {
                inline
                    .clone()
                    .or_else(|| it.next())
                    .ok_or_else(|| format!("{name} needs a value"))
            };
            match flag.as_str() {
                "--headless" => a.headless = true,
                "--frames" => {
                    let v = value("--frames")?;
                    a.frames = v
                        .parse()
                        .map_err(|_| format!("--frames: `{v}` is not a whole number"))?;
                }
                "--steps-per-frame" => {
                    let v = value("--steps-per-frame")?;
                    a.steps_per_frame = v
                        .parse()
                        .map_err(|_| format!("--steps-per-frame: `{v}` is not a whole number"))?;
                }
                "--seconds" => {
                    let v = value("--seconds")?;
                    a.seconds = Some(
                        v.parse::<f64>()
                            .ok()
                            .filter(|s| s.is_finite() && *s > 0.0)
                            .ok_or_else(|| {
                                format!("--seconds: `{v}` is not a positive number of seconds")
                            })?,
                    );
                }
                "--out" => a.out = PathBuf::from(value("--out")?),
                "--size" => {
                    let v = value("--size")?;
                    a.size = Some(parse_size(&v).ok_or_else(|| {
                        format!("--size: `{v}` is not WIDTHxHEIGHT (e.g. 640x480)")
                    })?);
                }
                "--mode" => {
                    let v = value("--mode")?;
                    a.settings.mode = RenderMode::from_name(&v).ok_or_else(|| {
                        format!("--mode: `{v}` is not textured, wireframe or vertices")
                    })?;
                }
                "--points" => a.settings.debug.control_points = true,
                "--normals" => a.settings.debug.sc_normals = true,
                "--face-normals" => a.settings.debug.face_normals = true,
                "--vertex-normals" => a.settings.debug.vertex_normals = true,
                "--camera" => {
                    let v = value("--camera")?;
                    a.camera = match v.as_str() {
                        "follow" => CameraMode::Follow,
                        "config" | "fixed" => CameraMode::Config,
                        _ => return Err(format!("--camera: `{v}` is not follow or config")),
                    };
                }
                "--eye" | "--look" => {
                    let v = value(&flag)?;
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
                _ => a.rest.push(arg),
            }
        }
        Ok(a)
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
    let (w, h) = (w.trim().parse().ok()?, h.trim().parse().ok()?);
    (w > 0 && h > 0).then_some((w, h))
}

/// Whether a window can be opened: on Linux and the BSDs, a `DISPLAY` or `WAYLAND_DISPLAY`
/// (or `WAYLAND_SOCKET`) is set; elsewhere, always.
pub fn display_available() -> bool {
    if cfg!(any(
        target_os = "linux",
        target_os = "freebsd",
        target_os = "openbsd",
        target_os = "netbsd",
        target_os = "dragonfly"
    )) {
        ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"]
            .iter()
            .any(|k| std::env::var_os(k).is_some_and(|v| !v.is_empty()))
    } else {
        true
    }
}

/// Opens a kiss3d window, or says why it cannot. kiss3d 0.47 panics when it cannot (its
/// event loop, window, surface or adapter: `expect`s in `Canvas::open`), so the panic is
/// caught, with the panic hook silenced meanwhile, and its message returned.
async fn open_window(title: &str, width: u32, height: u32) -> Result<Window, String> {
    use std::future::Future;
    use std::panic::{catch_unwind, AssertUnwindSafe};
    use std::task::Poll;
    let mut opening = Box::pin(Window::new_with_size(title, width, height));
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = std::future::poll_fn(|cx| {
        match catch_unwind(AssertUnwindSafe(|| opening.as_mut().poll(cx))) {
            Ok(Poll::Ready(window)) => Poll::Ready(Ok(window)),
            Ok(Poll::Pending) => Poll::Pending,
            Err(panic) => Poll::Ready(Err(panic)),
        }
    })
    .await;
    std::panic::set_hook(hook);
    result.map_err(|panic| {
        panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "kiss3d failed".to_string())
    })
}

/// Where frames go: a window on screen, or an off-screen surface writing PNG files.
#[allow(clippy::large_enum_variant)]
pub enum Surface {
    /// A window.
    Window(Window),
    /// An off-screen surface that writes `frames` frames into `out`.
    Offscreen {
        /// The surface.
        surface: OffscreenSurface,
        /// The frames' folder (`None`: frames are not written, see [`Surface::snap_image`]).
        out: Option<PathBuf>,
        /// How many frames to render.
        frames: usize,
        /// How many have been rendered.
        rendered: usize,
    },
}

impl Surface {
    /// Opens what `args` asks for: a `width` x `height` window titled `title`, or (with
    /// `--headless`, or when no display is available, or when the window cannot be opened: see
    /// the module docs) an off-screen surface that writes `args.frames` frames into `args.out`.
    pub async fn open(args: &RenderArgs, title: &str, width: u32, height: u32) -> Surface {
        let (w, h) = args.size.unwrap_or((width, height));
        let headless = args.headless || {
            let none = !display_available();
            if none {
                eprintln!(
                    "{title}: no display (neither DISPLAY nor WAYLAND_DISPLAY is set): rendering \
                     {} frames headless into {}",
                    args.frames,
                    args.out.display()
                );
            }
            none
        };
        if headless {
            return Self::offscreen(w, h, Some(&args.out), args.frames).await;
        }
        match open_window(title, w, h).await {
            Ok(window) => Surface::Window(window),
            Err(why) => {
                eprintln!(
                    "{title}: cannot open a window ({why}): rendering {} frames headless into {}",
                    args.frames,
                    args.out.display()
                );
                Self::offscreen(w, h, Some(&args.out), args.frames).await
            }
        }
    }

    /// An off-screen surface of `width` x `height` pixels for `frames` frames, writing them
    /// into `out` (created if needed) when given.
    pub async fn offscreen(width: u32, height: u32, out: Option<&Path>, frames: usize) -> Surface {
        // Single-sampled: with MSAA, llvmpipe's GL backend returned black frames.
        let surface = OffscreenSurface::new(width, height).await;
        Surface::Offscreen {
            surface,
            out: out.map(Path::to_path_buf),
            frames,
            rendered: 0,
        }
    }

    /// Whether this renders off-screen.
    pub fn is_headless(&self) -> bool {
        matches!(self, Surface::Offscreen { .. })
    }

    /// The window (an off-screen surface has one too, with no events), for drawing lines,
    /// points and text and for its settings.
    pub fn window_mut(&mut self) -> &mut Window {
        match self {
            Surface::Window(w) => w,
            Surface::Offscreen { surface, .. } => surface.window_mut(),
        }
    }

    /// The window, see [`Surface::window_mut`].
    pub fn window(&self) -> &Window {
        match self {
            Surface::Window(w) => w,
            Surface::Offscreen { surface, .. } => surface.window(),
        }
    }

    /// Frames rendered so far (off-screen), or 0.
    pub fn rendered(&self) -> usize {
        match self {
            Surface::Window(_) => 0,
            Surface::Offscreen { rendered, .. } => *rendered,
        }
    }

    /// True once an off-screen surface has rendered all its frames (never for a window).
    pub fn done(&self) -> bool {
        match self {
            Surface::Window(_) => false,
            Surface::Offscreen {
                frames, rendered, ..
            } => rendered >= frames,
        }
    }

    /// Renders one frame; off-screen, also writes it as `frame_NNNN.png` when a folder was
    /// given. False when the window was closed or the frames are all rendered; a frame that
    /// cannot be written is reported on stderr and ends the run.
    pub async fn render(&mut self, scene: &mut SceneNode3d, camera: &mut impl Camera3d) -> bool {
        match self {
            Surface::Window(w) => w.render_3d(scene, camera).await,
            Surface::Offscreen {
                surface,
                out,
                frames,
                rendered,
            } => {
                surface.render_3d(scene, camera).await;
                if let Some(dir) = out {
                    let path = dir.join(format!("frame_{:04}.png", *rendered));
                    let saved = std::fs::create_dir_all(&*dir)
                        .map_err(|e| e.to_string())
                        .and_then(|_| surface.snap_image().save(&path).map_err(|e| e.to_string()));
                    if let Err(e) = saved {
                        eprintln!("cannot write {}: {e}", path.display());
                        return false;
                    }
                }
                *rendered += 1;
                rendered < frames
            }
        }
    }

    /// The last rendered frame, RGB.
    pub fn snap_image(&self) -> image::RgbImage {
        match self {
            Surface::Window(w) => w.snap_image(),
            Surface::Offscreen { surface, .. } => surface.snap_image(),
        }
    }
}

/// Runs a future to completion on this thread (kiss3d's calls are `async`; natively they
/// never wait on anything but the GPU). For tests and `fn main`.
pub fn block_on<F: std::future::Future>(future: F) -> F::Output {
    kiss3d::pollster::block_on(future)
}
