//! Calibration (paper §4): the lab file, the log, the wet–dry law, the noise and replicates,
//! and the proof that it calibrates: synthetic lab curves made by our own model at a known bond
//! rate on another specimen are fitted back.

use crate::common;

use loess_dem::calibrate::evaluations::{Evaluation, Log, key};
use loess_dem::calibrate::lab::{self, LabCurve};
use loess_dem::calibrate::noise::Noise;
use loess_dem::calibrate::posterior;
use loess_dem::calibrate::wet_dry::WetDry;
use loess_dem::calibrate::{self, Calibration, Parameter, Problem, search};
use loess_dem::records::Record;
use loess_dem::scene::{Lateral, MembraneSpec, Scene};
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn lab_files_with_errors_name_the_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let head = "confining_kpa,axial_strain,deviatoric_kpa\n";
    let cases = [
        (
            "confining_kpa,deviatoric_kpa\n100,0.1\n",
            ":1:",
            "axial_strain",
        ),
        (
            &format!("{head}100,0,0\n100,0.01,x\n"),
            ":3:",
            "column 3 (`deviatoric_kpa`)",
        ),
        (
            &format!("{head}100,0,0\n100,0.02,50\n100,0.01,60\n"),
            ":4:",
            "does not increase",
        ),
        (&format!("{head}100,5,0\n"), ":2:", "write 0.05, not 5 %"),
        (&format!("{head}100,0,0\n100,0.01,5\n"), "", "at least 3"),
        (&format!("{head}-1,0,0\n"), ":2:", "< 0"),
        (head, "", "no data rows"),
    ];
    for (k, (text, at, what)) in cases.iter().enumerate() {
        let path = write(dir.path(), &format!("bad{k}.csv"), text);
        let e = lab::read(&path).unwrap_err().to_string();
        assert!(e.contains(&format!("bad{k}.csv{at}")), "{e}");
        assert!(e.contains(what), "{e}");
    }
}

#[test]
fn lab_files_group_curves_by_pressure_in_any_column_order() {
    let dir = tempfile::tempdir().unwrap();
    let text = "# a comment\naxial_strain,deviatoric_kpa,confining_kpa\n0,0,300\n0,0,100\n0.01,50,100\n0.01,80,300\n0.02,70,100\n0.02,90,300\n";
    let curves = lab::read(&write(dir.path(), "lab.csv", text)).unwrap();
    assert_eq!(curves.len(), 2);
    assert_eq!(curves[0].confining_kpa, 100.0);
    assert_eq!(
        curves[1].points,
        vec![(0.0, 0.0), (0.01, 80.0), (0.02, 90.0)]
    );
    assert_eq!(curves[0].peak_kpa(), 70.0);
    // What we write reads back the same.
    let again = lab::read(&write(dir.path(), "again.csv", &lab::to_csv(&curves))).unwrap();
    assert_eq!(again, curves);
}

#[test]
fn the_misfit_is_zero_on_the_lab_curve_and_the_relative_rms_off_it() {
    use loess_dem::calibrate::misfit::Objective;
    use loess_dem::records::Record;
    let lab = LabCurve {
        confining_kpa: 100.0,
        specimen: String::new(),
        points: vec![(0.0, 0.0), (0.01, 100.0), (0.02, 200.0)],
        volumetric: None,
    };
    let record = |e: f64, q: f64| Record::point(100.0, e, q);
    // Records at other strains, on the same line: the interpolation finds the lab values.
    let same: Vec<Record> = [0.0, 0.005, 0.015, 0.025]
        .iter()
        .map(|&e| record(e, 1e4 * e))
        .collect();
    let o = Objective::default();
    assert!(o.misfit(&lab, &same, [0.1, 0.5]).abs() < 1e-12);
    // 10 % low everywhere: an RMS of 10 % of the points' values, over the peak.
    let low: Vec<Record> = same
        .iter()
        .map(|r| record(r.axial_strain, 0.9 * r.deviatoric_kpa))
        .collect();
    let expected = ((10f64.powi(2) + 20f64.powi(2)) / 3.0).sqrt() / 200.0;
    assert!((o.misfit(&lab, &low, [0.1, 0.5]) - expected).abs() < 1e-12);
}

/// The volumetric term: zero on the lab's εv(ε), and an RMS over the lab's largest |εv| off it;
/// a lab file without εv cannot ask for it.
#[test]
fn the_volumetric_term_is_the_relative_rms_of_the_volumetric_curve() {
    use loess_dem::calibrate::misfit::Objective;
    use loess_dem::records::Record;
    // Contraction, then dilation: εv = 0, 0.002, −0.004.
    let lab = LabCurve {
        confining_kpa: 100.0,
        specimen: String::new(),
        points: vec![(0.0, 0.0), (0.01, 100.0), (0.02, 200.0)],
        volumetric: Some(vec![0.0, 0.002, -0.004]),
    };
    let record = |e: f64, v: f64| Record {
        volumetric_strain: v,
        ..Record::point(100.0, e, 1e4 * e)
    };
    let on_it = vec![record(0.0, 0.0), record(0.01, 0.002), record(0.02, -0.004)];
    let o = Objective {
        volumetric_weight: 2.0,
        ..Objective::default()
    };
    assert!(o.misfit(&lab, &on_it, [0.1, 0.5]).abs() < 1e-12);
    // 0.001 more dilation everywhere: RMS 0.001, over the largest |εv| 0.004, times 2.
    let shifted: Vec<Record> = on_it
        .iter()
        .map(|r| record(r.axial_strain, r.volumetric_strain - 0.001))
        .collect();
    assert!((o.misfit(&lab, &shifted, [0.1, 0.5]) - 2.0 * 0.001 / 0.004).abs() < 1e-12);
    // Without the weight, the same curves score the same.
    assert!(
        Objective::default()
            .misfit(&lab, &shifted, [0.1, 0.5])
            .abs()
            < 1e-12
    );
}

#[test]
fn table_10_laws_follow_the_table_and_low_density_degrades_most() {
    let laws = WetDry::paper();
    assert_eq!(laws.densities.len(), 4);
    for d in &laws.densities {
        for &(n, br) in &d.points {
            // Table 10 is not monotone (ρd 1.6 rises from 0.767 at 3 cycles to 0.857 at 9),
            // so a monotone law misses some of its points by up to that rise, 0.09.
            let miss = (d.law.at(n) - br).abs();
            assert!(
                miss <= 0.1,
                "ρd {}: {n} cycles {br} against {}",
                d.dry_density_g_cm3,
                d.law.at(n)
            );
        }
        assert!(d.law.at(0.0) == 1.0, "intact at 0 cycles");
    }
    // The paper: the loosest loess loses the most bonds.
    let after = |k: usize| laws.densities[k].law.at(12.0);
    assert!(
        (1..4).all(|k| after(0) < after(k) - 0.1),
        "{:?}",
        (0..4).map(after).collect::<Vec<_>>()
    );
    // Between densities the rate is interpolated; outside them refused.
    let mid = laws.bond_rate(1.45, 6.0).unwrap();
    let (a, b) = (laws.densities[0].law.at(6.0), laws.densities[1].law.at(6.0));
    assert!((mid - 0.5 * (a + b)).abs() < 1e-12);
    assert!(laws.bond_rate(1.3, 6.0).is_err());
    assert!(laws.bond_rate(1.5, -1.0).is_err());
}

#[test]
fn the_log_reads_back_and_drops_a_line_cut_by_a_kill() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("evaluations.csv");
    let keys = vec!["bond_rate".to_string()];
    let e = |v: f64, seed: u64, error: Option<&str>| Evaluation {
        values: vec![v],
        seed,
        misfit: 0.1 * v,
        strength_kpa: vec![Some(100.0 * v), None],
        wall_seconds: 1.5,
        error: error.map(str::to_string),
    };
    {
        let log = Log::open(&path, &keys, &[100.0, 300.0]).unwrap();
        log.push(e(0.1 + 0.2, 1, None)).unwrap();
        log.push(e(
            0.5,
            2,
            Some("instability at step 3: \"disc 4\",\nnon-finite"),
        ))
        .unwrap();
    }
    // A kill in the middle of a third line.
    let mut text = std::fs::read_to_string(&path).unwrap();
    text.push_str("0.7,1,0.0");
    std::fs::write(&path, text).unwrap();
    let log = Log::open(&path, &keys, &[100.0, 300.0]).unwrap();
    assert_eq!(log.all().len(), 2);
    let back = log.get(&key(&[0.1 + 0.2], 1)).unwrap();
    assert_eq!(back, e(0.1 + 0.2, 1, None), "values round-trip bit for bit");
    assert!(
        log.get(&key(&[0.5], 2))
            .unwrap()
            .error
            .unwrap()
            .contains("\"disc 4\"")
    );
    log.push(e(0.7, 1, None)).unwrap();
    let reread = Log::open(&path, &keys, &[100.0, 300.0]).unwrap();
    assert_eq!(reread.all().len(), 3);
    // Another calibration's parameters are refused.
    let other = Log::open(&path, &["fric".to_string()], &[100.0, 300.0]);
    assert!(other.err().unwrap().to_string().contains("--force"));
}

/// A calibration of `bond_rate` over `base` against `lab`, files in `dir`.
fn calibration(dir: &Path, base: &Scene, lab: &[LabCurve]) -> Calibration {
    write(dir, "base.ron", &base.to_ron());
    write(dir, "lab.csv", &lab::to_csv(lab));
    Calibration {
        scene: "base.ron".into(),
        lab: "lab.csv".into(),
        parameters: vec![Parameter {
            key: "bond_rate".into(),
            min: 0.2,
            max: 1.0,
        }],
        ..Calibration::default()
    }
}

/// A lab curve of three points at σ3 = 100 kPa, for the checks of a calibration file.
fn three_point_lab() -> Vec<LabCurve> {
    vec![LabCurve {
        confining_kpa: 100.0,
        specimen: String::new(),
        points: vec![(0.0, 0.0), (0.01, 50.0), (0.02, 60.0)],
        volumetric: None,
    }]
}

#[test]
fn calibration_files_with_errors_are_refused_with_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let lab = three_point_lab();
    let good = calibration(dir.path(), &common::small_scene(), &lab);
    let path = dir.path().join("cal.ron");
    Problem::new(good.clone(), &path).expect("the good one is valid");
    let mut bad: Vec<(Calibration, &str)> = Vec::new();
    let mut c = good.clone();
    c.parameters[0].key = "no_such_field".into();
    bad.push((c, "no_such_field"));
    let mut c = good.clone();
    c.parameters[0].max = 0.1;
    bad.push((c, "parameters[0]"));
    let mut c = good.clone();
    c.parameters[0].max = 1.5;
    bad.push((c, "bond_rate"));
    let mut c = good.clone();
    c.method = search::Method::Brent;
    c.parameters.push(Parameter {
        key: "fric".into(),
        min: 0.1,
        max: 0.9,
    });
    bad.push((c, "Brent fits one parameter"));
    let mut c = good.clone();
    c.seeds = vec![1, 1];
    bad.push((c, "seeds"));
    let mut c = good.clone();
    c.budget = 0;
    bad.push((c, "budget"));
    let mut c = good.clone();
    c.stand_in_seeds = vec![1, 1001];
    bad.push((c, "none of `seeds`"));
    let mut c = good.clone();
    c.posterior_points = Some(30);
    bad.push((c, "posterior_points"));
    let mut c = good.clone();
    c.lab = "missing.csv".into();
    bad.push((c, "missing.csv"));
    let mut c = good.clone();
    c.objective.volumetric_weight = 1.0; // the lab file has no volumetric_strain
    bad.push((c, "objective.volumetric_weight"));
    for (c, what) in bad {
        let e = Problem::new(c, &path).unwrap_err().to_string();
        assert!(e.contains(what), "{what}: {e}");
    }
    let text = "Calibration(scene: \"base.ron\", lab: \"lab.csv\", parameters: [(key: \"bond_rate\", min: 0.2)])";
    let file = write(dir.path(), "syntax.ron", text);
    let e = Problem::load(&file).unwrap_err().to_string();
    assert!(e.contains("syntax.ron:1:"), "{e}");
}

#[test]
fn parameters_are_described_to_the_decimals_their_grid_resolves() {
    // Grid steps of 0.004 (bond rate over [0.2, 1.0]) and 4 kPa (over [200, 1000] kPa).
    let dir = tempfile::tempdir().unwrap();
    let lab = three_point_lab();
    let mut c = calibration(dir.path(), &common::small_scene(), &lab);
    c.parameters.push(Parameter {
        key: "cb_shears_kpa".into(),
        min: 200.0,
        max: 1000.0,
    });
    c.resolution = 0.005;
    let problem = Problem::new(c, &dir.path().join("cal.ron")).unwrap();
    assert_eq!(
        problem.describe(&[0.63614, 519.87]),
        "bond_rate 0.636, cb_shears_kpa 520"
    );
}

/// The reduced specimen (about 1,550 discs) of the paper's size, at σ3 = 100 kPa: there the
/// peak follows the bond rate (480 kPa per unit of BR between 0.65 and 0.8, over four
/// specimens), where at 300 kPa friction carries it (about 100 kPa per unit: a 9 % specimen
/// scatter there is worth 0.4 of BR, and would only pull the fit).
fn reduced_scene() -> Scene {
    let mut s = Scene {
        name: "recovery".into(),
        ..Scene::default()
    };
    s.material.size_factor = 40.0;
    s.contact.bond.cb_tens_kpa = 500.0;
    s.contact.bond.cb_shears_kpa = 500.0;
    s.contact.fric = 0.6;
    s.boundary.lateral = Lateral::Membrane(MembraneSpec::default());
    s.protocol.confining_kpa = vec![100.0];
    s.protocol.loading_rate_m_s = 0.05;
    s.protocol.final_strain = 0.02;
    s
}

/// Lab curves made by our model on `scene` (its seed and bond rate).
fn synthetic_lab(scene: &Scene) -> Vec<LabCurve> {
    lab::synthetic(
        scene,
        Path::new("<test>"),
        Some(common::packings().as_ref()),
    )
    .unwrap()
}

#[test]
fn a_bond_rate_is_recovered_from_synthetic_lab_curves_of_another_specimen() {
    // The truth: BR 0.65 on the specimen of seed 7; the calibration sees seeds 1 and 2 only,
    // starting from an even grid of five rates over [0.2, 1.0].
    let mut truth = reduced_scene();
    truth.seed = 7;
    truth.contact.bond.bond_rate = 0.65;
    let lab = synthetic_lab(&truth);
    let dir = tempfile::tempdir().unwrap();
    let mut c = calibration(dir.path(), &reduced_scene(), &lab);
    c.seeds = vec![1, 2];
    c.stand_in_seeds = vec![3, 4];
    c.budget = 12;
    c.resolution = 0.01;
    let problem = Problem::new(c, &dir.path().join("cal.ron")).unwrap();
    let options = calibrate::Options {
        out: dir.path().join("out"),
        packings: Some(common::packings().clone()),
        ..calibrate::Options::default()
    };
    let report = calibrate::run(&problem, &options, &()).unwrap();
    let br = report.parameters[0].value;
    eprintln!(
        "recovered bond rate {br:.4} (best point {:.4}, seeds {:?}) in {} points; posterior {:?}; {:?}",
        report.parameters[0].best_evaluated,
        report.parameters[0].per_seed,
        report.evaluations,
        report.parameters[0].posterior,
        report.uncertainty
    );
    // What one specimen's randomness allows at 1,550 discs: at BR 0.65 and σ3 = 100 kPa the
    // peaks of seeds 1, 2, 3 and 7 are 271, 304, 279 and 332 kPa (standard deviation 27 kPa,
    // 9 %), which at 480 kPa per unit of BR is 0.057 of bond rate per specimen. The lab's one
    // specimen against the mean of two others then differs by 0.057·sqrt(1 + 1/2) = 0.070;
    // two of those, 0.14. The issue's ± 0.05 takes about four times the discs, or the mean of
    // several lab specimens (docs/reproduction.md §4).
    assert!((br - 0.65).abs() <= 0.14, "recovered {br}: {report:?}");
    // The posterior's interval holds the truth, and is no wider than the specimens' scatter
    // allows: ± 0.14 of a 0.8 range is 35 % of the bounds; half the range at most, or the
    // bond rate would be flagged as not identified at one pressure where the issue expects
    // it to be (docs/calibration.md, *Uncertainty*).
    let posterior = report.parameters[0]
        .posterior
        .as_ref()
        .expect("a posterior");
    let [lo, hi] = posterior.interval;
    assert!(
        lo <= 0.65 && 0.65 <= hi,
        "90 % interval [{lo}, {hi}] misses 0.65"
    );
    assert!(posterior.share_of_bounds < posterior::WIDE, "{posterior:?}");
    let uncertainty = report.uncertainty.as_ref().unwrap();
    assert_eq!(uncertainty.noise.replicates, vec![1, 2, 3, 4]);
    assert!(
        uncertainty.warnings.is_empty(),
        "{:?}",
        uncertainty.warnings
    );
    assert!(
        report.evaluations <= 13,
        "budget 12 and the estimate itself"
    );
    assert_eq!(report.failed, 0);
    for name in [
        "calibration.json",
        "evaluations.csv",
        "fit.svg",
        "misfit.png",
        "best_curves_seed1.csv",
        "posterior.svg",
    ] {
        assert!(options.out.join(name).exists(), "{name}");
    }
    // Run again: everything comes from the log, nothing is simulated twice.
    let rows = std::fs::read_to_string(options.out.join("evaluations.csv"))
        .unwrap()
        .lines()
        .count();
    let again = calibrate::run(&problem, &options, &()).unwrap();
    assert_eq!(again.parameters, report.parameters);
    let after = std::fs::read_to_string(options.out.join("evaluations.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, after, "a rerun simulates nothing new");
}

#[test]
fn the_bundled_calibration_is_valid() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/calibration/bond_rate.cal.ron");
    let problem = Problem::load(&path).unwrap();
    assert_eq!(problem.confining_kpa(), vec![100.0]);
    let last = problem
        .lab
        .iter()
        .map(LabCurve::final_strain)
        .fold(0.0, f64::max);
    assert_eq!(
        problem.scene.protocol.final_strain, last,
        "sheared as far as the lab"
    );
}

#[test]
fn a_start_run_as_a_sweep_is_read_back_as_the_cache_and_a_moved_calibration_continues() {
    // A made-up lab curve: the check is the bookkeeping, not the fit.
    let lab = vec![LabCurve {
        confining_kpa: 100.0,
        specimen: String::new(),
        points: vec![(0.0, 0.0), (0.004, 150.0), (0.008, 200.0)],
        volumetric: None,
    }];
    let dir = tempfile::tempdir().unwrap();
    let mut scene = common::small_scene();
    scene.protocol.final_strain = 0.008;
    let mut c = calibration(dir.path(), &scene, &lab);
    c.method = search::Method::StartOnly;
    c.start_points = Some(2);
    let path = dir.path().join("cal.ron");
    let problem = Problem::new(c, &path).unwrap();
    let start = problem.start_sweep();
    let sweep_dir = dir.path().join("start");
    let start_path = dir.path().join("start.ron");
    std::fs::write(&start_path, start.to_ron()).unwrap();
    let report =
        loess_dem::sweep::run(&start, &start_path, &sweep_dir, &Default::default(), &()).unwrap();
    assert_eq!(report.cases.len(), 2);
    let options = calibrate::Options {
        out: dir.path().join("out"),
        from_sweeps: vec![sweep_dir],
        ..calibrate::Options::default()
    };
    let fitted = calibrate::run(&problem, &options, &()).unwrap();
    let log = std::fs::read_to_string(options.out.join("evaluations.csv")).unwrap();
    assert_eq!(
        log.lines().count(),
        3,
        "the header and the two sweep cases, nothing run again:\n{log}"
    );
    assert_eq!(
        fitted.estimate,
        calibrate::Estimate::BestPoint,
        "two points fit no quadratic"
    );
    // The sweep's strengths are the log's.
    for case in &report.cases {
        let row = log
            .lines()
            .find(|l| l.starts_with(&format!("{},", case.case.values[0])))
            .unwrap();
        assert!(row.contains(&case.strength_kpa[0].to_string()), "{row}");
    }
    // The same calibration from copies of its files elsewhere, named by absolute paths,
    // continues in that folder: it is known by what the files hold, not where they are.
    let moved = dir.path().join("moved");
    std::fs::create_dir_all(&moved).unwrap();
    for f in ["base.ron", "lab.csv"] {
        std::fs::copy(dir.path().join(f), moved.join(f)).unwrap();
    }
    let mut c = problem.calibration.clone();
    (c.scene, c.lab) = (moved.join("base.ron"), moved.join("lab.csv"));
    let again = Problem::new(c.clone(), &moved.join("cal.ron")).unwrap();
    calibrate::run(&again, &options, &()).unwrap();
    let log = std::fs::read_to_string(options.out.join("evaluations.csv")).unwrap();
    assert_eq!(log.lines().count(), 3, "nothing run again:\n{log}");
    // Another calibration is refused there.
    c.seeds = vec![5];
    let other = Problem::new(c, &moved.join("cal.ron")).unwrap();
    let e = calibrate::run(&other, &options, &())
        .unwrap_err()
        .to_string();
    assert!(e.contains("another calibration"), "{e}");
}

#[test]
fn predict_prints_the_laws_bond_rate_and_refuses_a_density_outside_them() {
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_loess-dem"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&[
        "predict",
        "--density",
        "1.55",
        "--cycles",
        "6",
        "--bond-rate-only",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let rate = WetDry::paper().bond_rate(1.55, 6.0).unwrap();
    assert!(text.contains(&format!("{rate:.4}")), "{text}");
    let out = run(&[
        "predict",
        "--density",
        "1.3",
        "--cycles",
        "6",
        "--bond-rate-only",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("1.4 to 1.7"));
}

/// `predict`'s scene: the law's bond rate at the density, and between Table 1's densities its
/// porosity linear between theirs (Table 1 read from the shipped reference, 1.5 and 1.6 give
/// 0.22 and 0.20, so 1.55 gives 0.21); at a listed density, Table 1's own.
#[test]
fn predict_sets_the_states_density_bond_rate_and_porosity() {
    use loess_dem::scene::Porosity2d;
    let laws = WetDry::paper();
    let table1 = common::reference("table1_specimens.csv");
    let n2d = |rho: f64| table1.iter().find(|r| r[0] == rho).expect("a Table 1 row")[3];
    let base = Scene::parse(
        loess_dem::calibrate::wet_dry::PREDICT_SCENE.0,
        Path::new("<predict>"),
    )
    .unwrap();
    let p = laws
        .predict(base.clone(), Path::new("<predict>"), 1.55, 6.0)
        .unwrap();
    assert_eq!(p.scene.material.dry_density_g_cm3, 1.55);
    assert_eq!(p.scene.contact.bond.bond_rate, p.bond_rate);
    let (br_15, br_16) = (
        laws.bond_rate(1.5, 6.0).unwrap(),
        laws.bond_rate(1.6, 6.0).unwrap(),
    );
    assert!((p.bond_rate - 0.5 * (br_15 + br_16)).abs() < 1e-12);
    let mid = 0.5 * (n2d(1.5) + n2d(1.6));
    assert_eq!(p.interpolated_porosity, Some(mid));
    assert_eq!(p.scene.material.porosity_2d, Porosity2d::Value(mid));
    let listed = laws
        .predict(base, Path::new("<predict>"), 1.6, 6.0)
        .unwrap();
    assert_eq!(listed.interpolated_porosity, None);
    assert_eq!(listed.scene.material.porosity_2d, Porosity2d::Table1);
}

#[test]
fn the_noise_is_the_misfit_replicates_score_against_each_other() {
    // Replicates whose curves are q = (1 + δ) f(ε): against replicate j as the lab, replicate
    // i scores |δᵢ − δⱼ| rms(f) / ((1 + δⱼ) max f) on the curve term, so the draws' mean is
    // known exactly: each lab (every replicate, and the lab itself, δ = 0, scored by the
    // stand-ins only) weighs the same.
    let dir = tempfile::tempdir().unwrap();
    let strains: Vec<f64> = (0..=20).map(|k| 0.001 * k as f64).collect();
    let f = |e: f64| 300.0 * (1.0 - (-e / 0.004).exp());
    let curve = |scale: f64| -> Vec<Record> {
        strains
            .iter()
            .map(|&e| Record::point(100.0, e, scale * f(e)))
            .collect()
    };
    let lab = vec![LabCurve {
        confining_kpa: 100.0,
        specimen: String::new(),
        points: strains.iter().map(|&e| (e, f(e))).collect(),
        volumetric: None,
    }];
    let c = calibration(dir.path(), &common::small_scene(), &lab);
    let problem = Problem::new(c, &dir.path().join("cal.ron")).unwrap();
    let deltas = [0.0, 0.1, -0.05, 0.2];
    let replicates: Vec<(u64, Vec<Vec<Record>>)> = (deltas.iter().enumerate())
        .map(|(k, d)| (k as u64 + 1, vec![curve(1.0 + d)]))
        .collect();
    // One fit seed: each draw is one replicate against one other.
    let measured = Noise::measure(&problem, &replicates, 1).unwrap();
    let rms_f = (strains.iter().map(|&e| f(e).powi(2)).sum::<f64>() / strains.len() as f64).sqrt();
    let peak_f = f(0.02);
    let score = |di: f64, dj: f64| (di - dj).abs() * rms_f / ((1.0 + dj) * peak_f);
    let mut labs = Vec::new();
    for (j, &dj) in deltas.iter().enumerate() {
        let others = deltas.iter().enumerate().filter(|&(i, _)| i != j);
        labs.push(others.map(|(_, &di)| score(di, dj)).sum::<f64>() / 3.0);
    }
    labs.push(deltas[1..].iter().map(|&di| score(di, 0.0)).sum::<f64>() / 3.0);
    let mean = labs.iter().sum::<f64>() / labs.len() as f64;
    assert_eq!(measured.draws, 15);
    assert!(
        (measured.mean - mean).abs() < 1e-9 * mean,
        "{measured:?} against {mean}"
    );
    assert!(measured.sd > 0.0);
    // Too few replicates to stand in for the lab beside the model set.
    assert!(Noise::measure(&problem, &replicates[..2], 2).is_none());
}

#[test]
fn lab_specimens_of_one_pressure_are_replicates_fitted_together() {
    let dir = tempfile::tempdir().unwrap();
    let text = "confining_kpa,axial_strain,deviatoric_kpa,specimen\n100,0,0,a\n100,0.01,50,a\n100,0.02,60,a\n100,0,0,b\n100,0.01,70,b\n100,0.02,80,b\n";
    let curves = lab::read(&write(dir.path(), "lab.csv", text)).unwrap();
    assert_eq!(curves.len(), 2);
    assert_eq!(
        (curves[0].specimen.as_str(), curves[1].specimen.as_str()),
        ("a", "b")
    );
    assert_eq!(lab::pressures(&curves), (vec![100.0], vec![0, 0]));
    // Written back, read again: the same curves.
    let again = lab::read(&write(dir.path(), "again.csv", &lab::to_csv(&curves))).unwrap();
    assert_eq!(again, curves);
    // One simulated test serves both specimens; its misfit is their mean.
    let c = calibration(dir.path(), &common::small_scene(), &curves);
    let problem = Problem::new(c, &dir.path().join("cal.ron")).unwrap();
    assert_eq!(problem.confining_kpa(), vec![100.0]);
    let sim = vec![curves[0].records()];
    let window = problem.scene.protocol.modulus_window;
    let objective = problem.calibration.objective;
    let expected = 0.5 * objective.misfit(&curves[1], &sim[0], window);
    assert!((problem.misfit(&sim) - expected).abs() < 1e-12);
    // Two specimens need two stand-ins.
    let mut c = calibration(dir.path(), &common::small_scene(), &curves);
    c.stand_in_seeds = vec![9];
    let e = Problem::new(c, &dir.path().join("cal.ron"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("stand_in_seeds"), "{e}");
}

#[test]
fn every_calibration_field_is_documented() {
    let text = ron::ser::to_string_pretty(&Calibration::default(), Default::default()).unwrap();
    let docs =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/calibration.md"))
            .unwrap();
    let fields: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("    "))
        .filter(|l| l.starts_with(|c: char| c.is_ascii_lowercase()))
        .filter_map(|l| l.split(':').next())
        .collect();
    assert!(fields.len() >= 14, "{fields:?}");
    for f in fields {
        assert!(
            docs.contains(&format!("| `{f}` |")),
            "docs/calibration.md lacks `{f}`"
        );
    }
}
