//! A loaded [`Scene`] (`Data/config.txt` or a `.scene` file) as a rapier world: the terrain as
//! one fixed collider, the lava mass as a blob thrown from the scene's launch point. What the
//! volcano demo runs, so a test of the demo runs the same world.

use super::FluidBlobBuilder;
use crate::io::scene::Scene;
use crate::math::Real;
use rapier3d::prelude::{ColliderBuilder, ColliderHandle, IntegrationParameters, PhysicsWorld};

/// Coulomb friction of the scene's ground collider (rapier's coefficient, unitless): what a
/// thrown blob's rigid body meets in the contact step of its landing, before the hand-off.
pub const SCENE_GROUND_FRICTION: Real = 0.8;

impl Scene {
    /// A rapier world for this scene: its gravity (m/s^2, down) and frame step `dt` (s) as
    /// rapier's time step, and the terrain as one fixed collider with
    /// [`SCENE_GROUND_FRICTION`]. Returns the world and the ground collider's handle.
    ///
    /// ```
    /// use frf::io::scene::Scene;
    /// use frf::rapier::{BlobSet, FluidPipeline, Phase};
    /// let scene = Scene::from_config("Data/config.txt".as_ref()).unwrap();
    /// let (mut world, _ground) = scene.rapier_world();
    /// let mut blobs = BlobSet::new();
    /// let lava = blobs.insert(scene.thrown_blob(), &mut world).unwrap();
    /// let mut fluid = FluidPipeline::new();
    /// fluid.step(&mut world, &mut blobs);
    /// assert_eq!(blobs[lava].phase(), Phase::Flying); // thrown from y = 32 m
    /// assert!(world.bodies[blobs[lava].body().unwrap()].translation().y > 30.0);
    /// ```
    pub fn rapier_world(&self) -> (PhysicsWorld, ColliderHandle) {
        let mut world = PhysicsWorld {
            gravity: self.gravity_vector(),
            integration_parameters: IntegrationParameters {
                dt: self.dt,
                ..IntegrationParameters::default()
            },
            ..PhysicsWorld::default()
        };
        let ground = ColliderBuilder::new(self.surface.shape().clone())
            .position(*self.surface.pose())
            .friction(SCENE_GROUND_FRICTION);
        let handle = world.insert_collider(ground, None);
        (world, handle)
    }

    /// The scene's lava mass as a blob to insert into [`Scene::rapier_world`]: its rest shape
    /// and fluid parameters, its footprint centre at `position` (m), thrown at `velocity`
    /// (m/s): it flies as a rigid body until it lands.
    pub fn thrown_blob(&self) -> FluidBlobBuilder {
        FluidBlobBuilder::new(self.rest.clone())
            .params(self.params.clone())
            .translation(self.position)
            .linvel(self.velocity)
    }
}
