//! The seeded scene generator: terrains with their closed-form "is this under the ground"
//! oracle, and drops on them.

use frf::*;
use parry3d::shape::HeightField;

/// A small seeded generator (SplitMix64): the same scenes on every run and machine.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: Real, hi: Real) -> Real {
        let u = (self.next() >> 40) as Real / (1u64 << 24) as Real;
        lo + (hi - lo) * u
    }
}

/// The terrain's shape as a closed form.
#[derive(Debug, Clone, Copy)]
pub enum Form {
    /// Steps rising along +x: treads `tread` m long, risers `rise` m high, each riser leaning
    /// back `lean` m over the tread below (0: vertical; > 0: an overhang), first riser at x0.
    Stairs {
        x0: Real,
        tread: Real,
        rise: Real,
        lean: Real,
    },
    /// Flat at 0 with a square pit of half-width `half` and depth `depth`, walls `wall` m wide
    /// horizontally (0: vertical).
    Pit { half: Real, depth: Real, wall: Real },
    /// y = slope |x|.
    Valley { slope: Real },
    /// y = k (x^2 - z^2).
    Saddle { k: Real },
}

/// A generated terrain: the surface, its oracle, its highest point.
pub struct Terrain {
    pub name: String,
    pub surface: ParrySurface,
    pub form: Form,
    /// The ground's highest point, m.
    pub top: Real,
    /// Half the side of the square the terrain covers, m.
    pub half: Real,
    /// The closed form is the surface exactly (the TriMesh stairs and pits); otherwise the
    /// oracle is the ground's height from a ray cast straight down from high above (right for
    /// a surface with no overhang, as every other generated one is).
    pub exact: bool,
}

const HALF: Real = 6.0;

impl Form {
    /// The height of the ground's top at (x, z), for the forms without overhangs; for stairs,
    /// the tread's height, the riser taken as vertical at its foot.
    fn height(&self, x: Real, z: Real) -> Real {
        match *self {
            Form::Stairs {
                x0, tread, rise, ..
            } => {
                if x < x0 {
                    0.0
                } else {
                    (((x - x0) / tread).floor() + 1.0) * rise
                }
            }
            Form::Pit { half, depth, wall } => {
                let d = x.abs().max(z.abs());
                if d >= half {
                    0.0
                } else if d <= half - wall {
                    -depth
                } else {
                    -depth * (half - d) / wall
                }
            }
            Form::Valley { slope } => slope * x.abs(),
            Form::Saddle { k } => k * (x * x - z * z),
        }
    }

    /// How far under the ground `p` is (> 0 under it), by the closed form.
    fn depth(&self, p: Vector) -> Real {
        match *self {
            Form::Stairs {
                x0,
                tread,
                rise,
                lean,
            } => {
                // Step k's solid: y < (k + 1) rise for x past its riser, which leans back
                // linearly from its foot (at y = k rise) to its top.
                let mut depth: Real = -p.y; // the floor below the first riser
                for k in 0..64 {
                    let foot = x0 + k as Real * tread;
                    let (lo, hi) = (k as Real * rise, (k + 1) as Real * rise);
                    if foot - lean > p.x {
                        break;
                    }
                    if p.y < hi {
                        let along = ((p.y - lo) / rise).clamp(0.0, 1.0);
                        let face = foot - lean * along;
                        if p.x > face {
                            depth = depth.max((hi - p.y).min(p.x - face));
                        }
                    }
                }
                depth
            }
            _ => self.height(p.x, p.z) - p.y,
        }
    }
}

impl Terrain {
    /// Scene `i` of the generated set, its sizes from `rng`.
    pub fn generate(i: usize, rng: &mut Rng) -> Terrain {
        let trimesh = i % 2 == 1;
        let form = match (i / 2) % 6 {
            0 => Form::Stairs {
                x0: rng.range(-0.6, 0.6),
                tread: rng.range(0.6, 1.4),
                rise: 0.3,
                lean: 0.0,
            },
            1 => Form::Pit {
                half: rng.range(1.5, 2.5),
                depth: rng.range(0.5, 1.5),
                // Walls of 60 to 90 degrees.
                wall: if trimesh { 0.0 } else { rng.range(0.0, 0.5) },
            },
            2 => Form::Valley {
                slope: rng.range(0.3, 1.0),
            },
            3 => Form::Saddle {
                k: rng.range(0.05, 0.2),
            },
            4 => Form::Stairs {
                x0: rng.range(-0.6, 0.6),
                tread: rng.range(0.8, 1.4),
                rise: rng.range(0.2, 0.5),
                lean: if trimesh { rng.range(0.05, 0.2) } else { 0.0 },
            },
            _ => Form::Pit {
                half: rng.range(1.0, 2.0),
                depth: rng.range(1.0, 2.0),
                wall: if trimesh { 0.0 } else { rng.range(0.05, 0.3) },
            },
        };
        let surface = if trimesh {
            mesh(&form)
        } else {
            ParrySurface::heightfield(field(&form))
        };
        let top = match form {
            Form::Stairs {
                x0, tread, rise, ..
            } => (((HALF - x0) / tread).floor() + 1.0).max(0.0) * rise,
            Form::Pit { .. } => 0.0,
            Form::Valley { slope } => slope * HALF,
            Form::Saddle { k } => k * HALF * HALF,
        };
        let name = format!(
            "{} {form:?}",
            if trimesh { "TriMesh" } else { "heightfield" }
        );
        Terrain {
            name,
            surface,
            form,
            top,
            half: HALF,
            exact: trimesh && matches!(form, Form::Stairs { .. } | Form::Pit { .. }),
        }
    }

    /// How far under the ground `p` is, m (> 0: under it).
    pub fn depth(&self, p: Vector) -> Real {
        if self.exact {
            self.form.depth(p)
        } else {
            // From just above the top: the ray's tilt (1e-6) moves a hit 1 um per metre cast.
            let top = self.top.max(p.y) + 1.0;
            match self
                .surface
                .cast_down(Vector::new(p.x, top, p.z), top - p.y + 10.0)
            {
                Some(hit) => hit.point.y - p.y,
                None => Real::NEG_INFINITY,
            }
        }
    }

    /// A random drop: where the footprint's centre goes and the blob's velocity.
    pub fn drop(&self, rng: &mut Rng) -> (Vector, Vector) {
        let r = 0.5 * self.half;
        let at = Vector::new(rng.range(-r, r), 0.0, rng.range(-r, r));
        let v = Vector::new(
            rng.range(-3.0, 3.0),
            rng.range(-1.0, 0.5),
            rng.range(-3.0, 3.0),
        );
        (at, v)
    }
}

/// The heightfield of a form: 0.05 m cells, so a riser is one cell (80.5 degrees for 0.3 m).
fn field(form: &Form) -> HeightField {
    let n = (2.0 * HALF / 0.05) as usize + 1;
    terrain::heightfield_from_fn(2.0 * HALF, 2.0 * HALF, n, n, |x, z| form.height(x, z))
        .expect("heightfield")
}

/// The TriMesh of a form, wound with its faces up and out of the solid: a grid for the smooth
/// forms, exact vertical or leaning faces for the stairs and the pit.
fn mesh(form: &Form) -> ParrySurface {
    let (mut v, mut t) = (Vec::new(), Vec::new());
    // A quad a b c d (in order round it) facing `out`, the side away from the solid.
    let mut quad = |v: &mut Vec<Vector>, q: [Vector; 4], out: Vector| {
        let i = v.len() as u32;
        v.extend(q);
        if (q[1] - q[0]).cross(q[2] - q[0]).dot(out) > 0.0 {
            t.extend([[i, i + 1, i + 2], [i, i + 2, i + 3]]);
        } else {
            t.extend([[i, i + 2, i + 1], [i, i + 3, i + 2]]);
        }
    };
    let up = Vector::Y;
    let (h, z0, z1) = (HALF, -HALF, HALF);
    match *form {
        Form::Stairs {
            x0,
            tread,
            rise,
            lean,
        } => {
            let mut x = -h;
            let mut y = 0.0;
            let mut k = 0;
            loop {
                let foot = x0 + k as Real * tread;
                let end = foot.min(h);
                let tread = [
                    Vector::new(x, y, z1),
                    Vector::new(end, y, z1),
                    Vector::new(end, y, z0),
                    Vector::new(x, y, z0),
                ];
                quad(&mut v, tread, up);
                if foot >= h {
                    break;
                }
                // The riser, facing -x (and down, when it leans back over the tread).
                let top = foot - lean;
                let riser = [
                    Vector::new(foot, y, z1),
                    Vector::new(foot, y, z0),
                    Vector::new(top, y + rise, z0),
                    Vector::new(top, y + rise, z1),
                ];
                quad(&mut v, riser, -Vector::X);
                x = top;
                y += rise;
                k += 1;
            }
        }
        Form::Pit { half, depth, .. } => {
            let (a, d) = (half, -depth);
            let flat = |x0: Real, z0: Real, x1: Real, z1: Real, y: Real| {
                [
                    Vector::new(x0, y, z1),
                    Vector::new(x1, y, z1),
                    Vector::new(x1, y, z0),
                    Vector::new(x0, y, z0),
                ]
            };
            // The rim around the pit, then its floor, then four vertical walls facing in.
            for q in [
                flat(-h, a, h, h, 0.0),
                flat(-h, -h, h, -a, 0.0),
                flat(-h, -a, -a, a, 0.0),
                flat(a, -a, h, a, 0.0),
                flat(-a, -a, a, a, d),
            ] {
                quad(&mut v, q, up);
            }
            let c = |x: Real, y: Real, z: Real| Vector::new(x, y, z);
            let walls = [
                (
                    [c(-a, 0.0, -a), c(-a, d, -a), c(-a, d, a), c(-a, 0.0, a)],
                    Vector::X,
                ),
                (
                    [c(a, 0.0, a), c(a, d, a), c(a, d, -a), c(a, 0.0, -a)],
                    -Vector::X,
                ),
                (
                    [c(a, 0.0, -a), c(a, d, -a), c(-a, d, -a), c(-a, 0.0, -a)],
                    Vector::Z,
                ),
                (
                    [c(-a, 0.0, a), c(-a, d, a), c(a, d, a), c(a, 0.0, a)],
                    -Vector::Z,
                ),
            ];
            for (q, out) in walls {
                quad(&mut v, q, out);
            }
        }
        _ => {
            let n = 97;
            let step = 2.0 * h / (n - 1) as Real;
            for i in 0..n - 1 {
                for j in 0..n - 1 {
                    let p = |i: usize, j: usize| {
                        let (x, z) = (-h + i as Real * step, -h + j as Real * step);
                        Vector::new(x, form.height(x, z), z)
                    };
                    quad(
                        &mut v,
                        [p(i, j + 1), p(i + 1, j + 1), p(i + 1, j), p(i, j)],
                        up,
                    );
                }
            }
        }
    }
    ParrySurface::trimesh(terrain::trimesh(v, t).expect("trimesh"))
}
