//! How finely a time step must resolve a contact: the steps per shortest
//! contact period and the fraction of the critical displacement delta_c that
//! the fastest approach crosses in one step.
//!
//! The automatic step of the event rule (`SpeedRule::Events`) is T_min /
//! [`STEPS_PER_PERIOD`] halved as often as needed ([`level_step`]) for
//! every pair near a contact event (an approaching pair about to touch, a
//! separating contact about to reach its pull-off, a tangential spring
//! about to slip: [`crate::contact::reach`]) to cross at most
//! [`EVENT_FRACTION`] delta_c per step, and never finer than the bound
//! rule's step; re-chosen every step, it shrinks at once and grows by one
//! level after [`EVENT_HOLD`] period-limited steps of time that allow it
//! (each change of the step moves the leapfrog's conserved energy by up to
//! (omega dt)^2 / 8 of what the contacts vibrate with, so it changes
//! rarely).
//! The events themselves are booked at the work they do on the stepped
//! motion (docs/numerics.md), so the step may cross more than the bound
//! rule's [`OVERLAP_FRACTION`]. The event rule is the default. The bound rule is
//! min(T_min / [`STEPS_PER_PERIOD`], [`OVERLAP_FRACTION`] delta_c / v) with
//! v a bound of every relative speed, chosen once: with 0.01 delta_c per
//! step, making a contact costs at most about 0.5 % of the hysteresis loop
//! energy even without the event corrections. A step
//! given by hand must keep at least [`MIN_STEPS_PER_PERIOD`] steps per
//! period (the leapfrog of an oscillator is stable below omega dt = 2, that
//! is 3.2 steps per period, and 10 keep the energy error at a few percent)
//! and cross at most [`MAX_OVERLAP_FRACTION`] delta_c per step.

/// Steps per shortest contact period of the automatic step.
pub const STEPS_PER_PERIOD: f64 = 50.0;
/// Fraction of the smallest delta_c the fastest approach crosses per automatic step.
pub const OVERLAP_FRACTION: f64 = 0.01;
/// Fewest steps per shortest contact period a step may take.
pub const MIN_STEPS_PER_PERIOD: f64 = 10.0;
/// Largest fraction of delta_c the fastest approach may cross in one step.
pub const MAX_OVERLAP_FRACTION: f64 = 0.5;
/// Largest growth of an adaptive step from one step to the next.
pub const ADAPTIVE_GROWTH: f64 = 1.05;
/// Fraction of delta_c a pair near a contact event crosses per step of the
/// event rule.
pub const EVENT_FRACTION: f64 = 0.1;
/// How far ahead the event rule looks for events, in steps of the period
/// limit: a pair is near an event if it reaches it within this many such
/// steps at its current speed.
pub const EVENT_LOOKAHEAD: f64 = 4.0;
/// How long the event rule waits by default, with every level allowing a
/// longer step, before the step doubles: this many steps of the period
/// limit (2.56 shortest periods), that is `EVENT_HOLD` 2^k steps at level
/// k. Each change of the step moves the leapfrog's conserved energy, so a
/// shorter hold is a larger ledger error (docs/numerics.md, "The hold").
pub const EVENT_HOLD: u64 = 128;
/// Most halvings of the period limit the event rule makes.
pub const MAX_LEVEL: u32 = 40;

/// What bounds the automatic step besides the contact period.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SpeedRule {
    /// The event rule (the default): re-chosen every step from the pairs
    /// near a contact event, [`EVENT_FRACTION`] delta_c per step at their
    /// speed, the period limit elsewhere.
    #[default]
    Events,
    /// The bound rule: chosen once, `overlap_fraction` delta_c per step at
    /// twice the largest speed in the centre-of-mass frame (a bound of
    /// every relative speed).
    Bound,
}

/// The level of the event rule: the fewest halvings k (at most
/// [`MAX_LEVEL`]) with `top` / 2^k <= `limit`.
#[inline]
pub fn level_step(top: f64, limit: f64) -> u32 {
    let mut k = 0;
    let mut dt = top;
    while dt > limit && k < MAX_LEVEL {
        dt *= 0.5;
        k += 1;
    }
    k
}

/// The step that takes `steps_per_period` steps per `period` and crosses
/// `fraction` of `critical_displacement` per step at `speed` (infinite
/// limits are no limit): min(period / steps_per_period, fraction delta_c / v).
#[inline]
pub fn step_for(
    period: f64,
    critical_displacement: f64,
    speed: f64,
    steps_per_period: f64,
    fraction: f64,
) -> f64 {
    (period / steps_per_period).min(speed_limit(critical_displacement, speed, fraction))
}

/// fraction delta_c / v, infinite at rest.
#[inline]
pub fn speed_limit(critical_displacement: f64, speed: f64, fraction: f64) -> f64 {
    if speed > 0.0 {
        fraction * critical_displacement / speed
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_step_is_the_tighter_of_the_two_limits() {
        // period 1, delta_c 1: at rest the period limit, fast the speed limit
        assert_eq!(
            step_for(1.0, 1.0, 0.0, STEPS_PER_PERIOD, OVERLAP_FRACTION),
            0.02
        );
        assert_eq!(
            step_for(1.0, 1.0, 10.0, STEPS_PER_PERIOD, OVERLAP_FRACTION),
            0.001
        );
        assert_eq!(speed_limit(2.0, 4.0, MAX_OVERLAP_FRACTION), 0.25);
    }

    #[test]
    fn the_level_is_the_fewest_halvings_below_the_limit() {
        assert_eq!(level_step(1.0, f64::INFINITY), 0);
        assert_eq!(level_step(1.0, 1.0), 0);
        assert_eq!(level_step(1.0, 0.3), 2);
        assert_eq!(level_step(1.0, 0.25), 2);
        assert_eq!(level_step(1.0, 0.0), MAX_LEVEL);
    }
}
