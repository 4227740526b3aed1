//! The fluid's events (issue 15, item 2): landings, sleep and waking, and watched colliders
//! entering, staying in and leaving the fluid with the immersed depth and volume, delivered
//! through the channel collector in the documented order.

use crate::common::*;
use frf::rapier::{
    BlobSet, ContactPhase, FluidChannelCollector, FluidContact, FluidEvent, FluidPipeline,
};
use frf::FluidParams;
use rapier3d::prelude::*;
use std::sync::mpsc::{channel, Receiver};

fn collector() -> (
    FluidChannelCollector,
    Receiver<FluidEvent>,
    Receiver<FluidContact>,
) {
    let (es, er) = channel();
    let (cs, cr) = channel();
    (FluidChannelCollector::new(es, cs), er, cr)
}

fn step(
    fluid: &mut FluidPipeline,
    world: &mut PhysicsWorld,
    blobs: &mut BlobSet,
    handler: &FluidChannelCollector,
) {
    fluid.step_with_handlers(world, blobs, &(), &(), handler);
}

/// Three blobs dropped from the same height land in the same step: three `Landed` events in
/// handle order, in that step only, each with the arrival velocity (downwards, about
/// sqrt(2 g h) for the drop h of the blob's base).
#[test]
fn landings_come_once_in_handle_order() {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let h: Vec<_> = (0..3)
        .map(|k| {
            let at = Vector::new(-3.0 + 3.0 * k as f32, 1.0, 0.0);
            spawn(
                &mut blobs,
                &mut world,
                FluidParams::default(),
                at,
                Vector::ZERO,
            )
        })
        .collect();
    let (handler, events, _) = collector();
    let mut fluid = FluidPipeline::new();
    let mut landed_at = Vec::new();
    for n in 0..120 {
        step(&mut fluid, &mut world, &mut blobs, &handler);
        for e in events.try_iter() {
            if let FluidEvent::Landed { blob, velocity } = e {
                landed_at.push((n, blob, velocity));
            }
        }
    }
    assert_eq!(landed_at.len(), 3, "{landed_at:?}");
    let step0 = landed_at[0].0;
    for (k, (n, blob, v)) in landed_at.iter().enumerate() {
        assert_eq!((*n, *blob), (step0, h[k]), "same step, handle order");
        let free_fall = (2.0 * G * 1.0).sqrt();
        assert!(v.y < 0.0 && (-v.y / free_fall - 1.0).abs() < 0.15, "{v:?}");
    }
}

/// A blob on flat ground comes to rest and sleeps: one `FellAsleep`, at the step its
/// `is_asleep` turns true; a velocity given to it wakes it: one `Woke` the next step.
#[test]
fn sleeping_and_waking_are_reported_once() {
    let mut world = flat_world();
    let mut blobs = BlobSet::new();
    let p = FluidParams {
        sleep_speed: 1e-3,
        sleep_time: 0.5,
        ..FluidParams::default()
    };
    let h = spawn(
        &mut blobs,
        &mut world,
        p,
        Vector::new(0.0, 0.01, 0.0),
        Vector::ZERO,
    );
    let (handler, events, _) = collector();
    let mut fluid = FluidPipeline::new();
    let (mut slept, mut asleep_step) = (Vec::new(), None);
    for n in 0..900 {
        step(&mut fluid, &mut world, &mut blobs, &handler);
        let asleep = blobs[h].sliding().is_some_and(|s| s.is_asleep());
        if asleep && asleep_step.is_none() {
            asleep_step = Some(n);
        }
        for e in events.try_iter() {
            if let FluidEvent::FellAsleep { blob } = e {
                slept.push((n, blob));
            }
        }
        if asleep_step.is_some_and(|s| n > s + 10) {
            break;
        }
    }
    let s = asleep_step.expect("it falls asleep within 15 s");
    assert_eq!(slept, vec![(s, h)]);
    blobs
        .get_mut(h)
        .unwrap()
        .sliding_mut()
        .unwrap()
        .set_velocity(Vector::new(0.5, 0.0, 0.0));
    step(&mut fluid, &mut world, &mut blobs, &handler);
    let got: Vec<FluidEvent> = events.try_iter().collect();
    assert_eq!(got, vec![FluidEvent::Woke { blob: h }]);
    step(&mut fluid, &mut world, &mut blobs, &handler);
    assert_eq!(
        events.try_iter().count(),
        0,
        "no event while nothing changes"
    );
}

/// A watched sensor box (0.4 m square, 2 m tall) stood in the middle of a glue pool: `Enter`
/// at the first step, then `Stay`, with the fluid's depth there (the point query's) and
/// volume = area x depth within 5 %; moved out, one `Leave` (depth and volume 0), then
/// nothing; put back and removed from the scene, `Enter` then `Leave`, and it is no longer
/// watched.
#[test]
fn a_watched_collider_enters_stays_and_leaves() {
    let mut world = flat_world();
    let mut blobs = glue_pool(&mut world, GLUE_VISCOSITY);
    let pool = blobs.iter().next().unwrap().0;
    let half = 0.2;
    let sensor = world.insert_collider(
        ColliderBuilder::cuboid(half, 1.0, half)
            .sensor(true)
            .translation(Vector::new(0.0, 1.0, 0.0)),
        None,
    );
    let (handler, _, contacts) = collector();
    let mut fluid = FluidPipeline::new();
    fluid.watch(sensor);
    let mut phases = Vec::new();
    for n in 0..10 {
        step(&mut fluid, &mut world, &mut blobs, &handler);
        let got: Vec<FluidContact> = contacts.try_iter().collect();
        assert_eq!(got.len(), 1, "step {n}: {got:?}");
        let c = got[0];
        assert_eq!((c.collider, c.blob), (sensor, pool));
        phases.push(c.phase);
        let q = fluid
            .queries()
            .intersect_point(&blobs, Vector::new(0.0, 0.01, 0.0));
        let depth = q.expect("the pool's middle").depth;
        assert!(
            (c.depth / depth - 1.0).abs() < 0.05,
            "{} vs {depth}",
            c.depth
        );
        let expected = 4.0 * half * half * depth;
        assert!(
            (c.volume / expected - 1.0).abs() < 0.05,
            "{} vs {expected}",
            c.volume
        );
    }
    assert_eq!(phases[0], ContactPhase::Enter);
    assert!(phases[1..].iter().all(|p| *p == ContactPhase::Stay));
    world.colliders[sensor].set_translation(Vector::new(5.0, 1.0, 0.0));
    step(&mut fluid, &mut world, &mut blobs, &handler);
    let got: Vec<FluidContact> = contacts.try_iter().collect();
    assert_eq!(got.len(), 1);
    assert_eq!(
        (got[0].phase, got[0].depth, got[0].volume),
        (ContactPhase::Leave, 0.0, 0.0)
    );
    step(&mut fluid, &mut world, &mut blobs, &handler);
    assert_eq!(contacts.try_iter().count(), 0);
    world.colliders[sensor].set_translation(Vector::new(0.0, 1.0, 0.0));
    step(&mut fluid, &mut world, &mut blobs, &handler);
    assert_eq!(
        contacts.try_iter().next().map(|c| c.phase),
        Some(ContactPhase::Enter)
    );
    world.remove_collider(sensor);
    step(&mut fluid, &mut world, &mut blobs, &handler);
    let got: Vec<FluidContact> = contacts.try_iter().collect();
    assert_eq!(got.len(), 1);
    assert_eq!(
        (got[0].collider, got[0].phase),
        (sensor, ContactPhase::Leave)
    );
    assert!(fluid.watched().is_empty());
}

/// Many watched colliders over several blobs: the contacts come sorted by collider handle,
/// then blob handle, every step, and two runs of the scene give the same event sequence.
#[test]
fn events_come_in_a_deterministic_order() {
    let run = || {
        let mut world = world_with_terrain(40.0, |x, _| -0.3 * x);
        let mut blobs = BlobSet::new();
        for k in 0..4 {
            let at = Vector::new(-3.0 + 1.5 * k as f32, 1.5 + 0.3 * k as f32, 0.4 * k as f32);
            spawn(
                &mut blobs,
                &mut world,
                FluidParams::default(),
                at,
                Vector::ZERO,
            );
        }
        let mut fluid = FluidPipeline::new();
        // Sensors along the slope, watched in reverse order: the order is the handles'.
        let sensors: Vec<_> = (0..8)
            .map(|k| {
                let at = Vector::new(-3.0 + 1.0 * k as f32, 1.0 - 0.3 * (k as f32 - 3.0), 0.6);
                world.insert_collider(
                    ColliderBuilder::cuboid(0.6, 2.0, 1.2)
                        .sensor(true)
                        .translation(at),
                    None,
                )
            })
            .collect();
        for s in sensors.iter().rev() {
            fluid.watch(*s);
        }
        let (handler, events, contacts) = collector();
        let mut log: Vec<String> = Vec::new();
        let mut contact_count = 0;
        for n in 0..150 {
            step(&mut fluid, &mut world, &mut blobs, &handler);
            let got: Vec<FluidContact> = contacts.try_iter().collect();
            let keys: Vec<_> = got
                .iter()
                .map(|c| (c.collider.into_raw_parts(), c.blob.into_raw_parts()))
                .collect();
            let mut sorted = keys.clone();
            sorted.sort();
            assert_eq!(keys, sorted, "step {n}: contacts out of order");
            contact_count += got.len();
            for e in events.try_iter() {
                log.push(format!("{n}: {e:?}"));
            }
            for c in got {
                log.push(format!(
                    "{n}: {:?} {:?} {:?} {:e}",
                    c.collider, c.blob, c.phase, c.volume
                ));
            }
        }
        assert!(contact_count > 100, "{contact_count} contacts");
        log
    };
    let (a, b) = (run(), run());
    assert!(a == b, "two runs gave different events");
}
