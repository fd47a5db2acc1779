//! A grain on a flat surface in 3D: the 3D pair model ([`crate::contact::spatial`])
//! in the limit R_j -> infinity, as [`crate::contact::flat`] is the 2D one.
//!
//! # Bookkeeping
//! The geometry is that of the 2D flat ([`FlatGeometry`] with `DVec3`
//! vectors and `DQuat` rotations): n from the grain centre towards the
//! surface, d the distance, delta = R - d, R = R_i. A contact stores the two
//! contact frames of the pair model, fixed in the grain's frame (`p_i`) and
//! in the surface's (`p_j`), equal to the world frame with x axis n when made,
//! and the anchor A (surface frame, the foot of the normal when made). With
//! G_i = q_i p_i, G_j = q_s p_j, u_i = G_i e_x, u_j = G_j e_x (so u_i = n_i
//! and u_j = -n_j, the pointers of the pair model):
//! - rolling: xi = R (u_i - u_j), U_r = 2 k_r R^2 h, h = |u_i - u_j|^2 / 4;
//! - sliding: the pair's zeta_t is the tangential offset of the pointers'
//!   material points, P_i - P_j with P_i = x_i + R_i u_i, P_j = x_j - R_j u_j;
//!   as R_j -> infinity P_j becomes the anchor:
//!   s = (x_i + R u_i - A)_t (the part normal to n), U_s = k_s |s|^2 / 2;
//! - twisting: phi of the relative rotation G_j G_i^-1 (the pair's swing-twist
//!   split), U_t = k_t phi^2 / 2.
//!
//! Forces and torques are the gradients at fixed n in the surface frame, as
//! in 2D: on the grain -(F_n n + k_s s); the torque
//! M_i = k_r R^2 u_i x u_j - k_s R u_i x s + k_t phi g (g = dphi/dtheta_j of
//! the pair model); the surface gets the opposite force through the grain
//! centre and the couple -M_i.
//!
//! # Slips
//! The pair model's slips in the limit:
//! - rolling: u_i turns about e = u_i x u_j / |.| by -delta_b (the pair's
//!   a_i -> -delta_b, a_j -> 0), and the anchor moves with the grain's
//!   material point, by the tangential part of R (u_i' - u_i): s is unchanged
//!   exactly, and so is the twist (the swing from u_i' to u_j stays about e);
//! - sliding: the anchor moves by s - s_target, the frames stay;
//! - twisting: the surface's frame turns about u_j by the excess, which
//!   leaves u_i, u_j and s unchanged.
//!
//! Each slip changes only its channel's stored energy and dissipates its
//! loss; the evaluation reports how it changed the forces
//! ([`crate::contact::PairOutput::rolling_slip_jump`]). In the plane z = 0, with rotations
//! about z, this is the 2D flat model.

use super::super::reach::tangential_growth;
use super::super::spatial::{rotation_about, tangential_part, twist, x_axis};
use super::super::{Growth, JkrState, PairModel, SlipGrowth, Tangential};
use super::{FlatGeometry, FlatPointers};
use crate::contact::{SpatialEnergies, SpatialOutput};
use glam::{DQuat, DVec3};

/// Where a grain meets a surface in 3D.
pub type SpatialFlatGeometry = FlatGeometry<DVec3, DQuat>;

/// Contact history of a grain on a surface in 3D: `p_i` and `p_j` the
/// contact frames (grain frame, surface frame), whose x axes are u_i and u_j.
pub type SpatialFlatPointers = FlatPointers<DQuat, DVec3>;

/// The springs' generalized forces: torques, the force on the surface, dU/dx.
type Springs = Tangential<DVec3, DVec3>;

/// The state of a flat contact's springs at the current poses.
#[derive(Clone, Copy)]
struct Strain {
    /// World frames of grain and surface.
    gi: DQuat,
    gj: DQuat,
    /// Their x axes.
    ui: DVec3,
    uj: DVec3,
    /// Anchor in the world frame.
    anchor: DVec3,
    /// Sliding displacement s.
    s: DVec3,
}

impl SpatialFlatPointers {
    /// The frames and anchor of a contact made at `g`: both frames the world
    /// frame with x axis n, A the foot of the normal through the grain centre.
    pub fn spatial(g: &SpatialFlatGeometry) -> SpatialFlatPointers {
        let f = arc_from_x(g.normal);
        let foot = g.centre + g.normal * g.distance - g.origin;
        FlatPointers {
            p_i: (g.rot_i.conjugate() * f).normalize(),
            p_j: (g.rot_j.conjugate() * f).normalize(),
            anchor: g.rot_j.conjugate() * foot,
        }
    }
}

/// The shortest rotation from e_x to the unit `n`; from -e_x after a half
/// turn about e_z when n.e_x < 0, where `DQuat::from_rotation_arc(e_x, n)`
/// loses up to 1e-12 near n = -e_x (a rotation about e_z for n in the x-y
/// plane, either way).
fn arc_from_x(n: DVec3) -> DQuat {
    if n.x < 0.0 {
        DQuat::from_rotation_arc(DVec3::NEG_X, n) * DQuat::from_xyzw(0.0, 0.0, 1.0, 0.0)
    } else {
        DQuat::from_rotation_arc(DVec3::X, n)
    }
}

impl Strain {
    fn at(g: &SpatialFlatGeometry, ptr: &SpatialFlatPointers, r: f64) -> Strain {
        let (gi, gj) = (g.rot_i * ptr.p_i, g.rot_j * ptr.p_j);
        let (ui, uj) = (x_axis(gi), x_axis(gj));
        let anchor = g.origin + g.rot_j * ptr.anchor;
        let s = tangential_part(g.centre + ui * r - anchor, g.normal);
        Strain {
            gi,
            gj,
            ui,
            uj,
            anchor,
            s,
        }
    }

    /// h = sin^2(b/2) = |u_i - u_j|^2 / 4.
    fn versine(&self) -> f64 {
        0.25 * (self.ui - self.uj).length_squared()
    }

    /// The twist phi and dphi/dtheta_j.
    fn twist(&self) -> (f64, DVec3) {
        twist(self.gi, self.gj, self.ui)
    }

    /// Moves the anchor by `shift` (world frame), s by minus its tangential part.
    fn move_anchor(&mut self, shift: DVec3, n: DVec3) {
        self.anchor += shift;
        self.s -= tangential_part(shift, n);
    }

    /// The pointers of this strain at the poses of `g`.
    fn pointers(&self, g: &SpatialFlatGeometry) -> SpatialFlatPointers {
        FlatPointers {
            p_i: (g.rot_i.conjugate() * self.gi).normalize(),
            p_j: (g.rot_j.conjugate() * self.gj).normalize(),
            anchor: g.rot_j.conjugate() * (self.anchor - g.origin),
        }
    }
}

impl PairModel {
    /// [`PairModel::evaluate_flat`] in 3D, [`PairModel::evaluate_spatial`]
    /// for a grain (i) on a flat surface (j): applies any slip to the
    /// pointers and returns the force on the surface (`force_j`; the grain
    /// gets minus it), the torque on the grain (`torque_i`) and the couple on
    /// the surface about the grain centre (`torque_j` = -`torque_i`). `None`
    /// beyond the break overlap.
    #[inline]
    pub fn evaluate_flat_spatial(
        &self,
        g: &SpatialFlatGeometry,
        pointers: Option<&mut SpatialFlatPointers>,
        dt: f64,
        root: f64,
    ) -> Option<SpatialOutput> {
        let tangential = |ptr: &mut SpatialFlatPointers, s: JkrState, out: &mut SpatialOutput| {
            self.flat_spatial_tangential(ptr, g, s, out)
        };
        let delta = self.radius_i - g.distance;
        let (mut out, fn_total, ft) =
            self.evaluate_with::<2, _, _, _, _>([delta, root, dt], pointers, tangential, || {
                g.normal_speed
            })?;
        out.force_j = g.normal * fn_total + ft;
        Some(out)
    }

    /// Rolling, sliding and twisting on a flat: slips (each with its jump),
    /// stored energies, torques, tangential force, and dU/dx at fixed pointers.
    #[inline]
    fn flat_spatial_tangential(
        &self,
        ptr: &mut SpatialFlatPointers,
        g: &SpatialFlatGeometry,
        JkrState { x, y, force }: JkrState,
        out: &mut SpatialOutput,
    ) -> Springs {
        let (r, n) = (self.radius_i, g.normal);
        let mut st = Strain::at(g, ptr, r);
        let mut slipped = false;
        let jump = |a: &Springs, b: &Springs| self.spatial_jump(a, b, n, [x, y]);
        if let Some(rl) = &self.rolling {
            let h = st.versine();
            if h > self.critical_roll_versine {
                let before = self.flat_springs_at(&st, [x, y]);
                let w = st.ui.cross(st.uj);
                let sb = w.length();
                let axis = if sb > 0.0 {
                    w / sb
                } else {
                    st.ui.any_orthonormal_vector()
                };
                // u_i turns by -delta_b, the anchor follows its material point
                let delta_b = -self.roll_excess(sb, st.ui.dot(st.uj));
                let q = rotation_about(axis, -delta_b);
                let ui = q * st.ui;
                let s = st.s;
                st.move_anchor(tangential_part((ui - st.ui) * r, n), n);
                (st.gi, st.ui, st.s) = (q * st.gi, ui, s);
                let kr = rl.stiffness_at_xy(x, y).0;
                out.rolling_dissipated += 2.0 * kr * r * r * (h - st.versine());
                out.rolling_slip_jump = Some(jump(&before, &self.flat_springs_at(&st, [x, y])));
                slipped = true;
            }
            out.rolling_energy = 2.0 * rl.stiffness_at_xy(x, y).0 * r * r * st.versine();
        }
        if let Some(sl) = &self.sliding {
            let ks = sl.stiffness_at(x).0;
            let s2 = st.s.length_squared();
            if let Some(target) = sl.slip_target(s2.sqrt(), x, force) {
                let before = self.flat_springs_at(&st, [x, y]);
                let s_target = st.s * (target / s2.sqrt());
                st.move_anchor(st.s - s_target, n);
                st.s = s_target;
                out.sliding_dissipated += 0.5 * ks * (s2 - st.s.length_squared());
                out.sliding_slip_jump = Some(jump(&before, &self.flat_springs_at(&st, [x, y])));
                slipped = true;
            }
            out.sliding_energy = 0.5 * ks * st.s.length_squared();
        }
        // the twist (phi, dphi/dtheta_j) at the final strain, for the springs
        let mut twist_now = None;
        if let Some(tw) = &self.twisting {
            let kt = tw.stiffness;
            let phi = st.twist();
            let mut now = phi;
            let m_crit = tw.critical_torque_xy(x, y);
            if tw.slip && kt * phi.0.abs() > m_crit {
                let before = self.flat_springs_with(&st, [x, y], Some(phi));
                // the surface's frame turns about its own pointer
                st.gj = rotation_about(st.uj, (m_crit / kt).copysign(phi.0) - phi.0) * st.gj;
                now = st.twist();
                out.twisting_dissipated += 0.5 * kt * (phi.0 * phi.0 - now.0 * now.0);
                let after = self.flat_springs_with(&st, [x, y], Some(now));
                out.twisting_slip_jump = Some(jump(&before, &after));
                slipped = true;
            }
            out.twisting_energy = 0.5 * kt * now.0.powi(2);
            twist_now = Some(now);
        }
        if slipped {
            *ptr = st.pointers(g);
        }
        self.flat_springs_with(&st, [x, y], twist_now)
    }

    /// [`PairModel::flat_slip_growth`] in 3D ([`PairModel::spatial_slip_growth`]
    /// on a flat): u_i turns at w_i, u_j, n and the surface's frame at
    /// w_s, the anchor moves at `v_s`.
    pub fn flat_spatial_slip_growth(
        &self,
        g: &SpatialFlatGeometry,
        ptr: &SpatialFlatPointers,
        [v_i, v_s]: [DVec3; 2],
        [w_i, w_s]: [DVec3; 2],
    ) -> SlipGrowth {
        let (r, n) = (self.radius_i, g.normal);
        let st = Strain::at(g, ptr, r);
        let (dui, duj) = (w_i.cross(st.ui), w_s.cross(st.uj));
        let mut out = SlipGrowth::default();
        if self.rolling.is_some() {
            out.rolling = Growth::vector((st.ui - st.uj) * r, (dui - duj) * r);
        }
        if self.sliding.is_some() {
            let c = g.centre + st.ui * r - st.anchor;
            let dc = v_i + dui * r - v_s;
            out.sliding = tangential_growth([c, dc], [n, w_s.cross(n)]);
        }
        if self.twisting.is_some() {
            let (phi, dphi) = st.twist();
            out.twisting = Growth::scalar(phi, dphi.dot(w_s - w_i));
        }
        out
    }

    /// The springs' generalized forces at strain `st`, x = a/a0 (y = x^(1/2)).
    #[inline]
    fn flat_springs_at(&self, st: &Strain, xy: [f64; 2]) -> Springs {
        self.flat_springs_with(st, xy, None)
    }

    /// [`PairModel::flat_springs_at`] with the twist and dphi/dtheta_j of
    /// `st` when known (`None`: computed).
    #[inline]
    fn flat_springs_with(
        &self,
        st: &Strain,
        [x, y]: [f64; 2],
        twist_now: Option<(f64, DVec3)>,
    ) -> Springs {
        let r = self.radius_i;
        let mut res = Springs::default();
        if let Some(rl) = &self.rolling {
            let (kr, dkr) = rl.stiffness_at_xy(x, y);
            res.dudx += 2.0 * dkr * r * r * st.versine();
            res.torque_i += st.ui.cross(st.uj) * (kr * r * r);
        }
        if let Some(sl) = &self.sliding {
            let (ks, dks) = sl.stiffness_at(x);
            res.dudx += 0.5 * dks * st.s.length_squared();
            res.force += st.s * ks;
            res.torque_i -= st.ui.cross(st.s) * (ks * r);
        }
        if let Some(tw) = &self.twisting {
            let (phi, g) = twist_now.unwrap_or_else(|| st.twist());
            res.torque_i += g * (tw.stiffness * phi);
        }
        res.torque_j = -res.torque_i;
        res
    }

    /// Stored energies of a 3D flat contact at `g` without applying any slip;
    /// beyond the break overlap, [`PairModel::flat_spatial_energy_at_break`],
    /// booked as normal energy.
    pub fn flat_spatial_stored_energy(
        &self,
        g: &SpatialFlatGeometry,
        ptr: Option<&SpatialFlatPointers>,
    ) -> SpatialEnergies {
        let delta = self.radius_i - g.distance;
        let (normal, [rolling, sliding, twisting]) =
            self.stored_with(delta, |x| self.flat_spatial_springs(x, g, ptr));
        SpatialEnergies {
            normal,
            rolling,
            sliding,
            twisting,
        }
    }

    /// Stored energy of a 3D flat contact when it breaks.
    pub fn flat_spatial_energy_at_break(
        &self,
        g: &SpatialFlatGeometry,
        ptr: Option<&SpatialFlatPointers>,
    ) -> f64 {
        self.break_energy_with(|x| self.flat_spatial_springs(x, g, ptr))
    }

    /// Rolling, sliding and twisting energies at contact radius ratio x.
    fn flat_spatial_springs(
        &self,
        x: f64,
        g: &SpatialFlatGeometry,
        ptr: Option<&SpatialFlatPointers>,
    ) -> [f64; 3] {
        let Some(ptr) = ptr else {
            return [0.0; 3];
        };
        let r = self.radius_i;
        let st = Strain::at(g, ptr, r);
        let er = self
            .rolling
            .map_or(0.0, |rl| 2.0 * rl.stiffness_at(x).0 * r * r * st.versine());
        let es = self
            .sliding
            .map_or(0.0, |sl| 0.5 * sl.stiffness_at(x).0 * st.s.length_squared());
        let et = self
            .twisting
            .map_or(0.0, |tw| 0.5 * tw.stiffness * st.twist().0.powi(2));
        [er, es, et]
    }
}

#[cfg(test)]
mod tests;
