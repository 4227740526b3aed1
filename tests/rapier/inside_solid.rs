//! Blobs inserted inside a closed solid through the rapier layer (issues 11 and 12): put on
//! the solid's top, never left inside it or below the ground.

use crate::common::*;
use frf::rapier::{BlobSet, FluidPipeline};
use frf::FluidParams;
use rapier3d::prelude::*;

/// A closed box TriMesh, `half` m across in x and z, from y = 0 to `height`, faces outwards.
fn closed_box(half: f32, height: f32) -> TriMesh {
    let (h, y) = (half, height);
    let c = Vector::new;
    let v = vec![
        c(-h, 0.0, -h),
        c(h, 0.0, -h),
        c(h, 0.0, h),
        c(-h, 0.0, h),
        c(-h, y, -h),
        c(h, y, -h),
        c(h, y, h),
        c(-h, y, h),
    ];
    let faces: [([usize; 4], Vector); 6] = [
        ([0, 1, 2, 3], -Vector::Y),
        ([4, 5, 6, 7], Vector::Y),
        ([0, 1, 5, 4], -Vector::Z),
        ([3, 2, 6, 7], Vector::Z),
        ([0, 3, 7, 4], -Vector::X),
        ([1, 2, 6, 5], Vector::X),
    ];
    let mut t = Vec::new();
    for (q, out) in faces {
        let [a, b, cc, d] = q.map(|i| i as u32);
        if (v[q[1]] - v[q[0]]).cross(v[q[2]] - v[q[0]]).dot(out) > 0.0 {
            t.extend([[a, b, cc], [a, cc, d]]);
        } else {
            t.extend([[a, cc, b], [a, d, cc]]);
        }
    }
    frf::terrain::trimesh(v, t).unwrap()
}

/// A blob inserted at y = 1 m inside a fixed 4 m tall closed TriMesh box (and, apart, inside a
/// fixed cuboid): it is lifted onto the solid's top at insertion, lands there and slides on it;
/// after 3 s at 1/60 s every control point over the solid stands on its top (within 1 cm),
/// none inside it. Before, a column cast from inside the TriMesh met its inner floor: the blob
/// landed on the solid's underside, inside it.
#[test]
fn blob_inserted_inside_a_closed_trimesh_is_put_on_its_top() {
    for mesh in [true, false] {
        let mut world = PhysicsWorld::default();
        let collider = if mesh {
            ColliderBuilder::new(SharedShape::new(closed_box(3.0, 4.0)))
        } else {
            ColliderBuilder::cuboid(3.0, 2.0, 3.0).translation(Vector::new(0.0, 2.0, 0.0))
        };
        world.insert_collider(collider, None);
        let mut blobs = BlobSet::new();
        let h = spawn(
            &mut blobs,
            &mut world,
            FluidParams::default(),
            Vector::new(0.2, 1.0, -0.1),
            Vector::ZERO,
        );
        let mut fluid = FluidPipeline::new();
        run(&mut fluid, &mut world, &mut blobs, 180);
        let blob = blobs[h].sliding().expect("the blob landed and slides");
        let (mut lowest, mut highest) = (f32::MAX, f32::MIN);
        for p in blob.control_points() {
            if p.x.abs() < 3.0 && p.z.abs() < 3.0 {
                lowest = lowest.min(p.y);
                highest = highest.max(p.y);
            }
        }
        eprintln!(
            "inside a solid (mesh {mesh}): points over it from y {lowest:.4} to {highest:.4} m"
        );
        assert!(
            (lowest - 4.0).abs() < 0.01 && (highest - 4.0).abs() < 0.01,
            "mesh {mesh}: points at y {lowest}..{highest} m, the top is at 4 m"
        );
    }
}
