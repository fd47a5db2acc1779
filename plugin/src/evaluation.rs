//! One grain pair's evaluation by the pair kernel, apart from its sums:
//! [`PairCtx`] reads the gathered state and the models and gives a
//! [`PairEval`] (the contact's forces, stored energies and dissipation),
//! keeping the contact's record and pointers; [`Adhesion::apply_pair`]
//! adds it to the grains and the ledger. The step adds the evaluations in
//! the contacts' order whether they were made one by one or in parallel
//! ([`crate::parallel`]), so the sums have the same bits.

use super::integrate::BodyState;
use super::{c_dist, face, Adhesion, Contact, Dissipated, Stored};
use crate::contact::PairModel;
use crate::face::{AngVector, Vector};
use crate::kernel::{Kernel, Pair, PairGeometry};

/// What a grain pair's evaluation gives its grains and the ledger.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct PairEval {
    /// Force on j (the force on i is its opposite), torques on i and j.
    pub(super) force: Vector,
    pub(super) torque_i: AngVector,
    pub(super) torque_j: AngVector,
    /// Stored energies: normal, rolling, sliding, twisting.
    pub(super) stored: [f64; 4],
    /// Energies dissipated (rolling, sliding, damping, twisting), to be
    /// booked ([`dissipation`]); `None`: nothing to book (a batch lane
    /// without slip).
    pub(super) dissipated: Option<[f64; 4]>,
}

/// What the evaluation of a grain pair reads: the gathered state of the
/// grains and the pair models.
#[derive(Clone, Copy)]
pub(super) struct PairCtx<'a> {
    pub(super) scratch: &'a [BodyState],
    pub(super) models: &'a [PairModel],
    /// The interval of the damping dissipation (the kick).
    pub(super) dt: f64,
    /// Half the last step (a slip's shadow energy, [`dissipation`]).
    pub(super) half_prev: f64,
}

impl PairCtx<'_> {
    /// Where contact `c`'s grains meet.
    #[inline]
    pub(super) fn geometry(&self, c: &Contact) -> PairGeometry {
        let (si, sj) = (&self.scratch[c.i as usize], &self.scratch[c.j as usize]);
        PairGeometry {
            rel: sj.pos - si.pos,
            vrel: sj.vel - si.vel,
            rot: [si.rot, sj.rot],
        }
    }

    /// Contact `c` evaluated with its pointers `ptr` (`None`: no
    /// tangential springs), its record kept for the next evaluation;
    /// `None` if it broke.
    #[inline]
    pub(super) fn evaluate(
        &self,
        c: &mut Contact,
        ptr: Option<&mut face::Ptrs>,
    ) -> Option<PairEval> {
        let g = self.geometry(c);
        let model = &self.models[c.model as usize];
        let o = Pair::evaluate(model, &g, ptr, self.dt, c.last.root)?;
        c.last.record(&o, c_dist(g.rel));
        Some(self.output(c, &o, g.vrel))
    }

    /// What output `o` of contact `c` (relative velocity `vrel`) gives.
    #[inline(always)]
    pub(super) fn output(&self, c: &Contact, o: &face::Output, vrel: Vector) -> PairEval {
        let (wi, wj) = (
            self.scratch[c.i as usize].spin,
            self.scratch[c.j as usize].spin,
        );
        PairEval {
            force: face::force_j(o),
            torque_i: o.torque_i,
            torque_j: o.torque_j,
            stored: energies(o),
            dissipated: Some(dissipation(o, self.half_prev, |j| {
                face::power(j, vrel, wi, wj)
            })),
        }
    }
}

/// The stored energies of an output: normal, rolling, sliding, twisting.
#[inline(always)]
pub(super) fn energies(o: &face::Output) -> [f64; 4] {
    [
        o.normal_energy,
        o.rolling_energy,
        o.sliding_energy,
        o.twisting_energy,
    ]
}

/// The energies an evaluation dissipated (rolling, sliding, damping,
/// twisting). A slip found now happened during the last step, over which
/// the forces were held constant: the energy it took out of the motion is
/// the stored energy it released minus half its force jump's `power` times
/// the step dt_prev (`half_prev` = dt_prev / 2; the slip's offset of the
/// shadow energy that the kinetic estimate carries).
#[inline(always)]
pub(super) fn dissipation(
    o: &face::Output,
    half_prev: f64,
    power: impl Fn(&face::Jump) -> f64,
) -> [f64; 4] {
    let shadow = |jump: &Option<face::Jump>| jump.as_ref().map_or(0.0, |j| half_prev * power(j));
    [
        o.rolling_dissipated - shadow(&o.rolling_slip_jump),
        o.sliding_dissipated - shadow(&o.sliding_slip_jump),
        o.damping_dissipated,
        o.twisting_dissipated - shadow(&o.twisting_slip_jump),
    ]
}

impl Adhesion {
    /// What the evaluation of grain pairs reads, for the kick interval `dt`.
    #[inline]
    pub(super) fn pair_ctx(&self, dt: f64) -> PairCtx<'_> {
        PairCtx {
            scratch: &self.scratch,
            models: &self.models,
            dt,
            half_prev: 0.5 * self.clock.dt_prev,
        }
    }

    /// Adds contact `c`'s evaluation `e` to its grains, `stored` and the
    /// ledger.
    #[inline(always)]
    pub(super) fn apply_pair(&mut self, c: &Contact, e: &PairEval, stored: &mut Stored) {
        add_pair(&mut self.forces, &mut self.ledger.dissipated, c, e, stored);
    }

    /// Books the dissipation `d` of [`dissipation`] (twisting only in 3D).
    #[inline(always)]
    pub(super) fn add_dissipated(&mut self, d: [f64; 4]) {
        add_dissipated(&mut self.ledger.dissipated, d);
    }
}

/// Adds contact `c`'s evaluation `e` to its grains' `forces`, `stored` and
/// the account `dissipated` ([`Adhesion::apply_pair`] on borrowed parts).
#[inline(always)]
pub(super) fn add_pair(
    forces: &mut [face::Wrench],
    dissipated: &mut Dissipated,
    c: &Contact,
    e: &PairEval,
    stored: &mut Stored,
) {
    face::sub_add(&mut forces[c.i as usize], e.force, e.torque_i);
    face::add(&mut forces[c.j as usize], e.force, e.torque_j);
    add_stored(stored, e.stored);
    if let Some(d) = e.dissipated {
        add_dissipated(dissipated, d);
    }
}

/// Books the dissipation of [`dissipation`] in `d` (twisting only in 3D).
#[inline(always)]
pub(super) fn add_dissipated(d: &mut Dissipated, [rolling, sliding, damping, twisting]: [f64; 4]) {
    d.rolling += rolling;
    d.sliding += sliding;
    d.damping += damping;
    if face::DIM == 3 {
        d.twisting += twisting;
    }
}

/// Adds one evaluation's stored energies (normal, rolling, sliding,
/// twisting; the last only in 3D) to `stored`.
#[inline(always)]
pub(super) fn add_stored(stored: &mut Stored, [normal, rolling, sliding, twisting]: [f64; 4]) {
    stored.normal += normal;
    stored.rolling += rolling;
    stored.sliding += sliding;
    if face::DIM == 3 {
        stored.twisting += twisting;
    }
}
