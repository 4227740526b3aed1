//! Walls, holes, terrain edges, and a blob spawned inside the terrain.

use crate::common::*;
use frf::*;
use parry3d::shape::HeightFieldCellStatus;

/// A 30-degree slope (downhill +x) that runs into a 2 m vertical wall at x = 3: the points
/// stop at the wall (none gets past it), lose their velocity into it, stay finite and bounded,
/// and the volume stays within the bound as the mass piles up against it.
#[test]
fn a_vertical_wall_stops_the_flow() {
    let t = 30f32.to_radians().tan();
    let ground = field(40.0, 321, move |x, _| if x < 3.0 { -t * x } else { 2.0 });
    let mut w = Watch::on(ground, FluidParams::default(), Vector::new(-2.0, 0.0, 0.0));
    w.run(6.0, DT);
    let xmax = w
        .blob
        .control_points()
        .iter()
        .map(|p| p.x)
        .fold(Real::MIN, Real::max);
    eprintln!(
        "terrain wall: front at x = {xmax:.3} m, max speed {:.3} m/s, worst |V/V0 - 1| {:.2e}",
        w.blob.max_speed(),
        w.worst_volume
    );
    assert!(xmax < 3.0 + 0.125, "a point got past the wall: x = {xmax}");
    assert!(xmax > 2.0, "the flow never reached the wall");
}

/// A hole (heightfield cells removed) in the path down a slope, and the slope's own far edge:
/// the points over the hole find no ground and fall through, the rest slide off the terrain's
/// edge and fall; every point stays finite and under the free-fall bound for 6 s (60 m of
/// fall), and none is left on the ground.
#[test]
fn holes_and_terrain_edges() {
    let mut hf =
        terrain::heightfield_from_fn(24.0, 24.0, 97, 97, |x, _| -30f32.to_radians().tan() * x)
            .unwrap();
    // A 2 m x 2 m hole centred at x = 2 on the fall line (cells are 0.25 m).
    for i in 44..52 {
        for j in 52..60 {
            hf.set_cell_status(i, j, HeightFieldCellStatus::CELL_REMOVED);
        }
    }
    let ground = ParrySurface::heightfield(hf);
    let p = FluidParams {
        adhesion: 0.97,
        ..FluidParams::default()
    };
    let mut w = Watch::on(ground, p, Vector::new(-1.0, 0.0, 0.0));
    let mut fell = 0;
    for _ in 0..360 {
        w.step(DT);
        fell = fell.max(w.blob.supported().iter().filter(|s| !**s).count());
    }
    let lowest = w
        .blob
        .control_points()
        .iter()
        .map(|p| p.y)
        .fold(Real::MAX, Real::min);
    eprintln!(
        "terrain holes and edges: up to {fell} points in the air, lowest at y = {lowest:.1} m, \
         fastest {:.2} m/s (bound {:.2})",
        w.fastest.0, w.fastest.1
    );
    assert!(fell > 0, "no point fell");
    assert!(lowest < -20.0, "nothing fell far: {lowest}");
}

/// A blob spawned below a bumpy heightfield and below a TriMesh terrain (inside the ground)
/// is put on the surface above, not left inside: every point on the ground, finite.
#[test]
fn spawned_inside_the_terrain() {
    let bump = |x: Real, z: Real| 2.0 + 0.5 * (0.5 * x).sin() * (0.4 * z).cos();
    let hf = field(40.0, 129, bump);
    let b = blob(&hf, FluidParams::default(), Vector::new(1.0, -60.0, 2.0));
    for p in b.control_points() {
        assert!(
            (p.y - bump(p.x, p.z)).abs() < 0.01,
            "{p:?} not on the surface"
        );
    }
    let mut w = Watch::new(hf, b);
    w.run(1.0, DT);

    let v = vec![
        Vector::new(-10.0, 3.0, -10.0),
        Vector::new(10.0, 3.0, -10.0),
        Vector::new(-10.0, 3.0, 10.0),
        Vector::new(10.0, 3.0, 10.0),
    ];
    let mesh = ParrySurface::trimesh(terrain::trimesh(v, vec![[0, 2, 1], [1, 2, 3]]).unwrap());
    let b = BlobBuilder::new(rest())
        .position(Vector::new(0.0, -5.0, 0.0))
        .build(&mesh)
        .unwrap();
    assert!(b.control_points().iter().all(|p| (p.y - 3.0).abs() < 1e-3));
    let mut w = Watch::new(mesh, b);
    w.run(1.0, DT);
}

/// Runs `b` on `ground` for 600 s and returns when it left the world (s) and its highest
/// point then (m), checking that once frozen it costs no sub-steps and reports its rest volume.
fn run_until_left<S: SlidingSurface>(b: &mut Blob, ground: &S) -> Option<(f64, Real)> {
    let mut pipeline = FrfPipeline::new();
    let mut left = None;
    for frame in 1..=(600 * 60) {
        let stats = pipeline.step(b, ground, G, DT).clone();
        let ratio = b.volume() / b.rest().volume();
        match (b.status(), left) {
            (BlobStatus::Frozen { reason, time }, None) => {
                assert!(reason.contains("left the world"), "{reason}");
                let top = b
                    .control_points()
                    .iter()
                    .map(|p| p.y)
                    .fold(Real::MIN, Real::max);
                left = Some((*time, top));
            }
            (BlobStatus::Frozen { .. }, Some(_)) => {
                assert_eq!(stats.substeps, 0, "a blob that left still costs sub-steps");
                assert!(
                    (ratio - 1.0).abs() < 1e-6,
                    "volume ratio {ratio} at frame {frame}"
                );
            }
            (s, _) => assert!(left.is_none(), "came back: {s:?}"),
        }
    }
    left
}

/// The incline's heightfield seen only through `cast_down` and `below`: a ground that gives
/// no bounds.
struct Unbounded(ParrySurface);

impl SlidingSurface for Unbounded {
    fn cast_down(&self, origin: Vector, max_dist: Real) -> Option<SurfaceHit> {
        self.0.cast_down(origin, max_dist)
    }
    fn below(&self, point: Vector) -> Option<SurfaceHit> {
        self.0.below(point)
    }
}

/// Blobs leaving the world (issue 12): a blob sliding down a 20 m, 30-degree slope runs off
/// its edge (the ground's lowest point, the bottom of its box, y = -10 tan 30 = -5.77 m) and
/// falls; the frame its last point passes `LEFT_BOUNDS_MARGIN` (1 m) below the ground's box,
/// falling with no ground under any, it is frozen with a reason saying so, it costs nothing
/// more (no sub-steps), and its volume ratio stays 1 (not the hundreds an SV over falling
/// points measured) to 600 s. On a ground that gives no bounds, the floor is
/// `LEFT_WORLD_MARGIN` (50 m) under the lowest ground the blob stood on.
#[test]
fn a_blob_off_the_terrain_leaves_the_world() {
    let ground = incline(20.0, 30.0);
    let bottom = -10.0 * 30f32.to_radians().tan();
    let bounds = ground.bounds().expect("a heightfield is bounded");
    assert!((bounds.mins.y - bottom).abs() < 1e-3, "{bounds:?}");
    let mut b = BlobBuilder::new(rest()).build(&ground).unwrap();
    let (t, top) = run_until_left(&mut b, &ground).expect("the blob never left the world");
    let floor = bottom - frf::pipeline::LEFT_BOUNDS_MARGIN;
    eprintln!("left the world at t = {t:.3} s, its highest point at y = {top:.3} m");
    // Frozen the frame the last point passed the floor: at ~10 m/s, within 0.5 m of it.
    assert!(
        top < floor && top > floor - 0.5,
        "top {top} m, floor {floor} m"
    );
    assert!(t < 30.0, "left at t = {t} s");

    let ground = Unbounded(incline(20.0, 30.0));
    let mut b = BlobBuilder::new(rest()).build(&ground).unwrap();
    let (t2, top) = run_until_left(&mut b, &ground).expect("never left the unbounded world");
    // The lowest ground it stood on is the slope's foot, less a point's spacing.
    let floor = bottom - frf::pipeline::LEFT_WORLD_MARGIN;
    eprintln!("unbounded: left at t = {t2:.3} s, its highest point at y = {top:.3} m");
    assert!(
        top < floor && top > floor - 1.5,
        "top {top} m, floor {floor} m"
    );
    assert!(
        t2 > t,
        "left an unbounded world sooner ({t2} s) than a bounded one"
    );
}

/// The ground's bounds: a heightfield's and a TriMesh's box, moved with the pose; a
/// half-space (a plane) is unbounded.
#[test]
fn ground_bounds_are_the_shapes_box() {
    use parry3d::shape::{HalfSpace, SharedShape};
    let hf = incline(20.0, 30.0);
    let b = hf.bounds().unwrap();
    assert!(
        (b.maxs.x - 10.0).abs() < 1e-4 && (b.mins.z + 10.0).abs() < 1e-4,
        "{b:?}"
    );
    let mesh = terrain::trimesh(
        vec![
            Vector::new(-1.0, 2.0, -1.0),
            Vector::new(1.0, 2.0, -1.0),
            Vector::new(0.0, 3.0, 1.0),
        ],
        vec![[0, 2, 1]],
    )
    .unwrap();
    let moved = ParrySurface::new(
        SharedShape::new(mesh),
        Pose::from_translation(Vector::new(0.0, -5.0, 0.0)),
    );
    let b = moved.bounds().unwrap();
    assert!(
        (b.mins.y + 3.0).abs() < 1e-5 && (b.maxs.y + 2.0).abs() < 1e-5,
        "{b:?}"
    );
    let plane = ParrySurface::new(SharedShape::new(HalfSpace::new(Vector::Y)), Pose::IDENTITY);
    assert!(plane.bounds().is_none());
}
