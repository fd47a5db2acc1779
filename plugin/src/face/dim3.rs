use super::{Narrow, Wide};
use crate::contact::spatial::rotation_by_vector;
use crate::contact::spatial::{SpatialBatch, SpatialLanes};
use crate::contact::{
    ForceJump, PairModel, SlipGrowth, SpatialFlatGeometry, SpatialFlatPointers, SpatialOutput,
    SpatialPointers,
};
use crate::kernel::{Batched, Flat, Kernel, Pair, PairGeometry};
use glam::{DQuat, DVec3};

/// A vector of the physics (f64, whatever the world's precision).
pub type Vector = DVec3;
/// An angular velocity or torque of the physics.
pub type AngVector = DVec3;

/// Number of components of a position.
pub const DIM: usize = 3;
/// A position, velocity or force as given and reported.
pub type Coords = [f64; 3];
/// A spin or torque as given and reported (rad/s, world frame).
pub type Spin = [f64; 3];
/// The orientation record the plugin keeps: a unit quaternion.
pub type Attitude = DQuat;
/// The body rotation the kernel takes.
pub type Rot = DQuat;
/// The contact pointers of one contact.
pub type Ptrs = SpatialPointers;
pub type Output = SpatialOutput;
pub type Jump = ForceJump<DVec3, DVec3>;
/// Force (x, y, z) and torque (x, y, z) of a body.
pub type Wrench = [f64; 6];

#[inline]
pub fn vector(c: Coords) -> Vector {
    DVec3::from_array(c)
}
/// (x, y, 0) as coordinates.
#[inline]
pub fn in_plane(x: f64, y: f64) -> Coords {
    [x, y, 0.0]
}
#[inline]
pub fn coords(v: Vector) -> Coords {
    v.to_array()
}
#[inline]
pub fn spin(s: Spin) -> AngVector {
    DVec3::from_array(s)
}
#[inline]
pub fn spin_coords(w: AngVector) -> Spin {
    w.to_array()
}
/// |w|.
#[inline]
pub fn spin_norm(w: AngVector) -> f64 {
    w.length()
}
/// w . m.
#[inline]
pub fn spin_dot(w: AngVector, m: AngVector) -> f64 {
    w.dot(m)
}
/// The principal inertia of a sphere of moment `i`.
#[inline]
pub fn principal_inertia(i: f64) -> AngVector {
    DVec3::splat(i)
}
/// The pair model as the dimension uses it: in 3D with the twisting
/// spring of D&T section 2.2.3 (Wada et al. 2007) when
/// [`ModelOptions::twisting_on`](crate::contact::ModelOptions::twisting_on)
/// (by default with sliding, slipping with it).
#[inline]
pub fn pair_model(
    m: PairModel,
    c: &crate::material::ContactMaterial,
    o: &crate::contact::ModelOptions,
) -> PairModel {
    if o.twisting_on() {
        m.with_twisting(c, o.twisting_slips())
    } else {
        m
    }
}

/// The mass properties of a sphere of mass `mass` and moment of inertia
/// `inertia` centred on its body, in the world's precision.
pub fn sphere_mass(mass: f64, inertia: f64) -> crate::rapier::prelude::MassProperties {
    crate::rapier::prelude::MassProperties::new(
        crate::rapier::math::Vector::ZERO,
        mass.narrow(),
        principal_inertia(inertia).narrow(),
    )
}

/// The rotation of a body of attitude `a`, in the world's precision.
#[inline]
pub fn attitude_rotation(a: &Attitude) -> crate::rapier::math::Rotation {
    a.narrow()
}

/// The orientation and the moment of inertia of a user's body.
pub fn body_attitude(b: &crate::rapier::prelude::RigidBody) -> (Attitude, f64) {
    let i = b.mass_properties().local_mprops.principal_inertia();
    (b.rotation().wide(), i.x.wide())
}

#[inline]
pub fn force(w: &Wrench) -> Vector {
    DVec3::new(w[0], w[1], w[2])
}
#[inline]
pub fn torque(w: &Wrench) -> AngVector {
    DVec3::new(w[3], w[4], w[5])
}
/// Adds force `f` and torque `m`.
#[inline]
pub fn add(w: &mut Wrench, f: Vector, m: AngVector) {
    for k in 0..3 {
        w[k] += f[k];
        w[k + 3] += m[k];
    }
}
/// Subtracts force `f` and adds torque `m`.
#[inline]
pub fn sub_add(w: &mut Wrench, f: Vector, m: AngVector) {
    for k in 0..3 {
        w[k] -= f[k];
        w[k + 3] += m[k];
    }
}
/// Adds force `f`.
#[inline]
pub fn add_force(w: &mut Wrench, f: Vector) {
    for k in 0..3 {
        w[k] += f[k];
    }
}
/// Subtracts force `f`.
#[inline]
pub fn sub_force(w: &mut Wrench, f: Vector) {
    for k in 0..3 {
        w[k] -= f[k];
    }
}
#[inline]
pub fn wrench_finite(w: &Wrench) -> (bool, bool) {
    (force(w).is_finite(), torque(w).is_finite())
}
/// The sum of the components (non-finite if one is).
#[inline]
pub fn wrench_sum(w: &Wrench) -> f64 {
    w.iter().sum()
}

#[inline]
pub fn rotation(a: &Attitude) -> Rot {
    *a
}
/// Turns the attitude by spin `w` (world frame) over `dt`: q <- exp(w dt
/// / 2) q (spheres: no gyroscopic term), renormalised when `resync`
/// (every 1024 steps of the neighbour-list pipeline: a product of unit
/// quaternions drifts from unit length by rounding only); returns it.
#[inline]
pub fn turn(a: &mut Attitude, _prev: Rot, w: AngVector, dt: f64, resync: bool) -> Rot {
    if resync {
        turn_only(a, w, dt);
    } else if w != DVec3::ZERO {
        *a = rotation_by_vector(w * dt) * *a;
    }
    *a
}
/// The attitude advanced by a step, renormalised.
#[inline]
pub fn turn_only(a: &mut Attitude, w: AngVector, dt: f64) {
    if w != DVec3::ZERO {
        *a = (rotation_by_vector(w * dt) * *a).normalize();
    }
}
#[inline]
pub fn make_pointers(n: Vector, ri: Rot, rj: Rot) -> Ptrs {
    PairModel::make_spatial_pointers(n, ri, rj)
}
impl Kernel for Pair {
    type Geometry = PairGeometry;
    type History = Ptrs;
    #[inline]
    fn evaluate(
        m: &PairModel,
        g: &PairGeometry,
        h: Option<&mut Ptrs>,
        dt: f64,
        root: f64,
    ) -> Option<Output> {
        m.evaluate_spatial(g.rel, g.vrel, g.rot[0], g.rot[1], h, dt, root)
    }
    #[inline]
    fn energy_at_break(m: &PairModel, g: &PairGeometry, h: Option<&Ptrs>) -> f64 {
        m.spatial_energy_at_break(g.rel, g.rot[0], g.rot[1], h)
    }
}
impl Batched for Pair {
    const LANES: usize = crate::contact::spatial::LANES;
    type Lanes = SpatialLanes;
    type Batch = SpatialBatch;
    #[inline]
    fn batches(m: &PairModel) -> bool {
        m.lanes_apply()
    }
    #[inline]
    fn evaluate_batch(m: &PairModel, poses: &SpatialLanes, out: &mut SpatialBatch) {
        m.evaluate_spatial_lanes(poses, out);
    }
}
/// The tangential displacements of pair contact `g` and their rates at
/// spins `w` ([`PairModel::spatial_slip_growth`]).
#[inline]
pub(crate) fn pair_slip_growth(
    m: &PairModel,
    g: &PairGeometry,
    p: &Ptrs,
    w: [AngVector; 2],
) -> SlipGrowth {
    m.spatial_slip_growth(g.rel, g.vrel, g.rot, w, p)
}
/// The same of a grain on a surface: velocities `v` and spins `w` of the
/// grain and of the surface at the contact ([`PairModel::flat_spatial_slip_growth`]).
#[inline]
pub fn flat_slip_growth(
    m: &PairModel,
    g: &FlatGeo,
    p: &FlatPtrs,
    v: [Vector; 2],
    w: [AngVector; 2],
) -> SlipGrowth {
    m.flat_spatial_slip_growth(g, p, v, w)
}
/// Force on j of an output.
#[inline]
pub fn force_j(o: &Output) -> Vector {
    o.force_j
}
/// F_j . vrel + M_i . w_i + M_j . w_j.
#[inline]
pub fn power(j: &Jump, vrel: Vector, wi: AngVector, wj: AngVector) -> f64 {
    j.force_j.dot(vrel) + j.torque_i.dot(wi) + j.torque_j.dot(wj)
}

/// Where a grain meets a surface ([`crate::contact::flat::spatial`]).
pub type FlatGeo = SpatialFlatGeometry;
/// The history of a grain-surface contact.
pub type FlatPtrs = SpatialFlatPointers;
/// The world angular inertia of a dynamic surface's body and its inverse.
pub type Inertia = [Sym3; 2];

/// A symmetric 3x3 matrix in f64 (an inertia tensor): rapier's
/// `AngularInertia`, widened, with its product.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sym3 {
    m11: f64,
    m12: f64,
    m13: f64,
    m22: f64,
    m23: f64,
    m33: f64,
}

impl Sym3 {
    fn of(m: &crate::rapier::math::AngularInertia) -> Sym3 {
        Sym3 {
            m11: m.m11.wide(),
            m12: m.m12.wide(),
            m13: m.m13.wide(),
            m22: m.m22.wide(),
            m23: m.m23.wide(),
            m33: m.m33.wide(),
        }
    }

    /// The inverse (by the adjugate), zero where the matrix is singular.
    #[cfg(feature = "f32")]
    fn inverse(&self) -> Sym3 {
        let Sym3 {
            m11,
            m12,
            m13,
            m22,
            m23,
            m33,
        } = *self;
        let c11 = m22 * m33 - m23 * m23;
        let c12 = m13 * m23 - m12 * m33;
        let c13 = m12 * m23 - m13 * m22;
        let det = m11 * c11 + m12 * c12 + m13 * c13;
        if det == 0.0 || !det.is_finite() {
            return Sym3::default();
        }
        Sym3 {
            m11: c11 / det,
            m12: c12 / det,
            m13: c13 / det,
            m22: (m11 * m33 - m13 * m13) / det,
            m23: (m12 * m13 - m11 * m23) / det,
            m33: (m11 * m22 - m12 * m12) / det,
        }
    }

    /// M v, in the order of rapier's own product.
    #[inline]
    pub fn mul(&self, v: DVec3) -> DVec3 {
        DVec3::new(
            self.m11 * v.x + self.m12 * v.y + self.m13 * v.z,
            self.m12 * v.x + self.m22 * v.y + self.m23 * v.z,
            self.m13 * v.x + self.m23 * v.y + self.m33 * v.z,
        )
    }
}
/// The normal taken where a grain centre lies on a surface without one.
pub const DOWN: Vector = DVec3::NEG_Z;

/// The velocity at `p` of a body with velocity `vel`, spin `spin` and
/// centre of mass `com`: vel + spin x (p - com).
#[inline]
pub fn point_velocity(vel: Vector, spin: AngVector, com: Vector, p: Vector) -> Vector {
    vel + spin.cross(p - com)
}
/// The geometry of a grain at `centre` with rotation `rot_i` against a
/// surface (origin `origin`, rotation `rot_j`) at `distance` along `normal`.
#[inline]
pub fn flat_geometry(
    [normal, centre, origin]: [Vector; 3],
    distance: f64,
    [rot_i, rot_j]: [Rot; 2],
    normal_speed: f64,
) -> FlatGeo {
    crate::contact::FlatGeometry {
        normal,
        distance,
        centre,
        rot_i,
        origin,
        rot_j,
        normal_speed,
    }
}
/// The rotation of a pose, as the kernel takes it.
#[inline]
pub fn pose_rotation(p: &crate::rapier::math::Pose) -> Rot {
    p.rotation.wide()
}
#[inline]
pub fn flat_normal(g: &FlatGeo) -> Vector {
    g.normal
}
#[inline]
pub fn flat_centre(g: &FlatGeo) -> Vector {
    g.centre
}
/// The frames and anchor of a grain-surface contact made at `g`.
#[inline]
pub fn flat_pointers(g: &FlatGeo) -> FlatPtrs {
    SpatialFlatPointers::spatial(g)
}
impl Kernel for Flat {
    type Geometry = FlatGeo;
    type History = FlatPtrs;
    #[inline]
    fn evaluate(
        m: &PairModel,
        g: &FlatGeo,
        h: Option<&mut FlatPtrs>,
        dt: f64,
        root: f64,
    ) -> Option<Output> {
        m.evaluate_flat_spatial(g, h, dt, root)
    }
    #[inline]
    fn energy_at_break(m: &PairModel, g: &FlatGeo, h: Option<&FlatPtrs>) -> f64 {
        m.flat_spatial_energy_at_break(g, h)
    }
}
/// A force as an output holds it.
#[inline]
pub fn force_output(f: Vector) -> Vector {
    f
}
/// `t` plus the moment of force `f` at `lever`.
#[inline]
pub fn couple(t: AngVector, lever: Vector, f: Vector) -> AngVector {
    t + lever.cross(f)
}
/// The world angular inertia of a dynamic body and its inverse.
#[inline]
pub fn inertia(b: &crate::rapier::prelude::RigidBody) -> Inertia {
    let m = b.mass_properties();
    let inv = Sym3::of(&m.effective_world_inv_inertia);
    // rapier's inverse of an f32 inverse inertia overflows for a body of a
    // few microns (its determinant passes 1e38): invert it in f64 there
    #[cfg(feature = "f32")]
    let i = inv.inverse();
    #[cfg(feature = "f64")]
    let i = Sym3::of(&m.effective_angular_inertia());
    [i, inv]
}
/// The pose at `t` turned by the rotation vector `r`.
#[inline]
pub fn pose(t: Vector, r: AngVector) -> crate::rapier::math::Pose {
    crate::rapier::math::Pose::from_parts(t.narrow(), DQuat::from_scaled_axis(r).narrow())
}
/// `c` normalised, if finite and non-zero.
#[inline]
pub fn unit_vector(c: Coords) -> Option<Vector> {
    let v = DVec3::from_array(c);
    let n = v.length();
    (n.is_finite() && n > 0.0).then(|| v / n)
}
/// A box of half extents `h`.
#[inline]
pub fn cuboid(h: Vector) -> crate::rapier::prelude::SharedShape {
    crate::rapier::prelude::SharedShape::cuboid(h.x.narrow(), h.y.narrow(), h.z.narrow())
}
/// The volume factor of a surface's density: 1 (the collider's measure
/// is a volume).
#[inline]
pub fn slab(_thickness: f64) -> f64 {
    1.0
}
/// The orientation of a body as a surface reports it: its rotation
/// vector (axis times angle, rad).
#[inline]
pub fn orientation(b: &crate::rapier::prelude::RigidBody) -> Spin {
    b.rotation().wide().to_scaled_axis().to_array()
}
/// The leapfrog kinetic estimate of a body with an inertia tensor I:
/// `leapfrog` (the grains' estimate, the plugin's
/// `leapfrog_kinetic`) for the translation, and its rotational part
/// with w.I w for I w^2: 1/2 w_n . I w_(n+1) for equal steps, else
/// 1/2 w.I w - (dt_prev dt_next / 8) a.I a with w synchronized by half
/// the last step and a = I^-1 M.
#[inline]
pub fn body_kinetic(
    leapfrog: impl Fn((f64, f64), (Vector, AngVector), (Vector, AngVector), f64, f64) -> (f64, f64),
    (m, [i, inv]): (f64, &Inertia),
    (vel, w): (Vector, AngVector),
    (f, t): (Vector, AngVector),
    [dt_prev, dt_next]: [f64; 2],
) -> (f64, f64) {
    let zero = DVec3::ZERO;
    let (lin, _) = leapfrog((m, 1.0), (vel, zero), (f, zero), dt_prev, dt_next);
    let rot = if dt_prev == dt_next {
        0.5 * w.dot(i.mul(w)) + 0.5 * dt_next * w.dot(t)
    } else {
        let aw = inv.mul(t);
        let wh = w + aw * (0.5 * dt_prev);
        0.5 * wh.dot(i.mul(wh)) - 0.125 * dt_prev * dt_next * aw.dot(i.mul(aw))
    };
    (lin, rot)
}
