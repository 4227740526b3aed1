//! The vent keys of scene files and `Data/config.txt` ([`crate::params::VENT_SPECS`]):
//! `vent.rate = 0.5`, `vent.position = 0, 12, 0`, ... for one vent, `vent2.KEY` ... for
//! more. A vent's fluid is the scene's fluid parameters with any fluid key under the vent's
//! prefix applied (`vent.material = basaltic_lava`). Errors name the file and the line.

use crate::error::ConfigError;
use crate::flow::{Vent, VentRate};
use crate::io::bounds::{bounded, value_error, vector, POSITION_RANGE, VELOCITY_RANGE};
use crate::io::config::{ConfigFile, ConfigLine};
use crate::params::{FluidParams, Range, PARAM_SPECS, VENT_SPECS};
use std::collections::BTreeMap;

/// The most vents a file may hold (`vent.` and `vent2.` to `vent16.`).
pub const MAX_FILE_VENTS: usize = 16;

/// The vent number (1 for `vent.`) and the rest of the key, if `key` is a vent's.
pub(crate) fn vent_key(key: &str) -> Option<(usize, &str)> {
    let (head, field) = key.split_once('.')?;
    let n = match head.strip_prefix("vent")? {
        "" => 1,
        digits => digits
            .parse::<usize>()
            .ok()
            .filter(|n| (2..=MAX_FILE_VENTS).contains(n))?,
    };
    Some((n, field))
}

/// Every vent key with the first vent's prefix, for "did you mean" (`vent.rate`, ...).
pub(crate) fn known_keys() -> Vec<String> {
    VENT_SPECS
        .iter()
        .chain(PARAM_SPECS)
        .map(|s| format!("vent.{}", s.key))
        .collect()
}

fn prefix(n: usize) -> String {
    if n == 1 {
        "vent.".to_string()
    } else {
        format!("vent{n}.")
    }
}

/// The vents of the file, in number order, each over the scene's fluid `base`.
pub(crate) fn read_vents(f: &ConfigFile, base: &FluidParams) -> Result<Vec<Vent>, ConfigError> {
    let mut groups: BTreeMap<usize, Vec<&ConfigLine>> = BTreeMap::new();
    for l in &f.lines {
        if let Some((n, _)) = vent_key(&l.key) {
            groups.entry(n).or_default().push(l);
        }
    }
    groups
        .into_iter()
        .map(|(n, lines)| read_vent(f, base, &prefix(n), &lines))
        .collect()
}

fn read_vent(
    f: &ConfigFile,
    base: &FluidParams,
    prefix: &str,
    lines: &[&ConfigLine],
) -> Result<Vent, ConfigError> {
    let params = f.fluid_params(base, prefix, false)?;
    let mut vent = Vent::new(crate::math::Vector::ZERO, 0.0).params(params);
    let mut has_rate = false;
    let rate_range = VENT_SPECS[1].range;
    for l in lines {
        let field = &l.key[prefix.len()..];
        match field {
            "position" => vent.position = vector(f, l, POSITION_RANGE)?,
            "rate" => {
                vent.rate = VentRate::Constant(bounded(f, l, rate_range)? as f64);
                has_rate = true;
            }
            "schedule" => {
                vent.rate = VentRate::Schedule(schedule(f, l, rate_range)?);
                has_rate = true;
            }
            "temperature" => vent.temperature = bounded(f, l, VENT_SPECS[3].range)?,
            "velocity" => vent.exit_velocity = vector(f, l, VELOCITY_RANGE)?,
            "radius" => vent.radius = bounded(f, l, VENT_SPECS[5].range)?,
            "spacing" => vent.spacing = bounded(f, l, VENT_SPECS[6].range)?,
            k if FluidParams::is_key(k) => {}
            _ => {
                let known: Vec<String> = VENT_SPECS
                    .iter()
                    .chain(PARAM_SPECS)
                    .map(|s| format!("{prefix}{}", s.key))
                    .collect();
                let known: Vec<&str> = known.iter().map(String::as_str).collect();
                return Err(f.unknown(l, &known));
            }
        }
    }
    if !has_rate {
        let why = format!("this vent has no `{prefix}rate` or `{prefix}schedule` (m^3/s)");
        return Err(value_error(f, lines[0], &why));
    }
    vent.validate().map_err(|source| {
        // The line of the key at fault, else the vent's first line.
        let field = source.key.strip_prefix("vent.").unwrap_or(&source.key);
        let own = format!("{prefix}{field}");
        let line = lines
            .iter()
            .find(|l| l.key == own)
            .or_else(|| lines.first())
            .map_or(0, |l| l.line);
        ConfigError::Value {
            file: f.path.clone(),
            line,
            source,
        }
    })?;
    Ok(vent)
}

/// `time rate; time rate; ...` (s, m^3/s), each rate in `range`.
fn schedule(f: &ConfigFile, l: &ConfigLine, range: Range) -> Result<Vec<(f64, f64)>, ConfigError> {
    let bad = || {
        value_error(
            f,
            l,
            "expected `time rate; time rate; ...` (s, m^3/s: finite times from 0, \
             non-decreasing, rates from 0 to 1e4)",
        )
    };
    let mut out = Vec::new();
    for pair in l.value.split(';').map(str::trim).filter(|p| !p.is_empty()) {
        let nums: Vec<f64> = pair
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f64>().map_err(|_| bad()))
            .collect::<Result<_, _>>()?;
        let [t, q] = nums.as_slice() else {
            return Err(bad());
        };
        let last = out.last().map_or(0.0, |p: &(f64, f64)| p.0);
        if !(t.is_finite() && *t >= last && range.contains(*q)) {
            return Err(bad());
        }
        out.push((*t, *q));
    }
    if out.is_empty() {
        return Err(bad());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vent_keys_are_recognised_by_prefix() {
        assert_eq!(vent_key("vent.rate"), Some((1, "rate")));
        assert_eq!(vent_key("vent3.material"), Some((3, "material")));
        assert_eq!(vent_key("vent1.rate"), None);
        assert_eq!(vent_key("vent17.rate"), None);
        assert_eq!(vent_key("fluid.rate"), None);
        assert_eq!(vent_key("ventx.rate"), None);
    }
}
