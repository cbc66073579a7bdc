//! `qmaze generate`

use std::process::ExitCode;

use anyhow::Context as _;
use clap::{Args, ValueEnum};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

use qmaze::maze::{format, generate};

/// What to generate.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Kind {
    /// Walls at random cells, the target kept reachable.
    Random,
    /// A perfect maze: one path between any two cells.
    Perfect,
}

/// Options of `generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// What to generate.
    #[arg(long, value_enum, default_value = "random")]
    pub kind: Kind,
    /// WIDTHxHEIGHT.
    #[arg(long, default_value = "16x16")]
    pub size: String,
    /// Random: how many walls.
    #[arg(long, default_value_t = 77, value_parser = super::whole::<usize>(0, 1 << 30), allow_negative_numbers = true)]
    pub obstacles: usize,
    /// The seed.
    #[arg(long, default_value_t = 1, value_parser = super::parse_seed, allow_negative_numbers = true)]
    pub seed: u64,
    /// The maze's name.
    #[arg(long)]
    pub name: Option<String>,
}

/// Prints the maze.
///
/// # Errors
/// A bad size, or walls that cannot fit.
pub fn run(args: &GenerateArgs) -> anyhow::Result<ExitCode> {
    let (w, h) = qmaze::maze::parse_size(&args.size)?;
    let mut maze = match args.kind {
        Kind::Random => {
            let most = generate::most_walls(w, h);
            anyhow::ensure!(
                args.obstacles <= most,
                "{} walls do not fit on {w}x{h} with a path from corner to corner: at most {most}",
                args.obstacles
            );
            generate::random_obstacles(w, h, args.obstacles, args.seed).with_context(|| {
                format!(
                    "cannot place {} walls on {w}x{h} and keep the target reachable ({} random placements tried; \
                     above about 40 % walls a random placement rarely leaves a path on a large grid)",
                    args.obstacles,
                    generate::random_tries(w * h)
                )
            })?
        }
        Kind::Perfect => {
            // walls round rooms on the odd cells: one room needs 3 x 3
            anyhow::ensure!(
                w >= 3 && h >= 3,
                "a perfect maze needs at least 3x3 cells (walls round a room), got {w}x{h}"
            );
            generate::perfect(w, h, &mut Xoshiro256PlusPlus::seed_from_u64(args.seed))
        }
    };
    maze.name =
        args.name.clone().unwrap_or_else(|| format!("{:?}-{w}x{h}-seed{}", args.kind, args.seed).to_lowercase());
    out!("{}", format::write(&maze));
    Ok(ExitCode::SUCCESS)
}
