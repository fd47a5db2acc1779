//! How a simulation's time step is chosen and how it finds contacts (the
//! same in both dimensions).

use serde::{Deserialize, Serialize};

/// How the time step is chosen.
///
/// Safety factors: `steps_per_period` steps per shortest contact period
/// (default 50; a forced step needs at least [`MIN_STEPS_PER_PERIOD`]) and at
/// most `overlap_fraction` of the smallest delta_c crossed per step by the
/// fastest approach (default 0.01; a forced step at most
/// [`MAX_OVERLAP_FRACTION`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeStepControl {
    /// Steps per shortest contact oscillation period (normal, rolling or
    /// sliding mode of the stiffest contact that can occur). Default 50.
    pub steps_per_period: f64,
    /// What bounds the automatic step besides the period: `events` (the
    /// default: the pairs near a contact event, re-chosen every step, never
    /// finer than the bound rule's; docs/numerics.md, "The event rule") or
    /// `bound` (`overlap_fraction` at a bound of every relative speed,
    /// chosen once).
    pub speed_rule: SpeedRule,
    /// Largest fraction of the smallest delta_c that the fastest approach may
    /// cross in one step of the `bound` rule and of the adaptive step.
    /// Default 0.01 (contact making then costs at most about 0.5 % of the
    /// hysteresis loop energy, without the event corrections).
    pub overlap_fraction: f64,
    /// Largest fraction of the smallest delta_c that a pair near a contact
    /// event may cross in one step of the `events` rule. Default 0.1.
    pub event_fraction: f64,
    /// Period-limited steps of time in a row that must allow a longer step
    /// before the `events` rule doubles its step. Default 128; every change
    /// of the step moves the leapfrog's energy, so a longer hold keeps a
    /// long ring-down's ledger lower at the cost of steps
    /// (docs/numerics.md, "The hold").
    pub event_hold: u64,
    /// A user-forced step (s), used instead of the automatic one if it resolves
    /// the contacts (at least 10 steps per period, at most half a delta_c per step).
    pub fixed: Option<f64>,
    /// Adaptive step: re-chosen every step from the current speeds (see
    /// `Simulation::step`); ignored with `fixed`. Default off.
    pub adaptive: bool,
    /// Integration scheme. Default: rapier's symplectic Euler.
    pub scheme: Scheme,
    /// How new contacts are found and the bodies advanced. Default: a
    /// neighbour list with a skin of 0.1 smallest radii.
    pub pipeline: Pipeline,
}

/// How a `Simulation` finds new contacts and advances the bodies. Both give
/// the same dynamics (the same symplectic Euler step, the same contacts made
/// in the same steps); they differ in cost and in rounding.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pipeline {
    /// rapier's collision pipeline (broad and narrow phase) runs only when a
    /// grain has moved more than half the skin since its last run, with the
    /// skin as prediction distance; new contacts are looked for among the
    /// unbonded pairs it found within the skin. Between runs the plugin
    /// advances the bodies with the step rapier's one-substep integration
    /// makes (`Adhesion::advance`). `skin` is in units of the smallest
    /// grain radius.
    NeighbourList { skin: f64 },
    /// rapier's `PhysicsPipeline::step` every step: collision detection and
    /// integration by rapier, the path of a rapier user's own world.
    Rapier,
}

/// The default skin of the neighbour list, in smallest grain radii.
pub const DEFAULT_SKIN: f64 = 0.1;

impl Default for Pipeline {
    fn default() -> Self {
        Pipeline::NeighbourList { skin: DEFAULT_SKIN }
    }
}

impl Default for TimeStepControl {
    fn default() -> Self {
        TimeStepControl {
            steps_per_period: STEPS_PER_PERIOD,
            speed_rule: SpeedRule::default(),
            overlap_fraction: OVERLAP_FRACTION,
            event_fraction: EVENT_FRACTION,
            event_hold: EVENT_HOLD,
            fixed: None,
            adaptive: false,
            scheme: Scheme::SymplecticEuler,
            pipeline: Pipeline::default(),
        }
    }
}

impl TimeStepControl {
    /// The first field out of range, named within the control
    /// (`steps_per_period`, `event_hold`, `pipeline.skin`, ...), and why.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let positive =
            |field, v: f64| crate::scene::checks::positive(v).map_err(|reason| (field, reason));
        positive("steps_per_period", self.steps_per_period)?;
        positive("overlap_fraction", self.overlap_fraction)?;
        positive("event_fraction", self.event_fraction)?;
        if self.event_hold == 0 {
            return Err(("event_hold", "must be at least 1".into()));
        }
        if let Some(dt) = self.fixed {
            positive("fixed", dt)?;
        }
        if let Pipeline::NeighbourList { skin } = self.pipeline {
            positive("pipeline.skin", skin)
                .map_err(|(f, e)| (f, format!("{e} (smallest grain radii)")))?;
        }
        Ok(())
    }
}

/// Integration scheme. Both are rapier's kick-drift step; they differ in
/// what the given and reported velocities mean.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// v += a dt, x += v dt from the given velocities (rapier's integration);
    /// reported velocities are the half-step ones.
    #[default]
    SymplecticEuler,
    /// Velocity Verlet: a half kick a dt/2 at the start, then the same steps
    /// (the positions of velocity Verlet are those of the leapfrog), and
    /// velocities reported synchronized with positions, v_n = v + a dt/2.
    VelocityVerlet,
}

/// Minimum steps per period and maximum crossing fraction a forced step
/// must respect, and the automatic step's defaults ([`coag_physics::step`]).
pub use coag_physics::step::{
    SpeedRule, ADAPTIVE_GROWTH, EVENT_FRACTION, EVENT_HOLD, MAX_OVERLAP_FRACTION,
    MIN_STEPS_PER_PERIOD, OVERLAP_FRACTION, STEPS_PER_PERIOD,
};
