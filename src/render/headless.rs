//! Windowed or headless: [`Surface`], a window or a kiss3d [`OffscreenSurface`] whose frames a
//! [`Recorder`] writes (PNG stills and a GIF animation). The command line that chooses is
//! [`super::args::RenderArgs`].
//!
//! Without a display (no `DISPLAY` nor `WAYLAND_DISPLAY`) and without `--headless`, or when
//! a display is set but no window can be opened on it (a dead X server, an Xvfb without GL,
//! no GPU adapter for the window), [`Surface::open`] says so through `log` (target
//! `frf::render`: an `info` for no display, a `warn`, with the reason, for a window that
//! failed) and renders headless. The examples install a logger that prints these on stderr.
//!
//! On lavapipe (Mesa's software Vulkan) memory grows with every frame; [`avoid_lavapipe`],
//! called first thing in `main`, makes wgpu render on GL there instead, and a surface opened
//! on lavapipe says so (a `warn`).

pub use super::args::{CameraMode, Demo, HeadlessPlan, RenderArgs, DEFAULT_OUT, USAGE};
use super::recording::Recorder;
use kiss3d::prelude::*;
use std::path::Path;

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

/// The environment variable that lets a program render on lavapipe anyway (`1`).
pub const ALLOW_LAVAPIPE: &str = "FRF_ALLOW_LAVAPIPE";

/// Keeps wgpu off lavapipe, Mesa's software Vulkan driver, whose memory grows by some 10-25 MB
/// with every frame kiss3d renders (Mesa 22.3: the growth is inside the driver, wgpu's own
/// resources stay constant; see docs/TESTING.md), by asking the Vulkan loader (1.3.234 and
/// later) to hide it: `VK_LOADER_DRIVERS_DISABLE=*lvp_icd*`. Hardware drivers stay visible;
/// where lavapipe was the only Vulkan driver, wgpu renders on GL (llvmpipe), whose memory is
/// flat. Nothing is changed when `VK_LOADER_DRIVERS_DISABLE` or `VK_LOADER_DRIVERS_SELECT` is
/// already set, or when [`ALLOW_LAVAPIPE`] is `1`. Returns whether it set the variable.
///
/// It changes this process's environment: call it at the start of `main`, before any thread
/// is started and before the first window or off-screen surface (the loader reads it then).
pub fn avoid_lavapipe() -> bool {
    let set = |k: &str| std::env::var_os(k).is_some();
    if set("VK_LOADER_DRIVERS_DISABLE")
        || set("VK_LOADER_DRIVERS_SELECT")
        || std::env::var(ALLOW_LAVAPIPE).is_ok_and(|v| v == "1")
    {
        return false;
    }
    std::env::set_var("VK_LOADER_DRIVERS_DISABLE", "*lvp_icd*");
    true
}

/// Whether kiss3d's GPU context runs on lavapipe (a Vulkan adapter whose driver is Mesa's
/// llvmpipe), read from the adapter's report.
fn on_lavapipe() -> bool {
    use kiss3d::context::Context;
    if !Context::is_initialized() {
        return false;
    }
    let info = Context::get().adapter.get_info();
    format!("{:?}", info.backend) == "Vulkan" && info.driver.contains("llvmpipe")
}

/// Says, once, that rendering runs on lavapipe and what that costs.
fn warn_if_lavapipe() {
    static WARNED: std::sync::Once = std::sync::Once::new();
    if on_lavapipe() {
        WARNED.call_once(|| {
            log::warn!(
                target: "frf::render",
                "rendering on lavapipe (Mesa's software Vulkan): its memory grows with every \
                 frame; frf::render::headless::avoid_lavapipe() at the start of main renders \
                 on GL instead"
            )
        });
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

/// Where frames go: a window on screen, or an off-screen surface whose frames are recorded.
#[allow(clippy::large_enum_variant)]
pub enum Surface {
    /// A window.
    Window(Window),
    /// An off-screen surface that renders `frames` frames.
    Offscreen {
        /// The surface.
        surface: OffscreenSurface,
        /// What writes the frames (`None`: they are not written, see [`Surface::snap_image`]).
        recorder: Option<Recorder>,
        /// How many frames to render.
        frames: usize,
        /// How many have been rendered.
        rendered: usize,
        /// Why the last frame could not be written, if it could not.
        error: Option<String>,
    },
}

impl Surface {
    /// Opens what `args` asks for: a `width` x `height` window titled `frf: NAME`, or (with
    /// `--headless`, or when no display is available, or when the window cannot be opened: see
    /// the module docs) an off-screen surface rendering `plan`'s frames, its stills into
    /// `args.out` and its animation into `args.gif` (default `OUT/NAME.gif`). An error when
    /// the output folder or the animation's file cannot be created.
    pub async fn open(
        args: &RenderArgs,
        plan: &HeadlessPlan,
        name: &str,
        width: u32,
        height: u32,
    ) -> Result<Surface, String> {
        let (w, h) = args.size.unwrap_or((width, height));
        let what = if plan.whole_demo {
            format!(
                "the whole demo headless ({} frames, {} steps each)",
                plan.frames, plan.steps_per_frame
            )
        } else {
            format!("{} frames headless", plan.frames)
        };
        let headless = args.headless || {
            let none = !display_available();
            if none {
                log::info!(
                    target: "frf::render",
                    "{name}: no display (neither DISPLAY nor WAYLAND_DISPLAY is set): rendering \
                     {what} into {}",
                    args.out.display()
                );
            }
            none
        };
        if !headless {
            match open_window(&format!("frf: {name}"), w, h).await {
                Ok(window) => {
                    warn_if_lavapipe();
                    return Ok(Surface::Window(window));
                }
                Err(why) => log::warn!(
                    target: "frf::render",
                    "{name}: cannot open a window ({why}): rendering {what} into {}",
                    args.out.display()
                ),
            }
        }
        let gif = args
            .gif
            .clone()
            .unwrap_or_else(|| args.out.join(format!("{name}.gif")));
        let recorder = Recorder::new(&args.out, plan.stills.clone(), Some(&gif), plan.frame_ms())?;
        Ok(Self::offscreen_with(w, h, Some(recorder), plan.frames).await)
    }

    /// An off-screen surface of `width` x `height` pixels for `frames` frames, writing every
    /// one into `out` (created if needed) as `frame_NNNN.png` when given.
    pub async fn offscreen(width: u32, height: u32, out: Option<&Path>, frames: usize) -> Surface {
        let recorder = out.and_then(|dir| {
            Recorder::new(dir, (0..frames.min(100_000)).collect(), None, 0)
                .map_err(|e| log::warn!("frf::render: {e}"))
                .ok()
        });
        Self::offscreen_with(width, height, recorder, frames).await
    }

    /// An off-screen surface whose frames `recorder` writes.
    pub async fn offscreen_with(
        width: u32,
        height: u32,
        recorder: Option<Recorder>,
        frames: usize,
    ) -> Surface {
        // Single-sampled: with MSAA, llvmpipe's GL backend returned black frames.
        let surface = OffscreenSurface::new(width, height).await;
        warn_if_lavapipe();
        Surface::Offscreen {
            surface,
            recorder,
            frames,
            rendered: 0,
            error: None,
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

    /// Why a frame could not be written (which ended the run), if one could not.
    pub fn error(&self) -> Option<&str> {
        match self {
            Surface::Window(_) => None,
            Surface::Offscreen { error, .. } => error.as_deref(),
        }
    }

    /// Renders one frame; off-screen, also hands it to the recorder. False when the window
    /// was closed, the frames are all rendered or a frame could not be written (see
    /// [`Surface::error`]).
    pub async fn render(&mut self, scene: &mut SceneNode3d, camera: &mut impl Camera3d) -> bool {
        match self {
            Surface::Window(w) => w.render_3d(scene, camera).await,
            Surface::Offscreen {
                surface,
                recorder,
                frames,
                rendered,
                error,
            } => {
                surface.render_3d(scene, camera).await;
                if let Some(recorder) = recorder {
                    if let Err(e) = recorder.record(*rendered, &surface.snap_image()) {
                        *error = Some(e);
                        return false;
                    }
                }
                *rendered += 1;
                rendered < frames
            }
        }
    }

    /// Ends the recording: what was written (for the program to say where), if anything.
    pub fn finish(&mut self) -> Option<String> {
        match self {
            Surface::Window(_) => None,
            Surface::Offscreen { recorder, .. } => recorder.take().map(Recorder::finish),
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
