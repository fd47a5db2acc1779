//! The energy ledger: dissipated, stored and kinetic energy.

use super::rapier::prelude::*;
use super::{face, Adhesion};
use crate::face::Wide;
use crate::face::{AngVector, Vector};

pub use crate::energy::{Dissipated, Kinetic, Ledger, Stored};

/// The ledger's accounts: what the contacts store now, what they have
/// dissipated by channel, the work the event corrections of the last
/// evaluation do over the coming step (which the kinetic estimate holds in
/// advance), and the initial totals the error is counted from.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Accounts {
    pub(super) stored: Stored,
    pub(super) dissipated: Dissipated,
    pub(super) correction_work: f64,
    pub(super) initial_total: f64,
    pub(super) initial_kinetic: f64,
    /// Whether the initial totals were taken ([`Adhesion::rebase_ledger`]).
    pub(super) based: bool,
}

impl Adhesion {
    /// The kinetic energy of the grains at the last force evaluation (see
    /// [`Kinetic`]), computed when asked from the velocities and forces of
    /// that evaluation, and gravity.
    pub fn kinetic(&self) -> Kinetic {
        let (dt_prev, dt_next) = (self.clock.dt_prev, self.clock.dt_next);
        let gravity = self.gravity != Vector::ZERO;
        let mut kin = Kinetic::default();
        for ((g, f), s) in self.grains.iter().zip(&self.forces).zip(&self.scratch) {
            if !g.alive {
                continue;
            }
            let mut force = face::force(f);
            if gravity {
                force += self.gravity * g.mass;
            }
            let (lin, rot) = leapfrog_kinetic(
                (g.mass, g.inertia),
                (s.vel, s.spin),
                (force, face::torque(f)),
                dt_prev,
                dt_next,
            );
            kin.translational += lin;
            kin.rotational += rot;
        }
        kin.translational += self.ledger.correction_work;
        kin
    }

    /// Gravitational potential energy -sum m g.x of the grains and the
    /// dynamic surfaces at the last force evaluation (model units; 0 at the
    /// origin; 0 without gravity).
    pub fn potential(&self) -> f64 {
        if self.gravity == Vector::ZERO {
            return 0.0;
        }
        let g = self.gravity;
        let mut u = 0.0;
        for (gr, s) in self.grains.iter().zip(&self.scratch) {
            if gr.alive {
                u -= gr.mass * g.dot(s.pos);
            }
        }
        self.surfaces_potential(u)
    }

    /// Kinetic energy (translational, rotational) of all grains (model units).
    pub fn kinetic_energy(&self, bodies: &RigidBodySet) -> (f64, f64) {
        let mut lin = 0.0;
        let mut rot = 0.0;
        for g in self.grains.iter().filter(|g| g.alive) {
            let b = &bodies[g.body];
            let (v, w) = (b.linvel().wide(), b.angvel().wide());
            lin += 0.5 * g.mass * v.length_squared();
            rot += 0.5 * g.inertia * face::spin_dot(w, w);
        }
        (lin, rot)
    }

    /// [`Adhesion::kinetic_energy`] of the plugin's record of the grains'
    /// state when the bodies lag behind it (after
    /// [`Adhesion::advance_state`], before [`Adhesion::sync_bodies`]), else
    /// of the bodies. The same value in an f64 world.
    pub fn current_kinetic_energy(&self, bodies: &RigidBodySet) -> (f64, f64) {
        if !matches!(self.sync, super::integrate::Sync::Record { .. }) {
            return self.kinetic_energy(bodies);
        }
        let mut lin = 0.0;
        let mut rot = 0.0;
        for (g, s) in self.grains.iter().zip(&self.scratch) {
            if g.alive {
                lin += 0.5 * g.mass * s.vel.length_squared();
                rot += 0.5 * g.inertia * face::spin_dot(s.spin, s.spin);
            }
        }
        (lin, rot)
    }
}

impl Adhesion {
    /// The total of the ledger (world units): kinetic + stored + dissipated,
    /// plus the potential and the surfaces' kinetic energy when not zero.
    pub fn total_energy(&self) -> f64 {
        self.total_with(&self.kinetic(), self.surroundings_energy())
    }

    /// [`Adhesion::total_energy`] from the grains' kinetic energy `k` and
    /// the surroundings' `(potential, kinetic)`, computed once by the caller.
    fn total_with(&self, k: &Kinetic, (pot, ks): (f64, f64)) -> f64 {
        let mut total = k.translational
            + k.rotational
            + self.ledger.stored.total()
            + self.ledger.dissipated.total();
        if pot != 0.0 || ks != 0.0 {
            total += pot + ks;
        }
        total
    }

    /// The gravitational potential energy and the kinetic energy of the
    /// dynamic surfaces at the last force evaluation (world units).
    fn surroundings_energy(&self) -> (f64, f64) {
        let k = self.surfaces_kinetic();
        (self.potential(), k.translational + k.rotational)
    }

    /// Makes the state of the last force evaluation the ledger's initial
    /// state, from which [`Adhesion::ledger`] counts its error. The first
    /// [`Adhesion::apply_forces`] does it; call it again after adding
    /// energy (a grain thrown in) to count from there.
    pub fn rebase_ledger(&mut self) {
        let k = self.kinetic();
        self.ledger.initial_total = self.total_with(&k, self.surroundings_energy());
        self.ledger.initial_kinetic = k.translational + k.rotational;
        self.ledger.based = true;
    }

    /// The energy ledger at the last force evaluation (world units): the
    /// kinetic energy (the leapfrog estimate, see [`Kinetic`]), the stored
    /// energy by spring, the dissipation by channel, the potential and the
    /// surfaces' kinetic energy, their total, and the error (initial total
    /// - total) / initial kinetic energy since [`Adhesion::rebase_ledger`].
    pub fn ledger(&self) -> Ledger {
        self.ledger_in(1.0, 1.0)
    }

    /// [`Adhesion::ledger`] with energies in units of `energy` and the time in
    /// units of `time` (of the plugin's units).
    pub fn ledger_in(&self, energy: f64, time: f64) -> Ledger {
        let e = energy;
        let k = self.kinetic();
        let stored = self.ledger.stored.map(|x| x * e);
        let dissipated = self.ledger.dissipated.map(|x| x * e);
        let (pot, ks) = self.surroundings_energy();
        let total = self.total_with(&k, (pot, ks)) * e;
        let initial_total = self.ledger.initial_total * e;
        let initial_kinetic = self.ledger.initial_kinetic * e;
        Ledger {
            time: self.clock.time * time,
            kinetic_translational: k.translational * e,
            kinetic_rotational: k.rotational * e,
            stored,
            dissipated,
            potential: pot * e,
            kinetic_surfaces: ks * e,
            initial_total,
            initial_kinetic,
            total,
            relative_error: if initial_kinetic > 0.0 {
                (initial_total - total) / initial_kinetic
            } else {
                0.0
            },
        }
    }
}

/// The leapfrog kinetic estimate (translational, rotational) of one body of
/// mass and inertia `(m, inertia)` with velocity and spin `(vel, spin)`
/// under force and torque `(f, t)`: 1/2 m v_n . v_(n+1) for equal steps,
/// else the estimate of [`Adhesion::apply_forces_between`].
#[inline]
pub(super) fn leapfrog_kinetic(
    (m, inertia): (f64, f64),
    (vel, spin): (Vector, AngVector),
    (f, t): (Vector, AngVector),
    dt_prev: f64,
    dt_next: f64,
) -> (f64, f64) {
    if dt_prev == dt_next {
        // 1/2 m v_n . v_(n+1), v_(n+1) = v_n + F dt / m
        let dt_half = 0.5 * dt_next;
        (
            0.5 * m * vel.length_squared() + dt_half * vel.dot(f),
            face::spin_dot(0.5 * inertia * spin, spin) + face::spin_dot(dt_half * spin, t),
        )
    } else {
        let h = 0.5 * dt_prev;
        let (a, aw) = (f / m, t / inertia);
        let (v, w) = (vel + a * h, spin + aw * h);
        let c = 0.125 * dt_prev * dt_next;
        (
            0.5 * m * v.length_squared() - c * m * a.length_squared(),
            face::spin_dot(0.5 * inertia * w, w) - face::spin_dot(c * inertia * aw, aw),
        )
    }
}
