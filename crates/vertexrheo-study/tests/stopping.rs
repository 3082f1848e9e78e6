//! Long computations stop when their caller asks (the Python package's
//! Ctrl-C): the relaxation through its FIRE observer, linear sweeps through
//! a stop predicate, study runs through their observer, each with its named
//! reason and without losing finished work.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicUsize, Ordering};
use vertexrheo::geometry::StrainMode;
use vertexrheo::model::ModelParams;
use vertexrheo::rheology::{
    sweep_linear_discrete_stoppable, sweep_linear_stoppable, LinearMethod, LinearOptions,
    RheologyError,
};
use vertexrheo::solvers::{
    relax_observed, FireObserver, FireStatus, RelaxError, RelaxParams, TilingClass,
};
use vertexrheo::tiling::{disordered, hexagonal, DisorderedOptions, HexOptions};
use vertexrheo::tissue::Tissue;
use vertexrheo_study::{run_study, PointKey, Shard, Study, StudyObserver, StudyRunError};

/// Stops after `after` FIRE iterations.
struct StopAfter {
    after: usize,
    seen: usize,
}

impl FireObserver for StopAfter {
    fn observe(&mut self, _t: &Tissue, _s: &FireStatus) -> ControlFlow<()> {
        self.seen += 1;
        if self.seen > self.after {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

#[test]
fn a_stopped_relaxation_is_an_error_naming_the_iterations() {
    let mut t = disordered(&DisorderedOptions {
        cells: 60,
        side: 60f64.sqrt(),
        seed: 2,
        model: ModelParams::default().with_p0(3.7),
        ..Default::default()
    })
    .unwrap();
    let params = RelaxParams::for_tiling(TilingClass::Disordered);
    let mut obs = StopAfter { after: 10, seen: 0 };
    match relax_observed(&params, &mut t, &mut obs) {
        Err(RelaxError::Stopped { iterations }) => assert_eq!(iterations, 10),
        other => panic!("expected Stopped, got {other:?}"),
    }
    // an observer that never stops changes nothing: the relaxation converges
    let mut obs = StopAfter {
        after: usize::MAX,
        seen: 0,
    };
    let r = relax_observed(&params, &mut t, &mut obs).unwrap();
    assert!(r.fire_iterations > 0 && obs.seen >= r.fire_iterations);
}

#[test]
fn a_stopped_linear_sweep_is_interrupted_on_every_path() {
    // bitwise comparisons below: faer's parallel reductions may round
    // differently from run to run (the studies run it sequentially too)
    faer::set_global_parallelism(faer::Par::Seq);
    let t = hexagonal(&HexOptions {
        nx: 4,
        ..Default::default()
    })
    .unwrap();
    let omegas = [0.1, 1.0, 10.0];
    for method in [
        LinearMethod::Dense,
        LinearMethod::Sparse,
        LinearMethod::Krylov,
    ] {
        let opts = LinearOptions {
            method,
            ..LinearOptions::default()
        };
        let r = sweep_linear_stoppable(&t, StrainMode::Shear, &omegas, &opts, &|| true);
        assert!(
            matches!(r, Err(RheologyError::Interrupted)),
            "{method:?}: {r:?}"
        );
        let r =
            sweep_linear_discrete_stoppable(&t, StrainMode::Shear, &omegas, None, &opts, &|| true);
        assert!(matches!(r, Err(RheologyError::Interrupted)), "{method:?}");
        // polled but never true: the plain sweep
        let calls = AtomicUsize::new(0);
        let stop = || {
            calls.fetch_add(1, Ordering::Relaxed);
            false
        };
        let a = sweep_linear_stoppable(&t, StrainMode::Shear, &omegas, &opts, &stop).unwrap();
        let b = vertexrheo::rheology::sweep_linear(&t, StrainMode::Shear, &omegas, &opts).unwrap();
        assert_eq!(a.points, b.points);
        assert!(calls.load(Ordering::Relaxed) >= 2, "{method:?}");
    }
    // the sparse path stops between frequencies: after the first of them
    let calls = AtomicUsize::new(0);
    let opts = LinearOptions {
        method: LinearMethod::Sparse,
        ..LinearOptions::default()
    };
    let stop = || calls.fetch_add(1, Ordering::Relaxed) >= 3;
    let r = sweep_linear_stoppable(&t, StrainMode::Shear, &[1.0; 64], &opts, &stop);
    assert!(matches!(r, Err(RheologyError::Interrupted)));
}

/// Asks to stop after `after` points.
struct StopAfterPoints {
    after: usize,
    done: AtomicUsize,
}

impl StudyObserver for StopAfterPoints {
    fn point_done(&self, _key: &PointKey, _computed: bool) {
        self.done.fetch_add(1, Ordering::Relaxed);
    }
    fn stop_requested(&self) -> bool {
        self.done.load(Ordering::Relaxed) >= self.after
    }
}

#[test]
fn a_stopped_study_keeps_its_finished_points_and_resumes() {
    let text = r#"
name = "stoppable"
[frequencies]
min = 1e-2
max = 1e1
points = 3

[[tissues]]
name = "hex"
kind = "hex"
nx = 4
p0 = [3.5, 3.6, 3.7, 3.75]

[analysis]
modes = ["shear"]
method = "linear"
"#;
    let study = Study::from_toml(text, "test").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let obs = StopAfterPoints {
        after: 1,
        done: AtomicUsize::new(0),
    };
    let r = run_study(&study, text, dir.path(), Shard::ALL, &obs);
    assert!(matches!(r, Err(StudyRunError::Interrupted)), "{r:?}");
    let stored = std::fs::read_dir(dir.path().join("stoppable/points"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "json")
        })
        .count();
    assert!((1..4).contains(&stored), "{stored} points stored");
    let s = run_study(&study, text, dir.path(), Shard::ALL, &()).unwrap();
    assert_eq!((s.skipped, s.computed), (stored, 4 - stored));
}
