//! The growth scene: a RON file that drives [`super::grow`].
//!
//! ```ron
//! (
//!     material: "ice",
//!     distribution: (a_min: 2.5e-6, a_max: 2.5e-5),   // exponent: 3.5 (MRN) by default
//!     n_grains: 200,
//!     seed: 19,
//!     runs: [
//!         (label: "low velocity", velocity: Low(10.0)),
//!         (label: "turbulent", velocity: Draine((v_max: 5e4, l_max: 1e18, n_gas: 1e4, temperature: 20.0))),
//!     ],
//!     output: Some("out/fig19"),
//! )
//! ```
//! Every run grows its own aggregate from the same [`ImpactPlan`]. Optional
//! fields: `physics` (as in [`crate::scene::Physics`]), `settle`
//! ([`Settle`]: `max_duration` and `min_duration` count from each impact),
//! `cooling` ([`Cooling`]), `time_step` ([`TimeStepControl`]), `start_gap`
//! (the gap at which a grain starts, in delta_c of the pair it will touch,
//! default 0.1), `output` (folder for `growth.json`) and `dimension` (2, the
//! default, the paper's plane; or 3: spheres in space, see
//! `scenes/growth/bpca3d.ron`). Nothing else of a growth scene depends on
//! the dimension (it has no positions or vectors).

use super::plan::ImpactPlan;
use super::turbulence::VelocityModel;
use crate::aggregate::SizeDistribution;
use crate::contact::ModelOptions;
use crate::material::Material;
use crate::outcome::Settle;
use crate::scene::{Dimension, Physics, SceneError};
use crate::step_control::TimeStepControl;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A growth scene as written in a file (cgs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrowthScene {
    /// 2 (default: the paper's plane) or 3, as in scene files
    /// ([`Dimension`]).
    #[serde(default, skip_serializing_if = "Dimension::is_two")]
    pub dimension: Dimension,
    /// Table 1 material of every grain ("silicate" is quartz).
    pub material: String,
    pub distribution: Distribution,
    /// Grains in the sequence, the seed grain included.
    pub n_grains: usize,
    pub seed: u64,
    pub runs: Vec<RunSpec>,
    #[serde(default)]
    pub physics: Physics,
    #[serde(default)]
    pub settle: Settle,
    #[serde(default)]
    pub cooling: Cooling,
    #[serde(default)]
    pub time_step: TimeStepControl,
    /// Starting gap of a grain to the grain it will touch, in units of delta_c
    /// of that pair.
    #[serde(default = "default_start_gap")]
    pub start_gap: f64,
    /// Output folder for `growth.json` (relative to the working directory).
    #[serde(default)]
    pub output: Option<String>,
}

fn default_start_gap() -> f64 {
    0.1
}

/// dn/da ~ a^-exponent between a_min and a_max (cm).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Distribution {
    pub a_min: f64,
    pub a_max: f64,
    /// Default 3.5 (Mathis, Rumpl & Nordsieck 1977).
    #[serde(default = "default_exponent")]
    pub exponent: f64,
}

fn default_exponent() -> f64 {
    crate::aggregate::MRN_EXPONENT
}

impl Distribution {
    pub fn sizes(&self) -> SizeDistribution {
        SizeDistribution::PowerLaw {
            min: self.a_min,
            max: self.a_max,
            exponent: self.exponent,
        }
    }
}

/// One run: a label (used in output and figures) and its velocity model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub label: String,
    pub velocity: VelocityModel,
}

/// Numerical cooling between impacts (section 3.1 of the paper: clusters are
/// "numerically cooled in order to get rid of any vibrational energy in the
/// contacts"). See [`super`] for the procedure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Cooling {
    pub enabled: bool,
    /// Done when the kinetic energy is below this fraction of F_c delta_c of
    /// two of the smallest grains present. Default 1e-6.
    pub kinetic_fraction: f64,
    /// Steps between checks. Default 200.
    pub check_every: u64,
    /// Longest cooling (s). Default 2e-8.
    pub max_duration: f64,
}

impl Default for Cooling {
    fn default() -> Self {
        Cooling {
            enabled: true,
            kinetic_fraction: 1e-6,
            check_every: 200,
            max_duration: 2e-8,
        }
    }
}

/// A growth scene checked and resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct GrowthSetup {
    pub scene: GrowthScene,
    pub material: Material,
    pub sizes: SizeDistribution,
    pub plan: ImpactPlan,
    pub options: ModelOptions,
}

impl GrowthScene {
    /// Parses RON text; `file` names the source in errors (syntax errors
    /// carry line and column).
    pub fn from_ron(text: &str, file: Option<&Path>) -> Result<GrowthScene, SceneError> {
        crate::scene::parse_ron(text, file)
    }

    /// Reads and parses a growth scene file.
    pub fn load(path: &Path) -> Result<GrowthScene, SceneError> {
        crate::scene::parse_ron(&crate::scene::read_file(path)?, Some(path))
    }

    /// Pretty RON text.
    pub fn to_ron(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("growth scene serializes")
    }

    /// Checks every field; errors name the field and the reason.
    pub fn resolve(&self, file: Option<&Path>) -> Result<GrowthSetup, SceneError> {
        let err = |field: &str, reason: String| SceneError {
            file: file.map(Path::to_path_buf),
            position: None,
            field: Some(field.to_string()),
            reason,
        };
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(err(
                    field,
                    format!("must be a positive finite number, got {v}"),
                ))
            }
        };
        if let Some((field, reason)) = crate::scene::twisting_in_2d(self.dimension, &self.physics) {
            return Err(err(&field, reason));
        }
        let material = Material::by_name(&self.material).ok_or_else(|| {
            err(
                "material",
                format!(
                    "unknown material '{}' (Table 1: quartz/silicate, polystyrene, graphite, iron, ice)",
                    self.material
                ),
            )
        })?;
        let d = &self.distribution;
        positive("distribution.a_min", d.a_min)?;
        positive("distribution.a_max", d.a_max)?;
        if d.a_min > d.a_max {
            return Err(err(
                "distribution.a_min",
                format!("a_min {} cm is larger than a_max {} cm", d.a_min, d.a_max),
            ));
        }
        if !d.exponent.is_finite() {
            return Err(err(
                "distribution.exponent",
                format!("must be finite, got {}", d.exponent),
            ));
        }
        if self.n_grains == 0 {
            return Err(err("n_grains", "at least one grain needed".into()));
        }
        if self.runs.is_empty() {
            return Err(err("runs", "at least one run needed".into()));
        }
        for (k, r) in self.runs.iter().enumerate() {
            if r.label.trim().is_empty() {
                return Err(err(&format!("runs[{k}].label"), "must not be empty".into()));
            }
            if self.runs[..k].iter().any(|o| o.label == r.label) {
                return Err(err(
                    &format!("runs[{k}].label"),
                    format!("duplicate label '{}'", r.label),
                ));
            }
            r.velocity
                .validate()
                .map_err(|(f, why)| err(&format!("runs[{k}].velocity.{f}"), why))?;
        }
        let p = &self.physics;
        positive("physics.xi_crit", p.xi_crit)?;
        if let Some(a) = p.damping_time {
            if !(a.is_finite() && a >= 0.0) {
                return Err(err(
                    "physics.damping_time",
                    format!("must be a non-negative finite time (s), got {a}"),
                ));
            }
        }
        let s = &self.settle;
        if let Some(w) = s.window {
            positive("settle.window", w)?;
        }
        positive("settle.dissipation_fraction", s.dissipation_fraction)?;
        positive("settle.max_duration", s.max_duration)?;
        if !(s.min_duration.is_finite() && s.min_duration >= 0.0) {
            return Err(err(
                "settle.min_duration",
                format!(
                    "must be a non-negative finite time (s), got {}",
                    s.min_duration
                ),
            ));
        }
        let c = &self.cooling;
        positive("cooling.kinetic_fraction", c.kinetic_fraction)?;
        positive("cooling.max_duration", c.max_duration)?;
        if c.check_every == 0 {
            return Err(err("cooling.check_every", "must be at least 1".into()));
        }
        self.time_step
            .check()
            .map_err(|(f, why)| err(&format!("time_step.{f}"), why))?;
        positive("start_gap", self.start_gap)?;
        let sizes = d.sizes();
        let plan = ImpactPlan::new(self.n_grains, &sizes, self.seed)
            .map_err(|e| err(&e.parameter, e.reason))?;
        Ok(GrowthSetup {
            scene: self.clone(),
            material,
            sizes,
            plan,
            options: *p,
        })
    }
}

impl GrowthSetup {
    /// Reads, parses and resolves a growth scene file.
    pub fn load(path: &Path) -> Result<GrowthSetup, SceneError> {
        GrowthScene::load(path)?.resolve(Some(path))
    }

    /// The scene's dimension.
    pub fn dimension(&self) -> Dimension {
        self.scene.dimension
    }

    /// An error naming `dimension` unless the scene's is `dim`.
    pub fn check_dimension(&self, dim: Dimension) -> Result<(), SceneError> {
        if self.dimension() == dim {
            return Ok(());
        }
        Err(SceneError {
            file: None,
            position: None,
            field: Some("dimension".into()),
            reason: format!(
                "a {}D growth scene cannot grow a {dim}D aggregate",
                self.dimension()
            ),
        })
    }

    /// The output folder, if any.
    pub fn output(&self) -> Option<PathBuf> {
        self.scene.output.as_ref().map(PathBuf::from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"(
        material: "ice",
        distribution: (a_min: 2.5e-6, a_max: 2.5e-5),
        n_grains: 5,
        seed: 1,
        runs: [(label: "low", velocity: Low(10.0)),
               (label: "turb", velocity: Draine((v_max: 5e4, l_max: 1e18, n_gas: 1e4, temperature: 20.0)))],
    )"#;

    #[test]
    fn a_good_scene_resolves_with_defaults() {
        let s = GrowthScene::from_ron(GOOD, None).unwrap();
        assert_eq!(s.distribution.exponent, 3.5);
        assert_eq!(s.start_gap, 0.1);
        assert!(s.cooling.enabled);
        let setup = s.resolve(None).unwrap();
        assert_eq!(setup.plan.len(), 5);
        assert_eq!(setup.material.name, "ice");
        // round trip
        assert_eq!(GrowthScene::from_ron(&s.to_ron(), None).unwrap(), s);
    }

    #[test]
    fn syntax_errors_give_line_and_column() {
        let bad = GOOD.replace("n_grains: 5,", "n_grains: 5,,");
        let e = GrowthScene::from_ron(&bad, Some(Path::new("g.ron"))).unwrap_err();
        let (line, _) = e.position.unwrap();
        assert_eq!(line, 4, "{e}");
        assert!(e.to_string().starts_with("g.ron:4:"), "{e}");
        let unknown = GOOD.replace("seed: 1,", "seed: 1, sed: 2,");
        let e = GrowthScene::from_ron(&unknown, None).unwrap_err();
        assert!(e.reason.contains("sed"), "{e}");
    }

    #[test]
    fn bad_values_name_the_field() {
        let cases = [
            ("a_min: 2.5e-6", "a_min: -1.0", "distribution.a_min"),
            ("a_max: 2.5e-5", "a_max: 1e-7", "distribution.a_min"),
            ("n_grains: 5", "n_grains: 0", "n_grains"),
            ("\"ice\"", "\"cheese\"", "material"),
            ("Low(10.0)", "Low(0.0)", "runs[0].velocity.Low"),
            ("v_max: 5e4", "v_max: -5e4", "runs[1].velocity.Draine.v_max"),
            ("label: \"turb\"", "label: \"low\"", "runs[1].label"),
            (
                "seed: 1,",
                "seed: 1, physics: (twisting: Some(true)),",
                "physics.twisting",
            ),
            (
                "seed: 1,",
                "seed: 1, time_step: (event_hold: 0),",
                "time_step.event_hold",
            ),
            (
                "seed: 1,",
                "seed: 1, time_step: (pipeline: neighbour_list(skin: 0.0)),",
                "time_step.pipeline.skin",
            ),
        ];
        for (from, to, field) in cases {
            let text = GOOD.replace(from, to);
            let e = GrowthScene::from_ron(&text, None)
                .unwrap()
                .resolve(Some(Path::new("g.ron")))
                .unwrap_err();
            assert_eq!(e.field.as_deref(), Some(field), "{to}: {e}");
            assert!(e.to_string().starts_with("g.ron: field `"), "{e}");
        }
        // a dimension other than 2 or 3 is refused as the file is read
        let four = GOOD.replace("seed: 1,", "seed: 1, dimension: 4,");
        let e = GrowthScene::from_ron(&four, Some(Path::new("g.ron"))).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("dimension"), "{e}");
        assert_eq!(e.reason, "must be 2 or 3, got 4");
        assert!(e.position.is_some(), "{e}");
        assert!(e.to_string().starts_with("g.ron:"), "{e}");
        assert!(
            e.to_string()
                .ends_with(": field `dimension`: must be 2 or 3, got 4"),
            "{e}"
        );
        let three =
            GrowthScene::from_ron(&GOOD.replace("seed: 1,", "seed: 1, dimension: 3,"), None);
        let three = three.unwrap().resolve(None).unwrap();
        assert_eq!(three.dimension(), Dimension::Three);
        assert!(three.check_dimension(Dimension::Three).is_ok());
        let e = three.check_dimension(Dimension::Two).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("dimension"));
        // written back: the 3 is kept
        assert!(three.scene.to_ron().contains("dimension: 3"));
        // the default is not written back, so 2D scenes keep their text
        let explicit =
            GrowthScene::from_ron(&GOOD.replace("seed: 1,", "seed: 1, dimension: 2,"), None);
        assert_eq!(
            explicit.unwrap().to_ron(),
            GrowthScene::from_ron(GOOD, None).unwrap().to_ron()
        );
    }
}
