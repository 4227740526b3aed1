//! [`ModelState`]: a model's own per-blob state, which the blob carries without knowing its
//! type (the models are a layer above the blob).

use crate::math::Real;
use std::any::Any;
use std::fmt::Debug;

/// What the blob reads of a model's state; the model gets its own type back by downcasting.
pub(crate) trait ModelState: Debug + Send + Sync + 'static {
    /// Each control point's volume share, m^3: the real mass is `density` times it.
    fn shares(&self) -> &[Real];
    /// How far this blob's points act on another blob's, m (0 when not known yet).
    fn support_radius(&self) -> Real;
    /// A boxed copy (what [`Clone`] for the blob needs).
    fn boxed_clone(&self) -> Box<dyn ModelState>;
    /// For the model's downcast.
    fn as_any(&self) -> &dyn Any;
    /// For the model's downcast.
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl Clone for Box<dyn ModelState> {
    fn clone(&self) -> Self {
        self.boxed_clone()
    }
}
