//! Where each process of section 4 starts in a velocity sweep, as the
//! collision energy at that velocity over the process's critical energy
//! (the rows of Fig. 17), beside the recipe's predicted factor (Table 3).
//!
//! - sticking: the highest velocity at which the impactor sticks without any
//!   contact broken, E_1 / E_stick (section 4.1; predicted 1);
//! - visible restructuring: the lowest velocity with visible restructuring,
//!   E_eff / E_roll (section 4.2; predicted 5, "2-10");
//! - monomer loss: the lowest velocity losing a monomer, E_eff / (n_c E_break)
//!   (section 4.3; predicted 0.3 for small impactors, 3 for big ones);
//! - maximum compression: the velocity of maximum compaction,
//!   E_eff / (n_c E_roll) (section 4.4; predicted 1);
//! - catastrophic disruption: the lowest velocity breaking at least half of
//!   the contacts, E_eff / (n_c E_break) (section 4.5; predicted 10).
//!
//! A velocity grid brackets an onset only to within one grid step (a factor
//! of 2-2.5 in velocity, 4-6 in energy); the ratios carry that resolution.

use crate::recipe::{Column, Recipe};
use crate::sweep::{max_compression, SweepRecord};
use serde::{Deserialize, Serialize};

/// The five processes of section 4 whose onsets [`onsets`] returns, in its order.
pub const PROCESSES: [&str; 5] = [
    "sticking",
    "visible restructuring",
    "monomer loss",
    "maximum compression",
    "catastrophic disruption",
];

/// One process's onset in a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Onset {
    pub process: String,
    /// Velocity of the onset (cm/s), if the sweep shows it.
    pub velocity: Option<f64>,
    /// The compared energy there (erg): E_1 or E_eff.
    pub energy: Option<f64>,
    /// The critical energy it is divided by (erg) and its formula.
    pub critical: f64,
    pub critical_formula: String,
    /// energy / critical.
    pub ratio: Option<f64>,
    /// The recipe's factor for this process and collision column.
    pub predicted: f64,
}

/// The onsets of the five processes in `records` (any order) for a collision
/// described by `recipe`.
pub fn onsets(records: &[SweepRecord], recipe: &Recipe) -> Vec<Onset> {
    let mut r: Vec<&SweepRecord> = records.iter().collect();
    r.sort_by(|a, b| a.velocity.total_cmp(&b.velocity));
    let t = &recipe.typical;
    let n_c = recipe.collision.contacts;
    let small = recipe.column == Column::SmallGrain;
    let first_v = |f: &dyn Fn(&SweepRecord) -> bool| r.iter().find(|x| f(x)).map(|x| x.velocity);
    let stick_v = r
        .iter()
        .filter(|x| !x.outcome.bounced && x.outcome.broken_contacts == 0)
        .map(|x| x.velocity)
        .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v))));
    let make =
        |process: &str, v: Option<f64>, e1: bool, critical: f64, formula: &str, predicted: f64| {
            let energy = v.map(|v| if e1 { recipe.e_1(v) } else { recipe.e_eff(v) });
            Onset {
                process: process.into(),
                velocity: v,
                energy,
                critical,
                critical_formula: formula.into(),
                ratio: energy.map(|e| e / critical),
                predicted,
            }
        };
    vec![
        make(
            PROCESSES[0],
            stick_v,
            true,
            recipe.first.E_stick,
            "E_stick",
            1.0,
        ),
        make(
            PROCESSES[1],
            first_v(&|x| x.outcome.visible_restructuring),
            false,
            t.E_roll,
            "E_roll",
            5.0,
        ),
        make(
            PROCESSES[2],
            first_v(&|x| x.outcome.monomer_loss),
            false,
            n_c * t.E_break,
            "n_c E_break",
            if small { 0.3 } else { 3.0 },
        ),
        make(
            PROCESSES[3],
            max_compression(records),
            false,
            n_c * t.E_roll,
            "n_c E_roll",
            1.0,
        ),
        make(
            PROCESSES[4],
            first_v(&|x| x.outcome.catastrophic_disruption),
            false,
            n_c * t.E_break,
            "n_c E_break",
            10.0,
        ),
    ]
}
