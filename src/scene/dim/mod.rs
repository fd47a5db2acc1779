//! A scene prepared in one dimension: compiled once per dimension
//! ([`crate::planar::scene`], [`crate::spatial::scene`]) from this source,
//! with what differs in the dimension's `scene_face`. The scene as written,
//! its checks and the sweep are [`crate::scene`]'s, written once.

use super::world::SimError;
use crate::scene::{check_dimension, Scene, SceneError};
use std::path::Path;

mod place;
mod prepared;
pub(crate) mod surfaces;
pub use prepared::{BodyInfo, ImpactInfo, Prepared, Resolved};

use super::world::GrainInit;
use crate::material::Material;

/// Relaxation of an aggregate's grains (the dimension's `relax_with`).
pub(crate) type RelaxFn =
    fn(
        &[Material],
        &[(u32, u32, f64)],
        &[GrainInit],
        crate::contact::ModelOptions,
        &crate::step_control::TimeStepControl,
        &crate::relax::RelaxSettings,
        &mut dyn FnMut(f64),
    ) -> Result<(Vec<GrainInit>, crate::relax::RelaxReport), super::relax::RelaxError>;

/// The slowest rigid rotation period of an aggregate (the dimension's
/// `slow_period`).
pub(crate) type SlowPeriodFn = fn(
    &[Material],
    &[GrainInit],
    &[(usize, usize)],
    &dyn Fn(u32, u32) -> f64,
    &crate::contact::ModelOptions,
) -> f64;

/// Checks every field of `scene` (of this dimension), generates and
/// relaxes its aggregates and places its impactors, telling `progress`
/// what it is doing and the fraction of that done (see
/// [`Scene::prepare_with`]).
pub fn prepare_with(
    scene: &Scene,
    file: Option<&Path>,
    progress: &mut dyn FnMut(&str, f64),
) -> Result<Prepared, SceneError> {
    let dim = check_dimension(scene, file)?;
    if dim != super::face::DIM {
        return Err(SceneError {
            file: file.map(Path::to_path_buf),
            position: None,
            field: Some("dimension".into()),
            reason: format!(
                "a {dim}D scene where only {}D ones are taken (in 3D: coag run, check, sweep and convergence; coag::spatial::scene)",
                super::face::DIM,
            ),
        });
    }
    place::prepare(crate::scene::Preparation::new(scene, file)?, progress)
}

/// [`prepare_with`] without progress.
pub fn prepare(scene: &Scene, file: Option<&Path>) -> Result<Prepared, SceneError> {
    prepare_with(scene, file, &mut |_, _| {})
}

/// Sweep entry `index` of `scene` resolved.
pub fn resolve_at(
    scene: &Scene,
    file: Option<&Path>,
    index: usize,
) -> Result<Resolved, SceneError> {
    prepare(scene, file)?.at(index).map_err(|mut e| {
        e.file = file.map(Path::to_path_buf);
        e
    })
}

/// A simulation that cannot be built for a resolved scene, as a scene error:
/// a forced time step that cannot resolve the contacts names
/// `run.time_step.fixed`.
pub fn sim_error(file: Option<&Path>, e: &SimError) -> SceneError {
    SceneError {
        file: file.map(Path::to_path_buf),
        position: None,
        field: match e {
            SimError::UnresolvedStep { .. } => Some("run.time_step.fixed".into()),
            _ => None,
        },
        reason: e.to_string(),
    }
}
