//! The volume enclosed by SV and SC, and the thickness scale that keeps it.
//!
//! SV's vertices are `V_i = P_i + c K_i`; SC is SV's triangles over the `P_i`, reversed; where
//! a rim vertex has thickness, a skirt along SV's boundary closes the two. By the divergence
//! theorem the enclosed volume is a sum of tetrahedra, so it is a cubic polynomial in the
//! thickness scale `c`: the volume correction solves that cubic exactly instead of guessing.

use crate::math::{Real, Vector};

type V64 = [f64; 3];

fn to64(v: Vector, o: V64) -> V64 {
    [v.x as f64 - o[0], v.y as f64 - o[1], v.z as f64 - o[2]]
}
fn cross(a: V64, b: V64) -> V64 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn dot(a: V64, b: V64) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn add(a: V64, b: V64) -> V64 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// Adds the cubic of `det(u_a + c w_a, u_b + c w_b, u_c + c w_c) / 6` to `poly`.
fn add_triangle(poly: &mut [f64; 4], u: [V64; 3], w: [V64; 3]) {
    let uab = cross(u[0], u[1]);
    let mix = add(cross(u[0], w[1]), cross(w[0], u[1]));
    let wab = cross(w[0], w[1]);
    poly[0] += dot(uab, u[2]) / 6.0;
    poly[1] += (dot(uab, w[2]) + dot(mix, u[2])) / 6.0;
    poly[2] += (dot(mix, w[2]) + dot(wab, u[2])) / 6.0;
    poly[3] += dot(wab, w[2]) / 6.0;
}

/// The enclosed volume as a cubic in the thickness scale: `sum poly[k] c^k`, m^3, for control
/// points `p`, thickness offsets `k` (`V = P + c K`), SV's triangles and boundary edges.
pub(crate) fn thickness_polynomial(
    p: &[Vector],
    k: &[Vector],
    triangles: &[[u32; 3]],
    boundary: &[[u32; 2]],
) -> [f64; 4] {
    // Measure from the points' mean so large world coordinates do not cancel.
    let mut o = [0.0f64; 3];
    for v in p {
        o = add(o, [v.x as f64, v.y as f64, v.z as f64]);
    }
    let n = p.len().max(1) as f64;
    let o = [o[0] / n, o[1] / n, o[2] / n];
    let zero = [0.0; 3];
    let u = |i: u32| to64(p[i as usize], o);
    let w = |i: u32| {
        let v = k[i as usize];
        [v.x as f64, v.y as f64, v.z as f64]
    };
    let mut poly = [0.0f64; 4];
    for &[a, b, c] in triangles {
        // SV, outward.
        add_triangle(&mut poly, [u(a), u(b), u(c)], [w(a), w(b), w(c)]);
        // SC, the same triangle reversed, over P.
        add_triangle(&mut poly, [u(a), u(c), u(b)], [zero; 3]);
    }
    for &[a, b] in boundary {
        // Skirt quad V_b, V_a, P_a, P_b (outward), as two triangles.
        add_triangle(&mut poly, [u(b), u(a), u(a)], [w(b), w(a), zero]);
        add_triangle(&mut poly, [u(b), u(a), u(b)], [w(b), zero, zero]);
    }
    poly
}

/// The cubic at `c`.
pub(crate) fn eval(poly: &[f64; 4], c: f64) -> f64 {
    ((poly[3] * c + poly[2]) * c + poly[1]) * c + poly[0]
}

/// The scale in `[lo, hi]` whose volume is `target`: of the roots where the volume grows
/// with the scale (the physical branch; on folded ground SV can turn inside out at large
/// scales, and the cubic turns back down), the one nearest `guess` (the last step's scale, so
/// the surface does not jump). With no root, the scale whose volume comes closest.
/// Deterministic: a fixed geometric scan, then bisection-safeguarded Newton.
pub(crate) fn solve_scale(poly: &[f64; 4], target: f64, guess: f64, lo: f64, hi: f64) -> f64 {
    const SCAN: usize = 48;
    let f = |c: f64| eval(poly, c) - target;
    let guess = guess.clamp(lo, hi);
    let ratio = (hi / lo).powf(1.0 / SCAN as f64);
    let mut best: Option<(f64, f64, f64)> = None; // (distance to guess, a, b)
    let mut closest = (f64::INFINITY, guess);
    let mut a = lo;
    let mut fa = f(a);
    for k in 1..=SCAN {
        let b = if k == SCAN {
            hi
        } else {
            lo * ratio.powi(k as i32)
        };
        let fb = f(b);
        for (c, fc) in [(a, fa), (b, fb)] {
            if fc.abs() < closest.0 {
                closest = (fc.abs(), c);
            }
        }
        if fa <= 0.0 && fb > 0.0 {
            let d = if guess < a {
                (a / guess).ln()
            } else if guess > b {
                (guess / b).ln()
            } else {
                0.0
            };
            if best.is_none_or(|(bd, _, _)| d < bd) {
                best = Some((d, a, b));
            }
        }
        (a, fa) = (b, fb);
    }
    let Some((_, mut a, mut b)) = best else {
        return closest.1;
    };
    let mut c = guess.clamp(a, b);
    for _ in 0..60 {
        let fc = f(c);
        if fc.abs() <= 1e-12 * target.abs().max(1e-30) || b - a <= 1e-12 * b {
            break;
        }
        if fc < 0.0 {
            a = c;
        } else {
            b = c;
        }
        let d = (3.0 * poly[3] * c + 2.0 * poly[2]) * c + poly[1];
        let newton = c - fc / d;
        c = if d > 0.0 && newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
    }
    c
}

/// How much more than the target volume the blended offsets must be able to enclose: the
/// blend stops short of the cubic's hump top, where the scale would swing with every step.
const BLEND_MARGIN: f64 = 1.05;
/// Bisection steps of the blend (1/256 of the way).
const BLEND_STEPS: usize = 8;

/// An offset `k` turned towards the unit direction `mean` by `alpha` in [0, 1] (0: `k`
/// itself, 1: along `mean`), its length kept.
#[inline]
pub(crate) fn blend_offset(k: Vector, mean: Vector, alpha: Real) -> Vector {
    if alpha <= 0.0 {
        return k;
    }
    let len = k.length();
    if len <= 0.0 {
        return k;
    }
    ((k / len) * (1.0 - alpha) + mean * alpha).normalize_or(mean) * len
}

/// Whether the cubic `poly` reaches `target` somewhere on its growing branch in `[lo, hi]`.
fn reaches(poly: &[f64; 4], target: f64, lo: f64, hi: f64) -> bool {
    let c = solve_scale(poly, target, 1.0, lo, hi);
    (eval(poly, c) - target).abs() <= 1e-6 * target.abs().max(1e-30)
}

/// The least blend of SV's offsets towards the blob's mean normal that lets them enclose
/// `target` (with [`BLEND_MARGIN`] to spare), given the volume cubic of each blend
/// (`poly_at(alpha)`): 0 when the offsets along the ground's normals already do (the paper's
/// rule), 1 when even parallel offsets do not (the closest volume is then taken).
///
/// Why: over a concave crease (a V-valley's floor, a pit's foot, a step's inner corner) the
/// ground's normals on the two sides face each other, so offsets along them cross over the
/// crease once the fluid is thicker than its distance to it, SV folds through itself, and the
/// enclosed volume, a cubic in the thickness scale, turns back down below the rest volume:
/// measured on a V-valley of slope 1, the most it could enclose fell to 0.10 of the rest volume
/// (and the volume with it) while parallel offsets could enclose 6.5 times it. Offsets turned
/// towards one direction cross less; parallel ones never cross where SC does not fold.
/// Deterministic: a fixed bisection.
pub(crate) fn least_blend(
    mut poly_at: impl FnMut(Real) -> [f64; 4],
    target: f64,
    lo: f64,
    hi: f64,
) -> Real {
    let wanted = target * BLEND_MARGIN;
    if reaches(&poly_at(0.0), wanted, lo, hi) {
        return 0.0;
    }
    if !reaches(&poly_at(1.0), wanted, lo, hi) {
        return 1.0;
    }
    let (mut fails, mut holds): (Real, Real) = (0.0, 1.0);
    for _ in 0..BLEND_STEPS {
        let mid = 0.5 * (fails + holds);
        if reaches(&poly_at(mid), wanted, lo, hi) {
            holds = mid;
        } else {
            fails = mid;
        }
    }
    holds
}

/// SV's offsets `K` over the points `p` (in place) and the thickness scale `c` (returned) that
/// enclose `target` m^3 with SC: the offsets turned towards `mean` as little as lets them
/// ([`least_blend`]), then the scale solved on their cubic from `guess` within `[lo, hi]`.
/// The calibrated model's volume correction; the paper's runs the same steps over its own
/// one-pass sums.
#[allow(clippy::too_many_arguments)]
pub(crate) fn fit_offsets(
    p: &[Vector],
    k: &mut [Vector],
    mean: Vector,
    triangles: &[[u32; 3]],
    boundary: &[[u32; 2]],
    target: f64,
    guess: f64,
    (lo, hi): (f64, f64),
) -> Real {
    let base = thickness_polynomial(p, k, triangles, boundary);
    let mut turned = Vec::new();
    let alpha = least_blend(
        |a| {
            if a <= 0.0 {
                return base;
            }
            turned.clear();
            turned.extend(k.iter().map(|v| blend_offset(*v, mean, a)));
            thickness_polynomial(p, &turned, triangles, boundary)
        },
        target,
        lo,
        hi,
    );
    let poly = if alpha > 0.0 {
        for v in k.iter_mut() {
            *v = blend_offset(*v, mean, alpha);
        }
        thickness_polynomial(p, k, triangles, boundary)
    } else {
        base
    };
    solve_scale(&poly, target, guess, lo, hi) as Real
}

/// The volume (m^3) and its centroid (m) of the closed surface with vertices `V = P + K`.
pub(crate) fn volume_and_centroid(
    p: &[Vector],
    v: &[Vector],
    triangles: &[[u32; 3]],
    boundary: &[[u32; 2]],
) -> (Real, Vector) {
    let mut o = [0.0f64; 3];
    for q in p {
        o = add(o, [q.x as f64, q.y as f64, q.z as f64]);
    }
    let n = p.len().max(1) as f64;
    let o = [o[0] / n, o[1] / n, o[2] / n];
    let mut vol = 0.0f64;
    let mut m = [0.0f64; 3];
    let mut tet = |a: Vector, b: Vector, c: Vector| {
        let (a, b, c) = (to64(a, o), to64(b, o), to64(c, o));
        let d = dot(cross(a, b), c) / 6.0;
        vol += d;
        for k in 0..3 {
            m[k] += d * (a[k] + b[k] + c[k]) / 4.0;
        }
    };
    for &[a, b, c] in triangles {
        let (a, b, c) = (a as usize, b as usize, c as usize);
        tet(v[a], v[b], v[c]);
        tet(p[a], p[c], p[b]);
    }
    for &[a, b] in boundary {
        let (a, b) = (a as usize, b as usize);
        tet(v[b], v[a], p[a]);
        tet(v[b], p[a], p[b]);
    }
    let centroid = if vol.abs() > 1e-30 {
        Vector::new(
            (m[0] / vol + o[0]) as Real,
            (m[1] / vol + o[1]) as Real,
            (m[2] / vol + o[2]) as Real,
        )
    } else {
        Vector::new(o[0] as Real, o[1] as Real, o[2] as Real)
    };
    (vol as Real, centroid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cubic_is_the_volume_at_every_scale() {
        let p = [
            Vector::new(0.0, 0.0, 0.0),
            Vector::new(1.0, 0.1, 0.0),
            Vector::new(0.0, 0.2, 1.0),
        ];
        let k = [
            Vector::new(0.0, 0.5, 0.0),
            Vector::new(0.1, 0.2, 0.0),
            Vector::new(0.0, 0.3, 0.1),
        ];
        let tris = [[0u32, 2, 1]];
        let boundary = [[0u32, 2], [2, 1], [1, 0]];
        let poly = thickness_polynomial(&p, &k, &tris, &boundary);
        for c in [0.0f64, 0.5, 1.0, 2.0, 3.5] {
            let v: Vec<Vector> = p.iter().zip(&k).map(|(p, k)| *p + *k * c as Real).collect();
            let (direct, _) = volume_and_centroid(&p, &v, &tris, &boundary);
            assert!((eval(&poly, c) - direct as f64).abs() < 1e-6, "c = {c}");
        }
        assert!(eval(&poly, 0.0).abs() < 1e-9);
        let c = solve_scale(&poly, eval(&poly, 1.7), 1.0, 0.05, 20.0);
        assert!((c - 1.7).abs() < 1e-9, "{c}");
        assert_eq!(solve_scale(&poly, 1e9, 1.0, 0.05, 20.0), 20.0);
    }

    #[test]
    fn the_root_on_the_growing_branch_nearest_the_last_scale_wins() {
        // V(c) = c (3 - c): grows up to c = 1.5, then falls back (SV turning inside out).
        let poly = [0.0, 3.0, -1.0, 0.0];
        let c = solve_scale(&poly, 2.0, 1.2, 0.05, 20.0);
        assert!((c - 1.0).abs() < 1e-9, "{c}"); // not the falling root c = 2, nor the bound
                                                // Out of reach: the closest volume, at the top of the hump, not the bound.
        let c = solve_scale(&poly, 5.0, 1.0, 0.05, 20.0);
        assert!((c - 1.5).abs() < 0.2, "{c}");
    }
}
