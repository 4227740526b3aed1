//! The paper's config files: `parameter=value` lines, `#` comments, blank lines ignored.
//!
//! A model's config file is its file name plus `.info` (`Data/fluido.obj.info`). Unknown
//! keys, keys set twice, bad values and out-of-range values are errors that name the file, the
//! line and the key. Readers build the new settings aside and return them whole, so a bad
//! file changes nothing.

use crate::error::ConfigError;
use crate::io::text::{clip, read_text, TextError};
use crate::params::{FluidParams, PARAM_SPECS};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One `key=value` line of a config file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigLine {
    /// 1-based line number.
    pub line: usize,
    /// The key, trimmed.
    pub key: String,
    /// The value, trimmed (a trailing `# comment` removed).
    pub value: String,
}

/// A parsed config file: its lines in order, and where it came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigFile {
    /// The file (for error messages, and to resolve relative paths in values).
    pub path: PathBuf,
    /// Its `key=value` lines, in file order; no key appears twice.
    pub lines: Vec<ConfigLine>,
}

impl ConfigFile {
    /// Parses config text; `path` is only used to name the file in errors.
    ///
    /// A byte-order mark and `\r\n` or lone `\r` line endings are taken as [`read`](Self::read)
    /// takes them.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ConfigError> {
        let text =
            crate::io::text::normalize_newlines(text.strip_prefix('\u{feff}').unwrap_or(text));
        let mut lines: Vec<ConfigLine> = Vec::new();
        // Where each key was first set: a map, so a file of many lines is read in n log n.
        let mut first_line: BTreeMap<&str, usize> = BTreeMap::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let Some((k, v)) = content.split_once('=') else {
                return Err(ConfigError::Syntax {
                    file: path.to_path_buf(),
                    line,
                    text: clip(raw.trim(), 80),
                });
            };
            let (key, value) = (k.trim(), v.trim());
            if key.is_empty() {
                return Err(ConfigError::Syntax {
                    file: path.to_path_buf(),
                    line,
                    text: clip(raw.trim(), 80),
                });
            }
            if let Some(&first) = first_line.get(key) {
                return Err(ConfigError::Duplicate {
                    file: path.to_path_buf(),
                    line,
                    key: clip(key, 80),
                    first,
                });
            }
            first_line.insert(key, line);
            lines.push(ConfigLine {
                line,
                key: key.to_string(),
                value: value.to_string(),
            });
        }
        Ok(Self {
            path: path.to_path_buf(),
            lines,
        })
    }

    /// Reads and parses a file: UTF-8 with or without a byte-order mark, any line endings,
    /// at most [`MAX_TEXT_BYTES`](crate::io::text::MAX_TEXT_BYTES).
    pub fn read(path: &Path) -> Result<Self, ConfigError> {
        let file = path.to_path_buf();
        let text = read_text(path).map_err(|e| match e {
            TextError::Io(source) => ConfigError::Io { file, source },
            TextError::Encoding { line } => ConfigError::Text {
                file,
                line: Some(line),
                reason: "not UTF-8 text (save the file as UTF-8)".into(),
            },
            e @ TextError::TooLarge { .. } => ConfigError::Text {
                file,
                line: None,
                reason: e.to_string(),
            },
        })?;
        Self::parse(&text, path)
    }

    /// The line that sets `key`, if any.
    pub fn get(&self, key: &str) -> Option<&ConfigLine> {
        self.lines.iter().find(|l| l.key == key)
    }

    /// A path value, relative to this file's folder.
    pub fn resolve(&self, value: &str) -> PathBuf {
        let p = Path::new(value);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.path.parent().unwrap_or(Path::new(".")).join(p)
        }
    }

    /// An error for `line` whose key is not among `known`, with a suggestion.
    pub fn unknown(&self, line: &ConfigLine, known: &[&str]) -> ConfigError {
        ConfigError::UnknownKey {
            file: self.path.clone(),
            line: line.line,
            key: clip(&line.key, 80),
            hint: suggest(&line.key, known)
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default(),
        }
    }

    /// Applies the lines whose key starts with `prefix` (the prefix removed) to `params`:
    /// `preset` first, `material` next, then the others in file order, then a whole validation. Returns the new
    /// parameters; `params` itself is not touched, so an error changes nothing.
    /// With `strict`, every line must be a fluid parameter.
    pub fn fluid_params(
        &self,
        params: &FluidParams,
        prefix: &str,
        strict: bool,
    ) -> Result<FluidParams, ConfigError> {
        let mut next = params.clone();
        let keys: Vec<&str> = PARAM_SPECS.iter().map(|s| s.key).collect();
        let mut mine: Vec<(&ConfigLine, &str)> = Vec::new();
        for l in &self.lines {
            match l.key.strip_prefix(prefix) {
                Some(k) if FluidParams::is_key(k) => mine.push((l, k)),
                _ if strict => return Err(self.unknown(l, &keys)),
                _ => {}
            }
        }
        // The preset replaces everything, so it goes first wherever it stands; a material
        // sets several values, so it goes next and the other keys can change them.
        mine.sort_by_key(|(_, k)| match *k {
            "preset" => 0,
            "material" => 1,
            _ => 2,
        });
        for (l, k) in &mine {
            next.set(k, &l.value).map_err(|source| ConfigError::Value {
                file: self.path.clone(),
                line: l.line,
                source,
            })?;
        }
        next.validate().map_err(|source| {
            // The key's own line, else the line that switched the model or the preset.
            let line = ["", "model", "material", "preset"].iter().find_map(|k| {
                let k = if k.is_empty() { source.key.as_str() } else { k };
                mine.iter().find(|(_, m)| *m == k).map(|(l, _)| l.line)
            });
            match line {
                Some(line) => ConfigError::Value {
                    file: self.path.clone(),
                    line,
                    source,
                },
                None => ConfigError::Invalid {
                    file: self.path.clone(),
                    source,
                },
            }
        })?;
        Ok(next)
    }
}

/// Reads a fluid's `.info` file over `base` (every key must be a fluid parameter).
pub fn read_fluid_params(path: &Path, base: &FluidParams) -> Result<FluidParams, ConfigError> {
    ConfigFile::read(path)?.fluid_params(base, "", true)
}

/// The known key closest to `key` (edit distance at most 3), for "did you mean".
///
/// Keys whose lengths differ by more than 3 cannot be that close and are not compared, so a
/// huge unknown key costs no more than a short one.
pub fn suggest<'a>(key: &str, known: &[&'a str]) -> Option<&'a str> {
    let len = key.chars().count();
    known
        .iter()
        .filter(|k| k.chars().count().abs_diff(len) <= 3)
        .map(|k| (edit_distance(key, k), *k))
        .filter(|(d, _)| *d <= 3)
        .min()
        .map(|(_, k)| k)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<ConfigFile, ConfigError> {
        ConfigFile::parse(text, Path::new("fluido.obj.info"))
    }

    #[test]
    fn comments_blanks_and_values() {
        let f = parse("# a comment\n\nadhesion = 0.95 # trailing\nkernel=smooth\n").unwrap();
        assert_eq!(f.lines.len(), 2);
        assert_eq!(f.lines[0].line, 3);
        assert_eq!(f.lines[0].value, "0.95");
        let p = f.fluid_params(&FluidParams::default(), "", true).unwrap();
        assert_eq!(p.adhesion, 0.95);
    }

    #[test]
    fn errors_name_file_line_and_key() {
        let e = parse("adhesion=0.9\nadhesoin=0.8\n")
            .unwrap()
            .fluid_params(&FluidParams::default(), "", true)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("fluido.obj.info:2") && e.contains("adhesoin"),
            "{e}"
        );
        assert!(e.contains("did you mean `adhesion`"), "{e}");

        let e = parse("\nadhesion=2\n")
            .unwrap()
            .fluid_params(&FluidParams::default(), "", true)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(":2") && e.contains("adhesion") && e.contains("[0, 1]"),
            "{e}"
        );

        let e = parse("adhesion=abc")
            .unwrap()
            .fluid_params(&FluidParams::default(), "", true);
        assert!(e.unwrap_err().to_string().contains("expected a number"));

        let e = parse("no equals sign here").unwrap_err().to_string();
        assert!(e.contains(":1") && e.contains("parameter=value"), "{e}");

        let e = parse("adhesion=0.9\nadhesion=0.8").unwrap_err().to_string();
        assert!(e.contains(":2") && e.contains("first on line 1"), "{e}");
    }

    #[test]
    fn preset_applies_first_wherever_it_stands() {
        let f = parse("adhesion=0.8\npreset=seed\n").unwrap();
        let p = f.fluid_params(&FluidParams::default(), "", true).unwrap();
        assert_eq!(p.adhesion, 0.8);
        assert!(!p.volume_correction);
    }

    #[test]
    fn a_material_applies_after_the_preset_and_before_the_other_keys() {
        let f = parse("viscosity=30\nmaterial=honey\npreset=seed\n").unwrap();
        let p = f.fluid_params(&FluidParams::default(), "", true).unwrap();
        assert_eq!(p.viscosity, 30.0);
        assert_eq!(p.density, 1420.0);
        assert_eq!(p.model, crate::params::ModelKind::Calibrated);
        assert!(!p.volume_correction, "the seed preset went first");
    }

    #[test]
    fn prefixed_keys_in_a_scene() {
        let f = parse("fluid.adhesion=0.5\nrun.duration=3\n").unwrap();
        let p = f
            .fluid_params(&FluidParams::default(), "fluid.", false)
            .unwrap();
        assert_eq!(p.adhesion, 0.5);
    }
}
