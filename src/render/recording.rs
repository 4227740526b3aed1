//! What a headless run leaves behind: some frames as PNG stills and all of them as one GIF
//! animation, written as they come (nothing is held in memory but the frame at hand).

use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame, RgbImage, RgbaImage};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// The animation's frames are scaled down to at most this width, pixels, to keep the file
/// small (a few MB for a whole demo).
pub const GIF_WIDTH: u32 = 480;

/// Writes a headless run's stills and animation.
pub struct Recorder {
    dir: PathBuf,
    stills: Vec<usize>,
    written: Vec<PathBuf>,
    gif: Option<(PathBuf, GifEncoder<BufWriter<File>>)>,
    delay_ms: u32,
    frames: usize,
}

impl Recorder {
    /// Stills of the frames `stills` (indices) into `dir` as `frame_NNNN.png`, and every
    /// frame into the GIF `gif`, shown `delay_ms` each; `dir` and the GIF's folder are
    /// created. An error names the file that could not be created.
    pub fn new(
        dir: &Path,
        stills: Vec<usize>,
        gif: Option<&Path>,
        delay_ms: u32,
    ) -> Result<Self, String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let gif = match gif {
            Some(path) => {
                if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
                    std::fs::create_dir_all(parent)
                        .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
                }
                let file = File::create(path)
                    .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
                let mut encoder = GifEncoder::new_with_speed(BufWriter::new(file), 20);
                encoder
                    .set_repeat(Repeat::Infinite)
                    .map_err(|e| format!("{}: {e}", path.display()))?;
                Some((path.to_path_buf(), encoder))
            }
            None => None,
        };
        Ok(Self {
            dir: dir.to_path_buf(),
            stills,
            written: Vec::new(),
            gif,
            delay_ms: delay_ms.max(20),
            frames: 0,
        })
    }

    /// Records frame `index`: a still if it is one, and a frame of the animation.
    pub fn record(&mut self, index: usize, image: &RgbImage) -> Result<(), String> {
        if self.stills.binary_search(&index).is_ok() {
            let path = self.dir.join(format!("frame_{index:04}.png"));
            image
                .save(&path)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            self.written.push(path);
        }
        if let Some((path, encoder)) = &mut self.gif {
            let frame = Frame::from_parts(
                gif_frame(image),
                0,
                0,
                Delay::from_numer_denom_ms(self.delay_ms, 1),
            );
            encoder
                .encode_frame(frame)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        }
        self.frames += 1;
        Ok(())
    }

    /// The stills written so far.
    pub fn stills(&self) -> &[PathBuf] {
        &self.written
    }

    /// The animation's file, if one is written.
    pub fn gif(&self) -> Option<&Path> {
        self.gif.as_ref().map(|(p, _)| p.as_path())
    }

    /// Finishes the animation (the encoder writes its trailer when dropped) and says what was
    /// written, for the program to print.
    pub fn finish(self) -> String {
        let mut parts = Vec::new();
        if let Some((path, encoder)) = self.gif {
            drop(encoder);
            parts.push(format!(
                "the animation {} ({} frames, {} ms each)",
                path.display(),
                self.frames,
                self.delay_ms
            ));
        }
        match self.written.as_slice() {
            [] => {}
            [one] => parts.push(format!("the still {}", one.display())),
            many => parts.push(format!(
                "{} stills {}/frame_NNNN.png ({} to {})",
                many.len(),
                self.dir.display(),
                file_name(&many[0]),
                file_name(&many[many.len() - 1]),
            )),
        }
        parts.join(" and ")
    }
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// `image` as an RGBA frame at most [`GIF_WIDTH`] wide.
fn gif_frame(image: &RgbImage) -> RgbaImage {
    let rgba = image::DynamicImage::ImageRgb8(image.clone()).into_rgba8();
    if rgba.width() <= GIF_WIDTH {
        return rgba;
    }
    let h = (rgba.height() as u64 * GIF_WIDTH as u64 / rgba.width() as u64).max(1) as u32;
    image::imageops::resize(&rgba, GIF_WIDTH, h, image::imageops::FilterType::Triangle)
}
