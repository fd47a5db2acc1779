//! Contact of a grain with a flat surface: the pair model in the limit
//! R_j -> infinity (LAMMPS's `fix wall/gran` with the `jkr` model).
//!
//! # Bookkeeping on a flat
//! The surface is treated as flat at the contact, a sphere of infinite
//! radius, so the reduced radius is the grain radius: R = R_i. The geometry
//! comes from a point query of the surface (parry's projection of the grain
//! centre x_i): n, the unit normal from the grain centre towards the
//! surface, and d, the distance from the centre to the surface (negative
//! when the centre is inside the body). Overlap delta = R_i - d; t = perp(n).
//!
//! A contact stores the grain's pointer p_i (grain frame, n when made), the
//! surface's pointer p_j (surface frame, -n when made) and an *anchor* A, a
//! material point of the surface (surface frame, the foot of the normal
//! through x_i when made). With cos a_i = p_i.n, sin a_i = t.p_i,
//! cos a_j = -p_j.n, sin a_j = -t.p_j:
//! - rolling: xi = R (p_i + p_j) keeps its form, |xi| = 2 R |sin(b/2)|,
//!   b = a_j - a_i, U_r = k_r R^2 (1 - cos b);
//! - sliding: the pair's s = R_i sin a_i + R_j sin a_j is t.(P_i - P_j), the
//!   tangential offset of the two pointers' material points P = x + R p (as
//!   t.x_i = t.x_j). P_j, a point of grain j at distance R_j from its centre,
//!   becomes the anchor as R_j -> infinity: s = t.(x_i + R_i p_i - A),
//!   U_s = k_s s^2 / 2.
//!
//! Forces and torques are the gradients of U_n + U_r + U_s at fixed n and t
//! in the surface frame (exact on a face; at a vertex of a polygon n turns
//! about the vertex, which changes U_s by k_s s t.(dn) n.(P_i - A), of order
//! k_s s delta per radian: neglected): on the grain -(F_n n + k_s s t) with F_n the
//! repulsive normal force, the torque M_i = k_r R^2 sin b - k_s s R_i cos a_i.
//! The surface gets the opposite force through the grain centre and the
//! couple -M_i, so that momentum and angular momentum are conserved.
//!
//! # Slip on a flat
//! The pair's opposite-arc rule for a rolling slip delta_b rotates p_i by
//! -delta_b w_j/(w_i + w_j) and p_j by delta_b w_i/(w_i + w_j), w = R cos a.
//! As R_j -> infinity p_i turns by -delta_b, p_j does not turn, and the arc
//! on j, R_j delta_b w_i/(w_i + w_j) -> R_i cos a_i delta_b, moves P_j along
//! the surface: the anchor moves so that s stays fixed (here exactly, not
//! only to first order). The pair's sliding slip turns both pointers by
//! z/(R_i + R_j) -> 0 while R_j times it -> z: the anchor moves along the
//! surface by z = s - s_target and the pointers stay, so b is unchanged.
//! Each slip changes only its own channel's stored energy, and dissipates
//! that energy's loss; as for a pair, the evaluation reports how the slip
//! changed the forces ([`PairOutput::rolling_slip_jump`]).

use super::planar::{add, dot, half_versine, rel_angle, rolling_forces, sub, unrotate};
use super::{rotate, rotation_by, Growth, JkrState, PairModel, PairOutput, SlipGrowth, Tangential};
use crate::material::ContactMaterial;

/// Where a grain meets a surface, in the world frame: `V` a vector, `R` a
/// body rotation ((cos, sin) in 2D, a unit `DQuat` in 3D, see
/// [`spatial`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatGeometry<V = [f64; 2], R = [f64; 2]> {
    /// Unit normal from the grain centre towards the surface.
    pub normal: V,
    /// Distance from the grain centre to the surface along `normal`.
    pub distance: f64,
    /// Grain centre and rotation.
    pub centre: V,
    pub rot_i: R,
    /// Origin and rotation of the surface's frame.
    pub origin: V,
    pub rot_j: R,
    /// Rate of change of `distance`: n.(v_surface - v_i), the surface's
    /// velocity taken at the foot of the normal.
    pub normal_speed: f64,
}

/// Contact history of a grain on a surface: `P` a pointer (2D) or contact
/// frame (3D, see [`spatial`]), `A` a point.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FlatPointers<P = [f64; 2], A = [f64; 2]> {
    /// Grain pointer p_i (grain frame).
    pub p_i: P,
    /// Surface pointer p_j (surface frame).
    pub p_j: P,
    /// Anchor A (surface frame).
    pub anchor: A,
}

impl FlatPointers {
    /// The pointers of a contact made at `g`: p_i = n, p_j = -n, A the foot
    /// of the normal through the grain centre.
    pub fn new(g: &FlatGeometry) -> FlatPointers {
        let n = g.normal;
        let foot = [
            g.centre[0] + g.distance * n[0] - g.origin[0],
            g.centre[1] + g.distance * n[1] - g.origin[1],
        ];
        FlatPointers {
            p_i: unrotate(n, g.rot_i),
            p_j: unrotate([-n[0], -n[1]], g.rot_j),
            anchor: unrotate(foot, g.rot_j),
        }
    }
}

/// (cos a, sin a) of both pointers and t.(x_i - A) at `g`.
fn angles(g: &FlatGeometry, ptr: &FlatPointers) -> ([f64; 2], [f64; 2], f64) {
    let n = g.normal;
    let t = [-n[1], n[0]];
    let pi = rotate(ptr.p_i, g.rot_i);
    let pj = rotate(ptr.p_j, g.rot_j);
    let a = rotate(ptr.anchor, g.rot_j);
    let offset =
        t[0] * (g.centre[0] - g.origin[0] - a[0]) + t[1] * (g.centre[1] - g.origin[1] - a[1]);
    ([dot(pi, n), dot(pi, t)], [-dot(pj, n), -dot(pj, t)], offset)
}

/// The sliding spring on a flat, U_s = k_s s^2 / 2: the force k_s s along t
/// on the surface, the torque -k_s s R_i cos a_i on the grain and its
/// opposite, the couple on the surface about the grain centre, and
/// dU/dx = s^2 dk_s/dx / 2, (k_s, dk_s/dx) = `k`.
#[inline]
fn flat_sliding_forces(
    (ks, dks): (f64, f64),
    s: f64,
    ri: f64,
    ci: [f64; 2],
) -> Tangential<f64, f64> {
    Tangential {
        torque_i: -ks * s * ri * ci[0],
        torque_j: ks * s * ri * ci[0],
        force: ks * s,
        dudx: 0.5 * dks * s * s,
    }
}

impl PairModel {
    /// The model of a grain of radius `radius` on a flat surface, with the
    /// contact material `c` of the two materials (its reduced radius is
    /// replaced by `radius`, R_j -> infinity).
    pub fn flat(c: &ContactMaterial, radius: f64, options: &super::ModelOptions) -> PairModel {
        let c = ContactMaterial {
            reduced_radius: radius,
            ..*c
        };
        PairModel::new(&c, radius, f64::INFINITY, options)
    }

    /// [`PairModel::evaluate_from`] for a grain (i) on a flat surface (j):
    /// applies any slip to the pointers and returns the force on the surface
    /// (`force_j`; the grain gets minus it), the torque on the grain
    /// (`torque_i`) and the couple on the surface about the grain centre
    /// (`torque_j` = -`torque_i`). `None` beyond the break overlap.
    #[inline]
    pub fn evaluate_flat(
        &self,
        g: &FlatGeometry,
        pointers: Option<&mut FlatPointers>,
        dt: f64,
        root: f64,
    ) -> Option<PairOutput> {
        let n = g.normal;
        let t = [-n[1], n[0]];
        let tangential = |ptr: &mut FlatPointers, s: JkrState, out: &mut PairOutput| {
            self.flat_tangential(ptr, g, s, out)
        };
        let delta = self.radius_i - g.distance;
        let (mut out, fn_total, ft) =
            self.evaluate_with::<1, _, _, _, _>([delta, root, dt], pointers, tangential, || {
                g.normal_speed
            })?;
        out.force_j = [fn_total * n[0] + ft * t[0], fn_total * n[1] + ft * t[1]];
        Some(out)
    }

    /// Rolling and sliding on a flat: slip, torque on the grain, tangential
    /// force on the surface, and dU/dx at fixed pointers; records in `out`
    /// how each slip changed them.
    #[inline]
    fn flat_tangential(
        &self,
        ptr: &mut FlatPointers,
        g: &FlatGeometry,
        JkrState { x, y, force }: JkrState,
        out: &mut PairOutput,
    ) -> Tangential<f64, f64> {
        let r = self.radius_i;
        let n = g.normal;
        let t = [-n[1], n[0]];
        let (mut ci, cj, mut offset) = angles(g, ptr);
        let mut res = Tangential::default();
        // moves the anchor by `shift` along t (t.(x_i - A) drops by `shift`)
        let move_anchor = |ptr: &mut FlatPointers, offset: &mut f64, shift: f64| {
            let da = unrotate([t[0] * shift, t[1] * shift], g.rot_j);
            ptr.anchor = [ptr.anchor[0] + da[0], ptr.anchor[1] + da[1]];
            *offset -= shift;
        };
        let ks = self.sliding.map_or((0.0, 0.0), |sl| sl.stiffness_at(x));
        let sliding_at = |ci: [f64; 2], offset: f64| match &self.sliding {
            Some(_) => flat_sliding_forces(ks, r * ci[1] + offset, r, ci),
            None => Tangential::default(),
        };
        let jump = |q| self.force_jump(q, [x, y], n);
        if let Some(rl) = &self.rolling {
            let (kr, dkr) = rl.stiffness_at_xy(x, y);
            let r2 = self.reduced_radius * self.reduced_radius;
            let (mut sb, mut cb) = rel_angle(ci, cj);
            let h = half_versine(sb, cb);
            if h > self.critical_roll_versine {
                // p_i turns by delta_b = -sign(b) (|b| - b_c); p_j stays
                let delta_b = -self.roll_excess(sb.abs(), cb).copysign(sb);
                let before = add(rolling_forces([kr, dkr], r, sb, h), sliding_at(ci, offset));
                let rot = rotation_by(-delta_b);
                ptr.p_i = rotate(ptr.p_i, rot);
                let sin_before = ci[1];
                ci = rotate(ci, rot);
                // the anchor follows the grain's contact point: s unchanged
                move_anchor(ptr, &mut offset, r * (ci[1] - sin_before));
                (sb, cb) = rel_angle(ci, cj);
                let h_after = half_versine(sb, cb);
                out.rolling_dissipated += 2.0 * kr * r2 * (h - h_after);
                let after = add(
                    rolling_forces([kr, dkr], r, sb, h_after),
                    sliding_at(ci, offset),
                );
                out.rolling_slip_jump = Some(jump(sub(after, before)));
                let l = (ptr.p_i[0] * ptr.p_i[0] + ptr.p_i[1] * ptr.p_i[1]).sqrt();
                ptr.p_i = [ptr.p_i[0] / l, ptr.p_i[1] / l];
            }
            let hv = half_versine(sb, cb);
            out.rolling_energy = 2.0 * kr * r2 * hv;
            res = rolling_forces([kr, dkr], r, sb, hv);
        }
        if let Some(sl) = &self.sliding {
            let ks = ks.0;
            let mut s = r * ci[1] + offset;
            if let Some(target) = sl.slip_target(s, x, force) {
                let before = sliding_at(ci, offset);
                let u_before = 0.5 * ks * s * s;
                move_anchor(ptr, &mut offset, s - target);
                s = target;
                out.sliding_dissipated += u_before - 0.5 * ks * s * s;
                out.sliding_slip_jump = Some(jump(sub(sliding_at(ci, offset), before)));
            }
            out.sliding_energy = 0.5 * ks * s * s;
            res = add(res, sliding_at(ci, offset));
        }
        res
    }

    /// Stored energies (normal, rolling, sliding) of a flat contact at `g`
    /// without applying any slip; beyond the break overlap, what
    /// [`PairModel::flat_energy_at_break`] gives, booked as normal energy.
    pub fn flat_stored_energy(
        &self,
        g: &FlatGeometry,
        ptr: Option<&FlatPointers>,
    ) -> (f64, f64, f64) {
        let delta = self.radius_i - g.distance;
        let (en, [er, es]) = self.stored_with(delta, |x| self.flat_springs(x, g, ptr));
        (en, er, es)
    }

    /// Stored energy of a flat contact when it breaks: the normal energy at
    /// the break overlap plus what the rolling and sliding springs hold.
    pub fn flat_energy_at_break(&self, g: &FlatGeometry, ptr: Option<&FlatPointers>) -> f64 {
        self.break_energy_with(|x| self.flat_springs(x, g, ptr))
    }

    /// The rolling and sliding displacements of a flat contact at `g` and
    /// their rates ([`PairModel::planar_slip_growth`] on a flat), with the
    /// grain's velocity and spin `v_i`, `w_i` and the surface's velocity at
    /// the contact and spin `v_s`, `w_s`: n, t and p_j turn with the
    /// surface, a_i at w_i - w_s; s = R sin a_i + t.(x_i - A) with A moving
    /// at `v_s`.
    pub fn flat_slip_growth(
        &self,
        g: &FlatGeometry,
        ptr: &FlatPointers,
        [v_i, v_s]: [[f64; 2]; 2],
        [w_i, w_s]: [f64; 2],
    ) -> SlipGrowth {
        let (ci, cj, offset) = angles(g, ptr);
        let mut out = SlipGrowth::default();
        if self.rolling.is_some() {
            out.rolling = self.planar_rolling_growth(ci, cj, w_s - w_i);
        }
        if self.sliding.is_some() {
            let (n, r) = (g.normal, self.radius_i);
            let a = rotate(ptr.anchor, g.rot_j);
            let arm = [
                g.centre[0] - g.origin[0] - a[0],
                g.centre[1] - g.origin[1] - a[1],
            ];
            let dv = [v_i[0] - v_s[0], v_i[1] - v_s[1]];
            // t turns at w_s: dt/dt = -w_s n
            let ds = r * ci[0] * (w_i - w_s) + dot([-n[1], n[0]], dv) - w_s * dot(n, arm);
            out.sliding = Growth::scalar(r * ci[1] + offset, ds);
        }
        out
    }

    /// Rolling and sliding energies of a flat contact at contact radius ratio x.
    fn flat_springs(&self, x: f64, g: &FlatGeometry, ptr: Option<&FlatPointers>) -> [f64; 2] {
        let (mut er, mut es) = (0.0, 0.0);
        if let Some(ptr) = ptr {
            let (ci, cj, offset) = angles(g, ptr);
            if let Some(rl) = &self.rolling {
                let (sb, cb) = rel_angle(ci, cj);
                er =
                    2.0 * rl.stiffness_at(x).0 * self.reduced_radius.powi(2) * half_versine(sb, cb);
            }
            if let Some(sl) = &self.sliding {
                let s = self.radius_i * ci[1] + offset;
                es = 0.5 * sl.stiffness_at(x).0 * s * s;
            }
        }
        [er, es]
    }
}

pub mod spatial;
#[cfg(test)]
mod tests;
