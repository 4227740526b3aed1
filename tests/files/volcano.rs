//! The volcano demo's own scene (`Data/config.txt`, `Data/terreno.obj`): the lava mass ends
//! its run at rest at the foot of the volcano, on the moat's floor, whether it is thrown
//! through the air (rapier, as `examples/volcano.rs` runs it) or dropped on the flank (as
//! `frf-run` does).

use frf::generate::VolcanoShape;
use frf::io::scene::Scene;
use frf::rapier::{BlobSet, FluidPipeline, Phase};
use frf::{Blob, FrfPipeline, Vector};

/// How long the demo is watched, s: the mass must be at rest by then.
const WATCH: f64 = 60.0;
/// The last stretch of the watch over which the centroid must have (almost) stopped, s.
const LAST: f64 = 10.0;

fn demo() -> Scene {
    Scene::from_config(&crate::root().join("Data/config.txt")).expect("Data/config.txt loads")
}

/// Distance of `p` from the volcano's axis, m.
fn radius(p: Vector) -> f32 {
    (p.x * p.x + p.z * p.z).sqrt()
}

/// Horizontal distance between `a` and `b`, m.
fn across(a: Vector, b: Vector) -> f32 {
    ((a.x - b.x).powi(2) + (a.z - b.z).powi(2)).sqrt()
}

/// What a run ended with.
struct Run {
    /// Where the mass first touched the ground (its centroid then).
    landed: Vector,
    /// Its centroid `LAST` s before the end, and at the end.
    before: Vector,
    end: Vector,
    /// The fastest control point at the end, m/s.
    max_speed: f32,
}

impl Run {
    /// Checks the end of the run: on the moat's floor at the foot, got there by sliding, and
    /// at rest (the centroid drifting under `drift` m over the last `LAST` s, every point
    /// slower than `max_speed` m/s).
    fn check(&self, name: &str, run_out: f32, drift: f32, max_speed: f32) {
        let v = VolcanoShape::default();
        let r = radius(self.end);
        eprintln!(
            "{name}: landed at r {:.2} y {:.2}; at {WATCH} s at r {r:.2} y {:.3}, ran out {:.1} m, \
             drifted {:.4} m in the last {LAST} s, max point speed {:.4} m/s",
            radius(self.landed),
            self.landed.y,
            self.end.y,
            across(self.landed, self.end),
            across(self.before, self.end),
            self.max_speed
        );
        assert!(
            r > v.foot_radius - 1.5 && r < v.foot_radius + v.moat_floor,
            "{name}: ended at r {r}, not at the foot ({} m) on the moat floor",
            v.foot_radius
        );
        assert!(self.end.y < 0.5, "{name}: ended {} m up", self.end.y);
        assert!(
            across(self.landed, self.end) > run_out,
            "{name}: ran out only {} m",
            across(self.landed, self.end)
        );
        assert!(
            across(self.before, self.end) < drift,
            "{name}: still drifting, {} m in {LAST} s",
            across(self.before, self.end)
        );
        assert!(
            self.max_speed < max_speed,
            "{name}: a point still moves at {} m/s",
            self.max_speed
        );
        assert!(self.max_speed.is_finite() && self.end.is_finite());
    }
}

/// The demo as `examples/volcano.rs` runs it: thrown as a rapier body.
fn thrown() -> Run {
    let scene = demo();
    // The demo's own world (examples/volcano.rs builds the same), friction and all.
    let (mut world, _ground) = scene.rapier_world();
    let mut blobs = BlobSet::new();
    let lava = blobs.insert(scene.thrown_blob(), &mut world).unwrap();
    let mut pipeline = FluidPipeline::new();
    let (mut landed, mut before) = (None, None);
    while pipeline.time() < WATCH {
        pipeline.step(&mut world, &mut blobs);
        if let (Phase::Sliding, Some(s)) = (blobs[lava].phase(), blobs[lava].sliding()) {
            landed.get_or_insert(s.centroid());
            if pipeline.time() >= WATCH - LAST {
                before.get_or_insert(s.centroid());
            }
        }
    }
    let s: &Blob = blobs[lava].sliding().expect("it landed");
    Run {
        landed: landed.expect("it landed"),
        before: before.expect("it slid"),
        end: s.centroid(),
        max_speed: s.max_speed(),
    }
}

/// The demo as `frf-run` runs it: dropped onto the flank under the launch position, keeping
/// the launch velocity's part along the ground.
fn dropped() -> Run {
    let scene = demo();
    let mut blob = scene.blob().expect("the demo's blob builds");
    let landed = blob.centroid();
    let mut pipeline = FrfPipeline::new();
    let g = scene.gravity_vector();
    let steps = (WATCH / scene.dt as f64).round() as usize;
    let last = (LAST / scene.dt as f64).round() as usize;
    let mut before = landed;
    for k in 0..steps {
        if k == steps - last {
            before = blob.centroid();
        }
        pipeline.step(&mut blob, &scene.surface, g, scene.dt);
    }
    Run {
        landed,
        before,
        end: blob.centroid(),
        max_speed: blob.max_speed(),
    }
}

/// Thrown from near the rim, the mass flies, lands on the upper flank (above 8 m, inside
/// the foot), slides more than 15 m down to the foot and stops on the moat's floor within a
/// minute: its centroid moves less than 2 cm over the last 10 s (2 mm/s), no point faster
/// than 3 cm/s (the last points on the foot's edge settle).
#[test]
fn the_thrown_demo_mass_comes_to_rest_at_the_foot() {
    let run = thrown();
    let v = VolcanoShape::default();
    assert!(
        run.landed.y > 8.0 && radius(run.landed) < v.foot_radius - 10.0,
        "landed at {:?}, not on the flank",
        run.landed
    );
    run.check("thrown", 15.0, 0.08, 0.03);
}

/// Dropped on the flank under the launch point (the headless runner's way), the mass slides
/// more than 25 m down to the foot and stops on the moat's floor within a minute: its
/// centroid moves less than 15 cm over the last 10 s (it arrives at about 45 s; measured
/// 7.4 cm), no point faster than 1 cm/s (measured 6 mm/s).
#[test]
fn the_dropped_demo_mass_comes_to_rest_at_the_foot() {
    dropped().check("dropped", 25.0, 0.15, 0.01);
}
