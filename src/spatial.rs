//! The 3D glue: the rapier3d-f64 plugin and simulation of grains, compiled
//! from the one source shared with [`crate::planar`] (see
//! docs/dimensions.md), with the dimension's face ([`face`]), surfaces
//! (walls, obstacles) included.

pub use rapier3d_f64 as rapier;

/// The surfaces of the 3D plugin: walls, obstacles and their contacts (the
/// 2D source, with the dimension's face).
macro_rules! plugin_surfaces {
    () => {
        mod wall_contacts;
        mod wall_hooks;
        mod walls;
        pub use walls::{BrokenWallContact, Surface, SurfaceError, SurfaceId, WallContact};
    };
}

/// The surroundings of the 3D simulation: surfaces and gravity (the 2D
/// source, with the dimension's face).
macro_rules! world_surroundings {
    () => {
        #[path = "world/surroundings.rs"]
        mod surroundings;
        pub use surroundings::{SurfaceInit, SurfaceShape, Surroundings, SURFACE_THICKNESS};
    };
}

#[allow(clippy::duplicate_mod)]
#[path = "convergence/dim.rs"]
pub mod convergence;
#[allow(clippy::duplicate_mod)]
#[path = "experiment.rs"]
pub mod experiment;
#[allow(clippy::duplicate_mod)]
#[path = "growth/sim.rs"]
pub mod growth;
#[allow(clippy::duplicate_mod)]
#[path = "outcome.rs"]
pub mod outcome;
#[allow(clippy::duplicate_mod)]
#[path = "pair_run.rs"]
pub(crate) mod pair_run;
#[allow(clippy::duplicate_mod)]
#[path = "run/sim.rs"]
pub mod run;
#[allow(clippy::duplicate_mod)]
#[path = "scene/dim/mod.rs"]
pub mod scene;

/// The 3D surfaces have no outlines in a frame ([`crate::run::SurfaceOutline`]
/// is 2D).
mod outlines {
    pub fn surface_outlines(_: &super::world::Simulation) -> Vec<crate::run::SurfaceOutline> {
        Vec::new()
    }
}
#[allow(clippy::duplicate_mod)]
#[path = "plugin/mod.rs"]
pub mod plugin;
#[allow(clippy::duplicate_mod)]
#[path = "relax.rs"]
pub mod relax;
#[allow(clippy::duplicate_mod)]
#[path = "world.rs"]
pub mod world;

/// What the glue needs of the dimension: the 3D contact kernel
/// ([`crate::contact::spatial`]) with twisting, the body orientation as a
/// quaternion the plugin keeps, the spin a vector.
pub mod face {
    use crate::contact::spatial::rotation_by_vector;
    use crate::contact::spatial::{SpatialBatch, SpatialLanes};
    use crate::contact::{
        ForceJump, PairModel, SpatialFlatGeometry, SpatialFlatPointers, SpatialOutput,
        SpatialPointers,
    };
    use glam::{DQuat, DVec3};

    /// A snapshot of the simulation (cgs), as in 2D ([`super::run::Frame`]).
    pub use super::run::{frame, Frame};

    type Vector = DVec3;
    type AngVector = DVec3;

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
    /// The arguments of [`evaluate`].
    pub type Args = crate::contact::Poses<Vector, Rot>;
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

    /// The orientation and the moment of inertia of a user's body.
    pub fn body_attitude(b: &rapier3d_f64::prelude::RigidBody) -> (Attitude, f64) {
        let i = b.mass_properties().local_mprops.principal_inertia();
        (*b.rotation(), i.x)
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
    /// The contact at the poses of `a`, applying its slips to `p`.
    #[inline]
    pub fn evaluate(m: &PairModel, a: &Args, p: Option<&mut Ptrs>) -> Option<Output> {
        m.evaluate_spatial(a.rel, a.vrel, a.rot[0], a.rot[1], p, a.dt, a.root)
    }
    /// Stored energy at breaking, at distance `rel` and rotations `r`.
    #[inline]
    pub fn energy_at_break(m: &PairModel, rel: Vector, r: [Rot; 2], p: Option<&Ptrs>) -> f64 {
        m.spatial_energy_at_break(rel, r[0], r[1], p)
    }
    /// Whether the glue hands contacts to [`evaluate_lanes`] in batches.
    pub const BATCHED: bool = true;
    /// Contacts per batch of [`evaluate_lanes`].
    pub const LANES: usize = crate::contact::spatial::LANES;
    /// What [`evaluate_lanes`] gives.
    pub type Batch = SpatialBatch;
    /// The poses of a batch ([`SpatialLanes::set`]).
    pub type Lanes = SpatialLanes;
    /// Whether model `m`'s contacts go in lanes.
    #[inline]
    pub fn lanes_apply(m: &PairModel) -> bool {
        m.lanes_apply()
    }
    /// The contacts at `poses`, all of model `m`, at once into `b`
    /// ([`PairModel::evaluate_spatial_lanes`]). A lane not done must go
    /// through [`evaluate`].
    #[inline]
    pub fn evaluate_lanes(m: &PairModel, poses: &Lanes, b: &mut Batch) {
        m.evaluate_spatial_lanes(poses, b);
    }
    /// Whether lane `l` of `b` was evaluated.
    #[inline]
    pub fn lane_done(b: &Batch, l: usize) -> bool {
        b.done(l)
    }
    /// Lane `l`'s output and centre distance.
    #[inline]
    pub fn lane(b: &Batch, l: usize) -> (Output, f64) {
        b.lane(l)
    }
    /// Lane `l`'s force on j and torques on i and j.
    #[inline]
    pub fn lane_wrench(b: &Batch, l: usize) -> (Vector, AngVector, AngVector) {
        let [f, ti, tj] = b.wrench(l);
        (f, ti, tj)
    }
    /// Lane `l`'s JKR force, (a/a0)^(1/2), centre distance and normal energy.
    #[inline]
    pub fn lane_normal(b: &Batch, l: usize) -> [f64; 4] {
        b.normal(l)
    }
    /// Lane `l`'s stored energies: normal, rolling, sliding, twisting.
    #[inline]
    pub fn lane_energies(b: &Batch, l: usize) -> [f64; 4] {
        b.energies(l)
    }
    /// Lane `l`'s new pointers, if it is done and slipped (then [`lane`] has
    /// its output; a done lane without slip has all of it in [`lane_wrench`],
    /// [`lane_normal`] and [`lane_energies`]).
    #[inline]
    pub fn slipped_frames(b: &Batch, l: usize) -> Option<Ptrs> {
        b.slipped_frames(l)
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
    pub type Inertia = [rapier3d_f64::math::AngularInertia; 2];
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
    pub fn pose_rotation(p: &rapier3d_f64::math::Pose) -> Rot {
        p.rotation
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
    /// The grain-surface contact at `g`, applying its slips to `p`.
    #[inline]
    pub fn evaluate_flat(
        m: &PairModel,
        g: &FlatGeo,
        p: Option<&mut FlatPtrs>,
        dt: f64,
        root: f64,
    ) -> Option<Output> {
        m.evaluate_flat_spatial(g, p, dt, root)
    }
    #[inline]
    pub fn flat_energy_at_break(m: &PairModel, g: &FlatGeo, p: Option<&FlatPtrs>) -> f64 {
        m.flat_spatial_energy_at_break(g, p)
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
    pub fn inertia(b: &rapier3d_f64::prelude::RigidBody) -> Inertia {
        let m = b.mass_properties();
        [m.effective_angular_inertia(), m.effective_world_inv_inertia]
    }
    /// The pose at `t` turned by the rotation vector `r`.
    #[inline]
    pub fn pose(t: Vector, r: AngVector) -> rapier3d_f64::math::Pose {
        rapier3d_f64::math::Pose::from_parts(t, DQuat::from_scaled_axis(r))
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
    pub fn cuboid(h: Vector) -> rapier3d_f64::prelude::SharedShape {
        rapier3d_f64::prelude::SharedShape::cuboid(h.x, h.y, h.z)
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
    pub fn orientation(b: &rapier3d_f64::prelude::RigidBody) -> Spin {
        b.rotation().to_scaled_axis().to_array()
    }
    /// The leapfrog kinetic estimate of a body with an inertia tensor I:
    /// `leapfrog` (the grains' estimate, [`crate::spatial::plugin`]'s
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
            0.5 * w.dot(*i * w) + 0.5 * dt_next * w.dot(t)
        } else {
            let aw = *inv * t;
            let wh = w + aw * (0.5 * dt_prev);
            0.5 * wh.dot(*i * wh) - 0.125 * dt_prev * dt_next * aw.dot(*i * aw)
        };
        (lin, rot)
    }
}

/// What a scene needs of the dimension (see `crate::planar::scene_face`):
/// in 3D, positions as 3-vectors, orientations as rotation vectors, spins
/// as world-frame vectors; walls and obstacles, and an impactor shot at a
/// wall.
pub(crate) mod scene_face {
    use super::world::GrainInit;
    use crate::scene::{AggregateSpec, Turn};
    use glam::{DQuat, DVec3};

    pub type Point = [f64; 3];
    pub type Shape = crate::aggregate::ShapeStats3;

    /// A spin as written (rad/s, world frame; a number is about z).
    pub fn spin(t: &Turn) -> [f64; 3] {
        t.to_vector()
    }

    /// The unit vector towards where an impactor comes from: a number is an
    /// angle in the x-y plane, (cos phi, sin phi, 0); a vector is normalised.
    pub fn from_direction(t: &Turn) -> Result<Point, String> {
        match *t {
            Turn::Angle(phi) => {
                crate::scene::checks::finite(phi)?;
                let (s, c) = phi.sin_cos();
                Ok([c, s, 0.0])
            }
            Turn::Xyz(..) => {
                let u = DVec3::from_array(t.to_vector());
                if !u.is_finite() || u == DVec3::ZERO {
                    return Err(format!(
                        "must be a finite, non-zero direction, got {:?}",
                        u.to_array()
                    ));
                }
                Ok(u.normalize().to_array())
            }
        }
    }

    /// The rotation of a rotation vector (axis times angle, rad).
    fn rotation(t: &Turn) -> DQuat {
        DQuat::from_scaled_axis(DVec3::from_array(t.to_vector()))
    }

    /// The grains of aggregate `a` (centred, at rest) turned by its
    /// orientation, moved to its position, moving with v + omega x r.
    pub fn place_rigid(grains: &mut [GrainInit], a: &AggregateSpec) {
        let q = rotation(&a.orientation);
        let p = DVec3::from_array(a.position.to());
        let v = DVec3::from_array(a.velocity.to());
        let w = DVec3::from_array(a.spin.to_vector());
        for g in grains {
            let r = q * DVec3::from_array(g.position);
            g.position = (p + r).to_array();
            g.velocity = (v + w.cross(r)).to_array();
            g.spin = w.to_array();
        }
    }

    /// The grains turned by orientation `t` about the origin.
    pub fn turn(grains: &mut [GrainInit], t: &Turn) {
        let q = rotation(t);
        for g in grains {
            g.position = (q * DVec3::from_array(g.position)).to_array();
        }
    }

    pub(crate) use super::scene::surfaces::{check_surface_overlaps, placement_field, surface};

    /// Relaxation of an aggregate ([`super::relax`]).
    pub const RELAX: Option<super::scene::RelaxFn> = Some(super::relax::relax_with);
    /// The slowest rigid rotation period of an aggregate.
    pub const SLOW_PERIOD: Option<super::scene::SlowPeriodFn> = Some(super::relax::slow_period);
}
