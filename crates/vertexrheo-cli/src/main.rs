//! `vertexrheo`: command-line interface of the vertexrheo library.
//!
//! Every command prints JSON (or CSV) to stdout or writes it atomically to
//! `-o FILE`. Errors are one line on stderr with a non-zero exit status.

mod args;
mod cmd;
mod output;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use vertexrheo::resources::MemoryBudget;

/// Mechanics and linear rheology of epithelial tissues in the 2D vertex model.
///
/// Units: lengths sqrt(A0), stresses and moduli K A0, time gamma/(K A0).
#[derive(Debug, Parser)]
#[command(name = "vertexrheo", version, about, long_about = None)]
struct Cli {
    /// Memory limit for a request (e.g. 16G, 500M); requests estimated to
    /// need more are refused before they start. Default: 80% of this
    /// machine's physical memory.
    #[arg(long, global = true, value_parser = vertexrheo::resources::parse_size)]
    memory_limit: Option<u64>,
    #[command(subcommand)]
    command: Commands,
}

static BUDGET: std::sync::OnceLock<MemoryBudget> = std::sync::OnceLock::new();

/// The memory budget of this invocation (`--memory-limit`, or the machine's).
pub fn budget() -> &'static MemoryBudget {
    BUDGET.get_or_init(|| MemoryBudget::machine().with_hint("raise it with --memory-limit"))
}

#[derive(Debug, Subcommand)]
enum Commands {
    /// Run a study file (TOML), or the built-in quick-start study, into
    /// results/<study>/ (data, figures, report.md); resumable, shardable.
    Run(cmd::run::RunArgs),
    /// Merge the shards of a study into data, figures and report.md.
    Merge(cmd::run::MergeArgs),
    /// The expected work of each shard of a study and the assignment of
    /// its tissues that `run --shard K/N` uses (shards that finish together).
    Plan(cmd::plan::PlanArgs),
    /// Build a tiling and write it as a tissue file.
    #[command(subcommand)]
    Tissue(cmd::tissue::TissueCommand),
    /// Relax a tissue to a force-free state: FIRE with T1 transitions, then
    /// trust-region Newton polishing (the relaxation of the studies).
    Relax(cmd::relax::RelaxArgs),
    /// Print measurements of a tissue as JSON.
    Measure(cmd::measure::MeasureArgs),
    /// Closed-form predictions for the hexagonal tiling (p_c, affine and
    /// relaxed moduli, alpha, bulk modulus), optionally pre-deformed.
    Theory(cmd::theory::TheoryArgs),
    /// Fit viscoelastic models (SLS, Burgers, Jeffreys, generalised
    /// Maxwell, fractional) to a moduli CSV, or Herschel-Bulkley to a flow
    /// curve.
    Fit(cmd::fit::FitArgs),
    /// Local exponents d ln G'/d ln w and d ln G''/d ln w of a moduli CSV.
    Slopes(cmd::slopes::SlopesArgs),
    /// Render a tissue as SVG, PNG or VTK PolyData (by output extension).
    Render(cmd::render::RenderArgs),
    /// Frequency sweep of the storage and loss moduli (CSV).
    Sweep(cmd::sweep::SweepArgs),
    /// Step strain: the relaxation modulus G(t) after a strain step (CSV).
    Step(cmd::step::StepArgs),
    /// Quasistatic strain: relaxed stress and energy against strain (CSV).
    Quasistatic(cmd::quasistatic::QuasistaticArgs),
    /// Creep under an imposed stress: the compliance J(t) (CSV).
    Creep(cmd::creep::CreepArgs),
    /// Large-amplitude oscillatory shear: harmonics, Chebyshev
    /// coefficients and Lissajous cycles against the amplitude (CSV).
    Laos(cmd::laos::LaosArgs),
    /// Steady shear: the flow curve, steady stress against shear rate (CSV).
    Flow(cmd::flow::FlowArgs),
    /// Normal modes, density of states and relaxation spectrum (JSON).
    Spectrum(cmd::spectrum::SpectrumArgs),
    /// Benchmark the time-domain engine and a linear sweep (JSON).
    Bench(cmd::bench::BenchArgs),
    /// Convert a tissue file to or from the configuration JSON of RheoVM /
    /// ActiveJunctionModel (unit mapping in the library's io::rheovm).
    Convert(cmd::convert::ConvertArgs),
}

/// The command-line definition, with negative numbers accepted as option
/// values everywhere (`--omega-min -1` reaches the option's own check, which
/// names the option and the rule, instead of clap's "unexpected argument").
fn command() -> clap::Command {
    fn negatives(c: clap::Command) -> clap::Command {
        c.allow_negative_numbers(true).mut_subcommands(negatives)
    }
    negatives(Cli::command())
}

/// One clean line for an error: the chain of causes joined by `: `, each
/// cause left out when the text so far already contains it (an I/O error
/// that its wrapper prints is not printed twice), newlines folded.
fn one_line(e: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in e.chain() {
        let text = cause.to_string().replace('\n', " ");
        let text = text.trim();
        if text.is_empty() || line.contains(text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(text);
    }
    line
}

/// Whether the error is a write to a closed pipe (`vertexrheo ... | head`).
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// clap's error as one line: the message and what it lists (e.g. the
/// missing arguments), without the usage and help hints.
fn clap_one_line(text: &str) -> String {
    let parts: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty() && !l.starts_with("tip:"))
        .collect();
    if parts.is_empty() {
        "error: invalid arguments".into()
    } else {
        parts.join(" ")
    }
}

/// `--option -1e-7` as `--option=-1e-7`: clap reads only some negative
/// numbers (`-1`, `-0.5`) as values, so a long option followed by any
/// negative number (`-1e-7`, `-.5`, `-inf`, `-nan`) is joined to it and
/// reaches the option's own check, which names the option and the rule.
fn attach_negative_values(
    args: impl IntoIterator<Item = std::ffi::OsString>,
) -> Vec<std::ffi::OsString> {
    let mut out: Vec<std::ffi::OsString> = Vec::new();
    for a in args {
        let text = a.to_string_lossy();
        let negative = text.len() > 1
            && text.starts_with('-')
            && text[1..].trim().parse::<f64>().is_ok()
            && !text[1..].starts_with(['+', '-']);
        if let Some(prev) = out.last_mut() {
            let p = prev.to_string_lossy();
            if negative && p.starts_with("--") && p.len() > 2 && !p.contains('=') {
                let joined = format!("{p}={text}");
                *prev = joined.into();
                continue;
            }
        }
        out.push(a);
    }
    out
}

fn main() -> ExitCode {
    let parsed = command()
        .try_get_matches_from(attach_negative_values(std::env::args_os()))
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            eprintln!("{}", clap_one_line(&e.to_string()));
            return ExitCode::from(2);
        }
    };
    if let Some(limit) = cli.memory_limit {
        let b =
            MemoryBudget::bytes(limit, "--memory-limit").with_hint("raise it with --memory-limit");
        let _ = BUDGET.set(b);
    }
    let result = output::check_outputs(cli.command.inputs(), cli.command.outputs())
        .and_then(|()| dispatch(&cli.command));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // a closed pipe ends the output quietly, as Unix tools do
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::FAILURE
        }
    }
}

impl Commands {
    /// The files a command reads.
    fn inputs(&self) -> Vec<&Path> {
        match self {
            Commands::Relax(a) => vec![a.input.as_path()],
            Commands::Measure(a) => vec![a.input.as_path()],
            Commands::Convert(a) => vec![a.input.as_path()],
            Commands::Fit(a) => vec![a.input.as_path()],
            Commands::Slopes(a) => vec![a.input.as_path()],
            Commands::Render(a) => paths(&a.inputs),
            Commands::Sweep(a) => paths(&a.inputs),
            Commands::Step(a) => vec![a.input.as_path()],
            Commands::Quasistatic(a) => vec![a.input.as_path()],
            Commands::Creep(a) => vec![a.input.as_path()],
            Commands::Laos(a) => vec![a.input.as_path()],
            Commands::Flow(a) => vec![a.input.as_path()],
            Commands::Spectrum(a) => paths(&a.inputs),
            Commands::Plan(a) => vec![a.study.as_path()],
            Commands::Run(_)
            | Commands::Merge(_)
            | Commands::Tissue(_)
            | Commands::Theory(_)
            | Commands::Bench(_) => Vec::new(),
        }
    }

    /// The files a command writes (none of them may be an input).
    fn outputs(&self) -> Vec<Option<&Path>> {
        match self {
            Commands::Relax(a) => vec![a.output.as_deref()],
            Commands::Measure(a) => vec![a.output.as_deref()],
            Commands::Convert(a) => vec![a.output.as_deref()],
            Commands::Fit(a) => vec![a.output.as_deref(), a.collapse.as_deref()],
            Commands::Slopes(a) => vec![a.output.as_deref()],
            Commands::Render(a) => vec![Some(a.output.as_path())],
            Commands::Sweep(a) => vec![
                a.output.as_deref(),
                a.blocks.as_deref(),
                a.members.as_deref(),
            ],
            Commands::Spectrum(a) => vec![a.output.as_deref()],
            Commands::Step(a) => vec![a.output.as_deref()],
            Commands::Quasistatic(a) => vec![a.output.as_deref(), a.summary.as_deref()],
            Commands::Creep(a) => vec![a.output.as_deref(), a.summary.as_deref()],
            Commands::Laos(a) => vec![
                a.output.as_deref(),
                a.lissajous_output.as_deref(),
                a.summary.as_deref(),
            ],
            Commands::Flow(a) => vec![a.output.as_deref()],
            Commands::Theory(a) => vec![a.output.as_deref()],
            Commands::Bench(a) => vec![a.output.as_deref()],
            Commands::Tissue(cmd::tissue::TissueCommand::Hex(a)) => vec![a.output.as_deref()],
            Commands::Tissue(cmd::tissue::TissueCommand::Disordered(a)) => {
                vec![a.output.as_deref()]
            }
            Commands::Run(_) | Commands::Merge(_) | Commands::Plan(_) => Vec::new(),
        }
    }
}

fn paths(v: &[PathBuf]) -> Vec<&Path> {
    v.iter().map(PathBuf::as_path).collect()
}

fn dispatch(command: &Commands) -> anyhow::Result<()> {
    match command {
        Commands::Run(a) => cmd::run::run(a),
        Commands::Merge(a) => cmd::run::merge(a),
        Commands::Plan(a) => cmd::plan::run(a),
        Commands::Tissue(c) => cmd::tissue::run(c),
        Commands::Relax(a) => cmd::relax::run(a),
        Commands::Measure(a) => cmd::measure::run(a),
        Commands::Theory(a) => cmd::theory::run(a),
        Commands::Fit(a) => cmd::fit::run(a),
        Commands::Slopes(a) => cmd::slopes::run(a),
        Commands::Render(a) => cmd::render::run(a),
        Commands::Sweep(a) => cmd::sweep::run(a),
        Commands::Step(a) => cmd::step::run(a),
        Commands::Quasistatic(a) => cmd::quasistatic::run(a),
        Commands::Creep(a) => cmd::creep::run(a),
        Commands::Laos(a) => cmd::laos::run(a),
        Commands::Flow(a) => cmd::flow::run(a),
        Commands::Spectrum(a) => cmd::spectrum::run(a),
        Commands::Bench(a) => cmd::bench::run(a),
        Commands::Convert(a) => cmd::convert::run(a),
    }
}
