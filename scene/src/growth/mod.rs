//! Growing an aggregate grain by grain with the full contact physics
//! (Dominik & Tielens 1997, section 4.8 and Fig. 19).
//!
//! A [`GrowthScene`] fixes a material, an MRN size distribution, a number of
//! grains, a seed and one or more runs, each with a velocity model
//! ([`VelocityModel::Low`] or [`VelocityModel::Draine`], see [`turbulence`]).
//! All runs use the same [`ImpactPlan`]: the same radii and, impact by
//! impact, the same candidate lines (direction and offset fraction).
//!
//! # One impact
//! 1. The line: the first candidate of the plan that touches the current
//!    aggregate (about its mass centre, see [`plan`]) at the JKR equilibrium
//!    overlap, as hit-and-stick placement accepts it, its direction taken
//!    in the aggregate's frame: an impact off-centre turns the aggregate,
//!    and the angle it turned (best rigid fit of its grains after cooling to
//!    their positions before the impact, the new grain where it first
//!    touched) is added up impact by impact.
//! 2. The grain starts on that line `start_gap` delta_c (of the pair it will
//!    touch) before first touching (overlap 0), moving along the line at the impact speed of
//!    the run's model, the aggregate at rest: the collision is computed in
//!    the aggregate's rest frame. The dynamics are Galilean invariant, so this
//!    is the collision of the centre-of-mass frame seen from another frame;
//!    the reported energy is the centre-of-mass one, mu v^2 / 2.
//! 3. The grain joins the running [`Simulation`](crate::step_control::Simulation) ([`Simulation::add_grain`](crate::step_control::Simulation::add_grain):
//!    time step and prediction distance re-resolved for the grains present)
//!    and the world is stepped with every sub-model of the scene's `physics`
//!    until the impact is over (see [`ImpactRecord::finish`]): *settled*
//!    (after the first contact, a window without contacts made or broken in
//!    which less than `settle.dissipation_fraction` of the reference energy,
//!    collision energy plus F_c delta_c of the first contact, was dissipated;
//!    window: `settle.window` or 50 shortest contact periods), *separating*
//!    (every fragment apart from the aggregate out of reach and receding: a
//!    bounce or chipped grains), or the time limit `settle.max_duration`.
//!    These are the criteria of [`crate::outcome::run_collision`], counted
//!    from the impact and applied to the grains still present.
//! 4. The aggregate is the fragment holding most of the grains it had before;
//!    every other grain (the bounced projectile, chipped grains) is recorded
//!    as lost and removed from the world.
//! 5. Cooling (when `cooling.enabled`, the default): the paper cools its
//!    initial clusters "numerically ... to get rid of any vibrational energy
//!    in the contacts" (section 3.1). Without it the binding energy released
//!    by every new contact (of order F_c delta_c, far above a low-velocity
//!    impact) would accumulate as vibration over hundreds of impacts. The
//!    rigid motion of the aggregate (momentum and angular momentum of the
//!    impact) is subtracted, then the world is stepped with a per-grain
//!    quench: after every step a grain whose velocity points against its
//!    force (F.v < 0) is stopped, and likewise its spin (M w < 0), until the
//!    kinetic energy is below `cooling.kinetic_fraction` F_c delta_c of the
//!    smallest grains present (or `cooling.max_duration`). This is steepest
//!    descent to the nearest equilibrium; contacts keep their rolling and
//!    sliding state. The energy removed is recorded
//!    ([`ImpactRecord::cooling_energy`]). Both runs are cooled alike.
//!
//! # What is recorded
//! Per impact ([`ImpactRecord`]): radius, speed, energy against E_roll and
//! E_break of the first contact, the line used, whether the grain stuck,
//! lost grains, contacts made and broken (and how many of the new ones are
//! between grains already in the aggregate: rolling into a neighbour), the
//! largest non-rigid displacement of the old grains, and the porosity before,
//! after, and for hit-and-stick placement on the same aggregate (their
//! difference, [`ImpactRecord::compaction`], is what the impact's
//! restructuring did to the porosity), and the largest error of the energy
//! ledger over the impact ([`ImpactRecord::ledger_error`]). Per run ([`GrowthRun`]): the final
//! aggregate with its bonded contacts, both 2D porosities
//! ([`crate::aggregate::stats`]) and the largest ledger error of its
//! impacts.
//!
//! # In 3D
//! A scene with `dimension: 3` grows spheres in space
//! ([`crate::spatial::growth`], [`GrowthRun3`]), the same steps with what
//! depends on the dimension in [`space`]: lines uniform in direction and
//! offset over the disk ([`crate::aggregate::Point::random_line`]) in the
//! aggregate's frame, its orientation a rotation (recorded as rotation
//! vectors), the rigid spin removed before cooling from the 3x3 inertia
//! tensor, and the porosity 1 - phi of the filling factor
//! ([`crate::aggregate::Aggregate3::filling_factor`]). The twisting spring
//! of Wada et al. (2007) is on with sliding unless `physics: (twisting:
//! false)`, as in every 3D simulation (2D growth scenes refuse the field).
//!
//! # Results in 3D (`scenes/growth/bpca3d.ron`: 100 ice monomers, 0.1 micron)
//! The plan's hit-and-stick aggregates of monomers are BPCA: over 8 seeds
//! their filling factor is that of the BPCA generator
//! ([`crate::aggregate::Aggregate3::bpca`], its own lines) to 2 - 4 % at
//! every N from 16 to 4096 (0.187, 0.150, 0.138, 0.137 at N = 16, 128,
//! 1024, 4096; generator 0.214, 0.156, 0.140, 0.137), fractal dimension
//! 2.91 (generator 2.88; Kozasa et al. 1992: 3) over N = 64 - 4096
//! (`examples/growth3d_bpca.rs`).
//!
//! | seed | run | filling factor | contacts | restructured impacts | steps |
//! |---|---|---|---|---|---|
//! | 1 | hit and stick (plan BPCA, at delta0) | 0.153 | 99 | - | - |
//! | 1 | low velocity, 10 cm/s (E = 1e-4 E_roll) | 0.141 | 102 | 2 of 99 | 4.63 M |
//! | 1 | 20 m/s (E = 3.8 - 7.6 E_roll), the scene's event rule (hold 256) | 0.297 | 180 | 31 of 99 | 5.51 M |
//! | 1 | 20 m/s, the bound rule | 0.186 | 188 | 42 of 99 | 40.4 M |
//!
//! At 10 cm/s, as in 2D, no contact broke and every grain stayed on the
//! grain it first touched; two grains rolled into a second one; the snap-in
//! of each new contact rings down through rolling slips (the impact energy
//! is 1/4000 of F_c delta_c), whose small displacements make later lines
//! hit other grains than in the BPCA of the same sequence. At 20 m/s no
//! contact broke either; the projectiles rolled into 71 (bound rule: 72)
//! further contacts, and 10 (17) contacts formed between old grains. The
//! sequence of restructuring impacts is chaotic: one seed's filling factor
//! moves by 0.1 with the step rule, and over 16 seeds the porosity under
//! the bound rule is 0.717 +- 0.044, under the event rule (hold 128, 20
//! seeds) 0.709 +- 0.041, paired difference -0.008 +- 0.014
//! (docs/numerics.md, "Growth").
//!
//! # Determinism
//! The plan is drawn from ChaCha8 streams of the seed; the simulation is
//! single-threaded and iterates no hash map. The same scene gives the same
//! records and aggregates bit for bit (wall times aside). Runs are
//! independent and may run in parallel ([`grow_all`]).
//!
//! # Size range and cost
//! The MRN distribution (Mathis, Rumpl & Nordsieck 1977), dn/da ~ a^-3.5,
//! is usually quoted for radii of about 0.005 to 0.25 micron. Here the grains
//! are ice (as in the paper's Fig. 19) and `scenes/growth/fig19.ron` uses
//! a_min = 0.025 micron and a_max = 0.25 micron, a factor 10, at the low end
//! of the range of radii that the grains of Fig. 19 appear to span. Why not
//! down to 0.005 micron:
//! (a) the time step follows the stiffest contact, i.e. the smallest grains
//! (contact periods grow as about r^(7/6): 1.3e-11 s at 0.005 micron,
//! 8.7e-11 s at 0.025 micron, 1.3e-9 s at 0.25 micron), while the
//! restructuring that matters is the slow rolling of the large grains, so a
//! factor 50 in radius costs about 6.5 times more steps per impact than a
//! factor 10; (b) with a^-3.5 over a factor 50, 99.95 % of the grains are
//! below 0.1 micron (0.15 expected above it among 300), so the large-grain
//! impacts that did the compaction in the paper would be missing; over a
//! factor 10, 2.8 % are above 0.1 micron (8 expected among 300).
//!
//! # The low-velocity limit
//! `Low(10.0)`: 10 cm/s puts the impact energy at 1e-5 to 2e-3 E_roll of the
//! first contact, far below any restructuring, and the 0.1 delta_c gap is
//! crossed in about 1e-9 s. The collision is nevertheless not hit and stick:
//! the binding energy released when the contact forms (of order F_c delta_c,
//! some 1e4 times the impact energy) pulls on the neighbours, and in open
//! chains of small grains this rolls them by a few hundredths of a radius
//! (occasionally a radius). No contact breaks; now and then a grain rolls
//! into a neighbour. The topology is that of hit and stick on the run's own
//! aggregate plus those extra contacts, but the small displacements make
//! later grazing lines hit other grains than in the BPCA built from the
//! same sequence, so the two networks soon differ grain by grain while their
//! statistics (porosity) agree.

//! # Results (`scenes/growth/fig19.ron`: 300 ice grains, 0.025 - 0.25 micron)
//! 2D porosity, hull (1 - A_disks / A_hull) and gyration definitions
//! ([`crate::aggregate::stats`]); the paper: about 66 % and 53 %.
//!
//! | seed | run | hull | gyration | contacts |
//! |---|---|---|---|---|
//! | 19 | hit and stick (BPCA, no physics) | 64.4 % | 67.1 % | 305 |
//! | 19 | low velocity | 64.4 % | 65.4 % | 311 |
//! | 19 | turbulent (the scene's hold of 256) | 52.6 % | 53.7 % | 386 |
//! | 19 | turbulent, the hold of 128 | 55.5 % | 46.9 % | 386 |
//!
//! An earlier version of the code gave, for seed 19, 64.2 %,
//! 66.1 % and 316 contacts at low velocity, 55.6 %, 49.6 % and 377 turbulent,
//! and 56.7 %, 51.5 % and 398 with [`PairForm::LessCoupled`]; for seed 20
//! 57.6 %, 58.2 % and 304 (hit and stick), 59.6 %, 56.6 % and 316 (low
//! velocity), 52.6 %, 52.6 % and 373 (turbulent). The paragraph below is
//! about those runs.
//!
//! Over 8 seeds, BPCA of this distribution has a hull porosity of 62 +- 2 %
//! at 300 grains (66 % at 1000). No grain bounced or was lost (the less
//! coupled run broke 2 contacts, the others none). The low-speed runs kept
//! the hit-and-stick network (no contact broke; 17 extra contacts in each
//! from grains rolling into a neighbour). In the turbulent runs (speeds 83 -
//! 1109 cm/s, 80 % of them 490 - 850 cm/s) 36 % and 40 % of the impacts
//! restructured the aggregate, but the few largest grains did most of it
//! (seed 20 in parentheses): the 5 (4) impacts of grains above 0.15 micron,
//! at 2.6 - 32 E_roll, made 22 of 46 (18 of 40) of the contacts between
//! grains already in the aggregate and moved grains by up to 11 (27) radii;
//! intermediate grains (0.06 - 0.16 micron, up to a few E_roll) restructured
//! in 22 of 30 (20 of 29) impacts, those that did with on average more
//! smaller grains at the site (6.8 against 0.9; 5.2 against 4.3 for seed 20;
//! small samples). These runs are chaotic: a change of the arithmetic at the
//! rounding level (e.g. another JKR inversion) gives other aggregates with
//! the same statistics (an earlier version gave 62.8 % and 53.8 % for seed 19).
//! Wall time then, one core per run on two cores: 2 and 2.4 min (seed 19),
//! 1.9 and 2.3 min (seed 20), 3.2 min (less coupled); 1.1e7 - 1.6e7 steps
//! per run. Now (seed 19, one core of a shared machine): 7.2 and 10.7 min,
//! 1.09e7 and 1.28e7 steps; the largest ledger error of an impact 2.0e-4
//! and 5.6e-4.

pub mod plan;
pub mod report;
pub mod scene;
pub mod space;
pub mod turbulence;

pub use plan::{Hit, ImpactPlan};
pub use scene::{Cooling, Distribution, GrowthScene, GrowthSetup, RunSpec};
pub use space::GrowthPoint;
pub use space::{Aim, Aim3};
pub use turbulence::{Body, PairForm, Turbulence, VelocityModel};

use crate::aggregate::{AggregateError, AggregateOf};
use crate::energy::Dissipated;
use crate::outcome::Finish;
use crate::scene::SceneError;
use crate::GrainId;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::fmt;

/// What happened in one impact (cgs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactRecord {
    /// Impact index k (grain k of the plan; grain 0 seeds the aggregate).
    pub impact: u32,
    pub radius: f64,
    /// Impact speed relative to the aggregate (cm/s).
    pub speed: f64,
    /// Collision energy in the centre-of-mass frame, mu v^2 / 2 (erg).
    pub energy: f64,
    /// E_roll and E_break of the first contact (equations convention, the
    /// simulation's springs) (erg).
    pub e_roll: f64,
    pub e_break: f64,
    /// Grains in the aggregate before the impact.
    pub aggregate_grains: usize,
    /// Candidate line used, its direction angle (in the aggregate's frame;
    /// 3D: the azimuth in (-pi, pi], with the polar angle from +z in
    /// [0, pi]) and offset fraction (2D signed, 3D |b| / (B + r) in [0, 1)).
    pub candidate: usize,
    pub phi: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polar: Option<f64>,
    pub fraction: f64,
    /// Orientation of the aggregate's frame at the impact, and the angle by
    /// which the impact (and cooling) turned it (rad, best rigid fit of the
    /// grains to their positions before, the new one stuck where it first
    /// touched). 3D: the rotation angles in [0, pi], with the rotation
    /// vectors (axis times angle, world frame); the orientation after the
    /// impact is the turn composed on the left of the one before.
    pub orientation: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation_vector: Option<[f64; 3]>,
    pub turned: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turned_vector: Option<[f64; 3]>,
    /// Impact index of the grain touched first (the hit-and-stick partner
    /// on this aggregate), and its radius.
    pub partner: u32,
    pub partner_radius: f64,
    /// The site: grains of the aggregate within 3 radii of the projectile
    /// (centre to centre, where it first touches), and how many of them are
    /// smaller than it.
    pub site_grains: usize,
    pub site_smaller: usize,
    /// The grain belongs to the aggregate afterwards.
    pub stuck: bool,
    /// Impact indices of the grains lost (the projectile if it bounced,
    /// grains chipped off the aggregate).
    pub lost: Vec<u32>,
    /// Bonded pairs at the end that were not bonded at the start.
    pub new_contacts: usize,
    /// Of these, pairs of two grains already in the aggregate (a grain
    /// rolled into a neighbour).
    pub internal_new_contacts: usize,
    /// Contacts of the projectile at the end.
    pub projectile_contacts: usize,
    /// Pairs bonded at the start and not at the end.
    pub broken_contacts: usize,
    /// Largest non-rigid displacement of the old aggregate's grains, in
    /// their radii ([`max_nonrigid_displacement`](crate::outcome::max_nonrigid_displacement)).
    pub max_displacement: f64,
    /// Broken contacts, internal new contacts, or a displacement above
    /// [`VISIBLE_DISPLACEMENT`](crate::outcome::VISIBLE_DISPLACEMENT).
    pub restructured: bool,
    /// Porosity (2D hull, 3D 1 - filling factor: [`GrowthPoint::porosity`])
    /// before, with the grain stuck where it first touched at the JKR
    /// equilibrium overlap (hit and stick, the rest of the aggregate as it
    /// was), and after (once the impact is over, before cooling).
    pub porosity_before: f64,
    pub porosity_hit_and_stick: f64,
    pub porosity_after: f64,
    /// porosity_hit_and_stick - porosity_after: the porosity the impact's
    /// restructuring removed (negative: it opened the structure).
    pub compaction: f64,
    pub finish: Finish,
    /// Simulated time of the impact (s) and steps.
    pub duration: f64,
    pub steps: u64,
    /// Largest error of the energy ledger over the impact, |initial total -
    /// total| from where the grain was added, read at every check of the
    /// settling (200 steps), relative to the settling's reference energy:
    /// the collision energy plus F_c delta_c of the first contact, what the
    /// impact and the snap-in put into motion. (At 10 cm/s the snap-in is
    /// thousands of times the collision energy; the ledger's usual measure,
    /// relative to the kinetic energy, would weigh its ring-down against
    /// the collision alone.)
    #[serde(default)]
    pub ledger_error: f64,
    /// Energy dissipated during the impact, by channel (erg).
    pub dissipated: Dissipated,
    /// Cooling steps and the energy they removed (erg).
    pub cooling_steps: u64,
    pub cooling_energy: f64,
}

/// A grown aggregate and how it grew, in the plane (`[f64; 2]`) or in space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "GrowthRun")]
pub struct GrowthRunOf<V> {
    pub label: String,
    pub velocity: VelocityModel,
    pub impacts: Vec<ImpactRecord>,
    /// The final aggregate; each grain's tag is its impact index.
    pub aggregate: AggregateOf<V>,
    /// Bonded contacts as (impact index, impact index), smaller first, sorted.
    pub contacts: Vec<(u32, u32)>,
    /// Impact indices of all lost grains, in order of loss.
    pub lost: Vec<u32>,
    /// Porosity of the final aggregate ([`GrowthPoint::porosity`]: 2D hull
    /// porosity 1 - A_disks / A_hull, 3D 1 - filling factor), and the 2D
    /// gyration porosity (none in 3D).
    pub porosity: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub porosity_gyration: Option<f64>,
    /// Simulated time and steps, impacts and cooling included.
    pub simulated_time: f64,
    pub steps: u64,
    /// The largest [`ImpactRecord::ledger_error`] of the run.
    #[serde(default)]
    pub max_ledger_error: f64,
    /// Wall-clock time (s); the only field that is not reproducible.
    pub wall_seconds: f64,
}

/// A run grown in the plane.
pub type GrowthRun = GrowthRunOf<[f64; 2]>;
/// A run grown in space.
pub type GrowthRun3 = GrowthRunOf<[f64; 3]>;

/// Why a growth run failed.
#[derive(Debug)]
pub enum GrowthError {
    /// The simulation's error (a `SimError` of `coag-sim2d` or `coag-sim3d`).
    Sim(Box<dyn std::error::Error + Send + Sync>),
    Aggregate(AggregateError),
    Scene(SceneError),
}

impl fmt::Display for GrowthError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GrowthError::Sim(e) => write!(f, "{e}"),
            GrowthError::Aggregate(e) => write!(f, "{e}"),
            GrowthError::Scene(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for GrowthError {}

impl From<AggregateError> for GrowthError {
    fn from(e: AggregateError) -> Self {
        GrowthError::Aggregate(e)
    }
}
impl From<SceneError> for GrowthError {
    fn from(e: SceneError) -> Self {
        GrowthError::Scene(e)
    }
}

/// Grains of `frag` in `set`.
pub fn count_in(frag: &[GrainId], set: &HashSet<GrainId>) -> usize {
    frag.iter().filter(|g| set.contains(g)).count()
}

/// The dissipation between two ledger readings, by channel.
pub fn difference(a: Dissipated, b: Dissipated) -> Dissipated {
    a.since(&b)
}
