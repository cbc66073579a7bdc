//! `qmaze textbook`: the textbooks' figures rerun, each number beside the book's.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use clap::Args;

use qmaze::textbook::{self, Figure};

/// Options of `textbook`.
#[derive(Debug, Args)]
pub struct TextbookArgs {
    /// Write the report here, with each figure's chart (SVG) beside it, instead of to stdout.
    #[arg(long, value_name = "FILE", value_parser = super::utf8_path())]
    pub out: Option<PathBuf>,
    /// Seeds of each learning figure (Figure 6.4 over 100 by default, as measured).
    #[arg(long, default_value_t = 100, value_parser = super::whole::<u64>(2, 10_000), allow_negative_numbers = true)]
    pub seeds: u64,
    /// Replace the charts written beside --out where files of their names are there (without
    /// it, the run is refused and they are listed).
    #[arg(long, requires = "out")]
    pub replace: bool,
}

/// The chart tagged `tag` beside a report at `out`: `REPORT-figure-6-4.svg`.
fn chart_path(out: &Path, tag: &str) -> PathBuf {
    let stem = out.file_stem().map_or_else(|| "textbook".into(), |s| s.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}-{tag}.svg"))
}

/// A figure's chart beside a report at `out`, if it has one.
fn chart_file(out: &Path, f: &Figure) -> Option<PathBuf> {
    f.svg.as_ref().map(|_| chart_path(out, f.tag))
}

/// Reruns every figure and writes the report: exit 0 when every quantity holds within its
/// tolerance, 1 when one does not.
///
/// # Errors
/// A report or chart that cannot be written.
pub fn run(args: &TextbookArgs) -> anyhow::Result<ExitCode> {
    // every file is checked before the work, not found bad after it
    if let Some(out) = &args.out {
        let charts: Vec<PathBuf> = textbook::CHARTS.iter().map(|tag| chart_path(out, tag)).collect();
        qmaze::files::check_side_files(out, &charts, args.replace).map_err(anyhow::Error::msg)?;
    }
    let figures = textbook::figures(args.seeds)?;
    let name = |f: &Figure| {
        let out = args.out.as_deref()?;
        chart_file(out, f).and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
    };
    let text = textbook::report(&figures, &name);
    match &args.out {
        None => out!("{text}"),
        Some(out) => {
            for f in &figures {
                if let (Some(file), Some(svg)) = (chart_file(out, f), &f.svg) {
                    qmaze::files::write_atomic(&file, svg.as_bytes())
                        .with_context(|| format!("cannot write {}", file.display()))?;
                }
            }
            let existed = super::was_there(out);
            qmaze::files::write_atomic(out, text.as_bytes())
                .with_context(|| format!("cannot write {}", out.display()))?;
            say!("report written to {}{}, with its charts beside it", out.display(), super::replaced(existed));
        }
    }
    let missed: Vec<String> = figures
        .iter()
        .flat_map(|f| f.rows.iter().filter(|r| !r.holds).map(move |r| format!("{}: {}", f.tag, r.quantity)))
        .collect();
    for m in &missed {
        say!("outside its tolerance: {m}");
    }
    Ok(if missed.is_empty() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}
