//! Grain-grain contacts in a step: every bonded contact evaluated, contacts
//! made and broken, with the event corrections of making and breaking.

use super::evaluation::{add_stored, dissipation, energies, PairCtx};
use super::registry::LastEval;
use super::{c_dist, face, Adhesion, GrainId, Stored, SurfaceId};
use crate::contact::PairModel;
use crate::face::Vector;
use crate::kernel::{Kernel, Pair};

impl Adhesion {
    /// Evaluates every bonded contact in the gathered state, breaking those
    /// beyond their break overlap; returns the kick interval. Resets the
    /// forces and the stored energy first.
    pub(super) fn evaluate_contacts(&mut self, dt_prev: f64, dt_next: f64) -> f64 {
        let equal = dt_prev == dt_next;
        // the interval over which this step's forces act (damping dissipation)
        let kick = if equal {
            dt_next
        } else {
            0.5 * (dt_prev + dt_next)
        };
        self.clock.dt_prev = dt_prev;
        let mut stored = Stored::default();
        if crate::parallel::in_parallel(self.pairs.len()) {
            // the forces are reset there, the grains split among the threads
            self.forces.resize(self.grains.len(), Default::default());
            self.evaluate_pairs_in_parallel(kick, &mut stored);
            self.ledger.stored = stored;
            return kick;
        }
        self.forces.clear();
        self.forces.resize(self.grains.len(), Default::default());
        let far = self.grains.len() >= PREFETCH_GRAINS;
        #[cfg(feature = "dim3")]
        let mut batch = (self.tangential && self.lanes).then(Default::default);
        let mut k = 0;
        while k < self.pairs.len() {
            #[cfg(feature = "dim3")]
            if let Some(batch) = &mut batch {
                if let Some(next) = self.evaluate_batch_at(k, kick, &mut stored, batch, far) {
                    k = next;
                    continue;
                }
            }
            if far {
                self.prefetch_contact(k + PREFETCH_AHEAD);
            }
            if self.evaluate_contact(k, kick, &mut stored) {
                k += 1;
            } else {
                self.break_contact(k);
            }
        }
        self.ledger.stored = stored;
        kick
    }

    /// Prefetches the state and forces of contact k's grains, if there is one.
    #[inline]
    pub(super) fn prefetch_contact(&self, k: usize) {
        if let Some(c) = self.pairs.list.get(k) {
            let (i, j) = (c.i as usize, c.j as usize);
            prefetch(&self.scratch, i);
            prefetch(&self.scratch, j);
            prefetch(&self.forces, i);
            prefetch(&self.forces, j);
        }
    }

    /// Books the break of contact k (found broken in this step's state) and
    /// removes it.
    pub(super) fn break_contact(&mut self, k: usize) {
        let c = self.pairs.list[k];
        let g = self.pair_ctx(0.0).geometry(&c);
        let ptr = if self.tangential {
            Some(&self.pairs.pointers[k])
        } else {
            None
        };
        let model = &self.models[c.model as usize];
        self.ledger.dissipated.breaking += Pair::energy_at_break(model, &g, ptr);
        // Event correction: the last step carried the pair beyond the
        // break overlap under the JKR force F of the last evaluation,
        // of which the kinetic estimate holds the leapfrog's half
        // F (d_now - d_last) / 2, while the ledger swaps U_n(last)
        // for U_n(break) booked as dissipated. An extra normal force
        // over this step does the work that keeps the ledger level.
        let excess = c.last.break_excess(model, c_dist(g.rel));
        let f_c = model.jkr.pull_off_force;
        self.event_correction(c.i, Partner::Grain(c.j), -excess, f_c);
        if let Some(nb) = &mut self.neighbours {
            // the pair is within the pull-off gap: it may touch again
            nb.pairs.push((c.i, c.j));
        }
        self.pairs.break_off(k, self.clock.time);
    }

    /// Evaluates contact k and adds its forces; false if it broke.
    #[inline]
    pub(super) fn evaluate_contact(&mut self, k: usize, dt: f64, stored: &mut Stored) -> bool {
        let ctx = PairCtx {
            scratch: &self.scratch,
            models: &self.models,
            dt,
            half_prev: 0.5 * self.clock.dt_prev,
        };
        let ptr = self.tangential.then(|| &mut self.pairs.pointers[k]);
        let c = &mut self.pairs.list[k];
        let Some(e) = ctx.evaluate(c, ptr) else {
            return false;
        };
        let c = *c;
        self.apply_pair(&c, &e, stored);
        true
    }

    /// Whether grains a and b touch or overlap (delta >= 0) in the gathered state.
    #[inline]
    pub(super) fn touching(&self, a: GrainId, b: GrainId) -> bool {
        let (sa, sb) = (self.scratch[a as usize], self.scratch[b as usize]);
        let rel = sb.pos - sa.pos;
        let reach = self.grains[a as usize].radius + self.grains[b as usize].radius;
        rel.length_squared() <= reach * reach
    }

    /// Makes the contact of two touching grains and evaluates it, with the
    /// event correction of contact making.
    pub(super) fn make_contact(&mut self, a: GrainId, b: GrainId, kick: f64, stored: &mut Stored) {
        let k = self.add_contact(a, b);
        self.made += 1;
        if self.evaluate_contact(k, kick, stored) {
            // Event correction: the grains touched (delta = 0) during the last
            // step, so the attraction over [0, delta] did no work, and the
            // ledger now holds U_n(delta) and the force's term (dt_prev / 2)
            // F v_n of the kinetic estimate; an extra normal force over this
            // step does the missing work.
            let c = self.pairs.list[k];
            let f_c = self.models[c.model as usize].jkr.pull_off_force;
            let vn = self.normal_motion(c.i, Partner::Grain(c.j)).vn;
            let work = c.last.make_work(self.clock.dt_prev, vn);
            self.event_correction(c.i, Partner::Grain(c.j), work, f_c);
        } else {
            // cannot happen: a contact made at delta >= 0 is above the break overlap
            self.pairs.remove(k);
        }
    }

    /// Unit normal n from grain i towards its partner and the rate of change
    /// of their distance in the gathered state; the partner's inverse mass
    /// and acceleration along n under the forces applied so far.
    fn normal_motion(&self, i: GrainId, partner: Partner) -> NormalMotion {
        match partner {
            Partner::Grain(j) => {
                let (si, sj) = (self.scratch[i as usize], self.scratch[j as usize]);
                let rel = sj.pos - si.pos;
                let d = c_dist(rel);
                let n = rel / d;
                let vn = (sj.vel - si.vel).dot(n);
                let m = self.grains[j as usize].mass;
                NormalMotion {
                    n,
                    vn,
                    inv_mass: 1.0 / m,
                    acc: face::force(&self.forces[j as usize]) / m,
                }
            }
            Partner::Surface(s) => self.surface_normal_motion(i, s),
        }
    }

    /// Asks for a normal force pair between i and j, bounded by `f_c`, that
    /// does `work` on the stepped motion: second-order event location for
    /// contact making and breaking, which keeps the ledger and the sticking
    /// threshold free of an O(dt) bias. Applied by
    /// [`Adhesion::apply_event_corrections`] once every force is known.
    pub(super) fn event_correction(&mut self, i: GrainId, partner: Partner, work: f64, f_c: f64) {
        if work != 0.0 {
            self.corrections.push(EventCorrection {
                i,
                partner,
                work,
                f_c,
                force: 0.0,
            });
        }
    }

    /// Applies the event corrections asked for in this force evaluation, in
    /// order. A normal force f in this step's kick (interval `kick`) does the
    /// work f (v_n dt_prev + v_n' dt_next) / 2 in the ledger (its terms in
    /// the kinetic estimates now and after the step), v_n and v_n' the
    /// normal speeds before and after the kick; v_n' = u + f kick / mu, u
    /// from the forces applied so far, mu the reduced mass. f solves that
    /// quadratic (the root that tends to work / (v_n dt) as the step
    /// vanishes; its extremum if none reaches `work`), bounded by F_c. The
    /// second half, f v_n' dt_next / 2 with the final forces, is the
    /// kinetic estimate's `correction_work`: the ledger is level at the
    /// event's step too.
    pub(super) fn apply_event_corrections(&mut self, dt_prev: f64, dt_next: f64, kick: f64) {
        // the relative normal speed of i and its partner after this step's kick
        let speed_after = |a: &Adhesion, i: GrainId, m: &NormalMotion| {
            let (mi, fi) = (a.grains[i as usize].mass, &a.forces[i as usize]);
            let acc = m.acc - face::force(fi) / mi;
            m.vn + kick * acc.dot(m.n)
        };
        for k in 0..self.corrections.len() {
            let EventCorrection {
                i,
                partner,
                work,
                f_c,
                ..
            } = self.corrections[k];
            let m = self.normal_motion(i, partner);
            let u = speed_after(self, i, &m);
            let mi = self.grains[i as usize].mass;
            // a f^2 + b f = work
            let a = 0.5 * kick * (1.0 / mi + m.inv_mass) * dt_next;
            let b = 0.5 * (m.vn * dt_prev + u * dt_next);
            let disc = b * b + 4.0 * a * work;
            let f = if disc >= 0.0 {
                let q = b + disc.sqrt().copysign(b);
                if q == 0.0 {
                    continue;
                }
                2.0 * work / q
            } else {
                -b / (2.0 * a)
            };
            let f = f.clamp(-f_c, f_c);
            self.corrections[k].force = f;
            self.apply_normal_pair(i, partner, m.n, f);
        }
        self.ledger.correction_work = 0.0;
        for k in 0..self.corrections.len() {
            let c = self.corrections[k];
            let m = self.normal_motion(c.i, c.partner);
            self.ledger.correction_work += 0.5 * c.force * speed_after(self, c.i, &m) * dt_next;
        }
        self.corrections.clear();
    }
}

/// How many contacts ahead [`Adhesion::evaluate_contacts`] asks for the
/// grains' state and forces: a contact's grains are scattered over the
/// grains (in an aggregate grown grain by grain, one of them anywhere), and
/// at 10 000 grains and more they have often left the fast caches.
pub(super) const PREFETCH_AHEAD: usize = 8;

/// From how many grains on [`Adhesion::evaluate_contacts`] prefetches
/// (below, the grains' state and forces stay in the caches: 4 000 grains
/// take 0.6 MB).
pub(super) const PREFETCH_GRAINS: usize = 4000;

/// Asks the processor to bring `v[k]` (if any) into the cache; no effect
/// on any result.
#[inline(always)]
pub(super) fn prefetch<T>(v: &[T], k: usize) {
    #[cfg(target_arch = "x86_64")]
    if let Some(x) = v.get(k) {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let first = (x as *const T).cast::<i8>();
        let last = first.wrapping_add(std::mem::size_of::<T>() - 1);
        // SAFETY: a prefetch is a hint; it does not fault, read into the
        // program or write, whatever the address (here that of an element)
        unsafe {
            _mm_prefetch::<_MM_HINT_T0>(first);
            _mm_prefetch::<_MM_HINT_T0>(last);
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (v, k);
}

/// The other side of a contact of grain i.
#[derive(Clone, Copy, Debug)]
pub(super) enum Partner {
    Grain(GrainId),
    Surface(SurfaceId),
}

/// What [`Adhesion::normal_motion`] gives.
pub(super) struct NormalMotion {
    pub(super) n: Vector,
    pub(super) vn: f64,
    /// The partner's inverse mass (0: fixed) and acceleration.
    pub(super) inv_mass: f64,
    pub(super) acc: Vector,
}

/// A normal force pair between grain i and its partner, bounded by `f_c`,
/// that is to do `work` on the stepped motion (see
/// [`Adhesion::apply_event_corrections`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct EventCorrection {
    i: GrainId,
    partner: Partner,
    work: f64,
    f_c: f64,
    /// The force chosen (repulsive positive).
    force: f64,
}

impl Adhesion {
    /// Adds the normal force pair f (repulsive positive) along `n`: -f n on
    /// grain i, f n on its partner.
    fn apply_normal_pair(&mut self, i: GrainId, partner: Partner, n: Vector, f: f64) {
        match partner {
            Partner::Grain(j) => {
                face::sub_force(&mut self.forces[i as usize], n * f);
                face::add_force(&mut self.forces[j as usize], n * f);
            }
            Partner::Surface(s) => self.surface_normal_pair(i, s, n, f),
        }
    }

    /// Books the stored energies and the dissipation of one evaluation
    /// ([`dissipation`]; `power` of a force jump).
    #[inline]
    pub(super) fn book(
        &mut self,
        o: &face::Output,
        stored: &mut Stored,
        power: impl Fn(&face::Jump) -> f64,
    ) {
        add_stored(stored, energies(o));
        self.add_dissipated(dissipation(o, 0.5 * self.clock.dt_prev, power));
    }
}

impl LastEval {
    /// Keeps what the evaluation `o` at `distance` leaves for the next one.
    #[inline]
    pub(super) fn record(&mut self, o: &face::Output, distance: f64) {
        self.force = o.normal_force;
        self.root = o.radius_root;
        self.distance = distance;
        self.energy = o.normal_energy;
    }

    /// The work the breaking correction takes back: the last step carried
    /// the contact beyond the break overlap under the JKR force F of the last
    /// evaluation, of which the kinetic estimate holds the leapfrog's half
    /// F (d_now - d_last) / 2, while the ledger swaps U_n(last) for
    /// U_n(break) booked as dissipated.
    pub(super) fn break_excess(&self, model: &PairModel, distance_now: f64) -> f64 {
        let jkr = model.jkr;
        let u_break = jkr.pull_off_force
            * jkr.critical_displacement
            * crate::contact::normal::energy_ratio(model.break_radius_ratio);
        0.5 * self.force * (distance_now - self.distance) + (u_break - self.energy)
    }

    /// The work the making correction supplies: the contact was made
    /// (delta = 0) during the last step `dt_prev`, so the attraction over
    /// [0, delta] did no work, and the ledger now holds U_n(delta) and the
    /// force's term (dt_prev / 2) F v_n of the kinetic estimate, v_n =
    /// `normal_speed` now.
    pub(super) fn make_work(&self, dt_prev: f64, normal_speed: f64) -> f64 {
        -self.energy - 0.5 * dt_prev * self.force * normal_speed
    }
}
