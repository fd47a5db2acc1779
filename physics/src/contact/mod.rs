//! Contact physics of one grain pair, independent of any rigid-body engine.
//!
//! A pair model is composed of sub-models, one per degree of freedom, in the
//! spirit of LAMMPS's granular pair style: [`normal`] (JKR, always on),
//! [`rolling`], [`sliding`], [`twisting`] (3D only) and [`damping`] (each
//! optional). [`PairModel`] holds them; the geometry of the contact pointers
//! is the dimension's: [`planar`] (2D, body angles, the hot path of the 2D
//! simulation) and [`spatial`] (3D, quaternions). What does not depend on the
//! dimension is written once here and used by both: the JKR normal part
//! (overlap, break test, warm-started contact radius, normal force and
//! energy), the coupling of the tangential springs to the normal force
//! through k_r(a), the damping, the rolling slip's angles and the stored
//! energies at a break. [`flat`] is the model of a grain on a surface (the
//! limit R_j -> infinity), in 2D and in 3D ([`flat::spatial`]).

pub mod damping;
pub mod flat;
pub mod normal;
pub mod planar;
pub mod reach;
pub mod rolling;
pub mod sliding;
pub mod spatial;
pub mod twisting;

pub use damping::Damping;
pub use flat::spatial::{SpatialFlatGeometry, SpatialFlatPointers};
pub use flat::{FlatGeometry, FlatPointers};
pub use normal::{Jkr, PullOff};
pub use planar::{rotate, Pointers};
pub use reach::{Growth, SlipGrowth};
pub use rolling::Rolling;
pub use sliding::Sliding;
pub use spatial::{SpatialEnergies, SpatialOutput, SpatialPointers};
pub use twisting::Twisting;

use crate::material::ContactMaterial;

/// Which sub-models a pair model uses, and their parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PairModel {
    /// Grain radii.
    pub radius_i: f64,
    pub radius_j: f64,
    /// Reduced radius R.
    pub reduced_radius: f64,
    pub jkr: Jkr,
    /// Overlap at which the contact breaks.
    pub break_overlap: f64,
    /// x = a/a0 at the break.
    pub break_radius_ratio: f64,
    pub rolling: Option<Rolling>,
    pub sliding: Option<Sliding>,
    /// Twisting spring (3D only; the 2D evaluation has no twisting degree of
    /// freedom and ignores it). Off unless set by [`PairModel::with_twisting`].
    pub twisting: Option<Twisting>,
    pub damping: Option<Damping>,
    /// Critical relative pointer angle b_c = 2 asin(xi_crit / 2R) (rolling slip).
    pub critical_roll_angle: f64,
    /// sin^2(b_c / 2) = (xi_crit / 2R)^2, the slip test.
    pub critical_roll_versine: f64,
    /// (cos b_c, sin b_c).
    pub critical_roll_rotation: [f64; 2],
}

/// Switches and parameters of the sub-models, in the unit system of their
/// user (cgs in scene files and for [`crate::world::Simulation`]). In a
/// scene file every field may be left out (the default below).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ModelOptions {
    pub pull_off: PullOff,
    /// Rolling spring on.
    pub rolling: bool,
    /// Rolling slip beyond xi_crit (only with `rolling`).
    pub rolling_slip: bool,
    /// Critical rolling displacement xi_crit; default 1 Å.
    pub xi_crit: f64,
    /// Whether k_r carries the (a/a0)^(3/2) factor of eq. (11).
    pub rolling_contact_radius_factor: bool,
    /// Sliding spring on.
    pub sliding: bool,
    /// Sliding slip beyond F_fric (only with `sliding`).
    pub sliding_slip: bool,
    /// Whether k_s carries the a/a0 factor of eq. (21), k_s = 8 a G* (the
    /// paper's); default false: the constant 8 G* a0 (see [`PairModel::new`]).
    pub sliding_contact_radius_factor: bool,
    /// Whether the instability term of eqs. (18)-(20) (and (26)) acts for the
    /// materials that have it (ice, iron); default true (the paper's).
    pub instability_friction: bool,
    /// Viscoelastic relaxation time A of [`damping`]; `None` (default): no damping.
    pub damping_time: Option<f64>,
    /// Twisting spring on (3D only: section 2.2.3, Wada et al. 2007);
    /// `None` (default): on with `sliding`.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub twisting: Option<bool>,
    /// Twisting slip beyond M_crit of eq. (26) (only with twisting); `None`
    /// (default): as `sliding_slip`.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Option::is_none"))]
    pub twisting_slip: Option<bool>,
}

impl Default for ModelOptions {
    /// The paper's model: rolling and sliding with slip, xi_crit = 1 Å (in cm),
    /// the (a/a0)^(3/2) factor of eq. (11), no damping, displacement-controlled pull-off.
    fn default() -> Self {
        ModelOptions {
            pull_off: PullOff::Displacement,
            rolling: true,
            rolling_slip: true,
            xi_crit: crate::material::ANGSTROM,
            rolling_contact_radius_factor: true,
            sliding: true,
            sliding_slip: true,
            sliding_contact_radius_factor: false,
            instability_friction: true,
            damping_time: None,
            twisting: None,
            twisting_slip: None,
        }
    }
}

impl ModelOptions {
    /// Whether 3D contacts have the twisting spring: `twisting`, else `sliding`.
    pub fn twisting_on(&self) -> bool {
        self.twisting.unwrap_or(self.sliding)
    }

    /// Whether the twisting spring slips: `twisting_slip`, else `sliding_slip`.
    pub fn twisting_slips(&self) -> bool {
        self.twisting_slip.unwrap_or(self.sliding_slip)
    }
}

impl PairModel {
    /// The pair model of two grains with contact material `c` (any consistent
    /// unit system, the one of `c` and `options`), without twisting.
    ///
    /// The sliding spring uses k_s = 8 G* a0 (Wada et al. 2007) rather than
    /// 8 a G*: with an a-dependent k_s, the energy k_s s^2/2 would push the
    /// grains apart with a force of order e_slide/delta_c (tens of F_c for ice)
    /// whenever the tangential spring is loaded. The friction limit of eq. (20)
    /// follows the current a and normal force.
    pub fn new(
        c: &ContactMaterial,
        radius_i: f64,
        radius_j: f64,
        options: &ModelOptions,
    ) -> PairModel {
        let jkr = Jkr {
            pull_off_force: c.pull_off_force(),
            equilibrium_radius: c.equilibrium_radius(),
            critical_displacement: c.critical_displacement(),
        };
        let r = c.reduced_radius;
        let a0 = jkr.equilibrium_radius;
        let rolling = options.rolling.then(|| {
            let xi = if options.rolling_slip {
                options.xi_crit
            } else {
                f64::INFINITY
            };
            Rolling::new(
                jkr.pull_off_force,
                r,
                xi,
                options.rolling_contact_radius_factor,
            )
        });
        let critical_pressure = c.critical_pressure.filter(|_| options.instability_friction);
        let sliding = options.sliding.then(|| {
            Sliding::new(
                c.tangential_shear,
                c.reduced_shear,
                critical_pressure,
                a0,
                options.sliding_slip,
            )
            .with_contact_radius_factor(options.sliding_contact_radius_factor)
        });
        let damping = options
            .damping_time
            .map(|a| Damping::new(c.reduced_young, a0, a));
        let critical_roll_angle = match rolling {
            Some(rl) if rl.critical_displacement.is_finite() => {
                2.0 * (rl.critical_displacement / (2.0 * r)).min(1.0).asin()
            }
            _ => f64::INFINITY,
        };
        let critical_roll_versine = if critical_roll_angle.is_finite() {
            (0.5 * critical_roll_angle).sin().powi(2)
        } else {
            f64::INFINITY
        };
        let critical_roll_rotation = if critical_roll_angle.is_finite() {
            [critical_roll_angle.cos(), critical_roll_angle.sin()]
        } else {
            [-1.0, 0.0]
        };
        PairModel {
            critical_roll_versine,
            critical_roll_rotation,
            radius_i,
            radius_j,
            reduced_radius: r,
            jkr,
            break_overlap: jkr.break_overlap(options.pull_off),
            break_radius_ratio: options.pull_off.break_radius_ratio(),
            rolling,
            sliding,
            twisting: None,
            damping,
            critical_roll_angle,
        }
    }

    /// The model with the twisting spring of contact material `c` (the unit
    /// system of [`PairModel::new`]), slipping beyond M_crit if `slip`.
    pub fn with_twisting(mut self, c: &ContactMaterial, slip: bool) -> PairModel {
        self.twisting = Some(Twisting::new(
            c.reduced_shear,
            self.jkr.pull_off_force,
            self.jkr.equilibrium_radius,
            c.critical_pressure,
            slip,
        ));
        self
    }

    /// Whether the model needs contact pointers.
    pub fn tangential(&self) -> bool {
        self.rolling.is_some() || self.sliding.is_some() || self.twisting.is_some()
    }

    /// The evaluation both dimensions share: break test at overlap `delta`
    /// (R_i + R_j - d; R_i - d on a flat), contact radius (warm-started from
    /// `root`, [`normal::radius_ratio_newton`] with `NEWTON` steps at least), JKR force and
    /// energy, damping (normal speed from `normal_speed`, called only with
    /// damping). With pointers, `tangential(pointers, jkr, out)` evaluates the
    /// tangential springs into `out`; their torques go to `out`, their dU/dx
    /// into the normal force. Returns the output, the total normal force on j
    /// along n and the tangential force on j.
    #[inline(always)]
    fn evaluate_with<const NEWTON: usize, P, V: Default, A: Default, F: Default>(
        &self,
        [delta, root, dt]: [f64; 3],
        pointers: Option<&mut P>,
        tangential: impl FnOnce(&mut P, JkrState, &mut PairOutput<V, A>) -> Tangential<A, F>,
        normal_speed: impl FnOnce() -> f64,
    ) -> Option<(PairOutput<V, A>, f64, F)> {
        if delta < self.break_overlap {
            return None;
        }
        let jkr = &self.jkr;
        let d = delta / jkr.critical_displacement;
        let (x, y) = normal::radius_ratio_newton::<NEWTON>(d, root)?;
        let f_jkr = jkr.pull_off_force * normal::force_ratio_xy(x, y);
        let mut out = PairOutput {
            normal_energy: jkr.pull_off_force
                * jkr.critical_displacement
                * normal::energy_ratio_xy(x, y),
            ..PairOutput::default()
        };
        // dU/ddelta: repulsive normal force on j along n
        let mut fn_total = f_jkr;
        let mut ft = F::default();
        if let Some(ptr) = pointers {
            let state = JkrState { x, y, force: f_jkr };
            let tang = tangential(ptr, state, &mut out);
            fn_total += tang.dudx * self.dx_ddelta(x, y);
            ft = tang.force;
            out.torque_i = tang.torque_i;
            out.torque_j = tang.torque_j;
        }
        if let Some(damp) = &self.damping {
            let vn = normal_speed();
            let c = damp.coefficient_at(x);
            fn_total -= c * vn;
            out.damping_dissipated = c * vn * vn * dt;
        }
        out.normal_force = f_jkr;
        out.delta = delta;
        out.radius_ratio = x;
        out.radius_root = y;
        Some((out, fn_total, ft))
    }

    /// dx/ddelta at x = a/a0 (y = x^(1/2)): turns dU/dx at fixed pointers
    /// into a normal force.
    #[inline]
    fn dx_ddelta(&self, x: f64, y: f64) -> f64 {
        1.0 / (self.jkr.critical_displacement * normal::doverlap_dx_xy(x, y))
    }

    /// |b| - b_c from sin |b| and cos b, the excess angle a rolling slip
    /// removes.
    #[inline]
    fn roll_excess(&self, sb_abs: f64, cb: f64) -> f64 {
        let [cc, sc] = self.critical_roll_rotation;
        small_angle(sb_abs * cc - cb * sc, cb * cc + sb_abs * sc)
    }

    /// Normal energy U_n at contact radius ratio x.
    fn normal_energy(&self, x: f64) -> f64 {
        self.jkr.pull_off_force * self.jkr.critical_displacement * normal::energy_ratio(x)
    }

    /// Stored energy at the break: U_n at the break overlap plus the
    /// tangential springs `springs(x)` there.
    fn break_energy_with<const N: usize>(&self, springs: impl Fn(f64) -> [f64; N]) -> f64 {
        let x = self.break_radius_ratio;
        springs(x).iter().fold(self.normal_energy(x), |e, s| e + s)
    }

    /// Stored energies (normal, tangential springs) at overlap `delta`;
    /// beyond the break overlap, the energy at the break, booked as normal.
    fn stored_with<const N: usize>(
        &self,
        delta: f64,
        springs: impl Fn(f64) -> [f64; N],
    ) -> (f64, [f64; N]) {
        let x = if delta < self.break_overlap {
            None
        } else {
            normal::radius_ratio(delta / self.jkr.critical_displacement)
        };
        match x {
            Some(x) => (self.normal_energy(x), springs(x)),
            None => (self.break_energy_with(springs), [0.0; N]),
        }
    }
}

/// What the tangential springs see of the normal state: x = a/a0,
/// y = x^(1/2), and the JKR normal force (repulsive positive).
#[derive(Clone, Copy)]
struct JkrState {
    x: f64,
    y: f64,
    force: f64,
}

/// What the tangential springs give: torques, the force on j (along t in
/// 2D), and dU/dx at fixed pointers (their coupling to the normal force).
#[derive(Clone, Copy, Default)]
struct Tangential<A, F> {
    torque_i: A,
    torque_j: A,
    force: F,
    dudx: f64,
}

/// The angles (a_i, a_j) by which a rolling slip turns the two pointers:
/// a_j - a_i = `delta_b`, and w_i a_i + w_j a_j = 0 with the lever arms
/// w = R (pointer . n), so that the sliding displacement is unchanged to
/// first order (Wada et al. 2007).
#[inline]
fn roll_split(delta_b: f64, wi: f64, wj: f64) -> (f64, f64) {
    (-delta_b * wj / (wi + wj), delta_b * wi / (wi + wj))
}

/// What one contact evaluation produces: `V` the force vector, `A` the
/// torque ([f64; 2] and f64 in 2D, [`SpatialOutput`] in 3D). Forces on i are
/// minus those on j; the twisting fields are zero in 2D.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairOutput<V = [f64; 2], A = f64> {
    /// Force on grain j (world frame).
    pub force_j: V,
    pub torque_i: A,
    pub torque_j: A,
    /// JKR normal force (repulsive positive).
    pub normal_force: f64,
    pub delta: f64,
    /// a / a0.
    pub radius_ratio: f64,
    /// (a / a0)^(1/2), the warm start of the next [`PairModel::evaluate_from`].
    pub radius_root: f64,
    pub normal_energy: f64,
    pub rolling_energy: f64,
    pub sliding_energy: f64,
    pub twisting_energy: f64,
    /// Stored energy released by this call's rolling slip, at the fixed pose.
    pub rolling_dissipated: f64,
    pub sliding_dissipated: f64,
    pub twisting_dissipated: f64,
    pub damping_dissipated: f64,
    /// How this call's rolling slip changed the pair's forces and torques at
    /// the fixed pose (after minus before); `None` without slip. A slip found
    /// at the end of a step of a stepper that holds each step's forces
    /// constant (the leapfrog) happened during that step: the energy it took
    /// out of the stepped motion is `rolling_dissipated - jump . dq / 2`,
    /// dq the pose increment of the step ([`ForceJump::power`] times the
    /// step).
    pub rolling_slip_jump: Option<ForceJump<V, A>>,
    /// [`PairOutput::rolling_slip_jump`] of the sliding slip.
    pub sliding_slip_jump: Option<ForceJump<V, A>>,
    /// [`PairOutput::rolling_slip_jump`] of the twisting slip (3D).
    pub twisting_slip_jump: Option<ForceJump<V, A>>,
}

/// A pair's poses for one evaluation: `rel` x_j - x_i, `vrel` v_j - v_i,
/// `rot` the body rotations, `dt` the time step (for the damping
/// dissipation), `root` the [`PairOutput::radius_root`] of the previous
/// evaluation (0: none).
#[derive(Clone, Copy, Debug)]
pub struct Poses<V, R> {
    pub rel: V,
    pub vrel: V,
    pub rot: [R; 2],
    pub dt: f64,
    pub root: f64,
}

/// A change of a pair's generalized forces: the force on grain j (the force
/// on i is its opposite) and the torques on i and j.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForceJump<V = [f64; 2], A = f64> {
    pub force_j: V,
    pub torque_i: A,
    pub torque_j: A,
}

/// The rotation (cos phi, sin phi), by Taylor series for |phi| <= 1e-3
/// (truncation below 2e-21), the slips' and steps' usual case.
#[inline]
pub fn rotation_by(phi: f64) -> [f64; 2] {
    if phi.abs() <= 1e-3 {
        rotation_by_series(phi)
    } else {
        [phi.cos(), phi.sin()]
    }
}

/// [`rotation_by`]'s series, for |phi| <= 1e-3.
#[inline(always)]
fn rotation_by_series(phi: f64) -> [f64; 2] {
    let p2 = phi * phi;
    [
        1.0 - 0.5 * p2 * (1.0 - p2 / 12.0),
        phi * (1.0 - p2 / 6.0 * (1.0 - 0.05 * p2)),
    ]
}

/// The angle atan2(s, c), by series when it is small (|s/c| <= 1e-3, c > 0;
/// truncation below 2e-22).
#[inline]
fn small_angle(s: f64, c: f64) -> f64 {
    if c > 0.0 && s.abs() <= 1e-3 * c {
        small_angle_series(s / c)
    } else {
        s.atan2(c)
    }
}

/// atan t by its series to t^5, for |t| <= 1e-3 ([`small_angle`]).
#[inline(always)]
fn small_angle_series(t: f64) -> f64 {
    let t2 = t * t;
    t * (1.0 - t2 / 3.0 * (1.0 - 0.6 * t2))
}

#[cfg(test)]
mod tests;
