//! Text files as every reader takes them: UTF-8 with or without a byte-order mark, lines
//! ended by `\n`, `\r\n` or a lone `\r` (Unix, Windows, classic Mac), and a size limit.

use std::path::Path;

/// The largest text file the readers take, bytes (64 MiB): a bound on the memory a load
/// needs, well above the largest mesh a blob or a terrain can use.
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

/// Why a file's text cannot be had.
#[derive(Debug)]
pub enum TextError {
    /// The OS refused to read it.
    Io(std::io::Error),
    /// Larger than [`MAX_TEXT_BYTES`].
    TooLarge {
        /// Its size, bytes.
        bytes: u64,
    },
    /// Not UTF-8 from this line (1-based) on.
    Encoding {
        /// The line of the first byte that is not UTF-8.
        line: usize,
    },
}

impl std::fmt::Display for TextError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TextError::Io(e) => e.fmt(f),
            TextError::TooLarge { bytes } => write!(
                f,
                "the file is {bytes} bytes, more than the {MAX_TEXT_BYTES} bytes a reader takes"
            ),
            TextError::Encoding { line } => write!(f, "line {line} is not UTF-8 text"),
        }
    }
}

/// Reads a text file whole, with its line endings made `\n` and any byte-order mark removed.
pub fn read_text(path: &Path) -> Result<String, TextError> {
    let bytes = std::fs::metadata(path).map_err(TextError::Io)?.len();
    if bytes > MAX_TEXT_BYTES {
        return Err(TextError::TooLarge { bytes });
    }
    let raw = std::fs::read(path).map_err(TextError::Io)?;
    decode(&raw)
}

/// [`read_text`] on bytes already read.
pub fn decode(raw: &[u8]) -> Result<String, TextError> {
    let raw = raw.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(raw);
    let text = std::str::from_utf8(raw).map_err(|e| TextError::Encoding {
        line: line_of(&raw[..e.valid_up_to()]),
    })?;
    Ok(normalize_newlines(text))
}

/// `\r\n` and lone `\r` become `\n`.
pub fn normalize_newlines(text: &str) -> String {
    if !text.contains('\r') {
        return text.to_string();
    }
    text.replace("\r\n", "\n").replace('\r', "\n")
}

/// The 1-based line on which the byte after `before` stands, counting every line-ending style.
fn line_of(before: &[u8]) -> usize {
    let mut line = 1;
    let mut prev = 0u8;
    for &b in before {
        if b == b'\n' && prev != b'\r' || b == b'\r' {
            line += 1;
        }
        prev = b;
    }
    line
}

/// `text` cut to `max` characters with an ellipsis, for quoting input in a message.
pub fn clip(text: &str, max: usize) -> String {
    match text.char_indices().nth(max) {
        Some((i, _)) => format!("{}...", &text[..i]),
        None => text.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bom_and_every_line_ending_read_the_same() {
        let want = "a = 1\nb = 2\n";
        for raw in [
            "a = 1\nb = 2\n",
            "\u{feff}a = 1\r\nb = 2\r\n",
            "a = 1\rb = 2\r",
        ] {
            assert_eq!(decode(raw.as_bytes()).unwrap(), want, "{raw:?}");
        }
    }

    #[test]
    fn bad_utf8_names_its_line_in_each_line_ending_style() {
        for (raw, line) in [
            (&b"a\nb\n\xff"[..], 3),
            (b"a\r\nb\r\n\xff", 3),
            (b"a\rb\r\xff", 3),
            (b"\xff", 1),
        ] {
            match decode(raw) {
                Err(TextError::Encoding { line: l }) => assert_eq!(l, line, "{raw:?}"),
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn clip_keeps_short_text_and_cuts_long_text_on_a_character() {
        assert_eq!(clip("abc", 5), "abc");
        assert_eq!(clip("ééééé", 2), "éé...");
    }
}
