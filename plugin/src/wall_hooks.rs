//! What the dimension-independent parts of the plugin ask of the surfaces:
//! their share of the time-step limits, the neighbour list, the event
//! corrections and the ledger.

use super::clock::Watch;
use super::contacts::NormalMotion;
use super::integrate::BodyState;
use super::neighbours::Neighbours;
use super::rapier::prelude::*;
use super::{face, Adhesion, GrainId, SurfaceId};
use crate::contact::PairModel;
use crate::face::Vector;
use crate::face::Wide;

impl Adhesion {
    /// The flat models of every extreme grain class on every surface
    /// material present, with the grain's mass and inertia.
    pub(super) fn flat_classes(&self) -> Vec<(PairModel, f64, f64)> {
        if self.surfaces.is_empty() {
            return Vec::new();
        }
        let mut mats: Vec<u32> = self
            .surfaces
            .iter()
            .filter(|s| s.alive)
            .map(|s| s.material)
            .collect();
        mats.sort_unstable();
        mats.dedup();
        let mut v = Vec::new();
        for (mi, ri, _) in self.extreme_classes() {
            let rho = self.materials[mi as usize].density / self.units.density();
            let m = 4.0 / 3.0 * std::f64::consts::PI * ri.powi(3) * rho;
            for &ms in &mats {
                v.push((self.flat_model(mi, ri, ms), m, 0.4 * m * ri * ri));
            }
        }
        v
    }

    /// `vmax` or the fastest approach speed of a grain/surface pair in the
    /// narrow phase not in contact (grains in `state`, the surfaces as at
    /// the last force evaluation), whichever is larger.
    pub(super) fn surfaces_approach_speed(
        &self,
        state: impl Fn(GrainId) -> (Vector, Vector),
        narrow_phase: &NarrowPhase,
        mut vmax: f64,
    ) -> f64 {
        if self.surface_states.len() == self.surfaces.len() {
            for pair in narrow_phase.contact_pairs() {
                let Some((g, other)) = self.by_collider.grain_and_other(pair) else {
                    continue;
                };
                let Some(&s) = self.surface_index.get(&other) else {
                    continue;
                };
                if self.is_on_surface(g, s) {
                    continue;
                }
                let (pos, vel) = state(g);
                let at = BodyState {
                    pos,
                    vel,
                    ..BodyState::default()
                };
                vmax = vmax.max(-self.wall_geometry_at(&at, s).normal_speed);
            }
        }
        vmax
    }

    /// `vmax` or the fastest normal speed of a wall contact or approach of a
    /// listed grain/surface pair, whichever is larger; with
    /// [`Watch::Events`] also a wall contact's tangential spring growing
    /// towards its slip within the window, as the speed that crosses as
    /// much of the smallest delta_c (the grain's state the plugin's record,
    /// the surface's that of the last force evaluation).
    pub(super) fn walls_normal_speed(&self, mut vmax: f64, watch: Watch) -> f64 {
        for w in &self.walls.list {
            vmax = vmax.max(w.normal_speed.abs());
        }
        if let Watch::Events {
            window,
            smallest_dc,
        } = watch
        {
            let ps = &self.walls.pointers;
            for (w, p) in self.walls.list.iter().zip(ps) {
                let Some(st) = self.surface_states.get(w.surface as usize) else {
                    continue;
                };
                let g = self.wall_geometry(w.grain, w.surface);
                let foot = face::flat_centre(&g) + face::flat_normal(&g) * g.distance;
                let vs = face::point_velocity(st.vel, st.spin, st.com, foot);
                let gs = &self.scratch[w.grain as usize];
                let model = &self.flat_models[w.model as usize];
                let growth = face::flat_slip_growth(model, &g, p, [gs.vel, vs], [gs.spin, st.spin]);
                let rate = model.slip_rate(&growth, w.last.root, w.last.force, window);
                vmax = vmax.max(rate * smallest_dc);
            }
        }
        if let Some(nb) = &self.neighbours {
            for &(g, s) in &nb.walls {
                vmax = vmax.max(-self.wall_geometry(g, s).normal_speed);
            }
        }
        vmax
    }

    /// With a surface present, the largest relative speed of a grain pair or
    /// a grain and a surface (`vmax`: the largest grain speed in the
    /// centre-of-mass frame); `None` without surfaces.
    pub(super) fn surfaces_relative_speed(&self, bodies: &RigidBodySet, vmax: f64) -> Option<f64> {
        if !self.surfaces.iter().any(|s| s.alive) {
            return None;
        }
        // against a surface: the grain's own speed plus the fastest
        // surface's (a bound on its speed at any point near the grains)
        let mut vs: f64 = 0.0;
        for s in self.surfaces.iter().filter(|s| s.alive) {
            if let Some(b) = s.body.and_then(|h| bodies.get(h)) {
                let reach = self.grains.iter().filter(|g| g.alive).map(|g| {
                    let t = bodies[g.body].translation().wide() - b.center_of_mass().wide();
                    t.length()
                });
                let reach = reach.fold(0.0, f64::max);
                vs =
                    vs.max(b.linvel().wide().length() + face::spin_norm(b.angvel().wide()) * reach);
            }
        }
        let mut vg: f64 = 0.0;
        for g in self.grains.iter().filter(|g| g.alive) {
            let b = &bodies[g.body];
            vg = vg.max(b.linvel().wide().length() + face::spin_norm(b.angvel().wide()) * g.radius);
        }
        Some((2.0 * vmax).max(vg + vs))
    }

    /// The grain/surface pairs within the skin of the anchors of `nb`.
    pub(super) fn rebuild_wall_neighbours(
        &mut self,
        bodies: &RigidBodySet,
        narrow_phase: &NarrowPhase,
        nb: &mut Neighbours,
    ) {
        nb.walls.clear();
        if self.surfaces.is_empty() {
            return;
        }
        self.gather_surfaces(bodies);
        for pair in narrow_phase.contact_pairs() {
            let Some((g, other)) = self.by_collider.grain_and_other(pair) else {
                continue;
            };
            let Some(&s) = self.surface_index.get(&other) else {
                continue;
            };
            let at = BodyState {
                pos: nb.anchor[g as usize],
                ..BodyState::default()
            };
            let gap = self.wall_geometry_at(&at, s).distance - self.grains[g as usize].radius;
            if gap <= nb.skin && !self.is_on_surface(g, s) {
                nb.walls.push((g, s));
            }
        }
        nb.walls.sort_unstable();
    }

    /// The normal motion of grain `i` against surface `s` (see
    /// [`Adhesion::apply_event_corrections`]).
    pub(super) fn surface_normal_motion(&self, i: GrainId, s: SurfaceId) -> NormalMotion {
        let g = self.wall_geometry(i, s);
        let st = &self.surface_states[s as usize];
        let n = face::flat_normal(&g);
        let (inv_mass, acc) = if st.mass > 0.0 {
            (1.0 / st.mass, face::force(&st.force) / st.mass)
        } else {
            (0.0, Vector::ZERO)
        };
        NormalMotion {
            n,
            vn: g.normal_speed,
            inv_mass,
            acc,
        }
    }

    /// The normal force f (repulsive positive) along `n` between grain `i`
    /// and surface `s`.
    pub(super) fn surface_normal_pair(&mut self, i: GrainId, s: SurfaceId, n: Vector, f: f64) {
        let g = self.wall_geometry(i, s);
        let o = face::Output {
            force_j: face::force_output(n * f),
            ..face::Output::default()
        };
        self.apply_wall_output(i, s, &g, &o);
    }
}
