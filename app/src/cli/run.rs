//! `coag run [SCENE.ron]`: runs a scene of either dimension (the built-in
//! default scene if none is given) with the simulation crate of its
//! dimension ([`coag::api::run`]), with progress bars and the summary.

use super::progress::{PrepareBar, RunBar};
use super::CliResult;
use coag::api::{self, OutputDir, Progress, RunOptions, Stop};
use std::path::PathBuf;

#[derive(clap::Args, Default)]
pub struct Args {
    /// Scene file (RON); the built-in default scene if omitted.
    pub scene: Option<PathBuf>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Output folder (overrides the scene's `run.output`).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Entry of a velocity sweep to run (0 = the first).
    #[arg(long, default_value_t = 0)]
    pub sweep_index: usize,
    /// Write the snapshots (the scene's `run.snapshots`) to FILE as extended XYZ.
    #[arg(long, value_name = "FILE")]
    pub trajectory: Option<PathBuf>,
    /// Threads inside the run (default: all cores): the contacts and the
    /// grains of a step of a large world are split among them, with the
    /// same results, to the bit, for any count.
    #[arg(long, value_name = "N")]
    pub threads: Option<std::num::NonZeroUsize>,
    /// Contacts (grains) from which a step is split among the threads
    /// (checks on small worlds; the results are the same either way).
    #[arg(long, value_name = "N", hide = true)]
    pub parallel_from: Option<usize>,
}

pub fn run_cmd(args: Args) -> CliResult {
    rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.map_or(0, |n| n.get()))
        .build_global()?;
    if let Some(n) = args.parallel_from {
        coag::planar::plugin::parallel::set_threshold(n);
        coag::spatial::plugin::parallel::set_threshold(n);
    }
    let options = RunOptions {
        scene: args.scene,
        output: args.output.map_or(OutputDir::Scene, OutputDir::Dir),
        sweep_index: args.sweep_index,
        trajectory: args.trajectory,
    };
    // the preparing bar until the run starts, then the run's
    let mut preparing = Some(PrepareBar::new(!args.json));
    let mut running: Option<RunBar> = None;
    // the run on a thread of the pool: each step's parallel parts are then
    // split from inside it (one thread works on, the others steal) instead
    // of being handed to it from outside at every step, which costs a
    // wake-up each (20 % of a 2-thread run of 3000 grains)
    let out = rayon::scope(|_| {
        api::run(
            &options,
            &mut |p| match p {
                Progress::Preparing { stage, fraction } => {
                    if let Some(b) = &mut preparing {
                        b.update(stage, fraction);
                    }
                }
                Progress::Running { fraction } => {
                    preparing = None;
                    running
                        .get_or_insert_with(|| RunBar::new(!args.json))
                        .set(fraction);
                }
            },
            Stop::NEVER,
        )
    });
    drop(preparing);
    if let Some(b) = &running {
        b.finish();
    }
    let out = out?;
    if args.json {
        println!("{}", serde_json::to_string(&out.summary())?);
    } else {
        print!("{}", out.summary_text());
    }
    Ok(())
}
