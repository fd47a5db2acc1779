//! Adhesive dust grains in a rapier world: the contact physics of Dominik &
//! Tielens (1997, ApJ 480, 647) with the contact pointers of Wada et al.
//! (2007, ApJ 661, 320), as a plugin. One source builds four crates, as
//! rapier does: `coag2d` (over rapier2d, f32), `coag3d` (rapier3d, f32),
//! `coag2d-f64` and `coag3d-f64`; the dimension and the precision are the
//! crate's features, the contact physics ([`coag_physics`]) is f64 in all.
//!
//! [`Adhesion`] keeps the grains (rapier bodies with one ball collider each),
//! the surfaces (any other collider grains may touch, with a material), the
//! contact registries keyed by the grain pair and by the (grain, surface)
//! pair, and the energy ledger. It reads the poses, computes every contact
//! force with [`crate::contact`] (grain pairs with the pair model, grains on
//! surfaces with the flat model of [`crate::contact::flat`]) and hands them
//! to the bodies; rapier does broad phase, narrow phase and integration, with
//! its own contact response switched off for pairs with a grain. Pairs with
//! no grain keep rapier's response, untouched.
//!
//! A rapier user who owns the world, in any unit system:
//! 1. [`Adhesion::in_units`] with the world's units (SI, cgs, ...); every
//!    argument and result is in them (materials stay the cgs records);
//! 2. grains: [`Adhesion::insert_grain`] builds body and collider, or
//!    [`Adhesion::attach`] makes the user's own ball collider a grain;
//!    [`Adhesion::add_surface`] gives every other collider a grain may touch
//!    its material (a grain touching an unregistered collider is an error);
//! 3. [`configure`] the integration parameters (one substep, no caps, no
//!    CCD, a prediction distance covering the pull-off gap: see
//!    [`Adhesion::prediction_distance`]), or check the user's own with
//!    [`Adhesion::check_integration`]; tell the plugin the world's gravity
//!    ([`Adhesion::set_gravity`]) for its ledger;
//! 4. [`Adhesion::apply_forces`] before every `PhysicsPipeline::step` (the
//!    forces go to the bodies as impulses; the user's own forces stay), and
//!    [`Adhesion::after_step`] after it;
//! 5. [`Adhesion::remove_grain`] / [`Adhesion::detach`] /
//!    [`Adhesion::remove_surface`] when a body leaves (purges its history).
//!
//! See `examples/plugin.rs`.
//!
//! The research application (`coag`) uses the cheaper neighbour-list mode
//! ([`Adhesion::use_neighbour_list`]): rapier's collision pipeline runs only
//! when a grain has moved more than half a skin distance, new contacts are
//! looked for among the pairs it found within the skin (grain pairs and
//! grain/surface pairs; the surfaces must then be fixed), and between runs
//! [`Adhesion::advance`] makes the symplectic Euler step rapier's
//! one-substep integration makes, gravity included. Same contacts, same
//! trajectories to rounding, 4.6 to 7.7 times faster in the step benchmarks.
//!
//! The code by room: `registry` (grains, contacts and pair models),
//! `forces` (the force evaluation of a step), `contacts` (grain-grain
//! contacts evaluated, made and broken), `walls` (surfaces and their
//! contacts with grains), `neighbours` (the neighbour list), `integrate`
//! (the grains' state and its step), `timestep` (what the time step and the
//! prediction distance follow), `ledger` (the energies), `user` (a user's
//! bodies and integration parameters), `memory` (the heap the plugin's
//! arrays hold) and `error`.

pub mod clock;
mod contacts;
mod error;
mod evaluation;
pub mod face;
mod forces;
pub mod guard;
mod integrate;
mod kernel;
#[cfg(feature = "dim3")]
mod lanes;
mod ledger;
mod memory;
mod neighbours;
pub mod parallel;
mod registry;
mod store;
mod timestep;
mod user;
mod wall_contacts;
mod wall_hooks;
mod walls;

#[cfg(all(feature = "dim2", feature = "dim3"))]
compile_error!("a coag plugin crate is 2D or 3D: features `dim2` and `dim3` exclude each other");
#[cfg(all(feature = "f32", feature = "f64"))]
compile_error!("a coag plugin crate is f32 or f64: features `f32` and `f64` exclude each other");

/// The rapier crate this plugin crate works with.
#[cfg(all(feature = "dim2", feature = "f32"))]
pub extern crate rapier2d as rapier;
#[cfg(all(feature = "dim2", feature = "f64"))]
pub extern crate rapier2d_f64 as rapier;
#[cfg(all(feature = "dim3", feature = "f32"))]
pub extern crate rapier3d as rapier;
#[cfg(all(feature = "dim3", feature = "f64"))]
pub extern crate rapier3d_f64 as rapier;

pub use coag_physics;
pub use coag_physics::{contact, critical_energy, energy, material, step, units};
pub use contact::ModelOptions;
pub use material::Material;
pub use units::Units;

pub use error::StepError;
pub use ledger::{Dissipated, Kinetic, Ledger, Stored};
pub use registry::{BrokenContact, Contact, Grain, GrainId};
pub use timestep::model_period;
pub use user::ConfigError;
pub use walls::{BrokenWallContact, Surface, SurfaceError, SurfaceId, WallContact};

use crate::contact::PairModel;
use face::Vector;
use face::{Narrow, Real, Wide};
use integrate::BodyState;
use neighbours::Neighbours;
use rapier::prelude::*;
use registry::ColliderMap;
use rustc_hash::FxHashMap;
use std::collections::HashMap;
use walls::SurfaceState;

/// Adhesive contacts for a rapier world.
pub struct Adhesion {
    units: Units,
    options: ModelOptions,
    materials: Vec<Material>,
    /// gamma12 (cgs) for unlike material pairs; 0 when absent.
    interface_energy: HashMap<(u32, u32), f64>,
    grains: Vec<Grain>,
    by_collider: ColliderMap,
    models: Vec<PairModel>,
    /// Index into `models` by (material i, material j, radius i, radius j bits).
    /// The two index maps are for lookups only: no result depends on their order.
    model_index: FxHashMap<(u32, u32, u64, u64), u32>,
    tangential: bool,
    /// Grain pairs evaluated four at a time in 3D, where the pair kernel has
    /// lanes ([`Adhesion::set_contact_lanes`]).
    lanes: bool,
    scratch: Vec<BodyState>,
    forces: Vec<face::Wrench>,
    /// The grain pairs' evaluations of a parallel step ([`parallel`]).
    pair_records: parallel::PairRecords,
    /// Each grain's grain pairs, for the parallel sum of their forces.
    incidence: parallel::Incidence,
    /// Event corrections asked for in the force evaluation under way.
    corrections: Vec<contacts::EventCorrection>,
    made: usize,
    /// The neighbour list of [`Adhesion::use_neighbour_list`]; `None`: new
    /// contacts come from rapier's narrow phase every step.
    neighbours: Option<Neighbours>,
    /// Where the grains' state is: the bodies, the record `scratch`, or both.
    sync: integrate::Sync,
    /// Steps since the rotations in `scratch` were last computed from the
    /// angles ([`integrate::ROTATION_RESYNC`] or more: recompute them).
    rotation_steps: u32,
    /// The non-grain colliders grains can touch, and their index by collider.
    surfaces: Vec<walls::Surface>,
    surface_index: FxHashMap<ColliderHandle, SurfaceId>,
    /// Surface states of the last force evaluation, parallel to `surfaces`.
    surface_states: Vec<SurfaceState>,
    /// Flat contact models, indexed by (grain material, surface material, radius bits).
    flat_models: Vec<PairModel>,
    flat_index: FxHashMap<(u32, u32, u64), u32>,
    /// Gravity (model units) of the plugin's integration and of the ledger.
    gravity: Vector,
    /// The bonded grain pairs (i < j), with their contact pointers when
    /// there are tangential springs, and those broken.
    pairs: store::Store<Contact, face::Ptrs>,
    /// The bonded grain-surface contacts, with their histories, and those broken.
    walls: store::Store<WallContact, face::FlatPtrs>,
    /// The energy ledger's accounts.
    ledger: ledger::Accounts,
    /// The time, the steps and the plan of the coming one.
    clock: clock::Clock,
    /// The grains' positions in f64 in an f32 world ([`face::Positions`]).
    positions: face::Positions,
    /// Grains and surfaces checked for start overlaps ([`guard`]).
    checked_grains: usize,
    checked_surfaces: usize,
}

/// Sets what the contact forces need of rapier's integration parameters,
/// and nothing else: the time step `dt`, one substep (exact symplectic
/// Euler: with more, an undamped contact gains energy), no speed cap (a
/// grain may be fast), no contact recycling (its distances would be stale)
/// and a prediction distance covering the pull-off gap and the motion of a
/// step ([`Adhesion::prediction_distance`]); all in the world's units.
/// The length unit, the solver iterations of rapier's own contacts and CCD
/// (which a grain's body must not use) stay the user's.
pub fn configure(params: &mut IntegrationParameters, dt: f64, prediction_distance: f64) {
    params.dt = dt.narrow();
    params.num_solver_iterations = 1;
    params.normalized_max_linear_velocity = Real::MAX;
    params.contact_recycling = false;
    params.normalized_prediction_distance =
        (prediction_distance / params.length_unit.wide()).narrow();
}

impl Adhesion {
    /// A plugin for a world in the unit system `units` (SI, cgs, or any
    /// consistent set, see [`Units`]): every argument and result of the API
    /// is in those units (positions, radii, speeds, forces, energies, time),
    /// except the physical records, which are cgs whatever the world's
    /// units: the materials of Table 1, the interface energies, and the
    /// sub-model `options` (xi_crit in cm, the damping time in s), so that
    /// `ModelOptions::default()` is the paper's model (xi_crit = 1 Å) in
    /// every world.
    pub fn in_units(units: Units, materials: Vec<Material>, options: ModelOptions) -> Adhesion {
        let mut scaled = options;
        scaled.xi_crit = options.xi_crit / units.length;
        scaled.damping_time = options.damping_time.map(|a| a / units.time);
        Adhesion {
            units,
            tangential: options.rolling || options.sliding,
            lanes: true,
            options: scaled,
            materials,
            interface_energy: HashMap::new(),
            grains: Vec::new(),
            by_collider: ColliderMap::default(),
            models: Vec::new(),
            model_index: FxHashMap::default(),
            scratch: Vec::new(),
            forces: Vec::new(),
            pair_records: Default::default(),
            incidence: Default::default(),
            corrections: Vec::new(),
            made: 0,
            neighbours: None,
            sync: integrate::Sync::Bodies,
            rotation_steps: integrate::ROTATION_RESYNC,
            surfaces: Vec::new(),
            surface_index: FxHashMap::default(),
            surface_states: Vec::new(),
            flat_models: Vec::new(),
            flat_index: FxHashMap::default(),
            gravity: Vector::ZERO,
            pairs: store::Store::default(),
            walls: store::Store::default(),
            ledger: ledger::Accounts::default(),
            clock: clock::Clock::default(),
            checked_grains: 0,
            checked_surfaces: 0,
            positions: face::Positions::default(),
        }
    }

    /// Replaces the sub-model options (cgs records, as for
    /// [`Adhesion::in_units`]), e.g. with a damping time from
    /// [`Adhesion::critical_damping_time`]; only before the first grain or
    /// surface (their contact models are made with the options).
    pub fn set_options(&mut self, options: ModelOptions) -> Result<(), ConfigError> {
        if !self.grains.is_empty() || !self.surfaces.is_empty() {
            return Err(user::err(
                "ModelOptions",
                "set the options before the first grain or surface",
            ));
        }
        let (interface, gravity) = (std::mem::take(&mut self.interface_energy), self.gravity);
        *self = Adhesion::in_units(self.units, std::mem::take(&mut self.materials), options);
        self.interface_energy = interface;
        self.gravity = gravity;
        Ok(())
    }

    /// Adds a material (cgs) for grains or surfaces; returns its index.
    pub fn add_material(&mut self, material: Material) -> u32 {
        self.materials.push(material);
        (self.materials.len() - 1) as u32
    }

    /// gamma12 (cgs) of two materials: 0 for like ones or when not set.
    pub(crate) fn gamma12(&self, mi: u32, mj: u32) -> f64 {
        if mi == mj {
            0.0
        } else {
            self.interface_energy
                .get(&(mi.min(mj), mi.max(mj)))
                .copied()
                .unwrap_or(0.0)
        }
    }

    /// Sets the interface energy gamma12 (cgs) of two unlike materials.
    pub fn set_interface_energy(&mut self, m1: u32, m2: u32, gamma12: f64) {
        self.interface_energy
            .insert((m1.min(m2), m1.max(m2)), gamma12);
    }

    pub fn units(&self) -> &Units {
        &self.units
    }

    /// The sub-model options in model units.
    pub fn options(&self) -> &ModelOptions {
        &self.options
    }

    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    /// Whether contacts of one pair model are evaluated four at a time in
    /// SIMD lanes (3D; the default) or one at a time: the same bits either
    /// way (`crate::contact::spatial::SpatialLanes`), for checks and
    /// benchmarks.
    pub fn set_contact_lanes(&mut self, on: bool) {
        self.lanes = on;
    }

    pub fn grains(&self) -> &[Grain] {
        &self.grains
    }

    pub fn grain_of(&self, collider: ColliderHandle) -> Option<GrainId> {
        self.by_collider.get(&collider).copied()
    }

    pub fn contacts(&self) -> &[Contact] {
        &self.pairs.list
    }

    /// Pair model of contact `k`.
    pub fn contact_model(&self, k: usize) -> &PairModel {
        &self.models[self.pairs.list[k].model as usize]
    }

    pub fn time(&self) -> f64 {
        self.clock.time
    }

    pub fn dissipated(&self) -> &Dissipated {
        &self.ledger.dissipated
    }

    /// Stored energy at the last [`Adhesion::apply_forces`] (after its slips).
    pub fn stored(&self) -> &Stored {
        &self.ledger.stored
    }

    /// Number of contacts made since the start (initial bonds excluded).
    pub fn contacts_made(&self) -> usize {
        self.made
    }

    pub fn broken_contacts(&self) -> &[BrokenContact] {
        &self.pairs.broken
    }

    /// Sets the gravity (model units) that the plugin's own integration
    /// ([`Adhesion::advance`]) applies to the grains and that the ledger's
    /// potential energy and kinetic estimate use. In a rapier step rapier
    /// applies gravity: give it the same vector.
    pub fn set_gravity(&mut self, gravity: face::Coords) {
        self.gravity = face::vector(gravity);
    }

    pub fn gravity(&self) -> face::Coords {
        face::coords(self.gravity)
    }
}

#[inline]
fn c_dist(rel: Vector) -> f64 {
    rel.length()
}
