//! The force evaluation's entry points: the contact forces of a step,
//! checked and handed to rapier's bodies or kept for [`Adhesion::advance`].

use super::face;
use super::guard::Phase;
use super::rapier::prelude::*;
use super::{Adhesion, GrainId, StepError};
use crate::face::Narrow;

impl Adhesion {
    /// Computes every contact force and torque from the current poses and
    /// hands them to the bodies (see [`Adhesion::push_forces`]). Makes
    /// contacts for narrow-phase pairs that touch (delta >= 0) and breaks
    /// those pulled beyond the break overlap, booking their stored energy.
    /// Call before every `step`, with the step's `dt`.
    ///
    /// A non-finite force or torque stops here with an error naming the
    /// grain (rapier would otherwise quietly disable the body); so does a
    /// grain touching a non-grain collider that is not a registered surface.
    pub fn apply_forces(
        &mut self,
        bodies: &mut RigidBodySet,
        narrow_phase: &NarrowPhase,
        dt: f64,
    ) -> Result<(), StepError> {
        self.apply_forces_between(bodies, narrow_phase, dt, dt)
    }

    /// [`Adhesion::apply_forces`] for a changing step: `dt_prev` is the step
    /// that led to the current state (0 for a velocity-Verlet start, where the
    /// given velocities are those at t = 0), `dt_next` the coming one. The
    /// variable-step leapfrog kicks the velocities by F (dt_prev + dt_next)/2
    /// while rapier drifts by dt_next, so the impulse handed to rapier is
    /// F (dt_prev + dt_next) / 2; the kinetic estimate is
    /// 1/2 m |v_n|^2 - m |a|^2 dt_prev dt_next / 8 with the synchronized
    /// velocity v_n = v + a dt_prev / 2, which is 1/2 m v_(n-1/2) . v_(n+1/2)
    /// when the steps are equal. With equal steps this is exactly
    /// [`Adhesion::apply_forces`].
    pub fn apply_forces_between(
        &mut self,
        bodies: &mut RigidBodySet,
        narrow_phase: &NarrowPhase,
        dt_prev: f64,
        dt_next: f64,
    ) -> Result<(), StepError> {
        self.guard_apply(bodies, dt_next)?;
        self.positions
            .advance(bodies, &self.grains, &self.surfaces, self.clock.user_dt);
        self.compute_forces(bodies, narrow_phase, dt_prev, dt_next)?;
        if !self.ledger.based {
            self.rebase_ledger();
        }
        self.push_forces(bodies);
        Ok(())
    }

    /// [`Adhesion::apply_forces_between`] without handing the forces to the
    /// bodies: [`Adhesion::push_forces`] does that, right before the step.
    pub fn compute_forces(
        &mut self,
        bodies: &RigidBodySet,
        narrow_phase: &NarrowPhase,
        dt_prev: f64,
        dt_next: f64,
    ) -> Result<(), StepError> {
        self.gather(bodies);
        if !self.surfaces.is_empty() {
            self.gather_surfaces(bodies);
        }
        let kick = self.evaluate_contacts(dt_prev, dt_next);
        let mut stored = self.ledger.stored;
        self.evaluate_walls(kick, &mut stored);
        for pair in narrow_phase.contact_pairs() {
            let Some((a, b)) = self.by_collider.grains_of(pair) else {
                continue;
            };
            if self.touching(a, b) && !self.is_bonded(a, b) {
                self.make_contact(a, b, kick, &mut stored);
            }
        }
        let walls = self.make_walls_from(narrow_phase, kick, &mut stored);
        self.ledger.stored = stored;
        walls?;
        self.apply_event_corrections(dt_prev, dt_next, kick);
        self.finish_forces(dt_prev, dt_next)?;
        self.clock.phase = Phase::Computed;
        Ok(())
    }

    /// Hands the forces of the last [`Adhesion::compute_forces`] to rapier's
    /// bodies as impulses over the coming step: F dt on every grain (kicked
    /// by the variable-step scaling), and the reaction on every dynamic
    /// surface touched. Impulses change the velocities at once and leave the
    /// bodies' user forces alone: a force the user adds to a grain or a
    /// surface acts on top of the contacts, and rapier still applies gravity.
    /// Does nothing if the forces were already handed over.
    pub fn push_forces(&mut self, bodies: &mut RigidBodySet) {
        if self.clock.phase != Phase::Computed {
            return;
        }
        self.clock.phase = Phase::Stepping;
        let h = self.clock.kick_scale * self.clock.dt_next;
        for (g, f) in self.grains.iter().zip(&self.forces) {
            if !g.alive {
                continue;
            }
            let b = &mut bodies[g.body];
            b.apply_impulse((face::force(f) * h).narrow(), false);
            b.apply_torque_impulse((face::torque(f) * h).narrow(), false);
        }
        self.push_surface_forces(bodies, h);
    }

    /// [`Adhesion::apply_forces_between`] with the neighbour list of
    /// [`Adhesion::use_neighbour_list`] as the source of new contacts, which
    /// must be up to date ([`Adhesion::neighbours_stale`] false). The forces
    /// stay with the plugin for [`Adhesion::advance`]; rapier's bodies do
    /// not get them.
    pub fn apply_forces_listed(
        &mut self,
        bodies: &RigidBodySet,
        dt_prev: f64,
        dt_next: f64,
    ) -> Result<(), StepError> {
        if self.sync.fresh() {
            self.sync = self.sync.evaluated();
        } else {
            self.gather(bodies);
        }
        if !self.surfaces.is_empty() {
            self.gather_surfaces(bodies);
        }
        let kick = self.evaluate_contacts(dt_prev, dt_next);
        let mut stored = self.ledger.stored;
        self.evaluate_walls(kick, &mut stored);
        if let Some(mut nb) = self.neighbours.take() {
            let mut k = 0;
            if !self.any_touching(&nb.pairs) {
                // none made: the loop below would only look
                k = nb.pairs.len();
            }
            while k < nb.pairs.len() {
                let (a, b) = nb.pairs[k];
                if self.touching(a, b) {
                    nb.pairs.swap_remove(k);
                    self.make_contact(a, b, kick, &mut stored);
                } else {
                    k += 1;
                }
            }
            let mut k = 0;
            while k < nb.walls.len() {
                let (g, s) = nb.walls[k];
                if self.make_wall(g, s, kick, &mut stored) {
                    nb.walls.swap_remove(k);
                } else {
                    k += 1;
                }
            }
            self.neighbours = Some(nb);
        }
        self.ledger.stored = stored;
        self.apply_event_corrections(dt_prev, dt_next, kick);
        self.finish_forces(dt_prev, dt_next)
    }

    /// Force and torque on grain `id` from the last force evaluation (model
    /// units; without the variable-step kick scaling).
    pub fn force(&self, id: GrainId) -> face::Wrench {
        self.forces.get(id as usize).copied().unwrap_or_default()
    }

    /// Non-finite check and the kick scaling of the forces just computed.
    fn finish_forces(&mut self, dt_prev: f64, dt_next: f64) -> Result<(), StepError> {
        let equal = dt_prev == dt_next;
        // kick scaling of a changing step (exactly 1 for equal steps: not applied)
        let scale = if equal {
            1.0
        } else {
            (dt_prev + dt_next) / (2.0 * dt_next)
        };
        self.clock.kick_scale = scale;
        self.clock.dt_next = dt_next;
        if !self.forces_finite() {
            for (id, (g, f)) in self.grains.iter().zip(&self.forces).enumerate() {
                let (force_ok, torque_ok) = face::wrench_finite(f);
                if g.alive && !(force_ok && torque_ok) {
                    return Err(StepError::NonFinite {
                        grain: id as GrainId,
                        tag: g.tag,
                        time: self.clock.time,
                        what: if torque_ok {
                            "contact force"
                        } else {
                            "contact torque"
                        },
                        seconds: None,
                    });
                }
            }
        }
        Ok(())
    }
}

impl Adhesion {
    /// Whether every grain's force and torque are finite, with the grains
    /// split among the threads if many. A removed grain's is zero, so
    /// checking it too changes no answer, and spares reading the grains.
    fn forces_finite(&self) -> bool {
        // no early exit: the loop goes in vector instructions
        let finite = |fs: &[face::Wrench]| {
            !fs.iter()
                .flatten()
                .fold(false, |bad, x| bad | !x.is_finite())
        };
        if crate::parallel::in_parallel(self.forces.len()) {
            use rayon::prelude::*;
            let chunk = crate::parallel::chunk(self.forces.len());
            return self.forces.par_chunks(chunk).all(finite);
        }
        finite(&self.forces)
    }

    /// Whether a listed unbonded pair may touch: with many, looked for with
    /// the pairs split among the threads; else true (the serial loop looks).
    fn any_touching(&self, pairs: &[(GrainId, GrainId)]) -> bool {
        use rayon::prelude::*;
        !crate::parallel::in_parallel(pairs.len())
            || pairs.par_iter().any(|&(a, b)| self.touching(a, b))
    }
}
