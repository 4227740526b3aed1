//! The `parallel` feature gives the serial path's bits (run with `--features parallel`).

#[cfg(feature = "parallel")]
mod with_rayon {
    use crate::common::*;
    use frf::params::{NeighbourSearch, SlopeSampling};
    use frf::*;
    use std::sync::Arc;

    /// A 3000-point blob on bumpy ground, with ring sampling, for each neighbour search: the
    /// parallel step and the serial step give bitwise the same points, velocities and SV after
    /// every one of 20 frames.
    #[test]
    fn one_large_blob_in_parallel_is_bitwise_serial() {
        let ground = field(60.0, 129, |x, z| {
            0.4 * (0.3 * x).sin() + 0.3 * (0.25 * z).cos() - 0.3 * x
        });
        let rest = Arc::new(RestShape::cap(3.9, 0.9, 27, 3000).unwrap());
        for search in [NeighbourSearch::Grid, NeighbourSearch::AllPairs] {
            let p = FluidParams {
                neighbour_search: search,
                sampling: SlopeSampling::Ring,
                ..FluidParams::default()
            };
            let mut a = BlobBuilder::new(rest.clone())
                .params(p)
                .position(Vector::new(0.0, 50.0, 0.0))
                .build(&ground)
                .unwrap();
            let mut b = a.clone();
            let (mut pa, mut pb) = (FrfPipeline::new(), FrfPipeline::new());
            for k in 0..20 {
                pa.step(&mut a, &ground, G, DT);
                pb.step_parallel(&mut b, &ground, G, DT);
                assert!(
                    a.control_points() == b.control_points()
                        && a.velocities() == b.velocities()
                        && a.surface_vertices() == b.surface_vertices(),
                    "{search:?}: parallel differs after frame {k}"
                );
            }
        }
    }

    /// 400 control points driving a 3000-vertex SV on the bumpy ground: the parallel
    /// interpolation pass and volume sums give bitwise the serial SV, volume and thickness
    /// scale after every one of 20 frames.
    #[test]
    fn a_coarse_sc_driving_a_fine_sv_in_parallel_is_bitwise_serial() {
        let ground = field(60.0, 129, |x, z| {
            0.4 * (0.3 * x).sin() + 0.3 * (0.25 * z).cos() - 0.3 * x
        });
        let rest = Arc::new(RestShape::coarse_cap(3.9, 0.9, 27, 3000, 10, 400).unwrap());
        let mut a = BlobBuilder::new(rest)
            .position(Vector::new(0.0, 50.0, 0.0))
            .build(&ground)
            .unwrap();
        let mut b = a.clone();
        let (mut pa, mut pb) = (FrfPipeline::new(), FrfPipeline::new());
        for k in 0..20 {
            pa.step(&mut a, &ground, G, DT);
            pb.step_parallel(&mut b, &ground, G, DT);
            assert_eq!(a.surface_vertices().len(), 3000);
            assert!(
                a.control_points() == b.control_points()
                    && a.surface_vertices() == b.surface_vertices()
                    && a.volume().to_bits() == b.volume().to_bits()
                    && a.thickness_scale().to_bits() == b.thickness_scale().to_bits(),
                "parallel differs after frame {k}"
            );
        }
    }

    /// In a V-valley of slope 1, where SV's offsets are turned towards the mean normal to keep
    /// the volume (from about 1.5 s on), a plain blob and a coarse SC driving a finer SV give
    /// the serial bits on the threads after every one of 240 frames.
    #[test]
    fn the_offsets_turned_over_a_crease_in_parallel_are_bitwise_serial() {
        let ground = field(12.0, 241, |x, _| x.abs());
        for rest in [
            Arc::new(RestShape::cap(1.0, 0.5, 7, 201).unwrap()),
            Arc::new(RestShape::coarse_cap(1.0, 0.5, 14, 801, 7, 201).unwrap()),
        ] {
            let mut a = BlobBuilder::new(rest)
                .position(Vector::new(-1.0, 5.0, 0.0))
                .build(&ground)
                .unwrap();
            let mut b = a.clone();
            let (mut pa, mut pb) = (FrfPipeline::new(), FrfPipeline::new());
            for k in 0..240 {
                pa.step(&mut a, &ground, G, DT);
                pb.step_parallel(&mut b, &ground, G, DT);
                assert!(
                    a.control_points() == b.control_points()
                        && a.surface_vertices() == b.surface_vertices()
                        && a.volume().to_bits() == b.volume().to_bits(),
                    "parallel differs after frame {k}"
                );
            }
            let off = (a.volume() / a.rest().volume() - 1.0).abs();
            assert!(off < 0.01, "volume off by {off}");
        }
    }

    /// Twelve blobs stepped side by side on rayon's threads end with the bits of stepping
    /// them one after the other.
    #[test]
    fn many_blobs_in_parallel_are_bitwise_serial() {
        let ground = incline(80.0, 25.0);
        let mut a: Vec<Blob> = (0..12)
            .map(|k| {
                blob(
                    &ground,
                    FluidParams::default(),
                    Vector::new(
                        -20.0 + 3.0 * (k % 4) as Real,
                        0.0,
                        -6.0 + 4.0 * (k / 4) as Real,
                    ),
                )
            })
            .collect();
        let mut b = a.clone();
        let (mut pa, mut pb) = (FrfPipeline::new(), FrfPipeline::new());
        for _ in 0..30 {
            pa.step_all(&mut a, &ground, G, DT);
            pb.step_all_parallel(&mut b, &ground, G, DT);
        }
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.control_points(), y.control_points());
            assert_eq!(x.velocities(), y.velocities());
            assert_eq!(x.surface_vertices(), y.surface_vertices());
        }
    }
}
