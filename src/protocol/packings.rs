//! Packings shared between simulations: a genesis is most of a reduced test's time, and the
//! cases of a study that vary only the test, the bonds or the friction shear one packing.

use super::{Monitor, StopReason, genesis, pack};
use crate::error::{Error, Result};
use crate::params::{NumericsParams, Params};
use crate::world::World;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// The packed specimen before bonding, as genesis (or settling) left it.
pub struct Packing {
    pub(super) world: World,
    pub(super) genesis: Option<genesis::GenesisReport>,
    pub(super) steps: u64,
    pub(super) stop: StopReason,
}

/// Packings shared by the cases of a sweep, keyed by what genesis reads: the cases that vary
/// only the test, the bonds or the friction share one genesis (the same bits as their own).
#[derive(Default)]
pub struct Packings {
    slots: Mutex<HashMap<String, Arc<PackingSlot>>>,
    /// Keys that take another key's packing ([`Packings::share`]), with its parameters.
    sources: Mutex<HashMap<String, Params>>,
}

/// One key's packing: empty until made; locked while it is being made.
type PackingSlot = Mutex<Option<Arc<Packing>>>;

impl Packings {
    /// What genesis reads of `params`, as an exact key (`{:?}` prints every f64 exactly).
    fn key(params: &Params) -> String {
        let (law, p) = (&params.law, &params.protocol);
        format!(
            "{} {:?} {:?} {:?} {:?} {:?} {} {} {} {}",
            params.seed,
            params.material,
            params.specimen,
            params.generation,
            law.stiffness,
            params.numerics,
            law.viscous_normal,
            law.viscous_shear,
            law.normal_gamma,
            p.max_stage_steps,
        )
    }

    /// Makes the cases of `params` take the packing of `source` (made with `source`'s
    /// parameters, whichever case asks first): a study of a test's numerical settings then
    /// shears one specimen. Of what genesis reads, only the numerics may differ (the time
    /// step, damping and skin are the test's own); anything else, density scaling included,
    /// builds other grains or masses and is refused.
    pub fn share(&self, params: &Params, source: &Params) -> Result<()> {
        let mut as_source = params.clone();
        as_source.numerics = NumericsParams {
            density_scaling: params.numerics.density_scaling,
            ..source.numerics
        };
        if Self::key(&as_source) != Self::key(source) {
            return Err(Error::Invalid {
                path: "<scene>".into(),
                field: "numerics".into(),
                reason: "only cases that differ in their numerics (not in density scaling) can \
                         share a packing"
                    .into(),
            });
        }
        (self.sources.lock().unwrap_or_else(|e| e.into_inner()))
            .insert(Self::key(params), source.clone());
        Ok(())
    }

    /// The packing of `params`, made now unless a case made it before (a second caller with
    /// the same key waits for the first, then shares its result; a failure is not kept).
    /// A shared key's packing is made with its source's parameters.
    pub(super) fn get(&self, params: &Params, monitor: &dyn Monitor) -> Result<Arc<Packing>> {
        let source = (self.sources.lock().unwrap_or_else(|e| e.into_inner()))
            .get(&Self::key(params))
            .cloned();
        let params = source.as_ref().unwrap_or(params);
        let slot = self
            .slots
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .entry(Self::key(params))
            .or_default()
            .clone();
        let mut slot = slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = slot.as_ref() {
            return Ok(p.clone());
        }
        let made = Arc::new(pack(params, monitor)?);
        *slot = Some(made.clone());
        Ok(made)
    }
}
