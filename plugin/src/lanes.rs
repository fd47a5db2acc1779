//! Grain pairs evaluated in SIMD lanes (3D): the batch capability of the
//! pair kernel ([`Batched`]), in the step's loop over the contacts and in
//! the parallel evaluation's chunks.

use super::contacts::PREFETCH_AHEAD;
use super::evaluation::{add_pair, PairCtx, PairEval};
use super::registry::LastEval;
use super::{face, Adhesion, Contact, Stored};
use crate::contact::spatial::{SpatialBatch, SpatialLanes};
use crate::kernel::{Batched, Pair};

/// The poses of a batch and what it gives.
pub(super) type Lanes = (SpatialLanes, SpatialBatch);

/// Contacts per batch.
pub(super) const LANES: usize = <Pair as Batched>::LANES;

impl PairCtx<'_> {
    /// Evaluates the [`LANES`] contacts `cs` with their pointers `ps` in one
    /// batch into `lanes`, if they are of one model that goes in batches
    /// ([`Batched::batches`]); false if they are not.
    #[inline]
    pub(super) fn batch(&self, cs: &[Contact], ps: &[face::Ptrs], lanes: &mut Lanes) -> bool {
        let model = &self.models[cs[0].model as usize];
        if cs.iter().any(|c| c.model != cs[0].model) || !Pair::batches(model) {
            return false;
        }
        let (poses, batch) = lanes;
        for (l, (c, p)) in cs.iter().zip(ps).enumerate() {
            let (si, sj) = (&self.scratch[c.i as usize], &self.scratch[c.j as usize]);
            poses.set(l, sj.pos - si.pos, [si.rot, sj.rot], p, c.last.root);
        }
        Pair::evaluate_batch(model, poses, batch);
        true
    }

    /// Lane `l` of `batch`, contact `c` with pointers `p`: the batch's
    /// output if the lane is done, else the contact evaluated on its own
    /// (`None` if it broke); the contact's record and pointers kept.
    #[inline]
    pub(super) fn lane(
        &self,
        batch: &SpatialBatch,
        l: usize,
        c: &mut Contact,
        p: &mut face::Ptrs,
    ) -> Option<PairEval> {
        match self.lane_eval(batch, l, c, p) {
            LaneEval::Plain => {
                let [force, torque_i, torque_j] = batch.wrench(l);
                Some(PairEval {
                    force,
                    torque_i,
                    torque_j,
                    stored: batch.energies(l),
                    dissipated: None,
                })
            }
            LaneEval::Full(e) => e,
        }
    }

    /// [`PairCtx::lane`], leaving a lane done without slip in the batch.
    #[inline(always)]
    pub(super) fn lane_eval(
        &self,
        batch: &SpatialBatch,
        l: usize,
        c: &mut Contact,
        p: &mut face::Ptrs,
    ) -> LaneEval {
        if !batch.done(l) {
            return LaneEval::Full(self.evaluate(c, Some(p)));
        }
        if let Some(frames) = batch.slipped_frames(l) {
            let (o, distance) = batch.lane(l);
            *p = frames;
            c.last.record(&o, distance);
            let vrel = self.scratch[c.j as usize].vel - self.scratch[c.i as usize].vel;
            return LaneEval::Full(Some(self.output(c, &o, vrel)));
        }
        // no slip: the record as `output` gives it; nothing dissipated
        let [normal_force, root, distance, energy] = batch.normal(l);
        c.last = LastEval {
            force: normal_force,
            distance,
            energy,
            root,
        };
        LaneEval::Plain
    }
}

/// What [`PairCtx::lane_eval`] gives.
pub(super) enum LaneEval {
    /// Done without slip: the force and torques are the batch's
    /// [`SpatialBatch::wrench`], the stored energies its
    /// [`SpatialBatch::energies`], nothing dissipated.
    Plain,
    /// The evaluation (`None`: the contact broke).
    Full(Option<PairEval>),
}

impl Adhesion {
    /// Evaluates contacts k to k + [`LANES`] - 1 in one batch if there are
    /// so many from k on and they go in one ([`PairCtx::batch`]), and adds
    /// their forces in order up to the first that broke, which it breaks;
    /// returns the contact to go on with, `None` if they do not go in a
    /// batch.
    #[inline]
    pub(super) fn evaluate_batch_at(
        &mut self,
        k: usize,
        dt: f64,
        stored: &mut Stored,
        lanes: &mut Lanes,
        far: bool,
    ) -> Option<usize> {
        if k + LANES > self.pairs.len() {
            return None;
        }
        if far {
            for l in 0..LANES {
                self.prefetch_contact(k + PREFETCH_AHEAD + l);
            }
        }
        let mut next = k + LANES;
        let ctx = PairCtx {
            scratch: &self.scratch,
            models: &self.models,
            dt,
            half_prev: 0.5 * self.clock.dt_prev,
        };
        let cs = &mut self.pairs.list[k..k + LANES];
        let ps = &mut self.pairs.pointers[k..k + LANES];
        if !ctx.batch(cs, ps, lanes) {
            return None;
        }
        let (forces, dissipated) = (&mut self.forces, &mut self.ledger.dissipated);
        for l in 0..LANES {
            // nothing after a contact that broke is evaluated
            let Some(e) = ctx.lane(&lanes.1, l, &mut cs[l], &mut ps[l]) else {
                next = k + l;
                break;
            };
            add_pair(forces, dissipated, &cs[l], &e, stored);
        }
        if next < k + LANES {
            self.break_contact(next);
        }
        Some(next)
    }
}
