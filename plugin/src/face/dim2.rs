use super::{Narrow, Wide};
use crate::contact::{
    FlatGeometry, FlatPointers, ForceJump, PairModel, PairOutput, Pointers, SlipGrowth,
};
use crate::kernel::{Flat, Kernel, Pair, PairGeometry};
/// A vector of the physics (f64, whatever the world's precision).
pub type Vector = glam::DVec2;
/// An angular velocity or torque of the physics (about z).
pub type AngVector = f64;

/// Number of components of a position.
pub const DIM: usize = 2;
/// A position, velocity or force as given and reported.
pub type Coords = [f64; 2];
/// A spin or torque as given and reported (counter-clockwise).
pub type Spin = f64;
/// The orientation record the plugin keeps: the body angle (rad).
pub type Attitude = f64;
/// The body rotation the kernel takes: (cos, sin) of the angle.
pub type Rot = [f64; 2];
/// The contact pointers of one contact.
pub type Ptrs = Pointers;
pub type Output = PairOutput;
pub type Jump = ForceJump;
/// Force (x, y) and torque of a body.
pub type Wrench = [f64; 3];

#[inline]
pub fn vector(c: Coords) -> Vector {
    Vector::new(c[0], c[1])
}
/// (x, y) as coordinates.
#[inline]
pub fn in_plane(x: f64, y: f64) -> Coords {
    [x, y]
}
#[inline]
pub fn coords(v: Vector) -> Coords {
    [v.x, v.y]
}
#[inline]
pub fn spin(s: Spin) -> AngVector {
    s
}
#[inline]
pub fn spin_coords(w: AngVector) -> Spin {
    w
}
/// |w|.
#[inline]
pub fn spin_norm(w: AngVector) -> f64 {
    w.abs()
}
/// w . m.
#[inline]
pub fn spin_dot(w: AngVector, m: AngVector) -> f64 {
    w * m
}
/// The principal inertia of a sphere of moment `i`.
#[inline]
pub fn principal_inertia(i: f64) -> AngVector {
    i
}
/// The pair model as the dimension uses it (2D: no twisting).
#[inline]
pub fn pair_model(
    m: PairModel,
    _c: &crate::material::ContactMaterial,
    _o: &crate::contact::ModelOptions,
) -> PairModel {
    m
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
    crate::rapier::math::Rotation::new(a.narrow())
}

/// The orientation and the moment of inertia of a user's body.
pub fn body_attitude(b: &crate::rapier::prelude::RigidBody) -> (Attitude, f64) {
    let i = b.mass_properties().effective_angular_inertia();
    (b.rotation().angle().wide(), i.wide())
}

#[inline]
pub fn force(w: &Wrench) -> Vector {
    Vector::new(w[0], w[1])
}
#[inline]
pub fn torque(w: &Wrench) -> AngVector {
    w[2]
}
/// Adds force `f` and torque `m`.
#[inline]
pub fn add(w: &mut Wrench, f: Vector, m: AngVector) {
    w[0] += f.x;
    w[1] += f.y;
    w[2] += m;
}
/// Subtracts force `f` and adds torque `m`.
#[inline]
pub fn sub_add(w: &mut Wrench, f: Vector, m: AngVector) {
    w[0] -= f.x;
    w[1] -= f.y;
    w[2] += m;
}
/// Adds force `f`.
#[inline]
pub fn add_force(w: &mut Wrench, f: Vector) {
    w[0] += f.x;
    w[1] += f.y;
}
/// Subtracts force `f`.
#[inline]
pub fn sub_force(w: &mut Wrench, f: Vector) {
    w[0] -= f.x;
    w[1] -= f.y;
}
#[inline]
pub fn wrench_finite(w: &Wrench) -> (bool, bool) {
    (w[0].is_finite() && w[1].is_finite(), w[2].is_finite())
}
/// The sum of the components (non-finite if one is).
#[inline]
pub fn wrench_sum(w: &Wrench) -> f64 {
    w[0] + w[1] + w[2]
}

#[inline]
pub fn rotation(a: &Attitude) -> Rot {
    [a.cos(), a.sin()]
}
/// Turns the attitude by spin `w` over `dt` and returns its rotation:
/// theta += w dt, with (cos, sin) rotated from `prev` by w dt
/// (renormalised) unless `resync` or the turn is large, when it is
/// computed from the angle.
#[inline]
pub fn turn(a: &mut Attitude, prev: Rot, w: AngVector, dt: f64, resync: bool) -> Rot {
    *a += w * dt;
    let phi = w * dt;
    if resync || phi.abs() > 1e-3 {
        [a.cos(), a.sin()]
    } else {
        // rotate the last (cos, sin) by phi (Taylor series),
        // renormalized; exact again every ROTATION_RESYNC steps
        let r = crate::contact::rotate(prev, crate::contact::rotation_by(phi));
        let k = 1.5 - 0.5 * (r[0] * r[0] + r[1] * r[1]);
        [r[0] * k, r[1] * k]
    }
}
/// The attitude advanced by a rapier step (the plugin's record).
#[inline]
pub fn turn_only(a: &mut Attitude, w: AngVector, dt: f64) {
    *a += w * dt;
}

#[inline]
pub fn make_pointers(n: Vector, ri: Rot, rj: Rot) -> Ptrs {
    PairModel::make_pointers([n.x, n.y], ri, rj)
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
        m.evaluate_from(g.rel.into(), g.vrel.into(), g.rot[0], g.rot[1], h, dt, root)
    }
    #[inline]
    fn energy_at_break(m: &PairModel, g: &PairGeometry, h: Option<&Ptrs>) -> f64 {
        m.energy_at_break(g.rot[0], g.rot[1], g.rel.into(), h)
    }
}
/// The tangential displacements of pair contact `g` and their rates at
/// spins `w` ([`PairModel::planar_slip_growth`]).
#[inline]
pub(crate) fn pair_slip_growth(
    m: &PairModel,
    g: &PairGeometry,
    p: &Ptrs,
    w: [AngVector; 2],
) -> SlipGrowth {
    m.planar_slip_growth(g.rel.into(), g.vrel.into(), g.rot, w, p)
}
/// The same of a grain on a surface: velocities `v` and spins `w` of the
/// grain and of the surface at the contact ([`PairModel::flat_slip_growth`]).
#[inline]
pub fn flat_slip_growth(
    m: &PairModel,
    g: &FlatGeo,
    p: &FlatPtrs,
    v: [Vector; 2],
    w: [AngVector; 2],
) -> SlipGrowth {
    m.flat_slip_growth(g, p, [v[0].into(), v[1].into()], w)
}
/// Force on j of an output.
#[inline]
pub fn force_j(o: &Output) -> Vector {
    Vector::new(o.force_j[0], o.force_j[1])
}
#[inline]
pub fn power(j: &ForceJump, vrel: Vector, wi: AngVector, wj: AngVector) -> f64 {
    j.power([vrel.x, vrel.y], wi, wj)
}

/// Where a grain meets a surface ([`crate::contact::flat`]).
pub type FlatGeo = FlatGeometry;
/// The history of a grain-surface contact.
pub type FlatPtrs = FlatPointers;
/// The angular inertia of a dynamic surface's body.
pub type Inertia = f64;
/// The normal taken where a grain centre lies on a surface without one.
pub const DOWN: Vector = Vector::new(0.0, -1.0);

/// The velocity at `p` of a body with velocity `vel`, spin `spin` and
/// centre of mass `com`: vel + spin x (p - com).
#[inline]
pub fn point_velocity(vel: Vector, spin: AngVector, com: Vector, p: Vector) -> Vector {
    Vector::new(vel.x - spin * (p.y - com.y), vel.y + spin * (p.x - com.x))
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
    FlatGeometry {
        normal: normal.to_array(),
        distance,
        centre: centre.to_array(),
        rot_i,
        origin: origin.to_array(),
        rot_j,
        normal_speed,
    }
}
/// The rotation of a pose, as the kernel takes it.
#[inline]
pub fn pose_rotation(p: &crate::rapier::math::Pose) -> Rot {
    [p.rotation.re.wide(), p.rotation.im.wide()]
}
#[inline]
pub fn flat_normal(g: &FlatGeo) -> Vector {
    Vector::from_array(g.normal)
}
#[inline]
pub fn flat_centre(g: &FlatGeo) -> Vector {
    Vector::from_array(g.centre)
}
/// The pointers of a grain-surface contact made at `g`.
#[inline]
pub fn flat_pointers(g: &FlatGeo) -> FlatPtrs {
    FlatPointers::new(g)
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
        m.evaluate_flat(g, h, dt, root)
    }
    #[inline]
    fn energy_at_break(m: &PairModel, g: &FlatGeo, h: Option<&FlatPtrs>) -> f64 {
        m.flat_energy_at_break(g, h)
    }
}
/// A force as an output holds it.
#[inline]
pub fn force_output(f: Vector) -> [f64; 2] {
    [f.x, f.y]
}
/// `t` plus the moment of force `f` at `lever`.
#[inline]
pub fn couple(t: AngVector, lever: Vector, f: Vector) -> AngVector {
    t + lever.x * f.y - lever.y * f.x
}
/// The angular inertia of a dynamic body.
#[inline]
pub fn inertia(b: &crate::rapier::prelude::RigidBody) -> Inertia {
    b.mass_properties().effective_angular_inertia().wide()
}
/// The pose at `t` turned by `angle`.
#[inline]
pub fn pose(t: Vector, angle: AngVector) -> crate::rapier::math::Pose {
    crate::rapier::math::Pose::new(t.narrow(), angle.narrow())
}
/// `c` over its length (`hypot`), if finite and non-zero.
#[inline]
pub fn unit_vector(c: Coords) -> Option<Vector> {
    let n = c[0].hypot(c[1]);
    (n.is_finite() && n > 0.0).then(|| Vector::new(c[0] / n, c[1] / n))
}
/// A rectangle of half extents `h`.
#[inline]
pub fn cuboid(h: Vector) -> crate::rapier::prelude::SharedShape {
    crate::rapier::prelude::SharedShape::cuboid(h.x.narrow(), h.y.narrow())
}
/// The volume factor of a surface's density: its slab `thickness` (the
/// collider's measure is an area).
#[inline]
pub fn slab(thickness: f64) -> f64 {
    thickness
}
/// The orientation of a body as a surface reports it: its angle.
#[inline]
pub fn orientation(b: &crate::rapier::prelude::RigidBody) -> Spin {
    b.rotation().angle().wide()
}
/// The leapfrog kinetic estimate of a body (the plugin's
/// `leapfrog_kinetic`, passed as `leapfrog`).
#[inline]
pub fn body_kinetic(
    leapfrog: impl Fn((f64, f64), (Vector, AngVector), (Vector, AngVector), f64, f64) -> (f64, f64),
    (m, inertia): (f64, &Inertia),
    vw: (Vector, AngVector),
    ft: (Vector, AngVector),
    [dt_prev, dt_next]: [f64; 2],
) -> (f64, f64) {
    leapfrog((m, *inertia), vw, ft, dt_prev, dt_next)
}
