//! Threads inside one step: the grain pairs evaluated and the grains
//! stepped on rayon's threads (those of the pool the caller runs in), with
//! the same bits for any number of threads. A pair's evaluation depends on
//! its own contact only, so the pairs are evaluated in parallel into one
//! slot each ([`PairRecords`]). If none broke, each grain's force is the
//! sum of its pairs' in the contacts' order ([`Incidence`]), the grains
//! split among the threads, while one thread adds the energies in the
//! contacts' order; else the slots are added as the serial loop adds its
//! evaluations, breaking contacts as it does (the last contact takes a
//! broken one's place). So every sum is made in the order of the serial
//! step. A grain's step depends on that grain only.
//!
//! Below [`threshold`] contacts (or grains), or on one thread, the step
//! stays serial: the threads would cost more than they save, and the bits
//! are the same either way.
//!
//! Step from a thread of the pool (inside `rayon::scope` or
//! `ThreadPool::install`), as `coag run` does: from outside it, every
//! parallel part of every step is handed to the pool and waits for a
//! wake-up (a 3000-grain world stepped 20 % slower on 2 threads).

use super::contacts::{prefetch, PREFETCH_AHEAD, PREFETCH_GRAINS};
use super::evaluation::{add_dissipated, add_stored, PairCtx, PairEval};
use super::{face, Adhesion, Contact, Stored};
#[cfg(feature = "dim3")]
use crate::contact::spatial::SpatialBatch;
use crate::face::{AngVector, Vector};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The default of [`threshold`].
pub const DEFAULT_THRESHOLD: usize = 2048;

static THRESHOLD: AtomicUsize = AtomicUsize::new(DEFAULT_THRESHOLD);

/// Contacts (grains) per task of a parallel evaluation (step): a multiple
/// of the batch lanes, about a quarter of an even share of `n`, at most
/// 512 (the split changes no result).
#[inline]
pub(super) fn chunk(n: usize) -> usize {
    (n / (4 * rayon::current_num_threads()) / 4 * 4).clamp(4, 512)
}

/// From how many grain pairs (for the evaluation) or grains (for the step)
/// on a step is split among the threads, in every [`Adhesion`] of the
/// process.
pub fn threshold() -> usize {
    THRESHOLD.load(Ordering::Relaxed)
}

/// Sets [`threshold`] (e.g. low, to check on a small world that the
/// threads give the same bits as one).
pub fn set_threshold(n: usize) {
    THRESHOLD.store(n, Ordering::Relaxed);
}

/// Whether `n` contacts or grains are split among the threads.
#[inline]
pub(super) fn in_parallel(n: usize) -> bool {
    n >= threshold() && rayon::current_num_threads() > 1
}

/// A parallel step's record of its grain pairs' evaluations, one slot per
/// contact in each buffer: the wrench the per-grain sums read, and the
/// energies added in the contacts' order. Kept between steps (no
/// allocation per step).
#[derive(Default)]
pub(super) struct PairRecords {
    wrench: Vec<PairWrench>,
    /// Stored (normal, rolling, sliding, twisting), then dissipated
    /// (rolling, sliding, damping, twisting; zeros where nothing is to be
    /// booked, which adds nothing to the ledger's sums).
    energy: Vec<[f64; 8]>,
    /// False where the contact broke.
    held: Vec<bool>,
}

/// A grain pair's force on j and torques on i and j.
#[derive(Clone, Copy, Default)]
struct PairWrench {
    force: Vector,
    torque_i: AngVector,
    torque_j: AngVector,
}

/// A chunk of [`PairRecords`]' buffers.
struct Slots<'a> {
    wrench: &'a mut [PairWrench],
    energy: &'a mut [[f64; 8]],
    held: &'a mut [bool],
}

impl Slots<'_> {
    /// Records evaluation `e` (`None`: broke) in slot `k`; whether it held.
    #[inline(always)]
    fn put(&mut self, k: usize, e: Option<PairEval>) -> bool {
        let Some(e) = e else {
            self.held[k] = false;
            return false;
        };
        self.wrench[k] = PairWrench {
            force: e.force,
            torque_i: e.torque_i,
            torque_j: e.torque_j,
        };
        let [a, b, c, d] = e.stored;
        let [p, q, r, s] = e.dissipated.unwrap_or_default();
        self.energy[k] = [a, b, c, d, p, q, r, s];
        self.held[k] = true;
        true
    }
}

#[cfg(feature = "dim3")]
impl Slots<'_> {
    /// Records lane `l` of `batch`, done without slip, in slot `k`.
    #[inline(always)]
    fn put_plain(&mut self, k: usize, batch: &SpatialBatch, l: usize) -> bool {
        let [force, torque_i, torque_j] = batch.wrench(l);
        self.wrench[k] = PairWrench {
            force,
            torque_i,
            torque_j,
        };
        let [a, b, c, d] = batch.energies(l);
        self.energy[k] = [a, b, c, d, 0.0, 0.0, 0.0, 0.0];
        self.held[k] = true;
        true
    }
}

impl PairRecords {
    /// Sized for `n` contacts.
    fn resize(&mut self, n: usize) {
        // every slot is written before it is read: only new ones need a value
        self.wrench.resize(n, PairWrench::default());
        self.energy.resize(n, [0.0; 8]);
        self.held.resize(n, false);
    }

    /// Contact k's evaluation as the serial loop adds it.
    fn eval(&self, k: usize) -> PairEval {
        let (w, e) = (&self.wrench[k], &self.energy[k]);
        PairEval {
            force: w.force,
            torque_i: w.torque_i,
            torque_j: w.torque_j,
            stored: [e[0], e[1], e[2], e[3]],
            dissipated: Some([e[4], e[5], e[6], e[7]]),
        }
    }

    /// Removes slot k, the last taking its place (as the contacts do).
    fn swap_remove(&mut self, k: usize) {
        self.wrench.swap_remove(k);
        self.energy.swap_remove(k);
        self.held.swap_remove(k);
    }
}

impl PairCtx<'_> {
    /// Prefetches the state of contact k's grains in `cs`, if there is one.
    #[inline(always)]
    fn prefetch(&self, cs: &[Contact], k: usize) {
        if let Some(c) = cs.get(k) {
            prefetch(self.scratch, c.i as usize);
            prefetch(self.scratch, c.j as usize);
        }
    }

    /// Evaluates the contacts `cs` (with their pointers `ps`, if tangential)
    /// into `out`, in batches of lanes where `lanes` and they go in one,
    /// prefetching ahead if `far`; whether none broke.
    fn evaluate_chunk(
        &self,
        cs: &mut [Contact],
        mut ps: Option<&mut [face::Ptrs]>,
        mut out: Slots,
        (lanes, far): (bool, bool),
    ) -> bool {
        #[cfg(feature = "dim3")]
        let mut batch = super::lanes::Lanes::default();
        #[cfg(feature = "dim2")]
        let _ = lanes;
        let mut held = true;
        let mut k = 0;
        while k < cs.len() {
            #[cfg(feature = "dim3")]
            if let Some(ps) = ps.as_deref_mut().filter(|_| lanes) {
                use super::lanes::LANES;
                let end = k + LANES;
                if far {
                    for l in 0..LANES {
                        self.prefetch(cs, k + PREFETCH_AHEAD + l);
                    }
                }
                if end <= cs.len() && self.batch(&cs[k..end], &ps[k..end], &mut batch) {
                    for l in 0..LANES {
                        let (c, p) = (&mut cs[k + l], &mut ps[k + l]);
                        held &= match self.lane_eval(&batch.1, l, c, p) {
                            super::lanes::LaneEval::Plain => out.put_plain(k + l, &batch.1, l),
                            super::lanes::LaneEval::Full(e) => out.put(k + l, e),
                        };
                    }
                    k = end;
                    continue;
                }
            }
            if far {
                self.prefetch(cs, k + PREFETCH_AHEAD);
            }
            let e = self.evaluate(&mut cs[k], ps.as_deref_mut().map(|p| &mut p[k]));
            held &= out.put(k, e);
            k += 1;
        }
        held
    }
}

impl Adhesion {
    /// [`Adhesion::evaluate_contacts`]'s loop with the evaluations made in
    /// parallel, then added in order (see the module docs).
    pub(super) fn evaluate_pairs_in_parallel(&mut self, dt: f64, stored: &mut Stored) {
        let mut rec = std::mem::take(&mut self.pair_records);
        rec.resize(self.pairs.len());
        let ctx = PairCtx {
            scratch: &self.scratch,
            models: &self.models,
            dt,
            half_prev: 0.5 * self.clock.dt_prev,
        };
        let chunk = chunk(self.pairs.len());
        let far = self.grains.len() >= PREFETCH_GRAINS;
        let all_held = {
            let list = self.pairs.list.par_chunks_mut(chunk);
            let out = rec
                .wrench
                .par_chunks_mut(chunk)
                .zip(rec.energy.par_chunks_mut(chunk))
                .zip(rec.held.par_chunks_mut(chunk))
                .map(|((wrench, energy), held)| Slots {
                    wrench,
                    energy,
                    held,
                });
            if self.tangential {
                let lanes = self.lanes;
                let ps = self.pairs.pointers.par_chunks_mut(chunk);
                list.zip(ps)
                    .zip(out)
                    .map(|((cs, ps), out)| ctx.evaluate_chunk(cs, Some(ps), out, (lanes, far)))
                    .reduce(|| true, |a, b| a && b)
            } else {
                list.zip(out)
                    .map(|(cs, out)| ctx.evaluate_chunk(cs, None, out, (false, far)))
                    .reduce(|| true, |a, b| a && b)
            }
        };
        if all_held {
            // no contact broke: the serial loop's order is the contacts';
            // the energies are added on one thread while the others sum
            // the forces
            let mut d = self.ledger.dissipated;
            rayon::join(
                || self.sum_pair_forces(&rec.wrench),
                || {
                    for e in &rec.energy {
                        add_stored(stored, [e[0], e[1], e[2], e[3]]);
                        add_dissipated(&mut d, [e[4], e[5], e[6], e[7]]);
                    }
                },
            );
            self.ledger.dissipated = d;
            self.pair_records = rec;
            return;
        }
        self.forces.fill(Default::default());
        let mut k = 0;
        while k < self.pairs.len() {
            if far {
                self.prefetch_contact(k + PREFETCH_AHEAD);
            }
            if rec.held[k] {
                let c = self.pairs.list[k];
                self.apply_pair(&c, &rec.eval(k), stored);
                k += 1;
            } else {
                // the last contact takes its place, as in the serial loop
                self.break_contact(k);
                rec.swap_remove(k);
            }
        }
        self.pair_records = rec;
    }
}

/// Each grain's grain pairs in the contacts' order, with the side the grain
/// is on: what the parallel sum of the pairs' forces reads, rebuilt when
/// the contacts change.
#[derive(Default)]
pub(super) struct Incidence {
    /// The contacts' [`version`](super::store::Store::version) it holds,
    /// `None` before the first build.
    version: Option<u64>,
    /// Grain g's pairs are `entries[start[g]..start[g + 1]]`.
    start: Vec<u32>,
    /// 2 k for contact k's grain i, 2 k + 1 for its grain j.
    entries: Vec<u32>,
    /// Where each grain's next entry goes while building (kept to spare an
    /// allocation per rebuild).
    next: Vec<u32>,
}

impl Incidence {
    /// Rebuilt for `list` over `grains` grains, unless it holds `version`.
    fn update(&mut self, list: &[Contact], grains: usize, version: u64) {
        if self.version == Some(version) && self.start.len() == grains + 1 {
            return;
        }
        self.version = Some(version);
        self.start.clear();
        self.start.resize(grains + 1, 0);
        for c in list {
            self.start[c.i as usize + 1] += 1;
            self.start[c.j as usize + 1] += 1;
        }
        for g in 0..grains {
            self.start[g + 1] += self.start[g];
        }
        self.next.clear();
        self.next.extend_from_slice(&self.start);
        self.entries.clear();
        self.entries.resize(2 * list.len(), 0);
        for (k, c) in list.iter().enumerate() {
            for (side, g) in [(0, c.i), (1, c.j)] {
                let at = &mut self.next[g as usize];
                self.entries[*at as usize] = 2 * k as u32 + side;
                *at += 1;
            }
        }
    }
}

impl Adhesion {
    /// Sets every grain's force and torque to the sum of its pairs', the
    /// grains split among the threads: each grain's sum in the contacts'
    /// order, so the bits are those of the serial loop. `wrench` holds every
    /// contact's.
    fn sum_pair_forces(&mut self, wrench: &[PairWrench]) {
        let n = self.forces.len();
        self.incidence
            .update(&self.pairs.list, n, self.pairs.version());
        let inc = &self.incidence;
        let chunk = chunk(n);
        self.forces
            .par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(c, fs)| {
                for (l, f) in fs.iter_mut().enumerate() {
                    let g = c * chunk + l;
                    let mut sum = face::Wrench::default();
                    let (a, b) = (inc.start[g] as usize, inc.start[g + 1] as usize);
                    for &e in &inc.entries[a..b] {
                        let w = &wrench[(e >> 1) as usize];
                        if e & 1 == 0 {
                            face::sub_add(&mut sum, w.force, w.torque_i);
                        } else {
                            face::add(&mut sum, w.force, w.torque_j);
                        }
                    }
                    *f = sum;
                }
            });
    }
}
