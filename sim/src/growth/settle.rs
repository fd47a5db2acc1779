//! The end of an impact ([`coag_scene::growth`], steps 3 and 5): stepping
//! until the impact is over (settled, separating or out of time), and the
//! numerical cooling of the aggregate kept, with the removal of its rigid
//! motion.

use super::{bonded_pairs, P};
use crate::face;
use crate::plugin::GrainId;
use crate::rapier::prelude::Vector;
use crate::world::{GrainState, Ledger, SimError, Simulation};
use coag_scene::aggregate::distance;
use coag_scene::aggregate::space::{dot, sub};
use coag_scene::growth::space::RigidPart;
use coag_scene::growth::{Cooling, GrowthPoint};
use coag_scene::outcome::{Finish, Settle};
use coag_scene::run::fragments;
use std::collections::HashSet;

/// How an impact ended ([`settle_impact`]).
pub(super) struct Settling {
    pub(super) finish: Finish,
    /// Simulated time (s) and steps.
    pub(super) duration: f64,
    pub(super) steps: u64,
    /// [`coag_scene::growth::ImpactRecord::ledger_error`].
    pub(super) ledger_error: f64,
}

/// Steps until the impact is over ([`coag_scene::growth`], step 3), from a
/// ledger based where the grain was added; `reference` (erg) is the
/// collision energy plus F_c delta_c of the first contact.
pub(super) fn settle_impact(
    sim: &mut Simulation,
    settle: &Settle,
    present: &[GrainId],
    reference: f64,
) -> Result<Settling, SimError> {
    let t0 = sim.time();
    let s0 = sim.steps();
    let made0 = sim.adhesion.contacts_made();
    let window = settle
        .window
        .unwrap_or_else(|| 50.0 * sim.adhesion.shortest_period().unwrap_or(0.0) * sim.units().time);
    // the time, the dissipated energy (of the ledger `l`, read once per check)
    // and the contacts made and broken so far
    let mark = |sim: &Simulation, l: &Ledger| {
        (
            sim.time(),
            l.dissipated.total(),
            sim.adhesion.contacts_made(),
            sim.adhesion.broken_contacts().len(),
        )
    };
    let mut start = mark(sim, &sim.ledger());
    let check_every = 200;
    let mut ledger_error: f64 = 0.0;
    let finish = loop {
        sim.step_n(check_every)?;
        let l = sim.ledger();
        ledger_error = ledger_error.max((l.initial_total - l.total).abs() / reference);
        let t = sim.time() - t0;
        if t >= settle.max_duration {
            break Finish::TimeLimit;
        }
        let touched = sim.adhesion.contacts_made() > made0;
        if t < settle.min_duration || !touched {
            start = mark(sim, &l);
            continue;
        }
        if sim.time() - start.0 >= window {
            let now = mark(sim, &l);
            let changed = now.2 != start.2 || now.3 != start.3;
            // a bounce is reported as such even if it dissipates nothing more
            if !changed && separating(sim, present) {
                break Finish::Separating;
            }
            if !changed && now.1 - start.1 < settle.dissipation_fraction * reference {
                break Finish::Settled;
            }
            start = now;
        }
    };
    Ok(Settling {
        finish,
        duration: sim.time() - t0,
        steps: sim.steps() - s0,
        ledger_error,
    })
}

/// At least two fragments among `present`, and every fragment but the
/// largest is out of reach of it (no grain within 1.05 (r_i + r_j)) and
/// receding from it.
fn separating(sim: &Simulation, present: &[GrainId]) -> bool {
    let set: HashSet<GrainId> = present.iter().copied().collect();
    let pairs = bonded_pairs(sim).filter(|(i, j)| set.contains(i) && set.contains(j));
    let frags: Vec<Vec<GrainId>> = fragments(sim.adhesion.grains().len(), pairs)
        .into_iter()
        .filter(|f| set.contains(&f[0]))
        .collect();
    if frags.len() < 2 {
        return false;
    }
    let state = |g: GrainId| sim.grain_state(g);
    let com = |f: &[GrainId]| {
        let parts = f.iter().map(|&g| {
            let s = state(g);
            (s.mass, s.position, s.velocity)
        });
        mass_centre_motion(parts)
    };
    let main = &frags[0];
    let (xm, vm) = com(main);
    let main_states: Vec<GrainState> = main.iter().map(|&g| state(g)).collect();
    frags[1..].iter().all(|f| {
        let (x, v) = com(f);
        if dot(sub(x, xm), sub(v, vm)) <= 0.0 {
            return false;
        }
        f.iter().all(|&g| {
            let s = state(g);
            main_states
                .iter()
                .all(|m| distance(s.position, m.position) >= 1.05 * (s.radius + m.radius))
        })
    })
}

/// Numerical cooling ([`coag_scene::growth`], step 5). Returns the steps taken and the
/// energy removed (erg).
pub(super) fn cool(
    sim: &mut Simulation,
    members: &[GrainId],
    cooling: &Cooling,
) -> Result<(u64, f64), SimError> {
    if !cooling.enabled {
        return Ok((0, 0.0));
    }
    let e_unit = sim.units().energy();
    let energy = |sim: &Simulation| {
        let (lin, rot) = sim.adhesion.kinetic_energy(&sim.world.bodies);
        (lin + rot, sim.adhesion.stored().total())
    };
    let dissipated0 = sim.adhesion.dissipated().total();
    let (k0, u0) = energy(sim);
    remove_rigid_motion(sim, members);
    // F_c delta_c of two of the smallest grains present (model units)
    let r_min = members
        .iter()
        .map(|&g| sim.adhesion.grains()[g as usize].radius)
        .fold(f64::INFINITY, f64::min);
    let jkr = sim.adhesion.pair_model(0, r_min, 0, r_min).jkr;
    let threshold = cooling.kinetic_fraction * jkr.pull_off_force * jkr.critical_displacement;
    let t0 = sim.time();
    let s0 = sim.steps();
    loop {
        let (k, _) = energy(sim);
        if k < threshold || sim.time() - t0 >= cooling.max_duration {
            break;
        }
        for _ in 0..cooling.check_every {
            sim.step()?;
            quench(sim, members);
        }
    }
    // what is left is below the threshold: stop it
    for &g in members {
        let body = sim.adhesion.grains()[g as usize].body;
        let b = &mut sim.world.bodies[body];
        b.set_linvel(Vector::ZERO, false);
        b.set_angvel(face::spin(Default::default()), false);
    }
    let (k1, u1) = energy(sim);
    let dissipated = sim.adhesion.dissipated().total() - dissipated0;
    Ok((sim.steps() - s0, (k0 + u0 - k1 - u1 - dissipated) * e_unit))
}

/// Stops every grain moving against its force, and every spin against its torque.
fn quench(sim: &mut Simulation, members: &[GrainId]) {
    for &g in members {
        let body = sim.adhesion.grains()[g as usize].body;
        let f = sim.adhesion.force(g);
        let b = &mut sim.world.bodies[body];
        if face::force(&f).dot(b.linvel()) < 0.0 {
            b.set_linvel(Vector::ZERO, false);
        }
        if face::spin_dot(b.angvel(), face::torque(&f)) < 0.0 {
            b.set_angvel(face::spin(Default::default()), false);
        }
    }
}

/// The mass centre and its velocity of (mass, position, velocity) triples.
fn mass_centre_motion(parts: impl Iterator<Item = (f64, P, P)>) -> (P, P) {
    let (mut m, mut x, mut p) = (0.0, P::default(), P::default());
    for (mass, t, v) in parts {
        m += mass;
        for k in 0..face::DIM {
            x[k] += mass * t[k];
            p[k] += mass * v[k];
        }
    }
    (x.map(|c| c / m), p.map(|c| c / m))
}

/// Subtracts the centre-of-mass velocity and the rigid rotation of
/// `members`: the spin w = I^-1 L of their angular momentum L about their
/// mass centre and their inertia I about it ([`GrowthPoint::rigid_spin`]:
/// 2D the polar moment, 3D the tensor). A rigid motion is removed whole.
pub fn remove_rigid_motion(sim: &mut Simulation, members: &[GrainId]) {
    let motion = |g: GrainId| {
        let gr = &sim.adhesion.grains()[g as usize];
        let b = &sim.world.bodies[gr.body];
        let (t, v) = (face::coords(b.translation()), face::coords(b.linvel()));
        (gr.mass, gr.inertia, t, v, face::spin_coords(b.angvel()))
    };
    let motions: Vec<RigidPart<P>> = members.iter().map(|&g| motion(g)).collect();
    let (xc, vc) = mass_centre_motion(motions.iter().map(|&(m, _, t, v, _)| (m, t, v)));
    let parts: Vec<RigidPart<P>> = motions
        .iter()
        .map(|&(m, i, t, v, w)| (m, i, sub(t, xc), sub(v, vc), w))
        .collect();
    let w = P::rigid_spin(&parts);
    for (&g, &(_, _, r, dv, spin)) in members.iter().zip(&parts) {
        let body = sim.adhesion.grains()[g as usize].body;
        let b = &mut sim.world.bodies[body];
        b.set_linvel(face::vector(sub(dv, P::spin_velocity(w, r))), false);
        b.set_angvel(face::spin(spin) - face::spin(w), false);
    }
}
