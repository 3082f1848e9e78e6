//! `vertexrheo plan study.toml --shards N`: the expected work of each shard
//! of a study (the cost model of `vertexrheo_study::plan`) and the
//! assignment of its tissues, which `run --shard K/N` uses.

use anyhow::Context;
use clap::Args;
use std::path::PathBuf;
use vertexrheo_study::points::tissues;
use vertexrheo_study::Study;

/// Options of `plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Number of shards (the N of `run --shard K/N`).
    #[arg(long, default_value_t = 1)]
    pub shards: usize,
    /// Also list every tissue with its shard and expected time.
    #[arg(long)]
    pub tissues: bool,
}

/// Print the plan.
pub fn run(a: &PlanArgs) -> anyhow::Result<()> {
    if a.shards == 0 {
        anyhow::bail!("--shards must be at least 1");
    }
    let text = std::fs::read_to_string(&a.study)
        .with_context(|| format!("cannot read {}", a.study.display()))?;
    let study = Study::from_toml(&text, &a.study.display().to_string())?;
    if !study.include.is_empty() {
        anyhow::bail!(
            "{} is a collection: plan each of its studies (run --shard K/N splits each the same way)",
            a.study.display()
        );
    }
    let plan = vertexrheo_study::plan::plan(&study, a.shards);
    let total: f64 = plan.costs.iter().sum();
    // what the shards would take with tissues dealt round-robin
    // (at most one shard per tissue: shards beyond take nothing)
    let used = plan.shards.len();
    let mut round_robin = vec![0.0; used];
    for (i, c) in plan.costs.iter().enumerate() {
        round_robin[i % used] += c;
    }
    let rr = round_robin.iter().copied().fold(0.0, f64::max);
    println!(
        "study '{}': {} tissues, expected {} on one core in all; over {} shard(s) the slowest takes {} (tissues dealt round-robin: {})",
        study.name,
        plan.costs.len(),
        seconds(total),
        a.shards,
        seconds(plan.makespan()),
        seconds(rr)
    );
    println!("shard\ttissues\tpoints\texpected");
    if used < a.shards {
        println!(
            "(shards {}..{} take no tissue: the study has {} tissues)",
            used + 1,
            a.shards,
            plan.costs.len()
        );
    }
    for (k, s) in plan.shards.iter().enumerate() {
        println!(
            "{}/{}\t{}\t{}\t{}",
            k + 1,
            a.shards,
            s.tissues.len(),
            s.points,
            seconds(s.seconds)
        );
    }
    if a.tissues {
        println!("tissue\tshard\texpected");
        for (i, (key, _)) in tissues(&study).iter().enumerate() {
            println!(
                "{}\t{}/{}\t{}",
                key.id(),
                plan.shard_of[i] + 1,
                a.shards,
                seconds(plan.costs[i])
            );
        }
    }
    Ok(())
}

/// `12.3 s`, `4.5 min` or `2.1 h`.
fn seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}
