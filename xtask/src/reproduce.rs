//! `cargo xtask reproduce`: every scenario in configs/, run, measured,
//! compared with the paper and written out.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use clap::Args;
use fieldtree::scenario::{Scenario, ScenarioResults, run_all, run_count};
use indicatif::{ProgressBar, ProgressStyle};

use crate::{figures, output, repo_root, report};

/// Flags of `cargo xtask reproduce`.
#[derive(Args, Debug, Clone)]
pub struct Options {
    /// Run only the named scenario (its `scenario.name`); repeatable.
    #[arg(long = "only", value_name = "NAME")]
    pub only: Vec<String>,
    /// Runs (seeds) per algorithm, instead of each scenario's `runs`.
    #[arg(long, value_name = "N")]
    pub runs: Option<usize>,
    /// A few runs per algorithm (5), for CI and a first look.
    #[arg(long, conflicts_with = "runs")]
    pub quick: bool,
    /// Folder for reproduction.md, figures/ and data/ [default: docs/].
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Folder of scenario files [default: configs/].
    #[arg(long, value_name = "DIR")]
    pub configs: Option<PathBuf>,
}

/// Scenario files in `dir`, sorted by name so reports are stable.
fn scenario_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("{}: cannot list: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

/// Shows progress on a terminal, plain lines every tenth otherwise.
struct Progress {
    bar: Option<ProgressBar>,
    total: usize,
    done: AtomicUsize,
}

impl Progress {
    fn new(total: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(total as u64);
            if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} runs {elapsed}") {
                bar.set_style(style);
            }
            bar
        });
        Self {
            bar,
            total,
            done: AtomicUsize::new(0),
        }
    }

    fn tick(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        match &self.bar {
            Some(bar) => bar.inc(1),
            None => {
                let tenth = self.total.div_ceil(10).max(1);
                if done.is_multiple_of(tenth) || done == self.total {
                    eprintln!("reproduce: {done}/{} runs", self.total);
                }
            }
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

pub fn run(options: &Options) -> Result<(), String> {
    let root = repo_root();
    let configs = options
        .configs
        .clone()
        .unwrap_or_else(|| root.join("configs"));
    let out = options.out.clone().unwrap_or_else(|| root.join("docs"));
    let runs_override = if options.quick { Some(5) } else { options.runs };

    let mut scenarios = Vec::new();
    let mut errors = Vec::new();
    for file in scenario_files(&configs)? {
        // Report paths relative to the repository when they are inside it.
        let shown = file
            .strip_prefix(&root)
            .map_or(file.clone(), Path::to_path_buf);
        match std::fs::read_to_string(&file)
            .map_err(|e| format!("{}: cannot read: {e}", shown.display()))
            .and_then(|text| Scenario::from_toml(&text, &shown).map_err(|e| e.to_string()))
        {
            Ok(s) if options.only.is_empty() || options.only.iter().any(|n| n == s.name()) => {
                scenarios.push(match runs_override {
                    Some(n) => s.with_runs(n)?,
                    None => s,
                });
            }
            Ok(_) => {}
            Err(e) => errors.push(e),
        }
    }
    for name in &options.only {
        if !scenarios.iter().any(|s| s.name() == name) && errors.is_empty() {
            return Err(format!(
                "--only {name}: no scenario of that name in {}",
                configs.display()
            ));
        }
    }
    for e in &errors {
        eprintln!("error: {e}");
    }

    let progress = Progress::new(run_count(&scenarios));
    let started = std::time::Instant::now();
    let results = run_all(scenarios, || progress.tick());
    progress.finish();
    let wall = started.elapsed();
    let total: usize = results.iter().map(|r| r.runs.len()).sum();
    for r in &results {
        eprintln!("{}", report::console_summary(r));
    }
    eprintln!("reproduce: {} runs in {:.1} s", total, wall.as_secs_f64());

    if !errors.is_empty() {
        return Err(format!(
            "{} scenario file(s) could not be used (above); nothing was written to {}",
            errors.len(),
            out.display()
        ));
    }
    write_outputs(&results, &out, runs_override)
}

fn write_outputs(
    results: &[ScenarioResults],
    out: &Path,
    runs_override: Option<usize>,
) -> Result<(), String> {
    let mut figure_files = Vec::new();
    for r in results {
        for (name, svg) in figures::scenario_figures(r)? {
            let path = out.join("figures").join(&name);
            output::write_atomic(&path, svg.as_bytes())?;
            figure_files.push(name);
        }
    }
    output::write_atomic(
        &out.join("data").join("runs.csv"),
        report::csv(results).as_bytes(),
    )?;
    let text = report::markdown(results, runs_override);
    output::write_atomic(&out.join("reproduction.md"), text.as_bytes())?;
    eprintln!(
        "reproduce: wrote {}, {} figures and data/runs.csv",
        out.join("reproduction.md").display(),
        figure_files.len()
    );
    Ok(())
}
