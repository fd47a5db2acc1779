//! Fig. 17: the onsets of the five processes of section 4 in every collision
//! category, over the paper's velocity grid, against their critical energies.
//! `cargo run --release --example fig17_collected [CATEGORY...]`: 8 sweeps of
//! 11 collisions (88 runs); about 2.5 minutes on 2 cores; every run is
//! streamed to out/fig17/<scene>/sweep, so an interrupted run resumes. Give
//! scene stems (e.g. `fig08 fig15`) to run only some categories.
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let pick: Vec<String> = std::env::args().skip(1).collect();
    let cats: Vec<coag::figures::Category> = coag::figures::CATEGORIES
        .into_iter()
        .filter(|c| pick.is_empty() || pick.iter().any(|p| c.scene.trim_end_matches(".ron") == p))
        .collect();
    eprintln!(
        "Fig. 17: {} categories x 11 velocities; the slow end of each sweep dominates the cost",
        cats.len()
    );
    coag::figures::collected(&cats)?;
    Ok(())
}
