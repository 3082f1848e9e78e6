//! Merging the points of a study into data tables, fits, figures and the
//! report. Everything here is a pure function of the point files, so a
//! merge of shards equals a single run byte for byte.

use super::compute::{fit_moduli, FitSummary, PointResult};
use super::definition::{
    point_definition, read_tissue_stamp, tissue_definition, Definition, Stamp,
};
use super::ensemble::{ensembles, phase_name, Ensemble};
use super::figure_points::{figure_definition, figure_keys, FigurePoint};
use super::points::{tissues, PointKey};
use super::protocols::{protocol_definition, protocol_keys, ProtocolData, ProtocolPoint};
use super::run::FIGURE_POINTS;
use super::schema::Study;
use super::store::{csv_text, Store};
use super::StudyRunError;
use super::{CheckedBy, DefinitionError, Item};
use std::collections::BTreeSet;
use vertexrheo::rheology::Phase;

/// A fitted ensemble mean.
#[derive(Debug, Clone)]
pub struct EnsembleFit<'a> {
    /// The ensemble.
    pub ensemble: Ensemble<'a>,
    /// Mean storage modulus.
    pub storage: Vec<f64>,
    /// Its SEM.
    pub storage_sem: Vec<f64>,
    /// Mean loss modulus.
    pub loss: Vec<f64>,
    /// Its SEM.
    pub loss_sem: Vec<f64>,
    /// Standard deviation of the storage modulus across the members.
    pub storage_sd: Vec<f64>,
    /// Standard deviation of the loss modulus across the members.
    pub loss_sd: Vec<f64>,
    /// Fit of the mean (phase's model).
    pub fit: Option<FitSummary>,
    /// Why the fit failed.
    pub fit_error: Option<String>,
}

impl EnsembleFit<'_> {
    /// Error bars of the storage modulus: standard deviation or SEM.
    pub fn storage_bars(&self, bars: super::schema::ErrorBars) -> &[f64] {
        match bars {
            super::schema::ErrorBars::Sd => &self.storage_sd,
            super::schema::ErrorBars::Sem => &self.storage_sem,
        }
    }

    /// Error bars of the loss modulus: standard deviation or SEM.
    pub fn loss_bars(&self, bars: super::schema::ErrorBars) -> &[f64] {
        match bars {
            super::schema::ErrorBars::Sd => &self.loss_sd,
            super::schema::ErrorBars::Sem => &self.loss_sem,
        }
    }
}

/// Check the definitions of the study's stored tissues (an absent tissue is
/// no error: a point whose tissue could not be built is a recorded failure).
pub fn check_tissues(study: &Study, store: &Store) -> Result<(), StudyRunError> {
    for (k, fam) in tissues(study) {
        let id = k.id();
        if let Some(stamp) = read_tissue_stamp(store, &id)? {
            tissue_definition(&k, fam).check(&stamp).map_err(|m| {
                DefinitionError::boxed(store, Item::Tissue, &id, m, CheckedBy::Merge)
            })?;
        }
    }
    Ok(())
}

/// Load the stored results `wanted` (id, definition) of `sub`: all of
/// them, each computed from the definition the study asks, in order; else
/// [`StudyRunError::Incomplete`] naming the first missing one or a
/// [`DefinitionError`].
fn load_all<T: serde::de::DeserializeOwned>(
    store: &Store,
    sub: &str,
    item: Item,
    wanted: Vec<(String, Definition)>,
    stamp: impl Fn(&T) -> Stamp,
) -> Result<Vec<T>, StudyRunError> {
    let total = wanted.len();
    let mut out = Vec::with_capacity(total);
    let mut missing = Vec::new();
    for (id, def) in wanted {
        match store.load::<T>(sub, &id)? {
            Some(p) => {
                def.check(&stamp(&p))
                    .map_err(|m| DefinitionError::boxed(store, item, &id, m, CheckedBy::Merge))?;
                out.push(p)
            }
            None => missing.push(id),
        }
    }
    if let Some(first) = missing.first() {
        return Err(StudyRunError::Incomplete {
            missing: missing.len(),
            total,
            first: first.clone(),
        });
    }
    Ok(out)
}

/// Load every point of the study; error if any is missing or was computed
/// from another definition than the study asks.
pub fn load_points(study: &Study, store: &Store) -> Result<Vec<PointResult>, StudyRunError> {
    let mut wanted = Vec::new();
    for (t, fam) in tissues(study) {
        for &mode in &study.analysis.modes {
            let k = PointKey {
                tissue: t.clone(),
                mode,
            };
            wanted.push((k.id(), point_definition(study, &k, fam)));
        }
    }
    load_all(store, "points", Item::Point, wanted, PointResult::stamp)
}

/// Load every protocol point of the study (as [`load_points`]).
pub fn load_protocol_points(
    study: &Study,
    store: &Store,
) -> Result<Vec<ProtocolPoint>, StudyRunError> {
    let mut wanted = Vec::new();
    for (t, fam) in tissues(study) {
        for k in protocol_keys(study, &t) {
            wanted.push((k.id(), protocol_definition(study, &k, fam)));
        }
    }
    load_all(
        store,
        "protocols",
        Item::Protocol,
        wanted,
        ProtocolPoint::stamp,
    )
}

/// Load every figure point of the study (as [`load_points`]).
pub fn load_figure_points(study: &Study, store: &Store) -> Result<Vec<FigurePoint>, StudyRunError> {
    let wanted = figure_keys(study)
        .into_iter()
        .map(|(k, spec)| (k.id(), figure_definition(study, &k, spec)))
        .collect();
    load_all(
        store,
        FIGURE_POINTS,
        Item::Figure,
        wanted,
        |p: &FigurePoint| p.stamp.clone(),
    )
}

/// One row of `data/protocol-<name>.csv`: every sample of every point of
/// the protocol entry, long format. `x` is time (step, creep), strain
/// (quasistatic), the amplitude (LAOS) or the rate (flow); `y` is `G(t)`,
/// `J(t)`, the stress, `G'_1` or the flow stress; `linear` the exact
/// linear prediction at the same `x` where computed (quasistatic: `G_eq x`
/// above the unstrained stress; LAOS: `G'` of the scheme; flow: `eta_0
/// rate` of a fluid); `t1` whether T1s changed the topology in that
/// quasistatic step (empty otherwise).
#[derive(serde::Serialize, Default)]
struct ProtocolRow<'a> {
    family: &'a str,
    p0: f64,
    seed: u64,
    predeform: &'a str,
    value: Option<f64>,
    x: f64,
    y: f64,
    linear: Option<f64>,
    t1: Option<u8>,
}

/// The CSV of one protocol entry (module docs of [`ProtocolRow`]).
pub fn protocol_csv(pts: &[ProtocolPoint], name: &str) -> String {
    let mut all = Vec::new();
    for p in pts.iter().filter(|p| p.key.protocol == name) {
        let k = &p.key.tissue;
        let row = |value, x, y, linear, t1| ProtocolRow {
            family: &k.family,
            p0: k.p0,
            seed: k.seed,
            predeform: k.predeform.as_deref().unwrap_or(""),
            value,
            x,
            y,
            linear,
            t1,
        };
        let rows: Vec<ProtocolRow> = match &p.data {
            None => Vec::new(),
            Some(ProtocolData::Step {
                strain,
                time,
                modulus,
                linear,
                ..
            }) => (0..time.len())
                .map(|i| {
                    row(
                        Some(*strain),
                        time[i],
                        modulus[i],
                        linear.as_ref().map(|l| l[i]),
                        None,
                    )
                })
                .collect(),
            Some(ProtocolData::Creep {
                stress,
                time,
                compliance,
                linear,
                ..
            }) => (0..time.len())
                .map(|i| {
                    row(
                        Some(*stress),
                        time[i],
                        compliance[i],
                        linear.as_ref().map(|l| l[i]),
                        None,
                    )
                })
                .collect(),
            Some(ProtocolData::Quasistatic {
                steps,
                equilibrium_modulus,
                ..
            }) => {
                let s0 = steps.first().map_or(0.0, |s| s.stress);
                steps
                    .iter()
                    .map(|s| {
                        row(
                            None,
                            s.strain,
                            s.stress,
                            equilibrium_modulus.map(|g| s0 + g * s.strain),
                            Some(u8::from(s.t1)),
                        )
                    })
                    .collect()
            }
            Some(ProtocolData::Laos {
                rows,
                linear_discrete,
                ..
            }) => rows
                .iter()
                .map(|r| {
                    row(
                        Some(r.amplitude),
                        r.amplitude,
                        r.storage1(),
                        Some(linear_discrete[0]),
                        None,
                    )
                })
                .collect(),
            Some(ProtocolData::Flow {
                points,
                linear_viscosity,
                ..
            }) => points
                .iter()
                .map(|q| {
                    row(
                        None,
                        q.rate,
                        q.stress,
                        linear_viscosity.map(|eta| eta * q.rate),
                        None,
                    )
                })
                .collect(),
        };
        all.extend(rows);
    }
    csv_text(all)
}

/// Fit every ensemble mean with the model of its phase.
pub fn fit_ensembles<'a>(study: &Study, pts: &'a [PointResult]) -> Vec<EnsembleFit<'a>> {
    ensembles(pts)
        .into_iter()
        .map(|e| {
            let s = e.storage();
            let l = e.loss();
            let model = match e.phase {
                Some(Phase::Fluid) => study.analysis.fit_fluid.get(e.mode),
                Some(Phase::Unstable) => &vertexrheo::fit::FitChoice::None,
                _ => study.analysis.fit_solid.get(e.mode),
            };
            let (fit, fit_error) = match fit_moduli(model, e.omega(), &s.mean, &l.mean) {
                Ok(f) => (f, None),
                Err(err) => (None, Some(err)),
            };
            EnsembleFit {
                storage: s.mean,
                storage_sem: s.sem,
                storage_sd: s.sd,
                loss: l.mean,
                loss_sem: l.sem,
                loss_sd: l.sd,
                fit,
                fit_error,
                ensemble: e,
            }
        })
        .collect()
}

fn pd(p: &Option<String>) -> &str {
    p.as_deref().unwrap_or("none")
}

fn phase_str(p: Option<Phase>) -> &'static str {
    p.map(phase_name).unwrap_or("unknown")
}

/// One row of `data/<family>-<mode>.csv`: a member's moduli at one
/// frequency (`omega` in `K A0/gamma`, moduli in `K A0`).
#[derive(serde::Serialize, Default)]
struct RawRow<'a> {
    omega: f64,
    storage: f64,
    loss: f64,
    p0: f64,
    predeform: &'a str,
    seed: u64,
    phase: &'a str,
}

/// Raw per-member moduli of one family and mode.
pub fn raw_csv(
    pts: &[PointResult],
    family: &str,
    mode: vertexrheo::geometry::StrainMode,
) -> String {
    let rows = pts
        .iter()
        .filter(|p| p.key.tissue.family == family && p.key.mode == mode && p.failure.is_none())
        .flat_map(|p| {
            (0..p.omega.len()).map(move |i| RawRow {
                omega: p.omega[i],
                storage: p.storage[i],
                loss: p.loss[i],
                p0: p.key.tissue.p0,
                predeform: pd(&p.key.tissue.predeform),
                seed: p.key.tissue.seed,
                phase: phase_str(p.phase),
            })
        });
    csv_text(rows)
}

/// One row of `data/<family>-<mode>-mean.csv`: an ensemble's mean moduli
/// at one frequency with the standard error (`_sem`) and standard
/// deviation (`_sd`) across its members.
#[derive(serde::Serialize, Default)]
struct MeanRow<'a> {
    omega: f64,
    storage: f64,
    loss: f64,
    storage_sem: f64,
    loss_sem: f64,
    p0: f64,
    predeform: &'a str,
    phase: &'a str,
    members: usize,
    storage_sd: f64,
    loss_sd: f64,
}

/// Ensemble means with standard errors and standard deviations across the
/// members.
pub fn mean_csv(
    fits: &[EnsembleFit],
    family: &str,
    mode: vertexrheo::geometry::StrainMode,
) -> String {
    let rows = fits
        .iter()
        .filter(|f| f.ensemble.family == family && f.ensemble.mode == mode)
        .flat_map(|f| {
            let e = &f.ensemble;
            (0..e.omega().len()).map(move |i| MeanRow {
                omega: e.omega()[i],
                storage: f.storage[i],
                loss: f.loss[i],
                storage_sem: f.storage_sem[i],
                loss_sem: f.loss_sem[i],
                p0: e.p0,
                predeform: pd(&e.predeform),
                phase: phase_str(e.phase),
                members: e.members.len(),
                storage_sd: f.storage_sd[i],
                loss_sd: f.loss_sd[i],
            })
        });
    csv_text(rows)
}

/// Fitted constants of every ensemble of one family and mode: one row per
/// ensemble, a fixed part and then a value and standard-error column for
/// every constant any of the fits has (so the columns depend on the
/// models: written record by record rather than from a row type).
pub fn fits_csv(
    fits: &[EnsembleFit],
    family: &str,
    mode: vertexrheo::geometry::StrainMode,
) -> String {
    let sel: Vec<&EnsembleFit> = fits
        .iter()
        .filter(|f| f.ensemble.family == family && f.ensemble.mode == mode)
        .collect();
    let names: BTreeSet<String> = sel
        .iter()
        .filter_map(|f| f.fit.as_ref())
        .flat_map(|f| f.parameters.keys().chain(f.timescales.keys()).cloned())
        .collect();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "p0",
        "predeform",
        "phase",
        "members",
        "model",
        "rms_log_residual",
        "rms_rel_storage",
        "rms_rel_loss",
        "peak_error",
        "good_fit",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for n in &names {
        header.push(n.clone());
        header.push(format!("{n}_stderr"));
    }
    w.write_record(&header).expect("writing to memory");
    let num = |x: Option<f64>| x.map(|x| x.to_string()).unwrap_or_default();
    for f in sel {
        let e = &f.ensemble;
        let mut rec = vec![
            e.p0.to_string(),
            pd(&e.predeform).to_string(),
            phase_str(e.phase).to_string(),
            e.members.len().to_string(),
        ];
        match &f.fit {
            Some(ft) => rec.extend([
                ft.model.clone(),
                ft.rms_log_residual.to_string(),
                ft.quality.storage.to_string(),
                ft.quality.loss.to_string(),
                ft.quality.peak.to_string(),
                ft.quality.good.to_string(),
            ]),
            None => rec.extend(
                ["none".to_string()]
                    .into_iter()
                    .chain(vec![String::new(); 5]),
            ),
        }
        for n in &names {
            let v = f
                .fit
                .as_ref()
                .and_then(|ft| ft.parameters.get(n).or(ft.timescales.get(n)).copied());
            let se = f
                .fit
                .as_ref()
                .and_then(|ft| ft.stderr.get(n).copied().flatten());
            rec.push(num(v));
            rec.push(num(se));
        }
        w.write_record(&rec).expect("writing to memory");
    }
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

/// One row of the phase table.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseRow {
    /// Family.
    pub family: String,
    /// `p0`.
    pub p0: f64,
    /// Pre-deformation.
    pub predeform: Option<String>,
    /// Members with a known phase.
    pub members: usize,
    /// Of which fluid.
    pub fluid: usize,
    /// Of which unstable (saddles).
    pub unstable: usize,
}

impl PhaseRow {
    /// Fraction of fluid members.
    pub fn fluid_fraction(&self) -> f64 {
        self.fluid as f64 / self.members.max(1) as f64
    }
}

/// Fluid fraction per family, `p0` and pre-deformation (from the first
/// strain mode's points; the phase does not depend on the mode).
pub fn phase_table(study: &Study, pts: &[PointResult]) -> Vec<PhaseRow> {
    let Some(&mode) = study.analysis.modes.first() else {
        // a study of protocol points only has no moduli points
        return Vec::new();
    };
    let mut rows: Vec<PhaseRow> = Vec::new();
    for p in pts
        .iter()
        .filter(|p| p.key.mode == mode && p.failure.is_none())
    {
        let Some(ph) = p.phase else { continue };
        let t = &p.key.tissue;
        let idx = rows
            .iter()
            .position(|r| r.family == t.family && r.p0 == t.p0 && r.predeform == t.predeform);
        let r = match idx {
            Some(i) => &mut rows[i],
            None => {
                rows.push(PhaseRow {
                    family: t.family.clone(),
                    p0: t.p0,
                    predeform: t.predeform.clone(),
                    members: 0,
                    fluid: 0,
                    unstable: 0,
                });
                rows.last_mut().expect("just pushed")
            }
        };
        r.members += 1;
        r.fluid += usize::from(ph == Phase::Fluid);
        r.unstable += usize::from(ph == Phase::Unstable);
    }
    rows
}

/// One row of `data/phases.csv`.
#[derive(serde::Serialize, Default)]
struct PhaseCsvRow<'a> {
    family: &'a str,
    p0: f64,
    predeform: &'a str,
    members: usize,
    fluid: usize,
    unstable: usize,
    fluid_fraction: f64,
}

/// CSV of [`phase_table`].
pub fn phases_csv(rows: &[PhaseRow]) -> String {
    csv_text(rows.iter().map(|r| PhaseCsvRow {
        family: &r.family,
        p0: r.p0,
        predeform: pd(&r.predeform),
        members: r.members,
        fluid: r.fluid,
        unstable: r.unstable,
        fluid_fraction: r.fluid_fraction(),
    }))
}
