//! How near a contact's tangential springs are to a slip, for a time step
//! that resolves the elastic phase before a slip and only there: each
//! displacement (rolling |xi|, sliding |zeta_t|, twisting |phi|) with the
//! rate it grows at now, against its critical value (xi_crit, F_fric / k_s,
//! M_crit / k_t). A channel is *near a slip* when it reaches its critical
//! value within a look-ahead window at that rate, as a pair is near a touch
//! or a pull-off ([`crate::step`]); swings that stay below their limits are
//! not. The rates are the exact time derivatives of the displacements at
//! the current poses and velocities (the pointers fixed in the bodies,
//! docs of [`super::spatial`] and [`super::planar`]); the critical values
//! are taken as constant over the window.

use super::planar::{angles_at, half_versine, rel_angle};
use super::spatial::{tangential_part, twist, x_axis};
use super::{PairModel, Pointers, SpatialPointers};
use glam::{DQuat, DVec3};

/// A displacement's magnitude and the rate it grows at (d|u|/dt; |du/dt|
/// at u = 0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Growth {
    pub size: f64,
    pub rate: f64,
}

impl Growth {
    /// Of a signed scalar `u` changing at `du`.
    #[inline]
    pub fn scalar(u: f64, du: f64) -> Growth {
        Growth {
            size: u.abs(),
            rate: if u != 0.0 { du * u.signum() } else { du.abs() },
        }
    }

    /// Of a vector `u` changing at `du`.
    #[inline]
    pub fn vector(u: DVec3, du: DVec3) -> Growth {
        let size = u.length();
        Growth {
            size,
            rate: if size > 0.0 {
                u.dot(du) / size
            } else {
                du.length()
            },
        }
    }

    /// rate / `critical` if the displacement grows and reaches `critical`
    /// (finite, positive) within `window`, else 0.
    #[inline]
    pub fn slip_rate(&self, critical: f64, window: f64) -> f64 {
        let near = self.rate > 0.0 && self.size + self.rate * window >= critical;
        if near && critical > 0.0 && critical.is_finite() {
            self.rate / critical
        } else {
            0.0
        }
    }
}

/// The rolling, sliding and twisting displacements of a contact and their
/// rates (twisting zero in 2D and without the twisting spring).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlipGrowth {
    pub rolling: Growth,
    pub sliding: Growth,
    pub twisting: Growth,
}

impl PairModel {
    /// The critical displacements (xi_crit, F_fric / k_s, M_crit / k_t) at
    /// contact radius ratio x = y^2 and JKR normal force `normal_force`
    /// (eqs. 12, 20, 27); infinite for a channel that is off or does not
    /// slip.
    pub fn critical_displacements(&self, y: f64, normal_force: f64) -> [f64; 3] {
        let x = y * y;
        let rolling = self
            .rolling
            .map_or(f64::INFINITY, |rl| rl.critical_displacement);
        let sliding = match &self.sliding {
            Some(sl) if sl.slip => sl.friction_force(x, normal_force) / sl.stiffness_at(x).0,
            _ => f64::INFINITY,
        };
        let twisting = match &self.twisting {
            Some(tw) if tw.slip => tw.critical_torque_xy(x, y) / tw.stiffness,
            _ => f64::INFINITY,
        };
        [rolling, sliding, twisting]
    }

    /// The largest rate / critical displacement of the channels of `g` that
    /// reach their slip within `window` ([`Growth::slip_rate`]; 0 if none),
    /// at y = (a/a0)^(1/2) and the JKR normal force `normal_force`.
    pub fn slip_rate(&self, g: &SlipGrowth, y: f64, normal_force: f64, window: f64) -> f64 {
        let [r, s, t] = self.critical_displacements(y, normal_force);
        let rolling = g.rolling.slip_rate(r, window);
        let sliding = g.sliding.slip_rate(s, window);
        rolling.max(sliding).max(g.twisting.slip_rate(t, window))
    }

    /// The displacements of a 3D contact and their rates: `rel` x_j - x_i,
    /// `vrel` v_j - v_i, `rot` the body rotations, `spin` the angular
    /// velocities. With u = q f e_x fixed in the bodies, du/dt = omega x u:
    /// xi = R (u_i - u_j); zeta_t = c - (c.n) n, c = R_i u_i + R_j u_j, with
    /// dn/dt the part of vrel normal to n over d; dphi/dt = g.(omega_j -
    /// omega_i), g = dphi/dtheta_j (spatial module docs).
    pub fn spatial_slip_growth(
        &self,
        rel: DVec3,
        vrel: DVec3,
        [rot_i, rot_j]: [DQuat; 2],
        [wi, wj]: [DVec3; 2],
        ptr: &SpatialPointers,
    ) -> SlipGrowth {
        let d = rel.length();
        let n = rel / d;
        let (gi, gj) = (rot_i * ptr.frame_i, rot_j * ptr.frame_j);
        let (ui, uj) = (x_axis(gi), x_axis(gj));
        let (dui, duj) = (wi.cross(ui), wj.cross(uj));
        let (ri, rj, r) = (self.radius_i, self.radius_j, self.reduced_radius);
        let mut out = SlipGrowth::default();
        if self.rolling.is_some() {
            out.rolling = Growth::vector((ui - uj) * r, (dui - duj) * r);
        }
        if self.sliding.is_some() {
            let (c, dc) = (ui * ri + uj * rj, dui * ri + duj * rj);
            let dn = tangential_part(vrel, n) / d;
            out.sliding = tangential_growth([c, dc], [n, dn]);
        }
        if self.twisting.is_some() {
            let (phi, g) = twist(gi, gj, ui);
            out.twisting = Growth::scalar(phi, g.dot(wj - wi));
        }
        out
    }

    /// The displacements of a 2D contact and their rates: `rel` x_j - x_i,
    /// `vrel` v_j - v_i, `rot` the body rotations (cos, sin), `spin` the
    /// angular velocities. The pointers' angles from the line of centres
    /// change at omega_i - omega_n and omega_j - omega_n, omega_n = n x
    /// vrel / d: b = a_j - a_i at omega_j - omega_i, s = R_i sin a_i + R_j
    /// sin a_j (planar module docs).
    pub fn planar_slip_growth(
        &self,
        rel: [f64; 2],
        vrel: [f64; 2],
        [rot_i, rot_j]: [[f64; 2]; 2],
        [wi, wj]: [f64; 2],
        ptr: &Pointers,
    ) -> SlipGrowth {
        let (n, d, ci, cj) = angles_at(rel, rot_i, rot_j, ptr);
        let wn = (n[0] * vrel[1] - n[1] * vrel[0]) / d;
        let (ri, rj) = (self.radius_i, self.radius_j);
        let mut out = SlipGrowth::default();
        if self.rolling.is_some() {
            out.rolling = self.planar_rolling_growth(ci, cj, wj - wi);
        }
        if self.sliding.is_some() {
            let s = ri * ci[1] + rj * cj[1];
            let ds = ri * ci[0] * (wi - wn) + rj * cj[0] * (wj - wn);
            out.sliding = Growth::scalar(s, ds);
        }
        out
    }

    /// The rolling displacement 2 R sin(b / 2) of pointers at angles
    /// (cos, sin) `ci`, `cj` from the normal, b changing at `db`.
    #[inline]
    pub(super) fn planar_rolling_growth(&self, ci: [f64; 2], cj: [f64; 2], db: f64) -> Growth {
        let (sb, cb) = rel_angle(ci, cj);
        let h = half_versine(sb, cb);
        let r = self.reduced_radius;
        Growth::scalar(2.0 * r * h.sqrt().copysign(sb), r * (1.0 - h).sqrt() * db)
    }
}

/// The growth of the part c - (c.n) n of `c` normal to the unit `n`, with
/// c and n changing at `dc` and `dn`.
#[inline]
pub(super) fn tangential_growth([c, dc]: [DVec3; 2], [n, dn]: [DVec3; 2]) -> Growth {
    let dz = tangential_part(dc, n) - dn * n.dot(c) - n * dn.dot(c);
    Growth::vector(tangential_part(c, n), dz)
}

#[cfg(test)]
mod tests;
