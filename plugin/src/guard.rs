//! What the plugin refuses in a user's world, with an error that says what
//! to do: a time step that does not resolve the contacts, a grain that
//! starts inside another grain or a surface, and the calls of a step out of
//! order ([`Adhesion::apply_forces`] before rapier's step,
//! [`Adhesion::after_step`] after it, once each).

use super::rapier::prelude::*;
use super::{face, Adhesion, GrainId, StepError, SurfaceId};
use crate::step::{speed_limit, step_for, MAX_OVERLAP_FRACTION, MIN_STEPS_PER_PERIOD};
use crate::step::{OVERLAP_FRACTION, STEPS_PER_PERIOD};

/// Where a world stepped by rapier is in its step: the protocol of
/// [`Adhesion::apply_forces`] (the forces computed, then handed to the
/// bodies), `PhysicsPipeline::step`, [`Adhesion::after_step`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum Phase {
    /// After [`Adhesion::after_step`] (or at the start): the forces come next.
    #[default]
    Ready,
    /// The forces are computed and not yet handed to the bodies
    /// ([`Adhesion::push_forces`]).
    Computed,
    /// The forces are with the bodies: rapier's step and `after_step` come next.
    Stepping,
}

/// How far two bodies may reach into each other at the start, in JKR
/// equilibrium overlaps delta0 of their contact: the rule of `coag check`.
pub const START_OVERLAP_LIMIT: f64 = 2.0;

impl Adhesion {
    /// The step the plugin recommends for the grains now (world units): at
    /// most 1/50 of the shortest contact period, and at most 0.01 delta_c
    /// crossed per step at the fastest relative speed of two grains (twice
    /// the largest speed in the centre-of-mass frame). A step that is
    /// longer loses accuracy at contact making and breaking first; one past
    /// [`Adhesion::check_step`]'s limits is refused. `None` without grains.
    pub fn recommended_step(&self, bodies: &RigidBodySet) -> Option<f64> {
        let period = self.shortest_period()?;
        let dc = self.smallest_critical_displacement()?;
        let v = self.fastest_relative_speed(bodies);
        Some(step_for(period, dc, v, STEPS_PER_PERIOD, OVERLAP_FRACTION))
    }

    /// Checks a time step `dt` (world units) against the contacts of the
    /// grains now: at least 10 steps per shortest contact period and at
    /// most half a delta_c crossed per step at the fastest relative speed.
    /// The error names `IntegrationParameters::dt` and gives
    /// [`Adhesion::recommended_step`].
    pub fn check_step(&self, bodies: &RigidBodySet, dt: f64) -> Result<(), super::ConfigError> {
        let (Some(period), Some(dc)) = (
            self.shortest_period(),
            self.smallest_critical_displacement(),
        ) else {
            return Ok(());
        };
        let v = self.fastest_relative_speed(bodies);
        let recommended = step_for(period, dc, v, STEPS_PER_PERIOD, OVERLAP_FRACTION);
        let field = "IntegrationParameters::dt";
        if !(dt.is_finite() && dt > 0.0) {
            return Err(super::user::err(field, format!("{dt:e} is not a positive step; take Adhesion::recommended_step, {recommended:e}")));
        }
        if dt > period / MIN_STEPS_PER_PERIOD {
            return Err(super::user::err(
                field,
                format!(
                    "{dt:e} takes {:.3} steps per shortest contact period ({period:e}), fewer than {MIN_STEPS_PER_PERIOD}; take Adhesion::recommended_step, {recommended:e}",
                    period / dt
                ),
            ));
        }
        let by_speed = speed_limit(dc, v, MAX_OVERLAP_FRACTION);
        if dt > by_speed {
            return Err(super::user::err(
                field,
                format!(
                    "{dt:e}: the fastest grains ({v:e} relative) cross {:.3} delta_c ({dc:e}) per step, more than {MAX_OVERLAP_FRACTION}; take Adhesion::recommended_step, {recommended:e}",
                    v * dt / dc
                ),
            ));
        }
        Ok(())
    }

    /// The checks of a user's step, before its forces: the call order, the
    /// step (at least 10 steps per shortest period; the speed limit is
    /// [`Adhesion::check_integration`]'s), and the grains and surfaces new
    /// since the last check reaching into each other.
    pub(super) fn guard_apply(&mut self, bodies: &RigidBodySet, dt: f64) -> Result<(), StepError> {
        if self.clock.phase == Phase::Stepping {
            return Err(StepError::OutOfOrder {
                call: "apply_forces",
                reason: "called again without after_step: call Adhesion::after_step after every PhysicsPipeline::step",
            });
        }
        if let Some(period) = self.shortest_period() {
            if !(dt > 0.0 && dt <= period / MIN_STEPS_PER_PERIOD) {
                return Err(StepError::Unresolved {
                    dt,
                    period,
                    recommended: self
                        .recommended_step(bodies)
                        .unwrap_or(period / STEPS_PER_PERIOD),
                });
            }
        }
        if self.checked_grains < self.grains.len() || self.checked_surfaces < self.surfaces.len() {
            self.check_start_overlaps(bodies)?;
        }
        Ok(())
    }

    /// The call order of [`Adhesion::after_step`]: the forces must have
    /// been handed over since the last one.
    pub(super) fn guard_after_step(&mut self) -> Result<(), StepError> {
        if self.clock.phase != Phase::Stepping {
            return Err(StepError::OutOfOrder {
                call: "after_step",
                reason: "called without apply_forces before the step: call Adhesion::apply_forces before every PhysicsPipeline::step",
            });
        }
        self.clock.phase = Phase::Ready;
        Ok(())
    }

    /// Refuses a grain registered since the last check that reaches into
    /// another grain, or into a surface, by more than
    /// [`START_OVERLAP_LIMIT`] JKR equilibrium overlaps; a surface added
    /// since is checked against every grain.
    fn check_start_overlaps(&mut self, bodies: &RigidBodySet) -> Result<(), StepError> {
        self.gather(bodies);
        let new_grains = self.checked_grains as GrainId;
        let mut worst: Option<(GrainId, GrainId, f64, f64)> = None;
        self.for_each_overlap(|a, g, h, overlap| {
            if g.max(h) < new_grains || worst.is_some() {
                return;
            }
            let (gi, gj) = (&a.grains[g as usize], &a.grains[h as usize]);
            let delta0 = a
                .pair_model(gi.material, gi.radius, gj.material, gj.radius)
                .jkr
                .equilibrium_overlap();
            if overlap > START_OVERLAP_LIMIT * delta0 {
                worst = Some((g, h, overlap, delta0));
            }
        });
        if let Some((g, h, overlap, delta0)) = worst {
            return Err(StepError::StartOverlap {
                grain: g.max(h),
                tag: self.grains[g.max(h) as usize].tag,
                other: format!("grain {}", g.min(h)),
                overlap,
                delta0,
            });
        }
        if !self.surfaces.is_empty() {
            self.gather_surfaces(bodies);
        }
        for s in 0..self.surfaces.len() as SurfaceId {
            if !self.surfaces[s as usize].alive {
                continue;
            }
            let first = if (s as usize) < self.checked_surfaces {
                new_grains
            } else {
                0
            };
            for g in first..self.grains.len() as GrainId {
                let gr = &self.grains[g as usize];
                if !gr.alive {
                    continue;
                }
                let overlap = gr.radius - self.wall_geometry(g, s).distance;
                let ms = self.surfaces[s as usize].material;
                let delta0 = self
                    .flat_model(gr.material, gr.radius, ms)
                    .jkr
                    .equilibrium_overlap();
                if overlap > START_OVERLAP_LIMIT * delta0 {
                    return Err(StepError::StartOverlap {
                        grain: g,
                        tag: gr.tag,
                        other: format!(
                            "surface {s} (collider {:?})",
                            self.surfaces[s as usize].collider
                        ),
                        overlap,
                        delta0,
                    });
                }
            }
        }
        self.checked_grains = self.grains.len();
        self.checked_surfaces = self.surfaces.len();
        Ok(())
    }

    /// Calls `f(self, g, h, overlap)` for every pair of live grains g < h
    /// that overlap (overlap = r_g + r_h - |x_h - x_g| >= 0) in the gathered
    /// state, by a cell list of cell size the largest diameter, in the
    /// order of the grains and cells.
    pub(super) fn for_each_overlap(&self, mut f: impl FnMut(&Adhesion, GrainId, GrainId, f64)) {
        let alive: Vec<GrainId> = (0..self.grains.len() as GrainId)
            .filter(|&g| self.grains[g as usize].alive)
            .collect();
        let rmax = alive
            .iter()
            .map(|&g| self.grains[g as usize].radius)
            .fold(0.0, f64::max);
        let cell = 2.0 * rmax;
        let cell_of = |p: face::Vector| {
            let mut c = [0i64; 3];
            for (k, ck) in c.iter_mut().enumerate().take(face::DIM) {
                *ck = (p[k] / cell).floor() as i64;
            }
            c
        };
        let mut grid: rustc_hash::FxHashMap<[i64; 3], Vec<GrainId>> = Default::default();
        for &g in &alive {
            let p = self.scratch[g as usize].pos;
            grid.entry(cell_of(p)).or_default().push(g);
        }
        // the neighbouring cells' offsets (z stays 0 in 2D)
        let reach = |k: usize| if k < face::DIM { -1..=1 } else { 0..=0 };
        let mut offsets = Vec::new();
        for dx in reach(0) {
            for dy in reach(1) {
                for dz in reach(2) {
                    offsets.push([dx, dy, dz]);
                }
            }
        }
        for &g in &alive {
            let p = self.scratch[g as usize].pos;
            let c = cell_of(p);
            for o in &offsets {
                let Some(list) = grid.get(&[c[0] + o[0], c[1] + o[1], c[2] + o[2]]) else {
                    continue;
                };
                for &h in list {
                    if h <= g {
                        continue;
                    }
                    let q = self.scratch[h as usize].pos;
                    let d = (q - p).length();
                    let overlap =
                        self.grains[g as usize].radius + self.grains[h as usize].radius - d;
                    if overlap >= 0.0 {
                        f(self, g, h, overlap);
                    }
                }
            }
        }
    }
}
