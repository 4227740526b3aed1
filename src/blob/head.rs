//! The blob's energy head: the free-fall bound of the ground contract's third rule, "no point
//! is faster than free fall from the highest point allows".
//!
//! A point of a fluid released at rest can only turn height into speed: at height `y` it is
//! at most as fast as a fall from the fluid's top, plus what it started with. So the head is
//! the highest point of the blob's surface and control points when it was built (or handed
//! over by a flying body: `v0` is then its impact speed) and its fastest start speed `v0`:
//!
//! `|H| <= sqrt(v0^2 + 2 |g| max(head - y, 0) + w^2)`
//!
//! with `w^2` what the model's own forces can store per unit mass: in the paper's model the
//! repulsion, a spring that spreads a blob even without gravity, `w^2 = 12 F_max d0 / m` (six
//! full-strength pushes over the kernel's reach, twice the work over the mass); in the
//! calibrated model none (its flow is driven by gravity alone). Whatever feeds the fluid
//! energy (a vent, a prop pushing it) raises the head with [`Blob::raise_head`]. The pipeline
//! holds every point to the bound after every frame (`pipeline/guard.rs`), so the rule holds
//! at any step size whatever the model does.

use super::Blob;
use crate::math::Real;

/// The head of a blob: the height and the squared speed its points' energy is bounded by.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct EnergyHead {
    /// The highest point, m.
    pub height: Real,
    /// `v0^2 + w^2`, m^2/s^2.
    pub speed2: Real,
}

impl EnergyHead {
    /// No head yet (a blob being assembled): every speed is allowed.
    pub const UNSET: EnergyHead = EnergyHead {
        height: Real::INFINITY,
        speed2: Real::INFINITY,
    };
}

impl Blob {
    /// The ground contract's free-fall bound at height `y` (m) under gravity of magnitude `g`
    /// (m/s^2): the fastest any point may move there, m/s (see the module docs of
    /// `blob/head.rs`: `sqrt(v0^2 + 2 g max(head - y, 0) + w^2)`). The pipeline holds every
    /// point to it after every frame.
    pub fn speed_bound(&self, y: Real, g: Real) -> Real {
        let h = self.head;
        (h.speed2 + 2.0 * g.abs() * (h.height - y).max(0.0)).sqrt()
    }

    /// The head's height, m: the highest point of the blob's surface and control points at
    /// build (or hand-off), raised by whatever fed it energy since.
    pub fn head_height(&self) -> Real {
        self.head.height
    }

    /// Sets the head from the blob as it stands: its highest surface vertex or control point,
    /// its fastest point, and the model's own share `w^2` (the paper's repulsion).
    pub(crate) fn set_head(&mut self) {
        let height = self
            .surface_vertices
            .iter()
            .chain(&self.points)
            .chain(&self.control_surface)
            .map(|p| p.y)
            .fold(Real::NEG_INFINITY, Real::max);
        let v0 = self.max_speed();
        self.head = EnergyHead {
            height,
            speed2: v0 * v0 + self.own_share(),
        };
    }

    /// Raises the head for energy fed into the fluid from outside: fluid arriving at `height`
    /// m with `speed` m/s (a vent's mouth and its outflow speed, a prop's push). Whatever
    /// gives the points speed other than gravity and the model's own forces calls this first,
    /// or the pipeline holds them to the old bound. The head never falls.
    pub fn raise_head(&mut self, height: Real, speed: Real) {
        if height.is_finite() {
            self.head.height = self.head.height.max(height);
        }
        if speed.is_finite() {
            self.head.speed2 = self.head.speed2.max(speed * speed + self.own_share());
        }
    }

    /// The model's own `w^2` of the head, m^2/s^2.
    fn own_share(&self) -> Real {
        if self.calibrated.is_some() {
            0.0
        } else {
            let p = &self.params;
            12.0 * p.max_repulsion * self.d_zero / p.point_mass
        }
    }
}
