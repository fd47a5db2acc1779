//! What the time step and the prediction distance follow: the shortest
//! contact period, the smallest critical displacement, the fastest speeds
//! and the largest pull-off gap; and the damping time that settles a
//! contact.

use super::clock::Watch;
use super::integrate::BodyState;
use super::rapier::prelude::*;
use super::{c_dist, face, Adhesion, GrainId};
use crate::contact::{damping, PairModel};
use crate::face::Vector;
use crate::face::Wide;
use crate::kernel::PairGeometry;
use crate::material::ContactMaterial;
use std::collections::HashMap;

impl Adhesion {
    /// The shortest oscillation period of the contacts that can occur between
    /// the grains present (normal, rolling and sliding modes of single
    /// contacts at a = a0), model units.
    ///
    /// Normal: omega^2 = k_n (1/m_i + 1/m_j), k_n = dF/ddelta at delta0 (about
    /// 0.99 F_c/delta_c); rolling: omega^2 = k_r R^2 (1/I_i + 1/I_j); sliding:
    /// omega^2 = k_s (1/m_i + 1/m_j + R_i^2/I_i + R_j^2/I_j). Pairs examined:
    /// for every material, its smallest grain against the smallest and the
    /// largest grain of every material (the stiffest contacts are those of
    /// the smallest grains), and every extreme grain on every surface
    /// material present, the surface taken as of infinite mass (a light
    /// dynamic surface of mass M shortens the normal period by the factor
    /// (1 + m/M)^(-1/2), not followed).
    pub fn shortest_period(&self) -> Option<f64> {
        let classes = self.extreme_classes();
        let mut tmin = f64::INFINITY;
        for &(mi, ri) in classes
            .iter()
            .filter(|c| c.2)
            .map(|(m, r, _)| (m, r))
            .collect::<Vec<_>>()
            .iter()
        {
            for &(mj, rj, _) in &classes {
                let model = self.pair_model(*mi, *ri, mj, rj);
                let rho_i = self.materials[*mi as usize].density / self.units.density();
                let rho_j = self.materials[mj as usize].density / self.units.density();
                let m_i = 4.0 / 3.0 * std::f64::consts::PI * ri.powi(3) * rho_i;
                let m_j = 4.0 / 3.0 * std::f64::consts::PI * rj.powi(3) * rho_j;
                let (i_i, i_j) = (0.4 * m_i * ri * ri, 0.4 * m_j * rj * rj);
                tmin = tmin.min(model_period(&model, m_i, m_j, i_i, i_j));
            }
        }
        for (model, m_i, i_i) in self.flat_classes() {
            // the surface as a body of infinite mass and inertia
            let mut flat = model;
            flat.radius_j = 0.0;
            tmin = tmin.min(model_period(&flat, m_i, f64::INFINITY, i_i, f64::INFINITY));
        }
        tmin.is_finite().then_some(tmin)
    }

    /// (material, radius, is-smallest-of-its-material) of the extreme grains.
    pub(super) fn extreme_classes(&self) -> Vec<(u32, f64, bool)> {
        let mut ext: HashMap<u32, (f64, f64)> = HashMap::new();
        for g in self.grains.iter().filter(|g| g.alive) {
            let e = ext.entry(g.material).or_insert((g.radius, g.radius));
            e.0 = e.0.min(g.radius);
            e.1 = e.1.max(g.radius);
        }
        let mut v: Vec<(u32, f64, bool)> = Vec::new();
        let mut keys: Vec<_> = ext.keys().copied().collect();
        keys.sort_unstable();
        for m in keys {
            let (lo, hi) = ext[&m];
            v.push((m, lo, true));
            if hi != lo {
                v.push((m, hi, false));
            }
        }
        v
    }

    /// The smallest critical displacement delta_c among the pairs examined by
    /// [`Adhesion::shortest_period`] (model units).
    pub fn smallest_critical_displacement(&self) -> Option<f64> {
        let classes = self.extreme_classes();
        let mut dmin = f64::INFINITY;
        for &(mi, ri, _) in classes.iter().filter(|c| c.2) {
            for &(mj, rj, _) in &classes {
                dmin = dmin.min(self.pair_model(mi, ri, mj, rj).jkr.critical_displacement);
            }
        }
        for (model, _, _) in self.flat_classes() {
            dmin = dmin.min(model.jkr.critical_displacement);
        }
        dmin.is_finite().then_some(dmin)
    }

    /// The fastest normal speed |v_n| of a bonded contact and the fastest
    /// approach speed of a narrow-phase pair not bonded (model units): what
    /// the adaptive step follows ([`Watch::Normal`]); or, for
    /// [`Watch::Events`], the fastest of those pairs that reach a contact
    /// event within the window at their speed (an unbonded pair its touch,
    /// a contact its pull-off, or a tangential spring its slip): what the
    /// event rule follows. Pairs outside the narrow phase cannot touch
    /// within a step (the prediction distance covers the motion).
    pub fn fastest_normal_speed(
        &self,
        bodies: &RigidBodySet,
        narrow_phase: &NarrowPhase,
        watch: Watch,
    ) -> f64 {
        let unbonded = narrow_phase.contact_pairs().filter_map(|pair| {
            let (a, b) = self.by_collider.grains_of(pair)?;
            (!self.is_bonded(a, b)).then_some((a, b))
        });
        let state = |id: GrainId| {
            let g = &self.grains[id as usize];
            let b = &bodies[g.body];
            BodyState {
                pos: b.translation().wide(),
                vel: b.linvel().wide(),
                rot: face::rotation(&g.angle),
                spin: b.angvel().wide(),
            }
        };
        let (cs, ps) = (&self.pairs.list, &self.pairs.pointers[..]);
        let mut vmax = self.fastest_normal_speed_of(state, (cs, ps), unbonded, watch);
        vmax = self.walls_normal_speed(vmax, watch);
        let state = |id: GrainId| {
            let s = state(id);
            (s.pos, s.vel)
        };
        vmax = self.surfaces_approach_speed(state, narrow_phase, vmax);
        vmax
    }

    /// [`Adhesion::fastest_normal_speed`] with the neighbour list's pairs as
    /// the unbonded pairs that may touch.
    /// The state is the plugin's record of the last step (see
    /// [`Adhesion::advance_state`]). With many pairs they are split among
    /// the threads (a largest value: the same for any split).
    pub fn fastest_normal_speed_listed(&self, watch: Watch) -> f64 {
        let state = |id: GrainId| self.scratch[id as usize];
        let pairs = self.neighbour_pairs();
        let n = self.pairs.len() + pairs.len();
        let (cs, ps) = (&self.pairs.list, &self.pairs.pointers[..]);
        if crate::parallel::in_parallel(n) {
            use rayon::prelude::*;
            let chunk = crate::parallel::chunk(n);
            let bonded = cs
                .par_chunks(chunk)
                .enumerate()
                .map(|(k, cs)| {
                    let ps = ps.get(k * chunk..k * chunk + cs.len()).unwrap_or(&[]);
                    self.fastest_normal_speed_of(state, (cs, ps), [].into_iter(), watch)
                })
                .reduce(|| 0.0, f64::max);
            let unbonded = pairs
                .par_chunks(chunk)
                .map(|u| self.fastest_normal_speed_of(state, (&[], &[]), u.iter().copied(), watch))
                .reduce(|| 0.0, f64::max);
            return self.walls_normal_speed(bonded.max(unbonded), watch);
        }
        let v = self.fastest_normal_speed_of(state, (cs, ps), pairs.iter().copied(), watch);
        self.walls_normal_speed(v, watch)
    }

    /// The largest speed `watch` asks for over the bonded contacts and
    /// their pointers `bonded` (none: no tangential springs) and the
    /// unbonded pairs `unbonded` (not the surfaces').
    fn fastest_normal_speed_of(
        &self,
        state: impl Fn(GrainId) -> BodyState,
        (bonded, pointers): (&[super::Contact], &[face::Ptrs]),
        unbonded: impl Iterator<Item = (GrainId, GrainId)>,
        watch: Watch,
    ) -> f64 {
        // where the pair meets, the spins, the overlap r_a + r_b - d and its rate
        let pair = |a: GrainId, b: GrainId| {
            let (sa, sb) = (state(a), state(b));
            let g = PairGeometry {
                rel: sb.pos - sa.pos,
                vrel: sb.vel - sa.vel,
                rot: [sa.rot, sb.rot],
            };
            let d = c_dist(g.rel);
            let sum = self.grains[a as usize].radius + self.grains[b as usize].radius;
            let (delta, rate) = (sum - d, -g.vrel.dot(g.rel) / d);
            (g, [sa.spin, sb.spin], delta, rate)
        };
        let overlap = |a: GrainId, b: GrainId| {
            let (_, _, delta, rate) = pair(a, b);
            (delta, rate)
        };
        let mut vmax: f64 = 0.0;
        match watch {
            Watch::Normal => {
                for c in bonded {
                    vmax = vmax.max(overlap(c.i, c.j).1.abs());
                }
                for (a, b) in unbonded {
                    vmax = vmax.max(overlap(a, b).1);
                }
            }
            Watch::Events {
                window,
                smallest_dc,
            } => {
                for (k, c) in bonded.iter().enumerate() {
                    let (g, spins, delta, rate) = pair(c.i, c.j);
                    let model = &self.models[c.model as usize];
                    // a contact separating towards its pull-off overlap
                    if rate < 0.0 && delta + rate * window <= model.break_overlap {
                        vmax = vmax.max(-rate);
                    }
                    // a tangential spring growing towards its slip, as the
                    // speed that crosses as much of smallest_dc
                    if let Some(p) = pointers.get(k) {
                        let growth = face::pair_slip_growth(model, &g, p, spins);
                        let w = model.slip_rate(&growth, c.last.root, c.last.force, window);
                        vmax = vmax.max(w * smallest_dc);
                    }
                }
                // an unbonded pair approaching its touch
                for (a, b) in unbonded {
                    let (delta, rate) = overlap(a, b);
                    if rate > 0.0 && delta + rate * window >= 0.0 {
                        vmax = vmax.max(rate);
                    }
                }
            }
        }
        vmax
    }

    /// Largest relative speed any two grains can have now: twice the largest
    /// |v - v_cm| + omega r, centre-of-mass frame (model units).
    pub fn fastest_relative_speed(&self, bodies: &RigidBodySet) -> f64 {
        // speeds in the centre-of-mass frame, so that a boost changes nothing
        let (mut p, mut m) = (Vector::ZERO, 0.0);
        for g in self.grains.iter().filter(|g| g.alive) {
            p += bodies[g.body].linvel().wide() * g.mass;
            m += g.mass;
        }
        let vc = if m > 0.0 { p / m } else { Vector::ZERO };
        let mut vmax: f64 = 0.0;
        for g in self.grains.iter().filter(|g| g.alive) {
            let b = &bodies[g.body];
            let v = b.linvel().wide() - vc;
            vmax = vmax.max(v.length() + face::spin_norm(b.angvel().wide()) * g.radius);
        }
        if let Some(v) = self.surfaces_relative_speed(bodies, vmax) {
            return v;
        }
        2.0 * vmax
    }

    /// The damping time ([`ModelOptions::damping_time`], s) that damps the
    /// normal vibration of two grains of materials `mi`, `mj` and radii
    /// `ri`, `rj` (world units) about their JKR equilibrium critically
    /// ([`crate::contact::damping::critical_relaxation_time`]): what a world
    /// whose stuck grains should settle, rather than ring in their adhesive
    /// well for ever (the paper's model has no damping), may take. It
    /// dissipates in collisions too, and raises the sticking velocity.
    ///
    /// [`ModelOptions::damping_time`]: crate::ModelOptions::damping_time
    pub fn critical_damping_time(&self, mi: u32, ri: f64, mj: u32, rj: f64) -> f64 {
        let l = self.units.length;
        let (a, b) = (&self.materials[mi as usize], &self.materials[mj as usize]);
        let c = ContactMaterial::new(a, ri * l, b, rj * l, self.gamma12(mi, mj));
        let (m1, m2) = (a.grain_mass(ri * l), b.grain_mass(rj * l));
        damping::critical_relaxation_time(&c, m1 * m2 / (m1 + m2))
    }

    /// [`Adhesion::critical_damping_time`] of a grain of material `mg` and
    /// radius `r` (world units) on a fixed surface of material `ms` (the
    /// flat: reduced radius r, the grain's mass).
    pub fn critical_damping_time_on_surface(&self, mg: u32, r: f64, ms: u32) -> f64 {
        let l = self.units.length;
        let (a, b) = (&self.materials[mg as usize], &self.materials[ms as usize]);
        let c = ContactMaterial {
            reduced_radius: r * l,
            ..ContactMaterial::new(a, r * l, b, r * l, self.gamma12(mg, ms))
        };
        damping::critical_relaxation_time(&c, a.grain_mass(r * l))
    }

    /// The largest pull-off gap -break_overlap of the pairs that can occur (model units).
    pub fn largest_pull_off_gap(&self) -> f64 {
        let classes = self.extreme_classes();
        let mut gap: f64 = 0.0;
        for &(mi, ri, _) in &classes {
            for &(mj, rj, _) in &classes {
                gap = gap.max(-self.pair_model(mi, ri, mj, rj).break_overlap);
            }
        }
        for (model, _, _) in self.flat_classes() {
            gap = gap.max(-model.break_overlap);
        }
        gap
    }

    /// The prediction distance the narrow phase needs for a step `dt`: the
    /// largest pull-off gap plus twice the motion of the fastest pair in a
    /// step, with a factor 2 margin (model units).
    pub fn prediction_distance(&self, bodies: &RigidBodySet, dt: f64) -> f64 {
        2.0 * (self.largest_pull_off_gap() + 2.0 * self.fastest_relative_speed(bodies) * dt)
    }
}

/// Shortest oscillation period of one contact model for the given masses and inertias.
pub fn model_period(model: &PairModel, m_i: f64, m_j: f64, i_i: f64, i_j: f64) -> f64 {
    let kn = model
        .jkr
        .stiffness(model.jkr.equilibrium_overlap())
        .unwrap_or(0.0);
    let mut w2 = kn * (1.0 / m_i + 1.0 / m_j);
    if let Some(rl) = &model.rolling {
        w2 = w2.max(rl.stiffness * model.reduced_radius.powi(2) * (1.0 / i_i + 1.0 / i_j));
    }
    if let Some(sl) = &model.sliding {
        let (ri, rj) = (model.radius_i, model.radius_j);
        w2 = w2.max(sl.stiffness * (1.0 / m_i + 1.0 / m_j + ri * ri / i_i + rj * rj / i_j));
    }
    if let Some(tw) = &model.twisting {
        // twisting (3D): omega^2 = k_t (1/I_i + 1/I_j)
        w2 = w2.max(tw.stiffness * (1.0 / i_i + 1.0 / i_j));
    }
    2.0 * std::f64::consts::PI / w2.sqrt()
}
