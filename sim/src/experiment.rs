//! Collision experiments driven by scene files: a scene with one impactor,
//! prepared once (aggregates generated and relaxed), run at each speed of its
//! sweep; and the recipe inputs (section 4.7) of that collision. A scene
//! with a `grid` is a growth study over speed x impact parameter x seed
//! ([`coag_scene::grid`], `grid`). Compiled once per dimension
//! (`crate::experiment` is the 2D one).

mod grid;

use crate::critical_energy::{Convention, CriticalEnergies};
use crate::material::ContactMaterial;
use crate::outcome::{run_collision, run_collision_until, CollisionResult, Settle};
use crate::run;
use crate::scene::{BodyInfo, Prepared, Resolved};
use crate::world::{GrainInit, Simulation};
use coag_scene::grid::Grid;
use coag_scene::grid_summary::EnergyUnits;
use coag_scene::recipe::{Collision, Partner, Recipe};
use coag_scene::scene::{Body, Scene, SceneError, Speed};
use coag_scene::stop::Stop;
use coag_scene::sweep::{
    run_grid_records_until, run_records, run_records_until, SweepError, SweepOptions, SweepRecord,
};
use std::path::{Path, PathBuf};

/// A scene's velocity sweep.
pub struct SceneSweep {
    pub scene: Scene,
    pub path: Option<PathBuf>,
    pub prepared: Prepared,
    velocities: Vec<f64>,
    /// Given durations per entry (the scene's `run.durations`), if any;
    /// per speed in a growth study.
    durations: Vec<f64>,
    /// The growth study of a scene with a `grid`.
    grid: Option<grid::GrowthGrid>,
}

impl SceneSweep {
    /// Prepares `scene`; `velocities` replaces the speed list of its impactor
    /// (then the durations follow [`Prepared::final_state_duration`]). With
    /// a `grid` (a growth study) the entries are the grid's points
    /// ([`Grid::point`]) and [`SceneSweep::velocities`] their speeds.
    pub fn new(
        mut scene: Scene,
        path: Option<&Path>,
        velocities: Option<Vec<f64>>,
    ) -> Result<SceneSweep, SceneError> {
        let err = |reason: String| SceneError {
            file: path.map(Path::to_path_buf),
            position: None,
            field: Some("bodies".into()),
            reason,
        };
        let impactors = scene
            .bodies
            .iter()
            .filter(|b| matches!(b, Body::Impactor(_)))
            .count();
        if impactors != 1 {
            return Err(err(format!(
                "a collision experiment needs exactly one Impactor, the scene has {impactors}"
            )));
        }
        if let Some(v) = &velocities {
            for b in scene.bodies.iter_mut() {
                if let Body::Impactor(imp) = b {
                    imp.speed = Speed::Sweep(v.clone());
                    imp.shown.clear();
                }
            }
            scene.run.durations.clear();
        }
        let prepared = crate::scene::prepare(&scene, path)?;
        let velocities = scene
            .bodies
            .iter()
            .find_map(|b| match b {
                Body::Impactor(imp) => Some(imp.speed.values().to_vec()),
                _ => None,
            })
            .unwrap_or_default();
        let durations = scene.run.durations.clone();
        let (velocities, grid) = match &scene.grid {
            None => (velocities, None),
            Some(spec) => {
                let g = spec.grid(&velocities).map_err(|(f, reason)| SceneError {
                    file: path.map(Path::to_path_buf),
                    position: None,
                    field: Some(format!("grid.{f}")),
                    reason,
                })?;
                let g = grid::GrowthGrid::new(&scene, path, g, &prepared)?;
                (g.grid.velocities(), Some(g))
            }
        };
        Ok(SceneSweep {
            scene,
            path: path.map(Path::to_path_buf),
            prepared,
            velocities,
            durations,
            grid,
        })
    }

    pub fn velocities(&self) -> &[f64] {
        &self.velocities
    }

    /// The growth study's grid and energy units (`None`: a velocity sweep).
    pub fn growth(&self) -> Option<(&Grid, EnergyUnits)> {
        self.grid.as_ref().map(|g| (&g.grid, g.units))
    }

    /// The speeds the figure shows (`shown`), or all.
    pub fn shown(&self) -> Vec<f64> {
        self.scene
            .bodies
            .iter()
            .find_map(|b| match b {
                Body::Impactor(imp) if !imp.shown.is_empty() => Some(imp.shown.clone()),
                _ => None,
            })
            .unwrap_or_else(|| self.velocities.clone())
    }

    /// Simulated time limit of entry `index` (s).
    pub fn duration(&self, index: usize) -> f64 {
        self.durations
            .get(index)
            .copied()
            .or_else(|| self.prepared.final_state_duration(index))
            .unwrap_or(self.scene.run.duration)
    }

    pub fn resolved(&self, index: usize) -> Result<Resolved, SceneError> {
        self.prepared.at(index).map_err(|mut e| {
            e.file = self.path.clone();
            e
        })
    }

    /// The simulation of entry `index` and when to stop it: at its duration,
    /// or earlier once settled (see [`Settle`]) but not before a quarter of it.
    pub fn build(&self, index: usize) -> Result<(Simulation, Settle), String> {
        if let Some(g) = &self.grid {
            return g.build(index, &self.durations).map(|b| (b.0, b.1));
        }
        let r = self.resolved(index).map_err(|e| e.to_string())?;
        let control = self.scene.run_control_at(index);
        let sim = run::build(&r, &control).map_err(|e| e.to_string())?;
        let t = self.duration(index);
        Ok((
            sim,
            Settle {
                max_duration: t,
                min_duration: 0.25 * t,
                ..Settle::default()
            },
        ))
    }

    /// Runs entry `index` to its final state.
    pub fn run_one(
        &self,
        index: usize,
        progress: &mut dyn FnMut(f64),
    ) -> Result<CollisionResult, String> {
        let (mut sim, settle) = self.build(index)?;
        run_collision(&mut sim, &settle, progress).map_err(|e| e.to_string())
    }

    /// Runs the whole sweep (see [`run_records`]).
    pub fn run(
        &self,
        options: &SweepOptions,
        on_done: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Vec<SweepRecord>, SweepError> {
        self.run_until(options, on_done, Stop::NEVER)
    }

    /// [`SceneSweep::run`] that stops once `stop` is requested (see
    /// [`run_records_until`]).
    pub fn run_until(
        &self,
        options: &SweepOptions,
        on_done: &(dyn Fn(usize, usize) + Sync),
        stop: Stop,
    ) -> Result<Vec<SweepRecord>, SweepError> {
        if let Some(g) = &self.grid {
            let record = |i: usize, v: f64| g.record_until(i, v, &self.durations, stop);
            return run_grid_records_until(&g.grid, record, options, on_done, stop);
        }
        let record = |i: usize, v: f64| {
            let (mut sim, settle) = self.build(i)?;
            collision_record_until(i, v, &mut sim, &settle, stop)
        };
        run_records_until(&self.velocities, record, options, on_done, stop)
    }

    /// The recipe of this collision (section 4.7), from the resolved entry
    /// 0 (see [`recipe_of`]). Same-convention critical energies: the
    /// simulation's (`equations`).
    pub fn recipe(&self, xi_crit: f64) -> Result<Recipe, String> {
        let r = self.resolved(0).map_err(|e| e.to_string())?;
        recipe_of(&r, xi_crit)
    }
}

impl coag_scene::sweep::Sweep for SceneSweep {
    fn velocities(&self) -> &[f64] {
        SceneSweep::velocities(self)
    }
    fn run_until(
        &self,
        options: &SweepOptions,
        on_done: &(dyn Fn(usize, usize) + Sync),
        stop: Stop,
    ) -> Result<Vec<SweepRecord>, SweepError> {
        SceneSweep::run_until(self, options, on_done, stop)
    }
    fn recipe(&self, xi_crit: f64) -> Result<Recipe, String> {
        SceneSweep::recipe(self, xi_crit)
    }
    fn growth(&self) -> Option<(&Grid, EnergyUnits)> {
        SceneSweep::growth(self)
    }
    fn planned_steps(&self, index: usize) -> Result<f64, String> {
        let (sim, _) = self.build(index)?;
        Ok(self.duration(index) / sim.time_step())
    }
}

/// Runs collision `index` at `velocity` (cm/s) to its final state and its
/// record: outcome, budget, ledger error and steps.
pub fn collision_record(
    index: usize,
    velocity: f64,
    sim: &mut Simulation,
    settle: &Settle,
) -> Result<SweepRecord, String> {
    collision_record_until(index, velocity, sim, settle, Stop::NEVER)
}

/// [`collision_record`] that stops once `stop` is requested.
pub fn collision_record_until(
    index: usize,
    velocity: f64,
    sim: &mut Simulation,
    settle: &Settle,
    stop: Stop,
) -> Result<SweepRecord, String> {
    let res = run_collision_until(sim, settle, &mut |_| {}, stop).map_err(|e| e.to_string())?;
    Ok(collision_record_of(index, velocity, sim, res))
}

/// The record of run `index` at `velocity` whose result is `res`.
fn collision_record_of(
    index: usize,
    velocity: f64,
    sim: &Simulation,
    res: CollisionResult,
) -> SweepRecord {
    SweepRecord {
        index,
        velocity,
        outcome: res.outcome,
        budget: res.budget,
        ledger_error: sim.ledger().relative_error,
        time_step: sim.time_step(),
        steps: sim.steps(),
        growth: None,
    }
}

/// The recipe inputs of a resolved collision with one impactor:
/// - M1, M2 and m1 in eq. (35)'s roles ([`Collision::roles`]): body 1 is the
///   more massive body (the target, unless the impactor outweighs it), m1
///   its grain in the first touching pair;
/// - the typical contact: two like median grains of the target (the
///   cluster), whichever body is heavier; Table 3's column follows from M2
///   against that grain's mass;
/// - the first contact (E_stick): the first touching pair itself;
/// - n_c: the initial contacts within the two bodies.
pub fn recipe_of(r: &Resolved, xi_crit: f64) -> Result<Recipe, String> {
    let (imp, info) = r
        .bodies
        .iter()
        .find_map(|b| b.impact.as_ref().map(|i| (b, i)))
        .ok_or("the scene has no impactor")?;
    let target = r
        .bodies
        .get(info.target)
        .ok_or("the impactor's target is not a body of the scene")?;
    let material = |g: &GrainInit| &r.materials[g.material as usize];
    let mass = |g: &GrainInit| material(g).grain_mass(g.radius);
    let target_grain = info.first_touch.1.ok_or(
        "the recipe of section 4.7 is for two bodies of grains; the impactor's target is a wall",
    )?;
    let (gi, gt) = (&r.grains[info.first_touch.0], &r.grains[target_grain]);
    let partner = |b: &BodyInfo, g: &GrainInit| Partner {
        mass: b.mass,
        first_grain_mass: mass(g),
    };
    let contacts = |b: &BodyInfo| b.shape.as_ref().map_or(0, |s| s.contacts);
    let n_c = (contacts(imp) + contacts(target)).max(1) as f64;
    let collision = Collision::roles(partner(imp, gi), partner(target, gt), n_c);
    let mut cluster: Vec<&GrainInit> = r.grains[target.first_grain..][..target.grains]
        .iter()
        .collect();
    cluster.sort_by(|a, b| a.radius.total_cmp(&b.radius));
    let typical = cluster
        .get(cluster.len() / 2)
        .ok_or("the impactor's target has no grains")?;
    let gamma12 = r
        .interface_energies
        .iter()
        .find(|&&(a, b, _)| {
            (a, b) == (gi.material, gt.material) || (b, a) == (gi.material, gt.material)
        })
        .map_or(0.0, |e| e.2);
    let energies = |c: &ContactMaterial| {
        CriticalEnergies::new(c, xi_crit, Convention::Equations).map_err(|e| e.to_string())
    };
    let first = energies(&ContactMaterial::new(
        material(gi),
        gi.radius,
        material(gt),
        gt.radius,
        gamma12,
    ))?;
    let t = material(typical);
    let typical_energies = energies(&ContactMaterial::like(t, typical.radius, typical.radius))?;
    Recipe::from_contacts(collision, typical_energies, first, mass(typical))
        .map_err(|e| e.to_string())
}

/// Runs the collisions `build(index, velocity)` for every velocity of this
/// shard not already in the folder, in parallel, streaming each record as it
/// ends; then merges. `on_done(finished, total)` reports progress.
pub fn run_sweep<F>(
    velocities: &[f64],
    build: F,
    options: &SweepOptions,
    on_done: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<SweepRecord>, SweepError>
where
    F: Fn(usize, f64) -> Result<(Simulation, Settle), String> + Sync,
{
    let record = |i: usize, v: f64| {
        let (mut sim, settle) = build(i, v)?;
        collision_record(i, v, &mut sim, &settle)
    };
    run_records(velocities, record, options, on_done)
}
