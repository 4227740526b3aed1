//! The vent keys of scene files and `Data/config.txt` (`vent.KEY`, and `vent2.KEY` ... for
//! more vents): one row per key, with its unit, range and effect. A vent's fluid is the
//! scene's, changed by any fluid parameter under the same prefix (`vent.material = honey`).

use super::{ParamSpec, Range};
use crate::flow::{MAX_EXIT_SPEED, MAX_VENT_RATE, VENT_RADIUS_RANGE, VENT_TEMPERATURE_RANGE};

/// Every vent key, without its `vent.` prefix.
pub const VENT_SPECS: &[ParamSpec] = &[
    ParamSpec {
        key: "position",
        unit: "m",
        range: Range::closed(-1.0e5, 1.0e5),
        effect: "the vent's centre `x, y, z`: the fluid wells up on the ground under it (within 2 m plus the radius)",
        access: None,
    },
    ParamSpec {
        key: "rate",
        unit: "m^3/s",
        range: Range::closed(0.0, MAX_VENT_RATE),
        effect: "the volume given every second, from time 0 (or `schedule`); a vent key is needed for a vent",
        access: None,
    },
    ParamSpec {
        key: "schedule",
        unit: "s, m^3/s",
        range: Range::closed(0.0, MAX_VENT_RATE),
        effect: "`time rate; time rate; ...`: the rate piecewise linear through the points (times non-decreasing, two at one time make a step), held before the first and after the last; instead of `rate`",
        access: None,
    },
    ParamSpec {
        key: "temperature",
        unit: "K",
        range: Range::closed(VENT_TEMPERATURE_RANGE.0 as f64, VENT_TEMPERATURE_RANGE.1 as f64),
        effect: "the fluid's temperature as it leaves the vent, stored with the fluid for the heat model (no effect on the flow yet)",
        access: None,
    },
    ParamSpec {
        key: "velocity",
        unit: "m/s",
        range: Range::closed(-(MAX_EXIT_SPEED as f64), MAX_EXIT_SPEED as f64),
        effect: "the exit velocity `x, y, z` (speed at most 100 m/s): its part along the ground is the momentum the new fluid brings",
        access: None,
    },
    ParamSpec {
        key: "radius",
        unit: "m",
        range: Range::closed(VENT_RADIUS_RANGE.0 as f64, VENT_RADIUS_RANGE.1 as f64),
        effect: "the radius of the disc the fluid wells up over (default 0.5)",
        access: None,
    },
    ParamSpec {
        key: "spacing",
        unit: "m",
        range: Range::closed(0.0, VENT_RADIUS_RANGE.1 as f64),
        effect: "the distance between the points added at the vent: from radius / 20 to the radius, or 0 (the default) for half the radius",
        access: None,
    },
];
