//! End-to-end test of `laos`: the CSV columns, the Lissajous CSV of the
//! nearest swept amplitude, the summary, and the first harmonic against
//! `sweep --method linear` at small amplitude.

mod common;
use common::*;

#[test]
fn laos_writes_harmonics_lissajous_cycles_and_the_onset() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).display().to_string();
    let (t, out, liss, summary) = (p("t.json"), p("laos.csv"), p("l.csv"), p("s.json"));
    let (code, _, err) = run(&["tissue", "hex", "--nx", "3", "--p0", "3.6", "-o", &t]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(&[
        "laos",
        &t,
        "--amplitudes",
        "1e-4..0.2",
        "--points",
        "4",
        "--tol",
        "1e-8",
        "--lissajous",
        "0.19,0.2",
        "--lissajous-output",
        &liss,
        "--summary",
        &summary,
        "-o",
        &out,
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(&out).unwrap();
    assert!(csv.starts_with(
        "amplitude,storage1,loss1,i3_i1,i5_i1,e3_e1,v3_v1,t1_per_cycle,cycles,converged,\
         linear_storage,linear_loss,"
    ));
    let r = rows(&csv);
    assert_eq!(r.len(), 4);
    let num = |row: &Vec<String>, k: usize| row[k].parse::<f64>().unwrap();
    assert_eq!(num(&r[0], 0), 1e-4);
    assert_eq!(num(&r[3], 0), 0.2);
    for row in &r {
        assert_eq!(row[9], "true");
        assert_eq!(num(row, 7), 0.0, "no T1 in the honeycomb at 0.2");
    }
    // small amplitude: the first harmonic is the linear response, the
    // third is 1e-8 of it; the largest amplitude stiffens and thins
    let (g, l) = (num(&r[0], 10), num(&r[0], 11));
    assert!((num(&r[0], 1) - g).abs() < 1e-6 * g);
    assert!((num(&r[0], 2) - l).abs() < 1e-6 * g);
    assert!(num(&r[0], 3) < 1e-6);
    assert!(num(&r[3], 1) > 1.01 * g && num(&r[3], 5) > 0.0 && num(&r[3], 6) < 0.0);
    // independent: the linear sweep of the same time step (800 steps a
    // cycle at omega = 1: dt = 2 pi / 800)
    let lin = p("lin.csv");
    let dt = format!("{:e}", 2.0 * std::f64::consts::PI / 800.0);
    let (code, _, err) = run(&[
        "sweep",
        &t,
        "--method",
        "linear",
        "--omega-min",
        "1",
        "--omega-max",
        "1",
        "--points",
        "1",
        "--dt",
        &dt,
        "--discrete",
        "-o",
        &lin,
    ]);
    assert_eq!(code, 0, "{err}");
    let lr = rows(&std::fs::read_to_string(&lin).unwrap());
    assert!((num(&lr[0], 1) - g).abs() < 1e-9 * g);
    // Lissajous: both asked amplitudes are nearest to 0.2, written once
    let l = std::fs::read_to_string(&liss).unwrap();
    assert!(l.starts_with("amplitude,time,strain,strain_rate,stress\n"));
    let lrows = rows(&l);
    assert_eq!(lrows.len(), 100);
    assert!(lrows.iter().all(|x| x[0] == "0.2"));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let onset = s["onset_amplitude"].as_f64().unwrap();
    assert!(onset > 0.02 && onset < 0.2, "{onset}");
    assert_eq!(s["linear_storage"].as_f64().unwrap(), g);
}
