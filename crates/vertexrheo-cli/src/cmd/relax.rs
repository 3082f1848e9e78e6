//! `vertexrheo relax tissue.json -o relaxed.json`, and the relaxation
//! options shared with `tissue ... --relax`.
//!
//! Every relaxation is [`vertexrheo::solvers::relax`] (FIRE with T1
//! transitions, then trust-region Newton polishing in rounds) with the
//! defaults of [`RelaxParams::for_tiling`], the same as the studies'.

use crate::output::{command_line, emit};
use anyhow::Context;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use vertexrheo::io::{read_tissue, tissue_to_json};
use vertexrheo::solvers::fire::{FireObserver, FireStatus};
use vertexrheo::solvers::{relax_observed, RelaxParams, TilingClass};
use vertexrheo::t1::{T1Params, T1Rule};
use vertexrheo::tissue::Tissue;

/// T1 transitions during the relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum T1Arg {
    /// The library's rule: on, except for hexagonal tilings.
    Auto,
    /// On.
    On,
    /// Off (topology fixed).
    Off,
}

/// The FIRE variant (`FireVariant`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FireArg {
    /// Bitzek et al. 2006 (the default).
    Classic,
    /// FIRE 2.0 with its recommended parameters (`FireParams::fire2`).
    Fire2,
}

/// How a short junction changes topology (`T1Rule`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum T1RuleArg {
    /// Flip it at once into the rotated junction.
    Flip,
    /// The paper's code's rule: collapse it into a four-fold vertex, split
    /// later when a force test says the vertex is unstable.
    TwoStage,
}

impl From<T1RuleArg> for T1Rule {
    fn from(r: T1RuleArg) -> Self {
        match r {
            T1RuleArg::Flip => T1Rule::Flip,
            T1RuleArg::TwoStage => T1Rule::TwoStage,
        }
    }
}

/// Relaxation options (defaults from `RelaxParams` and `T1Params`).
#[derive(Debug, Args)]
pub struct RelaxOptions {
    /// Force tolerance: largest vertex force relative to K A0^{3/2}.
    #[arg(long, default_value_t = RelaxParams::default().fire.ftol, value_parser = crate::args::positive)]
    pub ftol: f64,
    /// FIRE iteration limit of one round (rounds alternate FIRE and
    /// Newton polishing).
    #[arg(long, default_value_t = RelaxParams::default().fire.max_iter, value_parser = crate::args::count)]
    pub max_iter: usize,
    /// FIRE iterations after which FIRE hands a state with a largest force
    /// below 1e-6 over to the Newton polish (per round).
    #[arg(long, default_value_t = RelaxParams::default().newton_after)]
    pub newton_after: usize,
    /// FIRE variant: classic (Bitzek et al. 2006) or fire2 (Guenole et al.
    /// 2020, with its recommended parameters).
    #[arg(long, value_enum, default_value_t = FireArg::Classic)]
    pub fire: FireArg,
    /// T1 transitions: auto (on, except for hexagonal tilings), on or off.
    #[arg(long, value_enum, default_value_t = T1Arg::Auto)]
    pub t1: T1Arg,
    /// T1 threshold in sqrt(A0) (junctions shorter than this are flipped).
    #[arg(long, default_value_t = T1Params::default().threshold, value_parser = crate::args::positive)]
    pub t1_threshold: f64,
    /// Length of a new junction after a T1, in units of the threshold.
    #[arg(long, default_value_t = T1Params::default().new_length_factor, value_parser = crate::args::positive)]
    pub t1_new_length_factor: f64,
    /// T1 rule: flip (default) or two-stage (four-fold vertex, then a
    /// force-tested split; the paper's code's rule).
    #[arg(long, value_enum, default_value_t = T1RuleArg::Flip)]
    pub t1_rule: T1RuleArg,
    /// No trust-region Newton polishing (FIRE only).
    #[arg(long)]
    pub no_polish: bool,
    /// Log the relaxation's progress (FIRE iterations, largest force, T1
    /// transitions, elapsed time) to stderr every 10000 FIRE iterations and
    /// every 10 Newton steps; on a terminal a status line shows it anyway.
    #[arg(short = 'v', long)]
    pub verbose: bool,
}

impl RelaxOptions {
    /// The relaxation parameters for a tiling of class `class` (the T1
    /// options are validated even when T1s end up off).
    pub fn params(&self, class: TilingClass) -> anyhow::Result<RelaxParams> {
        let mut p = RelaxParams::for_tiling(class);
        p.fire.ftol = self.ftol;
        p.fire.max_iter = self.max_iter;
        if self.fire == FireArg::Fire2 {
            p.fire = p.fire.fire2();
        }
        p.newton_after = self.newton_after;
        p.polish = !self.no_polish;
        let t1 = T1Params {
            threshold: self.t1_threshold,
            new_length_factor: self.t1_new_length_factor,
            rule: self.t1_rule.into(),
            ..T1Params::default()
        };
        t1.validate()
            .map_err(|e| anyhow::anyhow!("invalid relaxation option: {e}"))?;
        p.fire.t1 = match self.t1 {
            T1Arg::Auto => p.fire.t1.map(|_| t1),
            T1Arg::On => Some(t1),
            T1Arg::Off => None,
        };
        Ok(p)
    }

    /// Relax `t` in place; the record for the provenance.
    pub fn relax(&self, t: &mut Tissue, class: TilingClass) -> anyhow::Result<serde_json::Value> {
        let params = self.params(class)?;
        let estimate = vertexrheo::resources::relaxation(t.n_cells() as u64, "a tissue");
        crate::budget().check(&estimate)?;
        if self.verbose {
            eprintln!(
                "relaxing {} cells: estimated memory {}",
                t.n_cells(),
                vertexrheo::resources::human(estimate.bytes)
            );
        }
        let mut progress = RelaxProgress::new(self.verbose, t.n_cells());
        let report = relax_observed(&params, t, &mut progress);
        progress.finish();
        let report = report.context("relaxation failed")?;
        Ok(params.record(&report, t))
    }
}

/// FIRE iterations between two log lines of `-v`.
const LOG_EVERY: usize = 10_000;

/// FIRE iterations between two updates of the terminal status line.
const STATUS_EVERY: usize = 200;

/// The progress of a relaxation: a status line on a terminal (stderr; not
/// drawn when stderr is not a terminal) with the FIRE iterations of all
/// rounds, the largest force (`K A0^{3/2}`) and the T1 transitions so far,
/// and with `-v` a log line every [`LOG_EVERY`] iterations.
struct RelaxProgress {
    bar: indicatif::ProgressBar,
    verbose: bool,
    cells: usize,
    iterations: usize,
    newton_steps: usize,
    t1: usize,
    start: std::time::Instant,
}

impl RelaxProgress {
    fn new(verbose: bool, cells: usize) -> Self {
        let bar = indicatif::ProgressBar::with_draw_target(
            None,
            indicatif::ProgressDrawTarget::stderr_with_hz(4),
        );
        bar.set_style(
            indicatif::ProgressStyle::with_template("{spinner} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
        );
        RelaxProgress {
            bar,
            verbose,
            cells,
            iterations: 0,
            newton_steps: 0,
            t1: 0,
            start: std::time::Instant::now(),
        }
    }

    fn line(&self, max_force: f64) -> String {
        format!(
            "relaxing {} cells: {} FIRE iterations, max force {max_force:.3e}, {} T1s, {:.1} s",
            self.cells,
            self.iterations,
            self.t1,
            self.start.elapsed().as_secs_f64()
        )
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl FireObserver for RelaxProgress {
    fn observe(&mut self, _t: &Tissue, s: &FireStatus) -> std::ops::ControlFlow<()> {
        self.iterations += 1;
        if self.iterations.is_multiple_of(STATUS_EVERY) {
            self.bar.set_message(self.line(s.max_force));
            self.bar.tick();
        }
        if self.verbose && self.iterations.is_multiple_of(LOG_EVERY) {
            self.bar.suspend(|| eprintln!("{}", self.line(s.max_force)));
        }
        std::ops::ControlFlow::Continue(())
    }

    fn t1_events(&mut self, _iteration: usize, events: &[vertexrheo::t1::T1Event]) {
        self.t1 += events.iter().filter(|e| e.changed_topology()).count();
    }

    fn polish_step(&mut self, s: &vertexrheo::solvers::NewtonStatus) -> std::ops::ControlFlow<()> {
        self.newton_steps += 1;
        let line = format!(
            "{}; Newton step {} (max force {:.3e})",
            self.line(s.max_force),
            self.newton_steps,
            s.max_force
        );
        self.bar.set_message(line.clone());
        self.bar.tick();
        if self.verbose && self.newton_steps.is_multiple_of(NEWTON_LOG_EVERY) {
            self.bar.suspend(|| eprintln!("{line}"));
        }
        std::ops::ControlFlow::Continue(())
    }
}

/// Log a Newton step every this many steps with `-v`.
const NEWTON_LOG_EVERY: usize = 10;

/// Options of `relax`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct RelaxArgs {
    /// Input tissue file.
    pub input: PathBuf,
    /// Relaxation options.
    #[command(flatten)]
    pub relax: RelaxOptions,
    /// Output file (JSON to stdout if absent).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Relax a tissue.
pub fn run(a: &RelaxArgs) -> anyhow::Result<()> {
    let (mut t, mut prov) = read_tissue(&a.input)?;
    let class = prov.tiling_class();
    let mut history = a.relax.relax(&mut t, class)?;
    history["command"] = command_line().into();
    history["input_generator"] = prov.generator.clone().into();
    history["tiling_class"] = serde_json::to_value(class)?;
    match &mut prov.options {
        serde_json::Value::Object(m) => {
            m.insert("relax".into(), history);
        }
        v => *v = serde_json::json!({ "relax": history }),
    }
    emit(a.output.as_deref(), &tissue_to_json(&t, &prov))
}
