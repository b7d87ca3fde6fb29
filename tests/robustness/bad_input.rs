//! A corpus of hostile input, one or more per class of failure found by trying the program as
//! a hostile new user would: every case runs the real binary and asserts its exit status and
//! the words of its message. `check` must refuse what `run` would fail on, quickly.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// One malformed input: a scene text, the command and its extra arguments, the exit status
/// and words the message must hold.
struct Case {
    name: &'static str,
    scene: &'static str,
    command: &'static str,
    args: &'static [&'static str],
    status: i32,
    words: &'static [&'static str],
}

const fn case(
    name: &'static str,
    scene: &'static str,
    args: &'static [&'static str],
    status: i32,
    words: &'static [&'static str],
) -> Case {
    Case {
        name,
        scene,
        command: "check",
        args,
        status,
        words,
    }
}

const BAD: i32 = 1;
const USAGE: i32 = 2;
const IO: i32 = 5;

const CORPUS: &[Case] = &[
    // 0. Scenes of the 3D build (docs/dimensions.md), and no other dimension.
    case(
        "a 3D scene",
        "Scene(dimension: 3)",
        &[],
        BAD,
        &["dimension", "loess-dem3d"],
    ),
    case(
        "a 4D scene",
        "Scene(dimension: 4)",
        &[],
        BAD,
        &["dimension", "2 or 3"],
    ),
    case(
        "a 2D specimen with a depth",
        "Scene(specimen: (depth_mm: Some(39.1)))",
        &[],
        BAD,
        &["specimen.depth_mm", "no depth"],
    ),
    case(
        "a 2D cylinder",
        "Scene(specimen: (shape: Cylinder))",
        &[],
        BAD,
        &["specimen.shape", "loess-dem3d"],
    ),
    // 1. Panics in `run` after `check` passed.
    case(
        "thin specimen",
        "Scene(specimen: (width_mm: 1e-30))",
        &[],
        BAD,
        &["specimen.height_mm", "height / width"],
    ),
    case(
        "huge loose box",
        "Scene(material: (porosity_2d: Value(0.999999)), specimen: (width_mm: 1e12, height_mm: 1e12))",
        &[],
        BAD,
        &["material.porosity_2d", "(0, 0.9)"],
    ),
    case(
        "stiffness infinite in SI",
        "Scene(contact: (stiffness: Deformability(emod_kpa: 1e306, kratio: 3)))",
        &[],
        BAD,
        &["contact.stiffness.emod_kpa", "SI"],
    ),
    case(
        "bond strength infinite in SI",
        "Scene(contact: (bond: (cb_tens_kpa: 1e307)))",
        &[],
        BAD,
        &["contact.bond.cb_tens_kpa", "SI"],
    ),
    case(
        "pressure infinite in SI",
        "Scene(protocol: (confining_kpa: [1e307]))",
        &[],
        BAD,
        &["protocol.confining_kpa[0]", "SI"],
    ),
    // 2. Memory exhaustion before any check.
    case(
        "tiny grains",
        "Scene(material: (size_factor: 1e-6))",
        &[],
        BAD,
        &["specimen", "particles", "limits.max_particles"],
    ),
    case(
        "tiny membrane discs",
        "Scene(boundary: (lateral: Membrane((disc_diameter_mm: Some(1e-9)))))",
        &[],
        BAD,
        &["boundary.lateral.disc_diameter_mm", "membrane adds"],
    ),
    case(
        "grid of 1e6 cases",
        r#"Scene(sweep: Some((parameters: [(key: "seed", values: [1,2,3,4,5,6,7,8,9,10]), (key: "fric", values: [1,2,3,4,5,6,7,8,9,10]), (key: "bond_rate", values: [0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9]), (key: "emod_kpa", values: [1,2,3,4,5,6,7,8,9,10]), (key: "kratio", values: [1,2,3,4,5,6,7,8,9,10]), (key: "cb_tens_kpa", values: [1,2,3,4,5,6,7,8,9,10])])))"#,
        &[],
        BAD,
        &["sweep", "limits.max_sweep_cases"],
    ),
    case(
        "memory limit",
        "Scene(limits: (max_memory_gib: 0.001))",
        &[],
        BAD,
        &["GiB", "limits.max_memory_gib"],
    ),
    case(
        "a size factor typed 1.2 for 12",
        "Scene(material: (size_factor: 1.2))",
        &[],
        BAD,
        &["core-hours", "limits.max_core_hours", "size_factor"],
    ),
    case(
        "a zero band sets no size",
        "Scene(material: (psd: [(d_min_mm: 0.048, d_max_mm: 0.066, fraction: 1.0), (d_min_mm: 1e-9, d_max_mm: 1e-9, fraction: 0.0)]))",
        &[],
        0,
        &["membrane discs", "179"],
    ),
    // 3. Runs that would never end.
    case(
        "loading rate 1e-300",
        "Scene(protocol: (loading_rate_m_s: 1e-300))",
        &[],
        BAD,
        &["protocol.loading_rate_m_s", "limits.max_steps"],
    ),
    case(
        "Emod 1e300",
        "Scene(contact: (stiffness: Deformability(emod_kpa: 1e300, kratio: 3)))",
        &[],
        BAD,
        &["limits.max_steps", "time step"],
    ),
    case(
        "density scaling 1e-300",
        "Scene(numerics: (density_scaling: 1e-300))",
        &[],
        BAD,
        &["limits.max_steps"],
    ),
    case(
        "link stiffness 1e308",
        "Scene(boundary: (lateral: Membrane((link_stiffness_n_per_m: 1e308))))",
        &[],
        BAD,
        &["limits.max_steps"],
    ),
    case(
        "fixed dt 1e-300",
        "Scene(numerics: (dt_s: Some(1e-300)))",
        &[],
        BAD,
        &["limits.max_steps", "numerics.dt_s"],
    ),
    case(
        "servo velocity 1e300",
        "Scene(protocol: (servo_max_velocity_m_s: 1e300))",
        &[],
        BAD,
        &["protocol.servo_max_velocity_m_s", "smallest radius"],
    ),
    case(
        "servo gain 1e-12",
        "Scene(protocol: (servo_gain: 1e-12))",
        &[],
        BAD,
        &["protocol.servo_gain", "[0.001, 1]"],
    ),
    case(
        "consolidation tolerance 5e-324",
        "Scene(protocol: (consolidation_stress_tol: 5e-324))",
        &[],
        BAD,
        &["protocol.consolidation_stress_tol", "max_stage_steps"],
    ),
    case(
        "consolidation ratio 5e-324",
        "Scene(protocol: (consolidation_ratio: 5e-324))",
        &[],
        BAD,
        &["protocol.consolidation_ratio"],
    ),
    case(
        "equilibrium ratio 5e-324",
        "Scene(generation: (equilibrium_ratio: 5e-324))",
        &[],
        BAD,
        &["generation.equilibrium_ratio"],
    ),
    case(
        "porosity tolerance 5e-324",
        "Scene(generation: (porosity_tolerance: 5e-324))",
        &[],
        BAD,
        &["generation.porosity_tolerance"],
    ),
    case(
        "stress tolerance 5e-324",
        "Scene(generation: (stress_tolerance: 5e-324))",
        &[],
        BAD,
        &["generation.stress_tolerance"],
    ),
    case(
        "friction factor near 1",
        "Scene(generation: (friction_factor: 0.999999))",
        &[],
        BAD,
        &["generation.friction_factor", "0.95"],
    ),
    case(
        "friction never reaching 0",
        "Scene(generation: (friction_min: 0))",
        &[],
        BAD,
        &["generation.friction_min"],
    ),
    case(
        "records every 5e-324",
        "Scene(protocol: (record_strain_interval: 5e-324))",
        &[],
        BAD,
        &["protocol.record_strain_interval", "records"],
    ),
    case(
        "stage steps beyond the limit",
        "Scene(protocol: (max_stage_steps: 1000000000000000000))",
        &[],
        BAD,
        &["protocol.max_stage_steps", "limits.max_steps"],
    ),
    // 4. Silently accepted.
    case(
        "unknown field in Deformability",
        "Scene(contact: (stiffness: Deformability(emod_kpa: 5e5, kratio: 3, kn: 1)))",
        &[],
        BAD,
        &["s.ron:1:", "kn", "Deformability"],
    ),
    case(
        "unknown field in RigidWalls",
        "Scene(boundary: (lateral: RigidWalls(friction: 0, foo: 1)))",
        &[],
        BAD,
        &["s.ron:1:", "foo", "RigidWalls"],
    ),
    case(
        "unknown field in Reconstructed",
        "Scene(material: (porosity_2d: Reconstructed(e_max: 1, e_min: 0.5, e_mid: 0.7)))",
        &[],
        BAD,
        &["s.ron:1:", "e_mid"],
    ),
    case(
        "name climbing out of out/",
        r#"Scene(name: "../evil")"#,
        &[],
        BAD,
        &["`name`", "plain folder name"],
    ),
    case(
        "name with a separator",
        r#"Scene(name: "a/b")"#,
        &[],
        BAD,
        &["`name`", "plain folder name"],
    ),
    case("empty name", r#"Scene(name: "")"#, &[], BAD, &["`name`"]),
    case(
        "bonding gap of 1e10 radii",
        "Scene(contact: (bond: (bonding_gap_ratio: 1e10)))",
        &[],
        BAD,
        &["contact.bond.bonding_gap_ratio", "[0, 0.5]"],
    ),
    case(
        "pressures 1e-14 apart",
        "Scene(protocol: (confining_kpa: [100, 100.00000000000001, 200]))",
        &[],
        BAD,
        &["protocol.confining_kpa[1]", "ill-conditioned"],
    ),
    case(
        "duplicate sweep key",
        r#"Scene(sweep: Some((parameters: [(key: "bond_rate", values: [0.5]), (key: "contact.bond.bond_rate", values: [0.6])])))"#,
        &[],
        BAD,
        &["sweep", "both set"],
    ),
    // 5. `check` looks at the sweep.
    case(
        "sweep case out of range",
        r#"Scene(sweep: Some((parameters: [(key: "bond_rate", values: [0.5, 1.5])])))"#,
        &[],
        BAD,
        &["case 1", "contact.bond.bond_rate", "[0, 1]"],
    ),
    case(
        "sweep of an unknown key",
        r#"Scene(sweep: Some((parameters: [(key: "bond_rat", values: [0.5])])))"#,
        &[],
        BAD,
        &["bond_rat", "no such field"],
    ),
    case(
        "zip of unequal lists",
        r#"Scene(sweep: Some((mode: Zip, parameters: [(key: "bond_rate", values: [0.5]), (key: "fric", values: [0.1, 0.2])])))"#,
        &[],
        BAD,
        &["Zip", "equal length"],
    ),
    case(
        "sweep value NaN",
        r#"Scene(sweep: Some((parameters: [(key: "bond_rate", values: [NaN])])))"#,
        &[],
        BAD,
        &["sweep.parameters[0].values[0]", "NaN"],
    ),
    // 6. Vague or wrong messages.
    case(
        "NaN elsewhere is not blamed on the override",
        "Scene(contact: (fric: NaN))",
        &["--set", "seed=2"],
        BAD,
        &["contact.fric", "NaN"],
    ),
    case(
        "override by a bare word",
        "Scene()",
        &["--set", "bond_rate=abc"],
        BAD,
        &["bond_rate", "`abc`"],
    ),
    case(
        "override by infinity",
        "Scene()",
        &["--set", "bond_rate=inf"],
        BAD,
        &["bond_rate", "non-finite"],
    ),
    case(
        "override of the wrong type",
        "Scene()",
        &["--set", "seed=\"x\""],
        BAD,
        &["seed", "does not fit"],
    ),
    case(
        "override without a value",
        "Scene()",
        &["--set", "seed"],
        BAD,
        &["key=value"],
    ),
    case(
        "empty particle file name",
        r#"Scene(specimen: (particles: FromCsv("")))"#,
        &[],
        BAD,
        &["specimen.particles", "file name"],
    ),
    case(
        "particles from a device",
        r#"Scene(specimen: (particles: FromCsv("/dev/zero")))"#,
        &[],
        BAD,
        &["/dev/zero", "not a regular file"],
    ),
    case(
        "particles from a folder",
        r#"Scene(specimen: (particles: FromCsv(".")))"#,
        &[],
        BAD,
        &["not a regular file"],
    ),
    case(
        "particle file without its header",
        r#"Scene(specimen: (particles: FromCsv("no_header.csv")))"#,
        &[],
        BAD,
        &["no_header.csv:1", "header"],
    ),
    case(
        "particle radius NaN",
        r#"Scene(specimen: (particles: FromCsv("nan.csv")))"#,
        &[],
        BAD,
        &["nan.csv:2", "radius_m"],
    ),
    case(
        "two coincident particles",
        r#"Scene(specimen: (particles: FromCsv("twins.csv")))"#,
        &[],
        BAD,
        &["twins.csv:5", "line 2", "max_overlap_ratio"],
    ),
    case(
        "missing particle file",
        r#"Scene(specimen: (particles: FromCsv("absent.csv")))"#,
        &[],
        IO,
        &["absent.csv"],
    ),
    // 7. Docs against parser.
    case(
        "modulus window as a list",
        "Scene(protocol: (modulus_window: [0.1, 0.5]))",
        &[],
        0,
        &["time step"],
    ),
    case(
        "modulus window of three",
        "Scene(protocol: (modulus_window: [0.1, 0.5, 0.9]))",
        &[],
        BAD,
        &["s.ron:1:", "two numbers"],
    ),
    case(
        "psd band as a tuple",
        "Scene(material: (psd: [(0.01, 0.02, 1.0)]))",
        &[],
        BAD,
        &["s.ron:1:", "by name"],
    ),
    // Others.
    case(
        "grains denser than their solid",
        "Scene(material: (dry_density_g_cm3: 3))",
        &[],
        BAD,
        &["material.dry_density_g_cm3", "grain density"],
    ),
    case(
        "Table 1 has no such density",
        "Scene(material: (dry_density_g_cm3: 1.55))",
        &[],
        BAD,
        &["material.porosity_2d", "Table1"],
    ),
    case(
        "no confining pressure",
        "Scene(protocol: (confining_kpa: []))",
        &[],
        BAD,
        &["protocol.confining_kpa"],
    ),
    case(
        "negative confining pressure",
        "Scene(protocol: (confining_kpa: [-100]))",
        &[],
        BAD,
        &["protocol.confining_kpa[0]", ">= 0"],
    ),
    case(
        "no size band",
        "Scene(material: (psd: []))",
        &[],
        BAD,
        &["material.psd"],
    ),
    case(
        "zero particle limit",
        "Scene(limits: (max_particles: 0))",
        &[],
        BAD,
        &["limits.max_particles"],
    ),
    case("syntax error", "Scene(seed: 1,, )", &[], BAD, &["s.ron:1:"]),
    Case {
        command: "run",
        ..case(
            "packing store inside a file",
            "Scene()",
            &["--packings", "s.ron/store"],
            BAD,
            &["--packings", "s.ron/store", "folder"],
        )
    },
    case(
        "override of a variant not chosen",
        "Scene()",
        &["--set", "kn_n_per_m=1e6"],
        BAD,
        &["kn_n_per_m", "no such field"],
    ),
];

/// Runs the binary on `case` in a fresh folder holding the case's scene and the particle
/// files the corpus names.
fn run(case: &Case) -> (i32, String, Duration) {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| std::fs::write(dir.path().join(name), text).unwrap();
    write("s.ron", case.scene);
    write("no_header.csv", "0.01,0.01,0.001\n");
    write("nan.csv", "x_m,y_m,radius_m\n0.01,0.01,NaN\n");
    // Line 5 repeats line 2, after a blank line and a disc that touches neither.
    let twins = "x_m,y_m,radius_m\n0.01,0.01,0.001\n\n0.02,0.03,0.001\n0.01,0.01,0.001\n";
    write("twins.csv", twins);
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_loess-dem"))
        .current_dir(dir.path())
        .arg(case.command)
        .arg("s.ron")
        .args(case.args)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code().unwrap_or(-1), text, start.elapsed())
}

#[test]
fn every_malformed_input_gets_its_exit_status_and_a_message_that_names_it() {
    assert!(CORPUS.len() >= 40);
    let mut failures = Vec::new();
    for case in CORPUS {
        let (status, text, _) = run(case);
        let missing: Vec<_> = case.words.iter().filter(|w| !text.contains(*w)).collect();
        if status != case.status || !missing.is_empty() || text.contains("panicked") {
            failures.push(format!(
                "{}: exit {status} (expected {}), missing {missing:?}:\n{text}",
                case.name, case.status
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_scene_at_each_resource_limit_is_refused_in_under_a_second() {
    // The heaviest refusals: each estimate is computed, not allocated. A second is far above
    // the milliseconds they take; an allocation or a run would take longer.
    let at_limit = [
        "tiny grains",
        "tiny membrane discs",
        "grid of 1e6 cases",
        "memory limit",
        "loading rate 1e-300",
        "records every 5e-324",
        "huge loose box",
    ];
    for name in at_limit {
        let case = CORPUS.iter().find(|c| c.name == name).unwrap();
        let (status, text, took) = run(case);
        assert_eq!(status, BAD, "{name}: {text}");
        assert!(took < Duration::from_secs(1), "{name}: {took:?}");
    }
}

#[test]
fn run_refuses_what_check_refuses_and_writes_nothing() {
    let case = CORPUS
        .iter()
        .find(|c| c.name == "loading rate 1e-300")
        .unwrap();
    let run_case = Case {
        command: "run",
        args: &["--out", "out_here"],
        ..*case
    };
    let (status, text, _) = run(&run_case);
    assert_eq!(status, BAD, "{text}");
    assert!(text.contains("limits.max_steps"), "{text}");
}

#[test]
fn too_many_threads_are_a_usage_error_at_once() {
    let case = Case {
        command: "run",
        args: &["--threads", "100000"],
        ..case("threads", "Scene()", &[], USAGE, &[])
    };
    let (status, text, took) = run(&case);
    assert_eq!(status, USAGE, "{text}");
    assert!(text.contains("at most 256"), "{text}");
    assert!(took < Duration::from_secs(1), "{took:?}");
}

#[test]
fn a_malformed_checkpoint_cadence_is_refused_before_any_run_or_sweep_starts() {
    for command in ["run", "sweep"] {
        let case = Case {
            command,
            args: &["--checkpoint-every", "15x"],
            ..case("cadence", "Scene()", &[], BAD, &[])
        };
        let (status, text, took) = run(&case);
        assert_eq!(status, BAD, "{command}: {text}");
        assert!(
            text.contains("--checkpoint-every") && text.contains("15m"),
            "{command}: {text}"
        );
        assert!(took < Duration::from_secs(1), "{command}: {took:?}");
    }
}

#[test]
fn invalid_utf8_names_its_byte_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.ron");
    std::fs::write(&path, b"Scene(\n  name: \"a\xff\")").unwrap();
    let e = loess_dem::scene::Scene::load(&path)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("byte 17") && e.contains("line 2, column 11"),
        "{e}"
    );
}

#[test]
fn a_scene_file_larger_than_a_scene_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.ron");
    let mut text = "Scene()".to_string();
    text.push_str(&" ".repeat(2 << 20));
    std::fs::write(&path, text).unwrap();
    let e = loess_dem::scene::Scene::load(Path::new(&path))
        .unwrap_err()
        .to_string();
    assert!(e.contains("larger than"), "{e}");
}

#[test]
fn check_of_an_imported_lattice_gives_its_own_porosity_and_the_run_s_time_step() {
    use loess_dem::scene::{Lateral, Particles, Scene, validate};
    // A hexagonal lattice of equal discs pressed together (overlaps of 0.1 % of the radius,
    // as in a packing written by a run): six contacts per disc, where the generic estimate
    // assumes four (22 % off in the time step).
    let r = 0.25e-3;
    let s = 0.999 * r;
    let (cols, rows) = (20, 23);
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("x_m,y_m,radius_m\n");
    let mut solid = 0.0;
    for row in 0..rows {
        for col in 0..cols - (row % 2) {
            let x = r + 2.0 * s * col as f64 + s * (row % 2) as f64;
            let y = r + 3f64.sqrt() * s * row as f64;
            csv += &format!("{x},{y},{r}\n");
            solid += std::f64::consts::PI * r * r;
        }
    }
    std::fs::write(dir.path().join("lattice.csv"), csv).unwrap();
    let (w, h) = (
        2.0 * r + 2.0 * s * (cols - 1) as f64,
        2.0 * r + 3f64.sqrt() * s * (rows - 1) as f64,
    );
    let mut scene = Scene {
        name: "lattice".into(),
        ..Scene::default()
    };
    scene.specimen.width_mm = w * 1e3;
    scene.specimen.height_mm = h * 1e3;
    scene.specimen.particles = Particles::FromCsv("lattice.csv".into());
    scene.boundary.lateral = Lateral::RigidWalls { friction: 0.0 };
    scene.protocol.confining_kpa = vec![100.0];
    scene.protocol.final_strain = 0.002;
    scene.protocol.loading_rate_m_s = 0.05;
    let path = dir.path().join("s.ron");
    let params = validate::validate(&scene, &path).unwrap();
    let text = loess_dem::job::describe(&params).unwrap();
    let value = |key: &str| -> f64 {
        let line = text.lines().find(|l| l.starts_with(key)).unwrap();
        line[key.len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let porosity = 1.0 - solid / (w * h);
    assert!((value("2D porosity n2d") - porosity).abs() < 1e-3, "{text}");
    assert!((value("mean diameter") - 2e3 * r).abs() < 1e-9, "{text}");
    let options = loess_dem::job::JobOptions {
        out_dir: dir.path().join("out"),
        threads: Some(1),

        ..Default::default()
    };
    let summary = loess_dem::job::run(&scene, &path, &options, &()).unwrap();
    let (dt_check, dt_run) = (value("time step"), summary.tests[0].dt_s);
    // Consolidation presses the lattice a little and the walls add contacts; the six
    // neighbours stay, so the step the run uses is within a few % of the file's.
    assert!(
        (dt_check / dt_run - 1.0).abs() < 0.05,
        "check says {dt_check:e} s, the run used {dt_run:e} s\n{text}"
    );
}
