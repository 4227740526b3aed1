//! Where a point dropped down a vertical column lands: on the first surface below it that is
//! the ground's outside, never on the inside of a solid it was given in (a closed TriMesh's
//! inner floor, the cells under a heightfield). The blob builder places its control points so,
//! and the rapier layer lifts a spawned blob out of its fixed colliders so.

use super::surface::{SlidingSurface, SurfaceHit};
use crate::math::{Real, Vector, UP};

/// How far above a landing point its side of the surface is asked, m: inside a solid, the
/// point just above a floor is still inside; on the outside, it is in the air.
const OUTSIDE_SKIN: Real = 1e-3;
/// How far above a hit it is asked again, m (see `land_column`).
const REFINE_FROM: Real = 1.0;
/// The first rise of a column that started inside the ground, m; each next one doubles.
const FIRST_RISE: Real = 1.0;

/// The ground the column at `(x, z)` lands on, dropped from `top` and looking `reach` m down:
/// the first surface below `top` unless `top` or that surface's outside is under the ground
/// (the column starts inside a solid). Then the column starts again from 1, 2, 4, ... m above
/// `top`, up to `far` m, so it lands on the solid's top rather than on its inside; last, from
/// `far` m above (`None` if even that finds no outside). Every start is a [`SlidingSurface::below`]
/// question and a downward ray.
pub(crate) fn land_column<S: SlidingSurface + ?Sized>(
    surface: &S,
    x: Real,
    z: Real,
    top: Real,
    reach: Real,
    far: Real,
) -> Option<SurfaceHit> {
    // A hit found from high above carries f32's rounding at that height (about 1 mm at 1e4 m,
    // the skin itself): it is asked again from a metre above it before its side is judged.
    let precise = |hit: SurfaceHit| {
        surface
            .cast_down(
                Vector::new(x, hit.point.y + REFINE_FROM, z),
                2.0 * REFINE_FROM,
            )
            .unwrap_or(hit)
    };
    let outside = |hit: &SurfaceHit| surface.below(hit.point + UP * OUTSIDE_SKIN).is_none();
    let mut rise: Real = 0.0;
    while rise < far {
        let origin = Vector::new(x, top + rise, z);
        if surface.below(origin).is_none() {
            match surface.cast_down(origin, reach + rise).map(precise) {
                Some(hit) if outside(&hit) => return Some(hit),
                // Nothing below the given height: the ground is above it, if anywhere.
                None if rise == 0.0 => break,
                _ => {}
            }
        }
        rise = if rise == 0.0 { FIRST_RISE } else { 2.0 * rise };
    }
    let origin = Vector::new(x, top + far, z);
    surface
        .cast_down(origin, 2.0 * far + reach)
        .map(precise)
        .filter(|hit| outside(hit))
}
