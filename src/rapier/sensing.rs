//! The events stage's bookkeeping: the blobs' states as the last step left them (to see one
//! fall asleep, wake or freeze), and the watched colliders with the blobs each was in (to see
//! a contact begin, go on or end). Everything is kept sorted by handle, so the events come out
//! in the same order on every run.

use super::blob_set::{BlobHandle, BlobSet};
use super::coupling::immersion;
use super::events::{ContactPhase, FluidContact, FluidEvent};
use super::fluid_blob::State;
use super::query_surface::collider_id;
use crate::blob::BlobStatus;
use crate::math::Vector;
use rapier3d::prelude::{ColliderHandle, ColliderSet};

/// A blob's state at the end of a step: asleep, frozen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
struct Seen {
    blob: BlobHandle,
    asleep: bool,
    frozen: bool,
}

/// What the events stage remembers from one step to the next.
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Sensing {
    seen: Vec<Seen>,
    /// The watched colliders, sorted by handle.
    watched: Vec<ColliderHandle>,
    /// Last step's contacts, sorted by (collider, blob).
    inside: Vec<(ColliderHandle, BlobHandle)>,
}

fn contact_key(c: &(ColliderHandle, BlobHandle)) -> (u64, BlobHandle) {
    (collider_id(c.0), c.1)
}

impl Sensing {
    pub fn watch(&mut self, collider: ColliderHandle) {
        if let Err(k) = self.search(collider) {
            self.watched.insert(k, collider);
        }
    }

    /// Stops watching; true if it was watched. Its contacts end without a `Leave`.
    pub fn unwatch(&mut self, collider: ColliderHandle) -> bool {
        let Ok(k) = self.search(collider) else {
            return false;
        };
        self.watched.remove(k);
        self.inside.retain(|c| c.0 != collider);
        true
    }

    pub fn watched(&self) -> &[ColliderHandle] {
        &self.watched
    }

    fn search(&self, collider: ColliderHandle) -> Result<usize, usize> {
        self.watched
            .binary_search_by_key(&collider_id(collider), |c| collider_id(*c))
    }

    /// The blobs' own events since the last look (asleep, woken, frozen), by handle; then
    /// remembers the blobs as they are now.
    pub fn lifecycle(&mut self, blobs: &BlobSet, out: &mut Vec<FluidEvent>) {
        let now: Vec<Seen> = blobs
            .iter()
            .filter_map(|(h, b)| {
                let s = b.sliding()?;
                Some(Seen {
                    blob: h,
                    asleep: s.is_asleep(),
                    frozen: matches!(s.status(), BlobStatus::Frozen { .. }),
                })
            })
            .collect();
        for s in &now {
            let before = self
                .seen
                .binary_search_by_key(&s.blob, |p| p.blob)
                .ok()
                .map(|k| self.seen[k]);
            let (was_asleep, was_frozen) = before.map_or((false, false), |b| (b.asleep, b.frozen));
            if s.frozen && !was_frozen {
                let reason = match blobs[s.blob].sliding().map(|b| b.status()) {
                    Some(BlobStatus::Frozen { reason, .. }) => reason.clone(),
                    _ => String::new(),
                };
                out.push(FluidEvent::Frozen {
                    blob: s.blob,
                    reason,
                });
            }
            if s.asleep && !was_asleep {
                out.push(FluidEvent::FellAsleep { blob: s.blob });
            } else if was_asleep && !s.asleep {
                out.push(FluidEvent::Woke { blob: s.blob });
            }
        }
        self.seen = now;
    }

    /// The watched colliders' contacts with the sliding blobs now, against last step's: each
    /// collider in handle order, its blobs in handle order, enter or stay, then the contacts
    /// that ended (with a blob gone or a collider removed from the scene too). A removed
    /// collider is no longer watched.
    pub fn contacts(
        &mut self,
        colliders: &ColliderSet,
        blobs: &BlobSet,
        out: &mut Vec<FluidContact>,
    ) {
        let mut now: Vec<(ColliderHandle, BlobHandle)> = Vec::new();
        let mut found: Vec<FluidContact> = Vec::new();
        for &h in &self.watched {
            let Some(co) = colliders.get(h) else {
                continue;
            };
            let aabb = co.compute_aabb();
            for (bh, b) in blobs.iter() {
                let State::Sliding(s) = &b.state else {
                    continue;
                };
                let (lo, hi) = s.bounds();
                if lo.cmpgt(aabb.maxs).any() || hi.cmplt(aabb.mins).any() {
                    continue;
                }
                let Some(imm) = immersion(s, co) else {
                    continue;
                };
                let was = self
                    .inside
                    .binary_search_by_key(&contact_key(&(h, bh)), contact_key)
                    .is_ok();
                now.push((h, bh));
                found.push(FluidContact {
                    collider: h,
                    blob: bh,
                    phase: if was {
                        ContactPhase::Stay
                    } else {
                        ContactPhase::Enter
                    },
                    depth: imm.depth,
                    volume: imm.volume,
                    fluid_velocity: imm.fluid_velocity,
                });
            }
        }
        for &(h, bh) in &self.inside {
            let still = now
                .binary_search_by_key(&contact_key(&(h, bh)), contact_key)
                .is_ok();
            if !still {
                found.push(FluidContact {
                    collider: h,
                    blob: bh,
                    phase: ContactPhase::Leave,
                    depth: 0.0,
                    volume: 0.0,
                    fluid_velocity: Vector::ZERO,
                });
            }
        }
        now.sort_by_key(contact_key);
        found.sort_by_key(|c| (collider_id(c.collider), c.blob));
        out.extend(found);
        self.inside = now;
        self.watched.retain(|h| colliders.contains(*h));
    }
}
