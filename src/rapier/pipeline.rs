//! One step of a rapier scene with blobs in it, stages in order: rapier's step (flight and
//! props), impacts (hand-off to FRF), sliding (FRF on the query pipeline), and coupling (the
//! fluid's forces on props, for the next step). The user calls [`FluidPipeline::step`] instead
//! of rapier's: the order is the API's, not a convention.

use super::arrival::Arrival;
use super::blob_set::{BlobHandle, BlobSet, LeftWorld};
use super::coupling::{self, PropForces};
use super::fluid_blob::{Handoff, State};
use super::ground_watch::{is_ground, GroundWatch};
use super::prop_forces::{immerse_props, prop_entry, push_props};
use super::query_surface::{collider_id, collider_of, QuerySurface};
use crate::math::{Real, Vector};
use crate::pipeline::FrfPipeline;
use rapier3d::prelude::{
    Collider, ColliderHandle, EventHandler, InteractionGroups, PhysicsHooks, PhysicsWorld,
    QueryFilter, QueryFilterFlags, RigidBodyHandle,
};

/// Which colliders are ground that blobs land and slide on. The others (dynamic props) are
/// obstacles the flow pushes, and bodies the fluid buoys up and drags.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundFilter {
    /// Only colliders whose collision groups pass these (`None`: any).
    pub groups: Option<InteractionGroups>,
    /// Dynamic and kinematic bodies' colliders count as ground too (their tops carry fluid)
    /// instead of being obstacles and immersed props.
    pub moving_bodies: bool,
}

impl Default for GroundFilter {
    /// Fixed colliders (terrain, walls, static props), of any group.
    fn default() -> Self {
        Self {
            groups: None,
            moving_bodies: false,
        }
    }
}

/// Steps a rapier [`PhysicsWorld`] with the blobs of a [`BlobSet`].
#[derive(Debug)]
pub struct FluidPipeline {
    /// Which colliders are ground.
    pub ground: GroundFilter,
    /// Each sliding blob's ground rays are answered on the colliders around it
    /// ([`QuerySurface::focus`]; the default, `true`), or all through rapier's query pipeline
    /// (`false`). Both give the same hits, to the bit; the pipeline's way costs 2-4 times as
    /// much per ray, and is kept to check that.
    pub focus_ground: bool,
    frf: FrfPipeline,
    time: f64,
    revision: u64,
    collider_count: usize,
    watch: GroundWatch,
    left: Vec<LeftWorld>,
    prop_forces: Vec<PropForces>,
    others: Vec<Vector>,
    others_velocity: Vec<Vector>,
    applied: Vec<(RigidBodyHandle, Vector, Vector)>,
    /// The immersed props' motion over the step under way (see `coupling::plan`).
    plans: Vec<coupling::Plan>,
    /// Drag over the last step (collider, mean force N), once the step has moved the props.
    drags: Vec<(ColliderHandle, Vector)>,
    last_frf_us: f64,
}

impl Default for FluidPipeline {
    fn default() -> Self {
        Self {
            ground: GroundFilter::default(),
            focus_ground: true,
            frf: FrfPipeline::default(),
            time: 0.0,
            revision: 0,
            collider_count: 0,
            watch: GroundWatch::default(),
            left: Vec::new(),
            prop_forces: Vec::new(),
            others: Vec::new(),
            others_velocity: Vec::new(),
            applied: Vec::new(),
            plans: Vec::new(),
            drags: Vec::new(),
            last_frf_us: 0.0,
        }
    }
}

pub(super) fn is_blob(blob_colliders: &[ColliderHandle], h: ColliderHandle) -> bool {
    blob_colliders
        .binary_search_by_key(&collider_id(h), |c| collider_id(*c))
        .is_ok()
}

impl FluidPipeline {
    /// A pipeline whose ground is the scene's fixed colliders.
    pub fn new() -> Self {
        Self::default()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The fluid's forces on each prop during the last step, sorted by collider.
    pub fn prop_forces(&self) -> &[PropForces] {
        &self.prop_forces
    }

    /// Wall time of the last step's FRF stages (all sliding blobs), microseconds.
    pub fn frf_time_us(&self) -> f64 {
        self.last_frf_us
    }

    /// The blobs that left the world (fell below the set's [`super::WorldBound`]) in the last
    /// step, in handle order.
    pub fn left_world(&self) -> &[LeftWorld] {
        &self.left
    }

    /// Takes the blobs that left the world in the last step.
    pub fn take_left_world(&mut self) -> Vec<LeftWorld> {
        std::mem::take(&mut self.left)
    }

    /// Tells the sliding blobs that the ground changed in a way the step does not see by
    /// itself, so they sample it again and sleeping ones wake. Each step notices on its own a
    /// ground collider added, removed, moved, or given a new shape (`set_shape`) or box, even
    /// one swapped for another within a frame; only a shape edited in place that keeps its
    /// box needs this call.
    pub fn ground_changed(&mut self) {
        self.revision += 1;
    }

    /// One step: rapier's, then the fluid's. Use this instead of `world.step()`.
    pub fn step(&mut self, world: &mut PhysicsWorld, blobs: &mut BlobSet) {
        self.step_with_events(world, blobs, &(), &());
    }

    /// [`FluidPipeline::step`] with rapier hooks and an event handler.
    pub fn step_with_events(
        &mut self,
        world: &mut PhysicsWorld,
        blobs: &mut BlobSet,
        hooks: &dyn PhysicsHooks,
        events: &dyn EventHandler,
    ) {
        // The flying bodies' motion before rapier resolves any impact: the hand-off takes the
        // velocity the body arrives with, not the one the contact solver leaves it.
        let arriving: Vec<Arrival> = blobs
            .iter()
            .filter_map(|(h, b)| {
                let rb = world.bodies.get(b.body()?)?;
                Some(Arrival {
                    blob: h,
                    linvel: rb.linvel(),
                    angvel: rb.angvel(),
                    centre: rb.center_of_mass(),
                })
            })
            .collect();
        world.step_with_events(hooks, events);
        let dt = world.integration_parameters.dt;
        for a in &arriving {
            a.clamp_fall(world, blobs, dt);
        }
        // Take back last step's buoyancy forces (rapier keeps forces until reset); the coupling
        // stage adds this step's.
        for (body, f, t) in self.applied.drain(..) {
            if let Some(rb) = world.bodies.get_mut(body) {
                rb.add_force(-f, false);
                rb.add_torque(-t, false);
            }
        }
        self.finish_plans(world, blobs, dt);
        self.time += dt as f64;
        self.prop_forces.clear();
        self.left.clear();
        self.last_frf_us = 0.0;
        if blobs.is_empty() {
            return;
        }
        // A collider added or removed anywhere (a landed blob's body, a prop) also makes the
        // blobs sample again: what a swap keeping the count hides, the watch sees.
        let recount = world.colliders.len() != self.collider_count;
        self.collider_count = world.colliders.len();
        if self.watch.update(world, &self.ground) || recount || self.ground.moving_bodies {
            self.revision += 1;
        }
        let mut blob_colliders: Vec<ColliderHandle> =
            blobs.iter().filter_map(|(_, b)| b.collider()).collect();
        blob_colliders.sort_unstable_by_key(|c| collider_id(*c));
        self.land(world, blobs, &blob_colliders, &arriving);
        if blobs.iter().any(|(_, b)| b.sliding().is_some()) {
            let start = std::time::Instant::now();
            let impulses = self.slide(world, blobs, &blob_colliders, dt);
            self.last_frf_us = start.elapsed().as_secs_f64() * 1e6;
            self.couple(world, blobs, &blob_colliders, impulses, dt);
        }
        self.bound(world, blobs);
    }

    /// Last: the blobs under the world bound leave the set (see [`super::WorldBound`]).
    fn bound(&mut self, world: &mut PhysicsWorld, blobs: &mut BlobSet) {
        let Some(floor) = blobs.world_bound.floor(self.watch.lowest()) else {
            return;
        };
        let below: Vec<(BlobHandle, Vector)> = blobs
            .iter()
            .filter_map(|(h, b)| {
                let (at, top) = match &b.state {
                    State::Flying { body, collider } => {
                        let top = world.colliders.get(*collider)?.compute_aabb().maxs.y;
                        (world.bodies.get(*body)?.center_of_mass(), top)
                    }
                    State::Sliding(s) => (s.centroid(), s.bounds().1.y),
                };
                // Wholly below it (NaN never counts as fallen).
                (top < floor).then_some((h, at))
            })
            .collect();
        for (handle, position) in below {
            if let Some(blob) = blobs.remove(handle, world) {
                log::info!("frf: blob {handle:?} left the world at {position:?}");
                self.left.push(LeftWorld {
                    handle,
                    time: self.time,
                    position,
                    blob,
                });
            }
        }
    }

    /// Stage 2: a flying blob touching the ground hands off to FRF. Its control points go
    /// straight down under the body's pose, each with the tangential part of the body's
    /// velocity there (the normal part is absorbed); the body leaves the scene.
    fn land(
        &mut self,
        world: &mut PhysicsWorld,
        blobs: &mut BlobSet,
        blob_colliders: &[ColliderHandle],
        arriving: &[Arrival],
    ) {
        let mut landings = Vec::new();
        for (handle, b) in blobs.iter() {
            let State::Flying { body, collider } = b.state else {
                continue;
            };
            let touching = world.narrow_phase.contact_pairs_with(collider).any(|pair| {
                let other = if pair.collider1 == collider {
                    pair.collider2
                } else {
                    pair.collider1
                };
                pair.has_any_active_contact()
                    && !is_blob(blob_colliders, other)
                    && world
                        .colliders
                        .get(other)
                        .is_some_and(|co| is_ground(&self.ground, &world.bodies, co))
            });
            if touching {
                landings.push((handle, body));
            }
        }
        for (handle, body) in landings {
            let rb = &world.bodies[body];
            let (pose, com) = (*rb.position(), rb.center_of_mass());
            let (linvel, angvel) = arriving
                .iter()
                .find(|a| a.blob == handle)
                .map(|a| {
                    (
                        a.impact_velocity(world.gravity, world.integration_parameters.dt, com),
                        a.angvel,
                    )
                })
                .unwrap_or((rb.linvel(), rb.angvel()));
            let built = {
                let not_blob = |h: ColliderHandle, _: &Collider| !is_blob(blob_colliders, h);
                let surface = self.surface(world, &not_blob, false);
                let spec = &blobs.get(handle).expect("listed above").spec;
                spec.core
                    .clone()
                    .pose(pose)
                    .rigid_velocity(linvel, angvel, com)
                    .build(&surface)
            };
            match built {
                Ok(blob) => {
                    world.remove_body_with_colliders(body, true);
                    let fb = blobs.get_mut(handle).expect("listed above");
                    let mass = fb.mass();
                    let m_point = mass / blob.len() as Real;
                    fb.handoff = Some(Handoff {
                        time: self.time,
                        velocity: linvel,
                        angular_velocity: angvel,
                        point_momentum: blob.velocities().iter().copied().sum::<Vector>() * m_point,
                    });
                    fb.state = State::Sliding(Box::new(blob));
                }
                Err(e) => log::warn!("frf: blob {handle:?} could not land yet: {e}"),
            }
        }
    }

    /// The ground (and the obstacles) as seen by the query pipeline; `not_blob` keeps the
    /// flying blobs' own colliders out.
    fn surface<'a>(
        &self,
        world: &'a PhysicsWorld,
        not_blob: &'a dyn Fn(ColliderHandle, &Collider) -> bool,
        with_obstacles: bool,
    ) -> QuerySurface<'a> {
        let mut flags = QueryFilterFlags::EXCLUDE_SENSORS;
        if !self.ground.moving_bodies {
            flags |= QueryFilterFlags::ONLY_FIXED;
        }
        let ground = QueryFilter {
            flags,
            groups: self.ground.groups,
            predicate: Some(not_blob),
            ..QueryFilter::default()
        };
        let qp = |filter| {
            world.broad_phase.as_query_pipeline(
                world.narrow_phase.query_dispatcher(),
                &world.bodies,
                &world.colliders,
                filter,
            )
        };
        let obstacles = (with_obstacles && !self.ground.moving_bodies).then(|| {
            qp(QueryFilter {
                flags: QueryFilterFlags::EXCLUDE_SENSORS | QueryFilterFlags::EXCLUDE_FIXED,
                predicate: Some(not_blob),
                ..QueryFilter::default()
            })
        });
        QuerySurface::new(qp(ground), obstacles, self.revision)
    }

    /// Stage 3: every sliding blob's FRF step on the query pipeline, against the other blobs'
    /// points as they were before any moved. Returns the flow's impulses on obstacles.
    fn slide(
        &mut self,
        world: &PhysicsWorld,
        blobs: &mut BlobSet,
        blob_colliders: &[ColliderHandle],
        dt: Real,
    ) -> Vec<(ColliderHandle, Vector, Vector)> {
        let not_blob = |h: ColliderHandle, _: &Collider| !is_blob(blob_colliders, h);
        let mut surface = self.surface(world, &not_blob, true);
        let gravity = world.gravity;
        // Each sliding blob's box and points, before any moves.
        type Snapshot = ((Vector, Vector), Vec<Vector>, Vec<Vector>);
        let snapshot: Vec<Option<Snapshot>> = blobs
            .iter()
            .map(|(_, b)| {
                b.sliding().map(|s| {
                    (
                        s.bounds(),
                        s.control_points().to_vec(),
                        s.velocities().to_vec(),
                    )
                })
            })
            .collect();
        let mut impulses = Vec::new();
        for (k, (_, fb)) in blobs.iter_mut().enumerate() {
            let State::Sliding(blob) = &mut fb.state else {
                continue;
            };
            let reach = blob.zero_repulsion_distance();
            let (lo, hi) = blob.bounds();
            let (lo, hi) = (lo - Vector::splat(reach), hi + Vector::splat(reach));
            self.others.clear();
            self.others_velocity.clear();
            for (j, s) in snapshot.iter().enumerate() {
                if let Some(((olo, ohi), pts, vels)) = s {
                    let apart = olo.cmpgt(hi).any() || ohi.cmplt(lo).any();
                    if j != k && !apart {
                        self.others.extend_from_slice(pts);
                        self.others_velocity.extend_from_slice(vels);
                    }
                }
            }
            if self.focus_ground {
                surface.focus_on(blob, gravity, dt);
            }
            self.frf.step_among(
                blob,
                &surface,
                gravity,
                dt,
                &self.others,
                &self.others_velocity,
            );
            for imp in self.frf.obstacle_impulses() {
                let at = imp.point_sum / imp.contacts as Real;
                impulses.push((collider_of(imp.obstacle), imp.impulse, at));
            }
        }
        impulses
    }

    /// After rapier's step: the immersed props moved with their planned mean velocities; they
    /// get their true velocities back, and the fluid the drag's reaction, from how far each
    /// prop really moved (a prop held by a contact drags nothing).
    fn finish_plans(&mut self, world: &mut PhysicsWorld, blobs: &mut BlobSet, dt: Real) {
        self.drags.clear();
        for plan in self.plans.drain(..) {
            let Some(rb) = world.bodies.get_mut(plan.body) else {
                continue;
            };
            let moved = rb.center_of_mass() - plan.start;
            let v = coupling::true_velocity(plan.linear_mean, plan.linear_end, rb.linvel());
            let w = plan.angular_end + (rb.angvel() - plan.angular_mean);
            rb.set_linvel(v, true);
            rb.set_angvel(w, true);
            for part in plan.parts {
                // The drag's impulse over the step, -6 pi mu R (x - u dt), on the prop; the
                // fluid it cuts gets it back, shared by weight.
                let impulse = -(moved - part.fluid_velocity * dt) * part.rate;
                self.drags.push((part.collider, impulse / dt));
                let Some(State::Sliding(blob)) = blobs.get_mut(part.blob).map(|b| &mut b.state)
                else {
                    continue;
                };
                // Each point by the mass it stands for, so the fluid gets exactly the momentum
                // the prop lost (the calibrated model's shares differ point to point).
                for &(i, weight) in &part.points {
                    blob.add_velocity(i, -impulse * (weight / blob.point_mass(i)));
                }
            }
        }
    }

    /// Stage 4: the flow's pushes on the props (impulses), and the motion the fluid gives the
    /// props inside it over rapier's next step: buoyancy and drag (Schiller-Naumann) integrated with
    /// gravity in closed form (`coupling::plan`).
    fn couple(
        &mut self,
        world: &mut PhysicsWorld,
        blobs: &mut BlobSet,
        blob_colliders: &[ColliderHandle],
        impulses: Vec<(ColliderHandle, Vector, Vector)>,
        dt: Real,
    ) {
        let mut forces: Vec<PropForces> = Vec::new();
        push_props(world, &mut forces, impulses);
        if !self.ground.moving_bodies {
            for &(h, drag) in &self.drags {
                if let Some(k) = prop_entry(&mut forces, world, h) {
                    forces[k].drag += drag;
                }
            }
            let soaks = immerse_props(world, blobs, blob_colliders, &mut forces);
            self.apply_soaks(world, soaks, dt);
        }
        self.prop_forces = forces;
    }

    /// Buoyancy and drag on each immersed body: a drag plan rapier's step follows, or (no drag)
    /// buoyancy as a force rapier integrates with gravity.
    fn apply_soaks(&mut self, world: &mut PhysicsWorld, soaks: Vec<coupling::Soak>, dt: Real) {
        let gravity = world.gravity;
        for soak in soaks {
            let Some(rb) = world.bodies.get_mut(soak.body) else {
                continue;
            };
            let (body, buoyancy, torque) = (soak.body, soak.buoyancy, soak.torque);
            match coupling::plan(rb, gravity, soak, dt) {
                Some(plan) => {
                    // rapier moves the body at the step's mean velocity, its gravity taken off
                    // by a force (taken back after the step); buoyancy and drag are in the
                    // plan.
                    let weight = gravity * (rb.gravity_scale() * rb.mass());
                    rb.add_force(-weight, true);
                    self.applied.push((body, -weight, Vector::ZERO));
                    rb.set_linvel(plan.linear_mean, true);
                    rb.set_angvel(plan.angular_mean, true);
                    self.plans.push(plan);
                }
                None => {
                    rb.add_force(buoyancy, true);
                    rb.add_torque(torque, true);
                    self.applied.push((body, buoyancy, torque));
                }
            }
        }
    }
}
