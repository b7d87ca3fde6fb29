//! Packings shared between simulations: a genesis is most of a reduced test's time, and the
//! cases of a study that vary only the test, the bonds or the friction shear one packing.
//! With a store folder, a generated packing is also kept on disk for later runs, as PFC users
//! save a specimen once and restore it for each test.

use super::observer::Observer;
use super::packing::{Packing, SpecimenState, pack};
use crate::error::{Error, Result};
use crate::params::{NumericsParams, Params};
use crate::store;

use std::collections::HashMap;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Packings shared by the cases of a sweep, keyed by what genesis reads: the cases that vary
/// only the test, the bonds or the friction share one genesis (the same bits as their own);
/// with a store ([`Packings::stored`]), later runs share it too.
#[derive(Debug, Default)]
pub struct Packings {
    slots: Mutex<HashMap<String, Arc<PackingSlot>>>,
    /// Keys that take another key's packing ([`Packings::share`]), with its parameters.
    sources: Mutex<HashMap<String, Params>>,
    /// Folder that keeps generated packings across runs ([`Packings::stored`]).
    store: Option<PathBuf>,
    /// Packings under way that a checkpoint left, by key ([`Packings::resume_from`]).
    starts: Mutex<HashMap<String, SpecimenState>>,
}

/// One key's packing: empty until made; locked while it is being made.
type PackingSlot = Mutex<Option<Arc<Packing>>>;

impl Packings {
    /// Packings that are also kept in `dir` (created if missing), one file per genesis, and
    /// taken from there by any later run of a build of the same source
    /// ([`store::BUILD`]) that asks for the same genesis: the packing then has the bits
    /// the genesis would give. A file of another build or another genesis is made again and
    /// replaced. Imported particle lists are only settled, and not stored. The temporary
    /// files of writers killed before their rename are removed
    /// ([`store::remove_stale_writes`]).
    pub fn stored(dir: impl Into<PathBuf>) -> Result<Packings> {
        let dir = dir.into();
        std::fs::create_dir_all(&dir).map_err(|e| Error::Invalid {
            path: dir.clone(),
            field: "--packings".into(),
            reason: format!("a packing store needs a folder it can make and write ({e})"),
        })?;
        store::remove_stale_writes(&dir);
        Ok(Packings {
            store: Some(dir),
            ..Packings::default()
        })
    }

    /// The store of a `--packings` folder, to share between runs, if a folder is given.
    pub fn store_at(dir: Option<&Path>) -> Result<Option<Arc<Packings>>> {
        dir.map(|d| Packings::stored(d).map(Arc::new)).transpose()
    }

    /// The store's file for genesis `key`, if there is a store and the packing is generated.
    fn file(&self, params: &Params, key: &str) -> Option<PathBuf> {
        let dir = self
            .store
            .as_deref()
            .filter(|_| params.specimen.particles.is_none())?;
        let mut hash = DefaultHasher::new();
        key.hash(&mut hash);
        Some(dir.join(format!("{:016x}.bin", hash.finish())))
    }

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

    /// Makes the packing of `params`, when it is made here, continue from `state` (a
    /// checkpoint's) instead of starting anew; of two states, the one further on is kept.
    pub fn resume_from(&self, params: &Params, state: SpecimenState) {
        let key = Self::key(&self.source(params));
        let mut starts = self.starts.lock().unwrap_or_else(|e| e.into_inner());
        if starts.get(&key).is_none_or(|s| s.steps() < state.steps()) {
            starts.insert(key, state);
        }
    }

    /// The parameters `params`'s packing is made with: its source's, for a shared key.
    fn source(&self, params: &Params) -> Params {
        (self.sources.lock().unwrap_or_else(|e| e.into_inner()))
            .get(&Self::key(params))
            .cloned()
            .unwrap_or_else(|| params.clone())
    }

    /// The packing of `params`, made now unless a case made it before or the store holds it
    /// (a second caller with the same key waits for the first, then shares its result; a
    /// failure is not kept). A shared key's packing is made with its source's parameters.
    pub(super) fn get(&self, params: &Params, observer: &dyn Observer) -> Result<Arc<Packing>> {
        let params = &self.source(params);
        let key = Self::key(params);
        let slot = self
            .slots
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .entry(key.clone())
            .or_default()
            .clone();
        let mut slot = slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = slot.as_ref() {
            return Ok(p.clone());
        }
        let file = self.file(params, &key);
        // A missing file, or one of another build or genesis, or damaged, is made again.
        let read = |f: &Path| store::read::<Packing>(f, &key).ok();
        let made = match (file.as_deref().and_then(read)).filter(|p| p.world.check_tables().is_ok())
        {
            Some(stored) => Packing {
                stored: true,
                ..stored
            },
            None => {
                let start = (self.starts.lock().unwrap_or_else(|e| e.into_inner())).remove(&key);
                let made = pack(params, observer, start)?;
                // A store that cannot take the packing (full, read-only) costs later runs a
                // genesis, not this one its packing.
                if let Some(Err(e)) = file.map(|f| store::write(&f, &key, &made)) {
                    log::warn!("the packing store kept nothing: {e}");
                }
                made
            }
        };
        let made = Arc::new(made);
        *slot = Some(made.clone());
        Ok(made)
    }
}
