//! `vertexrheo run [study.toml] [--shard K/N] [--fresh]`: run a study;
//! without a file, the built-in quick-start study. `vertexrheo merge
//! results/<study>`.

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use vertexrheo_study::figure_points::FigureKey;
use vertexrheo_study::protocols::ProtocolKey;
use vertexrheo_study::{
    check_results, clear_stale_results, collection, merge_study, run_study, PointKey, RunSummary,
    Shard, Store, Study, StudyObserver, TissueKey,
};

/// Options of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Study file (TOML); the built-in quick-start study if absent.
    pub study: Option<PathBuf>,
    /// Run only shard K of N (1-based); merge afterwards with `vertexrheo merge`.
    #[arg(long, value_parser = Shard::parse)]
    pub shard: Option<Shard>,
    /// Folder that receives `<study name>/`.
    #[arg(long, default_value = "results")]
    pub results: PathBuf,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Log every finished tissue and point to stderr.
    #[arg(long, short)]
    pub verbose: bool,
    /// First remove the study's stored tissues and points that were
    /// computed from another definition (or are no longer part of it) and
    /// its merged outputs, then run (for a collection: of each of its
    /// studies). Without it, a run stops at such a result before writing
    /// anything. The shared cache is kept.
    #[arg(long)]
    pub fresh: bool,
}

/// Options of `merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// A study's results folder (`results/<study>`), holding `study.toml`
    /// and the points of all shards.
    pub dir: PathBuf,
}

struct Progress {
    bar: ProgressBar,
    verbose: bool,
}

impl Progress {
    /// One more point of the run's total (moduli, protocol or figure).
    fn done(&self, what: &str, id: &str, computed: bool) {
        self.bar.inc(1);
        if self.verbose {
            let how = if computed { "computed" } else { "already done" };
            self.bar.println(format!("{what} {id}: {how}"));
        }
    }
}

impl StudyObserver for Progress {
    fn start(&self, total: usize) {
        self.bar.set_length(total as u64);
    }
    fn point_done(&self, key: &PointKey, computed: bool) {
        self.done("point", &key.id(), computed);
    }
    fn protocol_done(&self, key: &ProtocolKey, computed: bool) {
        self.done("protocol point", &key.id(), computed);
    }
    fn figure_done(&self, key: &FigureKey, computed: bool) {
        self.done("figure point", &key.id(), computed);
    }
    fn tissue_built(&self, key: &TissueKey) {
        if self.verbose {
            self.bar.println(format!("tissue {}: built", key.id()));
        }
    }
}

/// Run a study, or each study of a collection.
pub fn run(a: &RunArgs) -> anyhow::Result<()> {
    let (text, origin) = match &a.study {
        Some(p) => (
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?,
            p.display().to_string(),
        ),
        None => (
            vertexrheo_study::QUICKSTART.to_string(),
            "built-in quickstart".to_string(),
        ),
    };
    let study = Study::from_toml(&text, &origin)?;
    if study.include.is_empty() {
        fresh(a, &study)?;
        let (summary, _) = run_one(a, &study, &text)?;
        if summary.failed > 0 {
            anyhow::bail!(
                "{} of {} points failed (recorded; listed in {}/report.md after the merge)",
                summary.failed,
                summary.points,
                a.results.join(&study.name).display()
            );
        }
        return Ok(());
    }
    let base = a
        .study
        .as_ref()
        .and_then(|p| p.parent())
        .map(PathBuf::from)
        .unwrap_or_default();
    let members = collection::members(&study, &base)?;
    // every member is checked before any is run, so a collection with one
    // edited study writes nothing
    for m in &members {
        fresh(a, &m.study)?;
    }
    for m in &members {
        check_results(&m.study, &a.results)?;
    }
    let mut failed = 0;
    let mut total = 0.0;
    for m in &members {
        let (s, seconds) = run_one(a, &m.study, &m.text)?;
        failed += s.failed;
        total += seconds;
    }
    let listed: Vec<collection::Listed> = members.iter().map(|m| m.listed()).collect();
    collection::write_index(&study, &text, &a.results, &listed)?;
    if !a.quiet {
        eprintln!(
            "{}: {} studies in {total:.1} s -> {}/report.md",
            study.name,
            members.len(),
            a.results.join(&study.name).display()
        );
    }
    if failed > 0 {
        anyhow::bail!(
            "{failed} points failed in {} (recorded; listed in each study's report.md)",
            study.name
        );
    }
    Ok(())
}

/// With `--fresh`: remove what of the study's stored results does not
/// match it, and its merged outputs.
fn fresh(a: &RunArgs, study: &Study) -> anyhow::Result<()> {
    if a.fresh {
        let removed = clear_stale_results(study, &a.results)?;
        if !a.quiet && removed > 0 {
            eprintln!(
                "{}: --fresh removed {removed} stored tissue and point files that do not match the study",
                study.name
            );
        }
    }
    Ok(())
}

/// Run one (non-collection) study; returns its summary and wall time.
fn run_one(a: &RunArgs, study: &Study, text: &str) -> anyhow::Result<(RunSummary, f64)> {
    let shard = a.shard.unwrap_or(Shard::ALL);
    // refuse what cannot fit before the results folder is made
    crate::budget().check(&vertexrheo_study::size::estimate(
        study,
        rayon::current_num_threads(),
    ))?;
    let bar = if a.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        let pb = ProgressBar::new(0);
        pb.set_style(
            ProgressStyle::with_template(
                "{msg} [{bar:40}] {pos}/{len} points ({elapsed}, eta {eta})",
            )
            .expect("valid template"),
        );
        pb.set_message(study.name.clone());
        pb
    };
    let obs = Progress {
        bar,
        verbose: a.verbose,
    };
    let start = std::time::Instant::now();
    let summary = run_study(study, text, &a.results, shard, &obs)?;
    obs.bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    if !a.quiet {
        let dir = a.results.join(&study.name);
        eprintln!(
            "{}: {} points ({} computed, of which {} from the cache; {} already done) in {seconds:.1} s -> {}{}",
            study.name,
            summary.points,
            summary.computed,
            summary.cached,
            summary.skipped,
            dir.display(),
            if summary.merged {
                "/report.md"
            } else {
                " (shard; merge when all shards are done)"
            }
        );
    }
    Ok((summary, seconds))
}

/// Merge the shards of a study.
pub fn merge(a: &MergeArgs) -> anyhow::Result<()> {
    let path = a.dir.join("study.toml");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let study = Study::from_toml(&text, &path.display().to_string())?;
    if study.include.is_empty() {
        let store = Store::open(&a.dir)?;
        merge_study(&study, &store)?;
        return Ok(());
    }
    // a collection: merge each of its studies (listed by the run), then
    // rewrite the index
    let dir = std::fs::canonicalize(&a.dir)
        .with_context(|| format!("cannot open {}", a.dir.display()))?;
    let list = dir.join("studies.json");
    let listed: Vec<collection::Listed> = serde_json::from_str(
        &std::fs::read_to_string(&list)
            .with_context(|| format!("cannot read {}", list.display()))?,
    )
    .with_context(|| format!("{}: not a list of studies", list.display()))?;
    let root = dir.parent().map(PathBuf::from).unwrap_or_default();
    for m in &listed {
        merge(&MergeArgs {
            dir: root.join(&m.name),
        })?;
    }
    collection::write_index(&study, &text, &root, &listed)?;
    Ok(())
}
