//! The contact of one grain pair in 2D: contact pointers, rolling and
//! sliding displacements, their slips, forces and torques.
//!
//! # 2D bookkeeping
//! Grains i and j, centres x_i, x_j, n = (x_j - x_i)/d, t = perp(n) = (-n_y, n_x),
//! overlap delta = R_i + R_j - d. Each contact stores two unit *contact
//! pointers* fixed in the grains' frames (Wada et al. 2007), p_i in i and p_j
//! in j, set to n and -n when the contact is made. With
//! cos a_i = p_i.n, sin a_i = t.p_i, cos a_j = -p_j.n, sin a_j = -t.p_j:
//! - rolling displacement xi = R (p_i + p_j), |xi| = 2 R |sin(b/2)|, b = a_j - a_i;
//! - sliding displacement s = t.(R_i p_i - R_j p_j) = R_i sin a_i + R_j sin a_j.
//!
//! Stored energies: U_n(delta) (JKR), U_r = k_r(a) |xi|^2 / 2 = k_r R^2 (1 - cos b),
//! U_s = k_s s^2 / 2. Forces and torques are their exact gradients, so with
//! slip and damping off the pair conserves energy. A rigid rotation of the
//! pair leaves a_i, a_j unchanged: no torque. Twisting has no degree of
//! freedom in 2D.
//!
//! Slip moves the pointers: rolling slip rotates them by opposite arcs (b
//! changes, s unchanged to first order), sliding slip by equal angles (s
//! changes, b exactly unchanged). The energy dissipated by a slip is the stored
//! energy before minus after; each evaluation also reports how a slip changed
//! the forces and torques ([`PairOutput::rolling_slip_jump`]), which a time
//! stepper needs to book the slip at the work it takes out of the motion.

use super::{roll_split, rotation_by, ForceJump, JkrState, PairModel, PairOutput, Tangential};

/// Contact pointers of one contact, unit vectors in the grains' body frames.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pointers {
    pub p_i: [f64; 2],
    pub p_j: [f64; 2],
}

impl Pointers {
    #[inline]
    fn renormalize(&mut self) {
        for p in [&mut self.p_i, &mut self.p_j] {
            let l = (p[0] * p[0] + p[1] * p[1]).sqrt();
            p[0] /= l;
            p[1] /= l;
        }
    }
}

impl PairModel {
    /// Contact pointers for a contact made now, along world normal `n`, with
    /// body angles given as (cos, sin).
    pub fn make_pointers(n: [f64; 2], rot_i: [f64; 2], rot_j: [f64; 2]) -> Pointers {
        Pointers {
            p_i: unrotate(n, rot_i),
            p_j: unrotate([-n[0], -n[1]], rot_j),
        }
    }

    /// Evaluates the contact at the current poses: applies any slip to the
    /// pointers, and returns forces, torques, stored energies and this call's
    /// dissipation. `None` if the contact has broken (delta below the break
    /// overlap); the caller books [`PairModel::energy_at_break`] then.
    ///
    /// `rel` is x_j - x_i, `vrel` v_j - v_i, `rot_*` the body rotations as
    /// (cos, sin), `dt` the time step (for the damping dissipation).
    #[inline]
    pub fn evaluate(
        &self,
        rel: [f64; 2],
        vrel: [f64; 2],
        rot_i: [f64; 2],
        rot_j: [f64; 2],
        pointers: Option<&mut Pointers>,
        dt: f64,
    ) -> Option<PairOutput> {
        self.evaluate_from(rel, vrel, rot_i, rot_j, pointers, dt, 0.0)
    }

    /// [`PairModel::evaluate`] with the contact radius found by a Newton
    /// iteration warm-started from `root`, the [`PairOutput::radius_root`] of
    /// the previous evaluation (0: none; see [`super::normal::radius_ratio_warm`]).
    /// The result agrees with the cold evaluation to rounding.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn evaluate_from(
        &self,
        rel: [f64; 2],
        vrel: [f64; 2],
        rot_i: [f64; 2],
        rot_j: [f64; 2],
        pointers: Option<&mut Pointers>,
        dt: f64,
        root: f64,
    ) -> Option<PairOutput> {
        let d = (rel[0] * rel[0] + rel[1] * rel[1]).sqrt();
        let inv_d = 1.0 / d;
        let n = [rel[0] * inv_d, rel[1] * inv_d];
        let t = [-n[1], n[0]];
        let tangential = |ptr: &mut Pointers, s: JkrState, out: &mut PairOutput| {
            self.tangential_state(ptr, n, t, d, rot_i, rot_j, s, out)
        };
        let vn = || vrel[0] * n[0] + vrel[1] * n[1];
        let (mut out, fn_total, ft) = self.evaluate_with::<1, _, _, _, _>(
            [self.radius_i + self.radius_j - d, root, dt],
            pointers,
            tangential,
            vn,
        )?;
        out.force_j = [fn_total * n[0] + ft * t[0], fn_total * n[1] + ft * t[1]];
        Some(out)
    }

    /// Rolling and sliding: slip, torques, tangential force, and dU/dx at
    /// fixed pointers; records in `out` how each slip changed them (see
    /// [`PairOutput::rolling_slip_jump`]).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn tangential_state(
        &self,
        ptr: &mut Pointers,
        n: [f64; 2],
        t: [f64; 2],
        d: f64,
        rot_i: [f64; 2],
        rot_j: [f64; 2],
        JkrState {
            x,
            y,
            force: f_normal,
        }: JkrState,
        out: &mut PairOutput,
    ) -> Tangential<f64, f64> {
        let (ri, rj, r) = (self.radius_i, self.radius_j, self.reduced_radius);
        let pi = rotate(ptr.p_i, rot_i);
        let pj = rotate(ptr.p_j, rot_j);
        // (cos a, sin a) of both pointers relative to the line of centres
        let mut ci = [dot(pi, n), dot(pi, t)];
        let mut cj = [-dot(pj, n), -dot(pj, t)];
        let mut res = Tangential::default();
        let ks = self.sliding.map_or((0.0, 0.0), |sl| sl.stiffness_at(x));
        let sliding_at = |ci: [f64; 2], cj: [f64; 2]| match &self.sliding {
            Some(_) => sliding_forces(ks, [ri, rj], ci, cj, d),
            None => Tangential::default(),
        };
        let jump = |q| self.force_jump(q, [x, y], n);

        if let Some(rl) = &self.rolling {
            let (kr, dkr) = rl.stiffness_at_xy(x, y);
            let (mut sb, mut cb) = rel_angle(ci, cj);
            let h = half_versine(sb, cb);
            if h > self.critical_roll_versine {
                // slip back to |b| = b_c, keeping s fixed to first order:
                // delta_b = -sign(b) (|b| - b_c)
                let delta_b = -self.roll_excess(sb.abs(), cb).copysign(sb);
                let (ai, aj) = roll_split(delta_b, ri * ci[0], rj * cj[0]);
                let s_before = self
                    .sliding
                    .map(|_| 0.5 * ks.0 * sq(ri * ci[1] + rj * cj[1]));
                let u_before = 2.0 * kr * r * r * h;
                let before = add(rolling_forces([kr, dkr], r, sb, h), sliding_at(ci, cj));
                let (rot_a, rot_b) = (rotation_by(ai), rotation_by(aj));
                ptr.p_i = rotate(ptr.p_i, rot_a);
                ptr.p_j = rotate(ptr.p_j, rot_b);
                ci = rotate(ci, rot_a);
                cj = rotate(cj, rot_b);
                (sb, cb) = rel_angle(ci, cj);
                let h_after = half_versine(sb, cb);
                let u_after = 2.0 * kr * r * r * h_after;
                let s_after = self
                    .sliding
                    .map(|_| 0.5 * ks.0 * sq(ri * ci[1] + rj * cj[1]));
                out.rolling_dissipated +=
                    u_before - u_after + s_before.unwrap_or(0.0) - s_after.unwrap_or(0.0);
                let after = add(
                    rolling_forces([kr, dkr], r, sb, h_after),
                    sliding_at(ci, cj),
                );
                out.rolling_slip_jump = Some(jump(sub(after, before)));
                ptr.renormalize();
            }
            let hv = half_versine(sb, cb);
            out.rolling_energy = 2.0 * kr * r * r * hv;
            res = rolling_forces([kr, dkr], r, sb, hv);
        }

        if let Some(sl) = &self.sliding {
            let ks = ks.0;
            let mut s = ri * ci[1] + rj * cj[1];
            if let Some(target) = sl.slip_target(s, x, f_normal) {
                let u_before = 0.5 * ks * s * s;
                let before = sliding_at(ci, cj);
                // rotate both pointers by the same angle: b exactly unchanged
                let mut a_tot = 0.0;
                for _ in 0..3 {
                    let w = ri * ci[0] + rj * cj[0];
                    let a = (target - s) / w;
                    let rot = rotation_by(a);
                    ci = rotate(ci, rot);
                    cj = rotate(cj, rot);
                    a_tot += a;
                    s = ri * ci[1] + rj * cj[1];
                }
                let rot = rotation_by(a_tot);
                ptr.p_i = rotate(ptr.p_i, rot);
                ptr.p_j = rotate(ptr.p_j, rot);
                out.sliding_dissipated += u_before - 0.5 * ks * s * s;
                out.sliding_slip_jump = Some(jump(sub(sliding_at(ci, cj), before)));
                ptr.renormalize();
            }
            out.sliding_energy = 0.5 * ks * s * s;
            res = add(res, sliding_at(ci, cj));
        }
        res
    }

    /// Stored energy of a contact at the moment it breaks (normal at the break
    /// overlap, plus whatever the rolling and sliding springs hold), which goes
    /// to the breaking channel.
    pub fn energy_at_break(
        &self,
        rot_i: [f64; 2],
        rot_j: [f64; 2],
        rel: [f64; 2],
        pointers: Option<&Pointers>,
    ) -> f64 {
        self.break_energy_with(|x| self.springs(x, rot_i, rot_j, rel, pointers))
    }

    /// Stored energies (normal, rolling, sliding) at a pose, without applying
    /// any slip; a contact beyond its break overlap holds what
    /// [`PairModel::energy_at_break`] gives, booked as normal energy.
    pub fn stored_energy(
        &self,
        rel: [f64; 2],
        rot_i: [f64; 2],
        rot_j: [f64; 2],
        pointers: Option<&Pointers>,
    ) -> (f64, f64, f64) {
        let d = (rel[0] * rel[0] + rel[1] * rel[1]).sqrt();
        let delta = self.radius_i + self.radius_j - d;
        let (en, [er, es]) =
            self.stored_with(delta, |x| self.springs(x, rot_i, rot_j, rel, pointers));
        (en, er, es)
    }

    /// Rolling and sliding energies at contact radius ratio x.
    fn springs(
        &self,
        x: f64,
        rot_i: [f64; 2],
        rot_j: [f64; 2],
        rel: [f64; 2],
        pointers: Option<&Pointers>,
    ) -> [f64; 2] {
        let (mut er, mut es) = (0.0, 0.0);
        if let Some(ptr) = pointers {
            let (_, _, ci, cj) = angles_at(rel, rot_i, rot_j, ptr);
            if let Some(rl) = &self.rolling {
                let (sb, cb) = rel_angle(ci, cj);
                er =
                    2.0 * rl.stiffness_at(x).0 * self.reduced_radius.powi(2) * half_versine(sb, cb);
            }
            if let Some(sl) = &self.sliding {
                es = 0.5 * sl.stiffness_at(x).0 * sq(self.radius_i * ci[1] + self.radius_j * cj[1]);
            }
        }
        [er, es]
    }
}

impl PairModel {
    /// A slip's change `q` of the generalized forces at x = a/a0 (y =
    /// x^(1/2)) as a [`ForceJump`] in the world frame, n the normal.
    #[inline]
    pub(super) fn force_jump(
        &self,
        q: Tangential<f64, f64>,
        [x, y]: [f64; 2],
        n: [f64; 2],
    ) -> ForceJump {
        let f_n = q.dudx * self.dx_ddelta(x, y);
        ForceJump {
            force_j: [f_n * n[0] - q.force * n[1], f_n * n[1] + q.force * n[0]],
            torque_i: q.torque_i,
            torque_j: q.torque_j,
        }
    }
}

impl ForceJump {
    /// Its power on the motion with relative velocity `vrel` (v_j - v_i) and
    /// spins `spin_i`, `spin_j`: F_j . vrel + M_i w_i + M_j w_j.
    #[inline]
    pub fn power(&self, vrel: [f64; 2], spin_i: f64, spin_j: f64) -> f64 {
        dot(self.force_j, vrel) + self.torque_i * spin_i + self.torque_j * spin_j
    }
}

/// The rolling spring's generalized force, U_r = k_r R^2 (1 - cos b) =
/// 2 k_r R^2 h with h = sin^2(b/2), (k_r, dk_r/dx) = `k`:
/// M_i = -dU/dtheta_i = k_r R^2 sin b = -M_j, dU/dx = 2 R^2 h dk_r/dx.
#[inline]
pub(super) fn rolling_forces([kr, dkr]: [f64; 2], r: f64, sb: f64, h: f64) -> Tangential<f64, f64> {
    let m = kr * r * r * sb;
    Tangential {
        torque_i: m,
        torque_j: -m,
        force: 0.0,
        dudx: 2.0 * dkr * r * r * h,
    }
}

/// The sliding spring's generalized force, U_s = k_s s^2 / 2 with
/// s = R_i sin a_i + R_j sin a_j, radii `[R_i, R_j]`, (k_s, dk_s/dx) = `k`:
/// the force on j, -dU/dx_j = k_s s w / d along t (w = R_i cos a_i +
/// R_j cos a_j), M_i = -k_s s R_i cos a_i, M_j = -k_s s R_j cos a_j, and
/// dU/dx = s^2 dk_s/dx / 2.
#[inline]
fn sliding_forces(
    (ks, dks): (f64, f64),
    [ri, rj]: [f64; 2],
    ci: [f64; 2],
    cj: [f64; 2],
    d: f64,
) -> Tangential<f64, f64> {
    let s = ri * ci[1] + rj * cj[1];
    let w = ri * ci[0] + rj * cj[0];
    Tangential {
        torque_i: -ks * s * ri * ci[0],
        torque_j: -ks * s * rj * cj[0],
        force: ks * s * w / d,
        dudx: 0.5 * dks * s * s,
    }
}

/// a + b, component by component.
#[inline]
pub(super) fn add(a: Tangential<f64, f64>, b: Tangential<f64, f64>) -> Tangential<f64, f64> {
    Tangential {
        torque_i: a.torque_i + b.torque_i,
        torque_j: a.torque_j + b.torque_j,
        force: a.force + b.force,
        dudx: a.dudx + b.dudx,
    }
}

/// a - b, component by component.
#[inline]
pub(super) fn sub(a: Tangential<f64, f64>, b: Tangential<f64, f64>) -> Tangential<f64, f64> {
    add(
        a,
        Tangential {
            torque_i: -b.torque_i,
            torque_j: -b.torque_j,
            force: -b.force,
            dudx: -b.dudx,
        },
    )
}

#[inline]
fn sq(v: f64) -> f64 {
    v * v
}

#[inline]
pub(super) fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// The normal n, the distance d and the pointers' (cos a, sin a) `ci`,
/// `cj` of a contact at `rel` = x_j - x_i with body rotations `rot_*`.
#[inline]
pub(super) fn angles_at(
    rel: [f64; 2],
    rot_i: [f64; 2],
    rot_j: [f64; 2],
    ptr: &Pointers,
) -> ([f64; 2], f64, [f64; 2], [f64; 2]) {
    let d = (rel[0] * rel[0] + rel[1] * rel[1]).sqrt();
    let n = [rel[0] / d, rel[1] / d];
    let t = [-n[1], n[0]];
    let pi = rotate(ptr.p_i, rot_i);
    let pj = rotate(ptr.p_j, rot_j);
    (n, d, [dot(pi, n), dot(pi, t)], [-dot(pj, n), -dot(pj, t)])
}

/// Rotates `v` by the rotation (cos, sin).
#[inline]
pub fn rotate(v: [f64; 2], rot: [f64; 2]) -> [f64; 2] {
    [rot[0] * v[0] - rot[1] * v[1], rot[1] * v[0] + rot[0] * v[1]]
}

#[inline]
pub(super) fn unrotate(v: [f64; 2], rot: [f64; 2]) -> [f64; 2] {
    rotate(v, [rot[0], -rot[1]])
}

/// (sin b, cos b) of b = a_j - a_i.
#[inline]
pub(super) fn rel_angle(ci: [f64; 2], cj: [f64; 2]) -> (f64, f64) {
    (cj[1] * ci[0] - cj[0] * ci[1], cj[0] * ci[0] + cj[1] * ci[1])
}

/// sin^2(b/2) = (1 - cos b)/2, accurate for small b.
#[inline]
pub(super) fn half_versine(sb: f64, cb: f64) -> f64 {
    if cb > 0.0 {
        0.5 * sb * sb / (1.0 + cb)
    } else {
        0.5 * (1.0 - cb)
    }
}
