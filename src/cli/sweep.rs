//! `qmaze sweep`

use std::process::ExitCode;

use clap::{Args, Subcommand, ValueEnum};

use qmaze::learn::params::{self, check_alpha, check_unit};
use qmaze::learn::{Algorithm, Epsilon, Params};
use qmaze::maze::presets;
use qmaze::sweep::{self, Sweep};

/// How a sweep is printed.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Format {
    /// Aligned text, rows γ and columns α.
    Table,
    /// A Markdown table, the same layout.
    Markdown,
    /// One line per cell.
    Csv,
    /// One JSON object.
    Json,
}

/// Options of `sweep`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    /// `sweep merge`: join shards.
    #[command(subcommand)]
    pub sub: Option<SweepSub>,
    /// Run only shard I of N (1 ≤ I ≤ N): the cells whose place in the table, row by row from
    /// 0, is I − 1 modulo N; printed as JSON for `qmaze sweep merge`.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<(u64, u64)>,
    /// A maze file, or a built-in maze's name.
    #[arg(long, short, default_value = presets::DEFAULT, value_parser = super::utf8_name())]
    pub maze: String,
    /// The learner: q, improved or sarsa.
    #[arg(long, default_value = "q")]
    pub algorithm: Algorithm,
    /// The α of each column, comma-separated, each in (0, 1].
    #[arg(long, default_value = "0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1", value_parser = parse_alphas)]
    pub alphas: Alphas,
    /// The γ of each row, comma-separated, each in [0, 1].
    #[arg(long, default_value = "0.5,0.6,0.7,0.8,0.9,1", value_parser = parse_gammas)]
    pub gammas: Gammas,
    /// Seeds per cell (1 to N).
    #[arg(long, default_value_t = 10, value_parser = super::whole::<u64>(1, 1000), allow_negative_numbers = true)]
    pub seeds: u64,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
    /// Threads (0: all cores). The results do not depend on it.
    #[arg(long, default_value_t = 0, value_parser = super::whole::<usize>(0, u64::MAX), allow_negative_numbers = true)]
    pub jobs: usize,
    /// Exploration rate ε, in [0, 1].
    #[arg(long, default_value_t = params::DEFAULT_EPSILON, value_parser = super::parse_epsilon, allow_negative_numbers = true)]
    pub epsilon: f64,
    /// The episode budget of each run.
    #[arg(long, default_value_t = 2000, value_parser = super::at_least(1), allow_negative_numbers = true)]
    pub max_episodes: u64,
    /// The step budget of each run.
    #[arg(long, default_value_t = 20_000_000, value_parser = super::at_least(1), allow_negative_numbers = true)]
    pub max_steps: u64,
    /// The reward reading, step-cost or sparse [default: the maze file's rewards].
    #[arg(long)]
    pub rewards: Option<qmaze::maze::reading::Reading>,
    /// When each run stops: shortest or stable.
    #[arg(long, default_value = "shortest")]
    pub until: qmaze::learn::Until,
}

/// What `sweep` can do besides running.
#[derive(Debug, Subcommand)]
pub enum SweepSub {
    /// Join the JSON shards of `sweep --shard I/N … --format json` into the table one machine
    /// would have printed.
    Merge(MergeArgs),
}

/// Options of `sweep merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shards' JSON files, in any order.
    #[arg(required = true, value_parser = super::utf8_path())]
    pub files: Vec<std::path::PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

fn parse_shard(s: &str) -> Result<(u64, u64), String> {
    let bad = || format!("{s:?}: give the shard as I/N with 1 ≤ I ≤ N ≤ 100000, as 2/8");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n) = (i.trim().parse::<u64>().map_err(|_| bad())?, n.trim().parse::<u64>().map_err(|_| bad())?);
    if i >= 1 && i <= n && n <= 100_000 { Ok((i, n)) } else { Err(bad()) }
}

/// Joins shards and prints the table.
///
/// # Errors
/// A file that cannot be read or is not a shard, or shards that do not make one sweep.
pub fn merge(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    use anyhow::Context as _;
    let mut shards = Vec::new();
    for path in &args.files {
        let name = path.display().to_string();
        let text =
            qmaze::files::read_text(path, qmaze::files::MAX_SHARD).with_context(|| format!("cannot read {name}"))?;
        let s: Sweep = serde_json::from_str(&text).with_context(|| format!("{name} is not the JSON of a sweep"))?;
        shards.push((name, s));
    }
    let merged = sweep::merge(&shards)?;
    out!("{}", render(&merged, args.format, false));
    Ok(ExitCode::SUCCESS)
}

/// The α values of a sweep.
#[derive(Debug, Clone)]
pub struct Alphas(pub Vec<f64>);
/// The γ values of a sweep.
#[derive(Debug, Clone)]
pub struct Gammas(pub Vec<f64>);

fn list(s: &str, check: impl Fn(f64) -> Result<f64, String>) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = s.split(',').map(|x| super::number(x).and_then(&check)).collect::<Result<_, _>>()?;
    if v.is_empty() { Err("give at least one value".into()) } else { Ok(v) }
}

fn parse_alphas(s: &str) -> Result<Alphas, String> {
    list(s, |v| check_alpha(v).map_err(|e| e.0)).map(Alphas)
}

fn parse_gammas(s: &str) -> Result<Gammas, String> {
    list(s, |v| check_unit("gamma", v).map_err(|e| e.0)).map(Gammas)
}

/// The cell's short text: median episodes, the share converged, the class.
fn brief(c: &sweep::Cell) -> String {
    if c.converged == 0.0 {
        return "no-convergence".to_owned();
    }
    format!("{} ({:.0}%) {} {:.0}%", c.episodes, 100.0 * c.converged, c.smoothness, 100.0 * c.class_share())
}

/// The sweep as text in `format`; `color` shades the table's cells by episodes (ANSI 24-bit).
#[must_use]
pub fn render(s: &Sweep, format: Format, color: bool) -> String {
    match format {
        Format::Json => serde_json::to_string(s).unwrap_or_default() + "\n",
        Format::Csv => csv(s),
        Format::Table => table(s, false, color),
        Format::Markdown => table(s, true, false),
    }
}

/// The sweep as CSV: a row a cell, each class's share in a column of its own.
fn csv(s: &Sweep) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    out.push_str("alpha,gamma,seeds,converged,episodes,episodes_min,episodes_max,steps,steps_min,steps_max,backups,wall_ms,smoothness");
    for class in qmaze::metrics::Smoothness::ALL {
        let _ = write!(out, ",share_{}", class.name().replace('-', "_"));
    }
    out.push_str(",extra_turns\n");
    for c in &s.cells {
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            c.alpha,
            c.gamma,
            c.seeds,
            c.converged,
            c.episodes,
            c.episodes_range.0,
            c.episodes_range.1,
            c.steps,
            c.steps_range.0,
            c.steps_range.1,
            c.backups,
            c.wall_ms,
            c.smoothness
        );
        for class in qmaze::metrics::Smoothness::ALL {
            let _ = write!(out, ",{}", c.classes.get(class.name()).copied().unwrap_or(0.0));
        }
        let _ = writeln!(out, ",{}", c.extra_turns.map_or_else(String::new, |v| v.to_string()));
    }
    out
}

/// The sweep as an aligned text table (coloured by the cell's shade when `color`) or as a
/// Markdown table (`md`): rows γ, columns α.
fn table(s: &Sweep, md: bool, color: bool) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let mut rows: Vec<Vec<String>> = vec![
        std::iter::once("γ \\ α".to_owned()).chain(s.alphas.iter().map(std::string::ToString::to_string)).collect(),
    ];
    for (r, g) in s.gammas.iter().enumerate() {
        rows.push(std::iter::once(g.to_string()).chain((0..s.alphas.len()).map(|c| brief(s.cell(r, c)))).collect());
    }
    let _ = writeln!(
        out,
        "{} on {}: median episodes to convergence (share of seeds converged), the class most seeds fall in and its share",
        s.algorithm, s.maze
    );
    let shades = qmaze::svg::sweep::shade(s);
    out.push_str(&layout_with(&rows, md, |i, k, text| {
        let shade = (color && !md && i > 0 && k > 0).then(|| shades[(i - 1) * s.alphas.len() + k - 1]);
        match shade {
            Some(Some(rgb @ (r, g, b))) => {
                let ink = if qmaze::palette::is_light(rgb) { "0;0;0" } else { "255;255;255" };
                format!("\x1b[48;2;{r};{g};{b}m\x1b[38;2;{ink}m{text}\x1b[0m")
            }
            _ => text,
        }
    }));
    out
}

/// Rows of cells as aligned text, or as a Markdown table (the first row is the head).
#[must_use]
pub fn layout(rows: &[Vec<String>], md: bool) -> String {
    layout_with(rows, md, |_, _, text| text)
}

/// [`layout`], with each padded cell (row `i`, column `k`) passed through `decorate`.
fn layout_with(rows: &[Vec<String>], md: bool, decorate: impl Fn(usize, usize, String) -> String) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let widths: Vec<usize> =
        (0..rows[0].len()).map(|k| rows.iter().map(|r| r[k].chars().count()).max().unwrap_or(0)).collect();
    for (i, row) in rows.iter().enumerate() {
        let cells: Vec<String> =
            row.iter().zip(&widths).enumerate().map(|(k, (c, w))| decorate(i, k, format!("{c:<w$}"))).collect();
        if md {
            let _ = writeln!(out, "| {} |", cells.join(" | "));
            if i == 0 {
                let _ = writeln!(out, "|{}|", widths.iter().map(|w| "-".repeat(w + 2)).collect::<Vec<_>>().join("|"));
            }
        } else {
            let _ = writeln!(out, "{}", cells.join("  ").trim_end());
        }
    }
    out
}

/// A progress bar on stderr for `runs` runs; indicatif draws it only on a terminal.
#[must_use]
pub fn progress(runs: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(Some(runs), indicatif::ProgressDrawTarget::stderr());
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// Runs the sweep and prints it.
///
/// # Errors
/// A bad maze or parameter.
pub fn run(args: &SweepArgs) -> anyhow::Result<ExitCode> {
    if let Some(SweepSub::Merge(m)) = &args.sub {
        return merge(m);
    }
    if args.shard.is_some() && !matches!(args.format, Format::Json) {
        anyhow::bail!("a shard is printed as JSON for `qmaze sweep merge`: add --format json");
    }
    let (maze, _) = presets::load_usable(&args.maze)?;
    let maze = super::with_reading(maze, args.rewards);
    let base = Params {
        algorithm: args.algorithm,
        epsilon: Epsilon::fixed(args.epsilon),
        max_episodes: args.max_episodes,
        max_steps: args.max_steps,
        until: args.until,
        ..Params::default()
    };
    base.validate()?;
    let (a, g) = (args.alphas.0.len(), args.gammas.0.len());
    let cells = args.shard.map_or((a * g) as u64, |sh| sweep::shard_size(a, g, sh));
    let bar = progress(cells * args.seeds);
    let s = {
        let runs = cells * args.seeds.max(1);
        let jobs = sweep::jobs_for(args.jobs, runs);
        if args.jobs > jobs {
            say!("--jobs {}: {jobs} threads do the work here (one a core, one a run at most)", args.jobs);
        }
        let grid =
            sweep::Grid { alphas: &args.alphas.0, gammas: &args.gammas.0, seeds: args.seeds, jobs, shard: args.shard };
        sweep::run_grid(&maze, base, &grid, &|| bar.inc(1))?
    };
    bar.finish_and_clear();
    let color = std::io::IsTerminal::is_terminal(&std::io::stdout())
        && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    out!("{}", render(&s, args.format, color));
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_coloured_only_when_asked() {
        let maze = presets::named("close");
        let p = Params { max_episodes: 300, ..Params::default() };
        let s = sweep::run(&maze, p, &[0.5, 1.0], &[0.9], 2, 1).expect("sweep");
        let plain = render(&s, Format::Table, false);
        let shaded = render(&s, Format::Table, true);
        assert!(!plain.contains('\x1b'));
        assert_eq!(shaded.matches("\x1b[48;2;").count(), 2, "one shaded cell per converged cell");
        assert!(!render(&s, Format::Markdown, true).contains('\x1b'), "Markdown stays plain");
    }
}
