//! The calibrated model's per-blob state ([`CalibratedState`]): the volume shares, set once
//! from the rest mesh, and the last kernel estimates of thickness.

use super::neighbours::{Grid, Pair};
use super::thickness::{self, Estimate};
use crate::blob::{Blob, ModelState};
use crate::math::{Real, Vector};

/// The calibrated model's state of one blob: the volume shares and the last kernel estimates.
///
/// ```
/// use std::sync::Arc;
/// use frf::{BlobBuilder, FluidParams, FrfPipeline, Material, ParrySurface, RestShape, Vector};
/// let ground = ParrySurface::heightfield(frf::terrain::flat(20.0, 20.0, 0.0).unwrap());
/// let rest = Arc::new(RestShape::cap(1.0, 0.5, 7, 201).unwrap());
/// let mut blob = BlobBuilder::new(rest)
///     .params(FluidParams::preset(Material::GoldenSyrup))
///     .build(&ground)
///     .unwrap();
/// let mut pipeline = FrfPipeline::new();
/// for _ in 0..60 {
///     pipeline.step(&mut blob, &ground, Vector::new(0.0, -9.81, 0.0), 1.0 / 60.0);
/// }
/// let c = blob.calibrated().unwrap();
/// // The shares keep the volume exactly; the syrup spread and thinned.
/// assert!((c.volume() / blob.rest().volume() - 1.0).abs() < 1e-4);
/// assert!(blob.footprint_radius() > 1.2 && c.max_thickness() < 0.45);
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CalibratedState {
    pub(super) shares: Vec<Real>,
    pub(super) estimate: Estimate,
    pub(super) normals: Vec<Vector>,
    pub(super) drive: Vec<Vector>,
    pub(super) g_normal: Vec<Real>,
    pub(super) support: Real,
    /// The estimate is of the points where they are now.
    pub(super) fresh: bool,
    pub(super) reynolds: Real,
    pub(super) warned: bool,
    pub(super) grid: Grid,
    pub(super) pairs: Vec<Pair>,
    pub(super) scratch: Vec<Real>,
    pub(super) mean_velocity: Vec<Vector>,
    /// The film law's velocity at each point, m/s (the target the velocity relaxes to).
    pub(super) film: Vec<Vector>,
    /// The velocities a sub-step moves the points with (XSPH-blended), m/s.
    pub(super) next: Vec<Vector>,
    /// Each point's own velocity after the sub-step (the momentum kept), m/s.
    pub(super) relaxed: Vec<Vector>,
    /// The gradient of the other blobs' thickness at each point (their fluid's free surface
    /// adds to this blob's), unitless.
    pub(super) external: Vec<Vector>,
    pub(super) other_grid: Grid,
    pub(super) other_pairs: Vec<Pair>,
}

impl CalibratedState {
    /// Each control point's fixed share of the volume, m^3.
    pub fn shares(&self) -> &[Real] {
        &self.shares
    }

    /// The blob's volume, the sum of the shares, m^3 (constant).
    pub fn volume(&self) -> Real {
        self.shares.iter().map(|v| *v as f64).sum::<f64>() as Real
    }

    /// The thickness at each control point, normal to the ground, m (the kernel estimate of
    /// the last step).
    pub fn thicknesses(&self) -> &[Real] {
        &self.estimate.thickness
    }

    /// The largest thickness, m.
    pub fn max_thickness(&self) -> Real {
        self.estimate.thickness.iter().copied().fold(0.0, Real::max)
    }

    /// The kernel's support radius H of the last step, m.
    pub fn support_radius(&self) -> Real {
        self.support
    }

    /// The driving acceleration at each point at the last sub-step, `g sin(theta)` along the
    /// slope less `g cos(theta)` times the thickness gradient, m/s^2.
    pub fn drive(&self) -> &[Vector] {
        &self.drive
    }

    /// The largest Reynolds number `|u| h / nu` at the last sub-step. Lubrication theory holds
    /// well below 1; above, the real fluid's inertia matters, which the model has to first
    /// order only (the momentum relaxing to the film law over `h^2 / (3 nu)`, not advected).
    pub fn reynolds_number(&self) -> Real {
        self.reynolds
    }

    /// Sets the kernel estimates at the points' current positions.
    pub(super) fn estimate_at(&mut self, points: &[Vector], fallback_support: Real) {
        let mut support =
            thickness::support_radius(&self.shares, &self.estimate.thickness, &mut self.scratch);
        if !(support > 0.0 && support.is_finite()) {
            support = fallback_support;
        }
        self.support = support;
        self.grid.pairs(points, support, &mut self.pairs);
        self.estimate.compute(&self.shares, &self.pairs, support);
        self.fresh = true;
    }
}

impl ModelState for CalibratedState {
    fn shares(&self) -> &[Real] {
        &self.shares
    }
    fn support_radius(&self) -> Real {
        self.support
    }
    fn boxed_clone(&self) -> Box<dyn ModelState> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn std::any::Any {
        self
    }
}

impl Blob {
    /// The calibrated model's state (volume shares, thicknesses, support radius, Reynolds
    /// number), or `None` for a blob of the paper's model.
    pub fn calibrated(&self) -> Option<&CalibratedState> {
        self.calibrated.as_deref()?.as_any().downcast_ref()
    }
}

/// Sets up the calibrated state of a blob just built (nothing for the paper's model): the
/// volume shares from the rest mesh, the first thickness estimate, and SV.
pub(crate) fn init(blob: &mut Blob) {
    if blob.params.model != crate::params::ModelKind::Calibrated {
        return;
    }
    let rest = blob.rest.clone();
    let n = rest.len();
    let cv = rest.thickness();
    let base = rest.base_points();
    // Each vertex's share: the volume over its barycentric third of every rest triangle
    // around it, where the linear thickness averages (22 h_a + 7 h_b + 7 h_c) / 36.
    let mut shares = vec![0.0f64; n];
    let mut areas = vec![0.0f64; n];
    for t in rest.triangles() {
        let [a, b, c] = t.map(|i| i as usize);
        let area = 0.5 * (base[b] - base[a]).cross(base[c] - base[a]).y.abs() as f64;
        let h = [cv[a] as f64, cv[b] as f64, cv[c] as f64];
        for (k, &v) in [a, b, c].iter().enumerate() {
            let own = h[k];
            let others = h[0] + h[1] + h[2] - own;
            shares[v] += area / 3.0 * (22.0 * own + 7.0 * others) / 36.0;
            areas[v] += area / 3.0;
        }
    }
    let total: f64 = shares.iter().sum();
    let scale = if total > 0.0 {
        rest.volume() as f64 / total
    } else {
        1.0
    };
    let shares: Vec<Real> = shares.iter().map(|v| (v * scale) as Real).collect();
    // A first thickness for the first support radius: share over rest area.
    let first: Vec<Real> = shares
        .iter()
        .zip(&areas)
        .map(|(v, a)| {
            if *a > 0.0 {
                (*v as f64 / a) as Real
            } else {
                0.0
            }
        })
        .collect();
    let mut estimate = Estimate::default();
    estimate.thickness = first;
    let mut state = CalibratedState {
        shares,
        estimate,
        normals: blob.normals.clone(),
        drive: vec![Vector::ZERO; n],
        g_normal: vec![0.0; n],
        support: 0.0,
        fresh: false,
        reynolds: 0.0,
        warned: false,
        grid: Grid::default(),
        pairs: Vec::new(),
        scratch: Vec::new(),
        mean_velocity: Vec::new(),
        film: Vec::new(),
        next: Vec::new(),
        relaxed: Vec::new(),
        external: vec![Vector::ZERO; n],
        other_grid: Grid::default(),
        other_pairs: Vec::new(),
    };
    state.estimate_at(&blob.points, fallback_support(blob));
    // The builder's velocities (along the ground) are kept: the layer's momentum, which the
    // viscous friction takes away over `h^2 / (3 nu)` (a blob handed off from flight).
    super::rebuild_surface(blob, &state);
    blob.calibrated = Some(Box::new(state));
}

/// A support radius to use when the shares give none (every thickness zero).
pub(super) fn fallback_support(blob: &Blob) -> Real {
    thickness::SUPPORT_OVER_SPACING * blob.rest.spacing().max(1e-3)
}
