//! The step clock: the time, the steps on either side of the current state
//! and the kick of a changing step, the user's step protocol, and the
//! application's plan of the coming step with the rules that choose it
//! (the automatic step, the forced step's limits, the adaptive step).
//!
//! A rapier user gives the step to every [`Adhesion::apply_forces`]; the
//! research application plans it here ([`Adhesion::plan_steps`],
//! [`Adhesion::next_step`]) and hands it over the same way.

use super::guard::Phase;
use super::Adhesion;
use crate::rapier::prelude::RigidBodySet;
use crate::step::{
    level_step, speed_limit, step_for, SpeedRule, ADAPTIVE_GROWTH, EVENT_FRACTION, EVENT_HOLD,
    EVENT_LOOKAHEAD, MAX_LEVEL, MAX_OVERLAP_FRACTION, MIN_STEPS_PER_PERIOD,
};
use crate::step::{OVERLAP_FRACTION, STEPS_PER_PERIOD};

/// How finely the automatic step resolves the contacts: `steps_per_period`
/// steps per shortest contact period, and per step at most
/// `event_fraction` of the smallest delta_c crossed by a pair near a
/// contact event (the event rule) or `overlap_fraction` by the fastest
/// relative speed (the bound rule and the adaptive step; [`crate::step`]);
/// the event rule doubles its step after `event_hold` period-limited steps
/// of time in a row that allow it ([`EVENT_HOLD`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepRule {
    pub steps_per_period: f64,
    pub overlap_fraction: f64,
    pub speed_rule: SpeedRule,
    pub event_fraction: f64,
    pub event_hold: u64,
}

impl Default for StepRule {
    fn default() -> Self {
        StepRule {
            steps_per_period: STEPS_PER_PERIOD,
            overlap_fraction: OVERLAP_FRACTION,
            speed_rule: SpeedRule::default(),
            event_fraction: EVENT_FRACTION,
            event_hold: EVENT_HOLD,
        }
    }
}

/// What the step of the application follows from step to step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Follow {
    /// A constant step (forced, or the bound rule's).
    #[default]
    Constant,
    /// The event rule: the period limit halved `level` times, at most
    /// `finest` times (the bound rule's step); `hold` steps in a row have
    /// allowed a longer one.
    Events { level: u32, hold: u64, finest: u32 },
    /// The adaptive step.
    Adaptive,
}

/// What [`Adhesion::next_step`] asks of the state: the fastest normal
/// speed (the adaptive step), or for the event rule the fastest speed of a
/// pair that reaches a contact event within `window` (model time) at its
/// speed: a touch, a pull-off, or a slip of a contact's rolling, sliding or
/// twisting spring (its displacement's rate against its critical value,
/// [`crate::contact::PairModel::slip_rate`], as the speed that crosses as
/// much of `smallest_dc`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Watch {
    Normal,
    Events { window: f64, smallest_dc: f64 },
}

/// A forced step that cannot resolve the contacts (seconds), with the
/// largest it may be and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Unresolved {
    pub dt: f64,
    pub limit: f64,
    pub reason: String,
}

/// The time and the steps of the plugin (its units).
#[derive(Clone, Copy, Debug)]
pub(super) struct Clock {
    pub(super) time: f64,
    /// The step that led to the current state, and the coming one, of the
    /// last force evaluation.
    pub(super) dt_prev: f64,
    pub(super) dt_next: f64,
    /// The kick scaling (dt_prev + dt_next) / (2 dt_next) of the last force
    /// evaluation (1 for equal steps).
    pub(super) kick_scale: f64,
    /// The step of the last [`Adhesion::after_step`] (a user's world).
    pub(super) user_dt: f64,
    pub(super) phase: Phase,
    pub(super) plan: Plan,
}

impl Default for Clock {
    fn default() -> Self {
        Clock {
            time: 0.0,
            dt_prev: 0.0,
            dt_next: 0.0,
            kick_scale: 1.0,
            user_dt: 0.0,
            phase: Phase::Ready,
            plan: Plan::default(),
        }
    }
}

/// The application's plan of the coming step.
#[derive(Clone, Copy, Debug)]
pub(super) struct Plan {
    /// The coming step.
    pub(super) dt: f64,
    /// The adaptive step before any clipping to the horizon.
    pub(super) nominal: f64,
    /// The time the steps are clipped to land on.
    pub(super) horizon: Option<f64>,
    pub(super) rule: StepRule,
    pub(super) follow: Follow,
    /// The adaptive limits for the grains present: period /
    /// steps_per_period, the smallest delta_c, the largest pull-off gap.
    pub(super) by_period: f64,
    pub(super) smallest_dc: f64,
    pub(super) pull_off_gap: f64,
}

impl Default for Plan {
    fn default() -> Self {
        Plan {
            dt: 0.0,
            nominal: 0.0,
            horizon: None,
            rule: StepRule::default(),
            follow: Follow::Constant,
            by_period: f64::INFINITY,
            smallest_dc: f64::INFINITY,
            pull_off_gap: 0.0,
        }
    }
}

impl Adhesion {
    /// The step for `rule` now: min(period / steps_per_period,
    /// overlap_fraction delta_c / v_rel,max) by the bound rule; by the event
    /// rule period / steps_per_period halved until it is at most
    /// event_fraction delta_c / v_rel,max (its first step, before any pair
    /// is examined); or `forced` (plugin units) if it resolves the contacts
    /// (at least 10 steps per shortest period, at most half a delta_c per
    /// step); the error is in seconds.
    pub fn resolve_step(
        &self,
        bodies: &RigidBodySet,
        rule: &StepRule,
        forced: Option<f64>,
    ) -> Result<f64, Unresolved> {
        let period = self.shortest_period().unwrap_or(f64::INFINITY);
        let dc = self
            .smallest_critical_displacement()
            .unwrap_or(f64::INFINITY);
        let vmax = self.fastest_relative_speed(bodies);
        let auto = match rule.speed_rule {
            SpeedRule::Bound => step_for(
                period,
                dc,
                vmax,
                rule.steps_per_period,
                rule.overlap_fraction,
            ),
            SpeedRule::Events => {
                let top = period / rule.steps_per_period;
                let limit = speed_limit(dc, vmax, rule.event_fraction);
                level_of(top, level_step(top, limit))
            }
        };
        let t_unit = self.units.time;
        let Some(dt) = forced else {
            return Ok(auto);
        };
        let dt_s = dt * t_unit;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Unresolved {
                dt: dt_s,
                limit: auto * t_unit,
                reason: "it must be positive and finite".into(),
            });
        }
        let limit_period = period / MIN_STEPS_PER_PERIOD;
        let limit_speed = speed_limit(dc, vmax, MAX_OVERLAP_FRACTION);
        if dt > limit_period {
            return Err(Unresolved {
                dt: dt_s,
                limit: limit_period * t_unit,
                reason: format!(
                    "fewer than {MIN_STEPS_PER_PERIOD} steps per shortest contact period ({:e} s)",
                    period * t_unit
                ),
            });
        }
        if dt > limit_speed {
            return Err(Unresolved {
                dt: dt_s,
                limit: limit_speed * t_unit,
                reason: format!("the fastest approach would cross more than {MAX_OVERLAP_FRACTION} delta_c per step"),
            });
        }
        Ok(dt)
    }

    /// Plans the steps of the application: the step of
    /// [`Adhesion::resolve_step`] becomes the coming one, re-chosen every
    /// step from the speeds if `adaptive` or by the event rule (not forced;
    /// [`Adhesion::next_step`]), and the limits are taken for the grains
    /// present. Returns the step.
    pub fn plan_steps(
        &mut self,
        bodies: &RigidBodySet,
        rule: StepRule,
        forced: Option<f64>,
        adaptive: bool,
    ) -> Result<f64, Unresolved> {
        // the adaptive step starts at the bound rule's step (it follows
        // overlap_fraction, not the event rule)
        let first = if adaptive {
            StepRule {
                speed_rule: SpeedRule::Bound,
                ..rule
            }
        } else {
            rule
        };
        let dt = self.resolve_step(bodies, &first, forced)?;
        let horizon = self.clock.plan.horizon;
        let follow = if adaptive {
            Follow::Adaptive
        } else if forced.is_none() && rule.speed_rule == SpeedRule::Events {
            let top = self.shortest_period().unwrap_or(f64::INFINITY) / rule.steps_per_period;
            let level = level_step(top, dt);
            // never finer than the bound rule's step: it resolves every
            // approach at overlap_fraction delta_c already
            let bound = StepRule {
                speed_rule: SpeedRule::Bound,
                ..rule
            };
            let finest = self
                .resolve_step(bodies, &bound, None)
                .map_or(MAX_LEVEL, |b| level_step(top, b));
            Follow::Events {
                level: level.min(finest),
                hold: 0,
                finest,
            }
        } else {
            Follow::Constant
        };
        self.clock.plan = Plan {
            dt,
            nominal: dt,
            horizon,
            rule,
            follow,
            ..Plan::default()
        };
        self.update_step_limits();
        Ok(dt)
    }

    /// The adaptive limits for the grains present: period /
    /// steps_per_period, the smallest delta_c, the largest pull-off gap.
    pub fn update_step_limits(&mut self) {
        let plan = self.clock.plan;
        let by_period =
            self.shortest_period().unwrap_or(f64::INFINITY) / plan.rule.steps_per_period;
        let smallest_dc = self
            .smallest_critical_displacement()
            .unwrap_or(f64::INFINITY);
        let pull_off_gap = self.largest_pull_off_gap();
        let p = &mut self.clock.plan;
        (p.by_period, p.smallest_dc, p.pull_off_gap) = (by_period, smallest_dc, pull_off_gap);
    }

    /// The coming step of the plan (plugin units).
    pub fn coming_step(&self) -> f64 {
        self.clock.plan.dt
    }

    /// The adaptive plan's step before any clipping to the horizon.
    pub fn nominal_step(&self) -> f64 {
        self.clock.plan.nominal
    }

    /// Whether the plan is the adaptive step.
    pub fn is_adaptive(&self) -> bool {
        self.clock.plan.follow == Follow::Adaptive
    }

    /// Whether the plan re-chooses the step every step (adaptive, or the
    /// event rule).
    pub fn step_varies(&self) -> bool {
        self.clock.plan.follow != Follow::Constant
    }

    /// What the plan's step follows.
    pub fn step_follow(&self) -> Follow {
        self.clock.plan.follow
    }

    /// Clips the planned steps so that one ends exactly at `t_end` (plugin
    /// units): the step before it is shortened.
    pub fn set_horizon(&mut self, t_end: f64) {
        self.clock.plan.horizon = Some(t_end);
    }

    /// The step after the coming one, for the state the coming one leads
    /// to: with the adaptive plan min(period / steps_per_period,
    /// overlap_fraction delta_c / v, 1.05 h_prev) for the fastest normal
    /// speed `v` (it grows by at most 5 % a step and shrinks at once); by
    /// the event rule period / steps_per_period halved k times, k the
    /// fewest halvings that keep event_fraction delta_c per step at the
    /// fastest speed `v` of a pair within [`EVENT_LOOKAHEAD`] period-limited
    /// steps of an event, at most the bound rule's level (k grows at once
    /// and falls by one after `event_hold` period-limited steps of time,
    /// event_hold 2^k steps, in a row that allow it); else the planned one;
    /// clipped to land on the horizon. `speed(self, watch)` gives `v`. The
    /// coming step becomes it.
    pub fn next_step(&mut self, speed: impl FnOnce(&Adhesion, Watch) -> f64) -> f64 {
        let mut next = self.clock.plan.nominal;
        match self.clock.plan.follow {
            Follow::Constant => {}
            Follow::Adaptive => {
                let v = speed(self, Watch::Normal);
                let p = &mut self.clock.plan;
                let by_speed = speed_limit(p.smallest_dc, v, p.rule.overlap_fraction);
                next = p.by_period.min(by_speed).min(ADAPTIVE_GROWTH * p.nominal);
                p.nominal = next;
            }
            Follow::Events {
                level,
                hold,
                finest,
            } => {
                let top = self.clock.plan.by_period;
                let window = self.event_window();
                let smallest_dc = self.clock.plan.smallest_dc;
                // at the bound rule's level 0 the step is the period limit
                // whatever the speeds: the pass over the pairs is spared
                let v = if finest == 0 {
                    0.0
                } else {
                    speed(
                        self,
                        Watch::Events {
                            window,
                            smallest_dc,
                        },
                    )
                };
                let p = &mut self.clock.plan;
                let need = level_step(top, speed_limit(p.smallest_dc, v, p.rule.event_fraction))
                    .min(finest);
                let (level, hold) = if need >= level {
                    (need, 0)
                } else if hold + 1 >= p.rule.event_hold.saturating_mul(1 << level) {
                    (level - 1, 0)
                } else {
                    (level, hold + 1)
                };
                p.follow = Follow::Events {
                    level,
                    hold,
                    finest,
                };
                next = level_of(top, level);
                p.nominal = next;
            }
        }
        if let Some(t_end) = self.clock.plan.horizon {
            let rest = t_end - self.clock.time;
            if rest > 0.0 && rest < next * (1.0 - 1e-9) {
                next = rest;
            }
        }
        self.clock.plan.dt = next;
        next
    }

    /// How far ahead the event rule looks for events (model time):
    /// [`EVENT_LOOKAHEAD`] steps of the period limit; 0 for the other
    /// rules. The neighbour list is rebuilt early enough that every pair
    /// that can touch within it at the grains' speeds is listed
    /// ([`Adhesion::advance_state`]).
    pub fn event_window(&self) -> f64 {
        match self.clock.plan.follow {
            Follow::Events { .. } => EVENT_LOOKAHEAD * self.clock.plan.by_period,
            _ => 0.0,
        }
    }

    /// The prediction distance of a varying plan for step `dt`: the
    /// largest pull-off gap plus twice the motion of the fastest pair, with
    /// a factor 2 margin ([`Adhesion::prediction_distance`] with the limits
    /// of the plan).
    pub fn planned_prediction_distance(&self, bodies: &RigidBodySet, dt: f64) -> f64 {
        let vmax = self.fastest_relative_speed(bodies);
        2.0 * (self.clock.plan.pull_off_gap + 2.0 * vmax * dt)
    }
}

/// `top` halved `level` times.
fn level_of(top: f64, level: u32) -> f64 {
    top * 0.5f64.powi(level as i32)
}
