//! Stepping a simulation: the step, its horizon and batches.

use super::{detect_collisions, SimError, Simulation, TimeStepControl};
use crate::plugin::clock::{StepRule, Watch};
use crate::plugin::{Adhesion, StepError};
use crate::rapier::prelude::*;
use crate::units::Units;

impl Simulation {
    /// Clips the steps so that one ends exactly at `t_end` (s): the step
    /// before it is shortened. Set it before the step that would cross it
    /// is chosen (e.g. right after [`Simulation::new`]).
    pub fn set_horizon(&mut self, t_end: f64) {
        let t = t_end / self.units().time;
        self.adhesion.set_horizon(t);
    }

    /// Steps until the horizon `t_end` (s) set by [`Simulation::set_horizon`]
    /// (or the first step boundary at or after it).
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), SimError> {
        let t = t_end / self.units().time;
        self.adhesion.invalidate_state();
        while self.adhesion.time() < t - 1e-6 * self.adhesion.coming_step() {
            self.step_inner()?;
        }
        self.adhesion.sync_bodies(&mut self.world.bodies);
        Ok(())
    }

    /// `n` steps of [`Simulation::step`]. Between them the rapier bodies are
    /// not updated (the neighbour-list pipeline keeps the state in the
    /// plugin), which makes it cheaper than `n` calls of `step` for large
    /// worlds; the bodies are up to date when it returns, as after `step`.
    pub fn step_n(&mut self, n: u64) -> Result<(), SimError> {
        self.adhesion.invalidate_state();
        for _ in 0..n {
            self.step_inner()?;
        }
        self.adhesion.sync_bodies(&mut self.world.bodies);
        Ok(())
    }

    /// `n` steps continuing from the plugin's record of the grains' state,
    /// leaving the rapier bodies behind it (the neighbour-list pipeline):
    /// [`Simulation::step_n`] without reading the bodies first or writing
    /// them after. Between such calls nothing may change the bodies; call
    /// [`Simulation::sync_bodies`] before anything reads them. The same
    /// dynamics as `step_n`, without its passes over the bodies.
    pub fn step_on(&mut self, n: u64) -> Result<(), SimError> {
        for _ in 0..n {
            self.step_inner()?;
        }
        Ok(())
    }

    /// Brings the rapier bodies up to the plugin's record after
    /// [`Simulation::step_on`] (nothing to do if they are).
    pub fn sync_bodies(&mut self) {
        self.adhesion.sync_bodies(&mut self.world.bodies);
    }

    /// Translational and rotational kinetic energy of the grains (model
    /// units), from the plugin's record of their state when it is current
    /// (after [`Simulation::step_on`]), else from the bodies.
    pub fn kinetic_energy(&self) -> (f64, f64) {
        self.adhesion.current_kinetic_energy(&self.world.bodies)
    }

    /// The coming time step (s).
    pub fn time_step(&self) -> f64 {
        self.adhesion.coming_step() * self.adhesion.units().time
    }

    /// Time (s).
    pub fn time(&self) -> f64 {
        self.adhesion.time() * self.adhesion.units().time
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }

    pub fn units(&self) -> &Units {
        self.adhesion.units()
    }

    /// One step: the symplectic Euler step with the forces of the current
    /// state (made by the plugin with the neighbour-list [`Pipeline`](super::Pipeline), by
    /// rapier's `PhysicsPipeline::step` with [`Pipeline::Rapier`](super::Pipeline::Rapier)), then the
    /// contact forces of the new state (ready for the next step). Rapier's
    /// bodies are up to date when it returns.
    ///
    /// With the adaptive controller the coming step is re-chosen from the new
    /// state: h = min(period / steps_per_period, overlap_fraction delta_c / v,
    /// 1.05 h_prev), with v the fastest normal speed of a bonded contact or
    /// approach speed of an unbonded pair that may touch (on the neighbour
    /// list, [`Adhesion::fastest_normal_speed_listed`], or in rapier's narrow
    /// phase, [`Adhesion::fastest_normal_speed`]);
    /// it grows by at most 5 % a step and shrinks at once. The event rule
    /// (the default automatic step) re-chooses it from the pairs near a
    /// contact event ([`Adhesion::next_step`]). The prediction distance
    /// follows a varying step. The forces are handed over with the
    /// variable-step leapfrog kick of [`Adhesion::apply_forces_between`].
    pub fn step(&mut self) -> Result<(), SimError> {
        self.step_n(1)
    }

    /// [`Simulation::step`], leaving the rapier bodies behind the plugin's
    /// state with the neighbour-list pipeline (the caller syncs them).
    fn step_inner(&mut self) -> Result<(), SimError> {
        if self.adhesion.skin().is_some() {
            self.step_with::<Listed>()
        } else {
            self.step_with::<Rapier>()
        }
    }

    /// One step with the pipeline `S`.
    fn step_with<S: Stepper>(&mut self) -> Result<(), SimError> {
        let varies = self.adhesion.step_varies();
        let t_unit = self.adhesion.units().time;
        let w = &mut self.world;
        let h = self.adhesion.coming_step();
        S::advance(&mut self.adhesion, w, h).map_err(|e| e.with_time_unit(t_unit))?;
        let world = &*w;
        let next = self
            .adhesion
            .next_step(|a, watch| S::fastest_normal_speed(a, world, watch));
        if varies {
            S::follow_step(&self.adhesion, w);
        }
        if self.adhesion.neighbours_stale() {
            // rapier's collision pipeline reads the bodies: bring them up to date
            self.adhesion.sync_bodies(&mut w.bodies);
            let pd = w.integration_parameters.normalized_prediction_distance;
            detect_collisions(w, &mut self.adhesion, pd);
        }
        S::forces(&mut self.adhesion, w, h, next).map_err(|e| e.with_time_unit(t_unit))?;
        self.steps += 1;
        Ok(())
    }

    /// The forces of the current state, by the pipeline in use.
    pub(super) fn apply_forces(&mut self, dt_prev: f64, dt_next: f64) -> Result<(), StepError> {
        let (a, w) = (&mut self.adhesion, &self.world);
        if a.skin().is_some() {
            Listed::forces(a, w, dt_prev, dt_next)
        } else {
            Rapier::forces(a, w, dt_prev, dt_next)
        }
    }

    /// Runs of rapier's collision pipeline so far (one per neighbour-list
    /// rebuild; every step with [`Pipeline::Rapier`](super::Pipeline::Rapier)).
    pub fn collision_detections(&self) -> u64 {
        if self.adhesion.skin().is_some() {
            self.adhesion.neighbour_rebuilds()
        } else {
            self.steps + 1
        }
    }
}

/// How a simulation steps: the plugin's neighbour-list pipeline
/// ([`Listed`]) or rapier's ([`Rapier`]).
trait Stepper {
    /// The symplectic Euler step `h` with the forces of the current state.
    fn advance(a: &mut Adhesion, w: &mut PhysicsWorld, h: f64) -> Result<(), StepError>;
    /// The fastest normal speed of the pairs that touch or may touch, for
    /// the step rules that follow the state ([`Watch`]).
    fn fastest_normal_speed(a: &Adhesion, w: &PhysicsWorld, watch: Watch) -> f64;
    /// What follows the choice of a step that varies.
    fn follow_step(a: &Adhesion, w: &mut PhysicsWorld);
    /// The contact forces of the current state, for the step `dt_next`
    /// after `dt_prev`.
    fn forces(
        a: &mut Adhesion,
        w: &PhysicsWorld,
        dt_prev: f64,
        dt_next: f64,
    ) -> Result<(), StepError>;
}

/// The neighbour-list pipeline: the plugin steps its own record of the
/// grains, and new contacts come from the neighbour list (rapier's
/// collision pipeline runs only when the list is stale).
struct Listed;

impl Stepper for Listed {
    fn advance(a: &mut Adhesion, w: &mut PhysicsWorld, h: f64) -> Result<(), StepError> {
        a.advance_state(&w.bodies, h)
    }
    fn fastest_normal_speed(a: &Adhesion, _: &PhysicsWorld, watch: Watch) -> f64 {
        a.fastest_normal_speed_listed(watch)
    }
    fn follow_step(_: &Adhesion, _: &mut PhysicsWorld) {}
    fn forces(
        a: &mut Adhesion,
        w: &PhysicsWorld,
        dt_prev: f64,
        dt_next: f64,
    ) -> Result<(), StepError> {
        a.apply_forces_listed(&w.bodies, dt_prev, dt_next)
    }
}

/// Rapier's pipeline: `PhysicsPipeline::step` every step, new contacts
/// from its narrow phase.
struct Rapier;

impl Stepper for Rapier {
    fn advance(a: &mut Adhesion, w: &mut PhysicsWorld, h: f64) -> Result<(), StepError> {
        w.integration_parameters.dt = h;
        w.integration_parameters.min_ccd_dt = h;
        a.push_forces(&mut w.bodies);
        w.step();
        a.after_step(&w.bodies, h)
    }
    fn fastest_normal_speed(a: &Adhesion, w: &PhysicsWorld, watch: Watch) -> f64 {
        a.fastest_normal_speed(&w.bodies, &w.narrow_phase, watch)
    }
    /// The prediction distance follows the step.
    fn follow_step(a: &Adhesion, w: &mut PhysicsWorld) {
        let nominal = a.nominal_step();
        w.integration_parameters.normalized_prediction_distance =
            a.planned_prediction_distance(&w.bodies, nominal);
    }
    fn forces(
        a: &mut Adhesion,
        w: &PhysicsWorld,
        dt_prev: f64,
        dt_next: f64,
    ) -> Result<(), StepError> {
        a.compute_forces(&w.bodies, &w.narrow_phase, dt_prev, dt_next)
    }
}

/// Plans the steps of `control` with the plugin's clock (model units): the
/// automatic step (by its speed rule), or the forced one if it resolves the
/// contacts, adaptive if asked; a forced step that cannot is an error naming it in seconds.
pub fn plan_steps(
    adhesion: &mut Adhesion,
    bodies: &RigidBodySet,
    control: &TimeStepControl,
) -> Result<f64, SimError> {
    let rule = StepRule {
        steps_per_period: control.steps_per_period,
        overlap_fraction: control.overlap_fraction,
        speed_rule: control.speed_rule,
        event_fraction: control.event_fraction,
        event_hold: control.event_hold,
    };
    let t_unit = adhesion.units().time;
    let forced = control.fixed.map(|dt_s| dt_s / t_unit);
    let adaptive = control.adaptive && control.fixed.is_none();
    adhesion
        .plan_steps(bodies, rule, forced, adaptive)
        .map_err(|e| SimError::UnresolvedStep {
            dt: control.fixed.unwrap_or(e.dt),
            limit: e.limit,
            reason: e.reason,
        })
}
