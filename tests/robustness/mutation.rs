//! Seeded mutants of every bundled scene: parsing, overriding, validating, estimating and, for
//! the small ones `check` accepts, building the specimen and taking a few steps never panic,
//! whatever the mutant holds.

use loess_dem::protocol::step_params;
use loess_dem::scene::{Scene, estimate::Estimate, overrides, validate};
use loess_dem::step::StepPipeline;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// Numbers a hostile user types: zero, signs, the edges of f64 and u64, NaN, infinity.
const EXTREMES: &[&str] = &[
    "0",
    "-0",
    "-1",
    "0.5",
    "2",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "NaN",
    "inf",
    "-inf",
    "18446744073709551615",
    "1e19",
    "1e-12",
    "1e12",
];
/// Characters of RON's syntax to insert.
const SYNTAX: &[char] = &[
    '(', ')', '[', ']', ',', ':', '"', ' ', 'a', '0', '.', 'e', '-',
];
/// Keys for `--set` on an accepted mutant.
const KEYS: &[&str] = &[
    "bond_rate",
    "fric",
    "emod_kpa",
    "kratio",
    "seed",
    "confining_kpa",
    "size_factor",
    "loading_rate_m_s",
    "dt_safety",
    "stress_kpa",
    "width_mm",
    "name",
];

fn bundled_scenes() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![
        root.join("scenes/quickstart.ron"),
        root.join("scenes/reference_rho17.ron"),
    ];
    let mut paper: Vec<PathBuf> = std::fs::read_dir(root.join("scenes/paper"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    paper.sort();
    files.extend(paper);
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// The spans of the numbers in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut spans = Vec::new();
    let mut k = 0;
    while k < bytes.len() {
        let starts = bytes[k].is_ascii_digit()
            && (k == 0 || !bytes[k - 1].is_ascii_alphanumeric() && bytes[k - 1] != b'_');
        if starts {
            let end = (k..bytes.len())
                .find(|&j| !(bytes[j].is_ascii_alphanumeric() || b".+-_".contains(&bytes[j])))
                .unwrap_or(bytes.len());
            spans.push((k, end));
            k = end;
        } else {
            k += 1;
        }
    }
    spans
}

/// One to three random edits of `text`: a number replaced by an extreme, a character
/// deleted or inserted, a line repeated.
fn mutate(text: &str, rng: &mut ChaCha8Rng) -> String {
    let mut s = text.to_string();
    for _ in 0..rng.random_range(1..=3) {
        let spans = numbers(&s);
        match rng.random_range(0..10) {
            0..=5 if !spans.is_empty() => {
                let (a, b) = spans[rng.random_range(0..spans.len())];
                let with = EXTREMES[rng.random_range(0..EXTREMES.len())];
                s.replace_range(a..b, with);
            }
            6 | 7 if !s.is_empty() => {
                let at = rng.random_range(0..s.len());
                if s.is_char_boundary(at) && s.is_char_boundary(at + 1) {
                    s.remove(at);
                }
            }
            8 => {
                let at = rng.random_range(0..=s.len());
                if s.is_char_boundary(at) {
                    s.insert(at, SYNTAX[rng.random_range(0..SYNTAX.len())]);
                }
            }
            _ => {
                let lines: Vec<&str> = s.lines().collect();
                let k = rng.random_range(0..lines.len());
                let mut out: Vec<&str> = lines.clone();
                out.insert(k, lines[k]);
                s = out.join("\n");
            }
        }
    }
    s
}

/// Everything `check` and the start of `run` do with a mutant; errors are fine, panics not.
fn exercise(text: &str, path: &Path, rng: &mut ChaCha8Rng, builds: &mut usize) {
    let Ok(mut scene) = Scene::parse(text, path) else {
        return;
    };
    let key = KEYS[rng.random_range(0..KEYS.len())];
    let value = EXTREMES[rng.random_range(0..EXTREMES.len())];
    let _ = overrides::apply(&mut scene.clone(), &format!("{key}={value}"), path);
    if scene.sweep.is_some() {
        let _ = loess_dem::sweep::validate_cases(&scene, path);
    }
    scene.sweep = None;
    let Ok(params) = validate::validate(&scene, path) else {
        return;
    };
    let e = Estimate::of(&params);
    assert!(
        e.dt > 0.0 && e.shear_steps <= scene.limits.max_steps,
        "{e:?}"
    );
    let _ = loess_dem::job::describe(&params);
    // A few accepted mutants small enough to build: placement and the first steps.
    if *builds < 40 && e.grains < 3000.0 {
        *builds += 1;
        if let Ok(mut specimen) = loess_dem::specimen::build(&params) {
            let world = &mut specimen.world;
            let sp = step_params(&params, world.discs.mean_grain_radius());
            let mut pipeline = StepPipeline::new();
            for _ in 0..20 {
                if pipeline.step(world, &sp).is_err() {
                    break;
                }
            }
        }
    }
}

#[test]
fn thousands_of_mutated_scenes_never_panic() {
    let scenes = bundled_scenes();
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let (mut builds, mut accepted, mut total) = (0usize, 0usize, 0usize);
    for round in 0..10_000 {
        let (path, text) = &scenes[round % scenes.len()];
        let mutant = mutate(text, &mut rng);
        let mut local = ChaCha8Rng::seed_from_u64(round as u64);
        let result = catch_unwind(AssertUnwindSafe(|| {
            exercise(&mutant, path, &mut local, &mut builds)
        }));
        assert!(
            result.is_ok(),
            "mutant {round} of {} panicked:\n{mutant}",
            path.display()
        );
        total += 1;
        if Scene::parse(&mutant, path)
            .ok()
            .and_then(|s| validate::validate(&s, path).ok())
            .is_some()
        {
            accepted += 1;
        }
    }
    println!("{total} mutants, {accepted} accepted by validation, {builds} built and stepped");
    // The mutants must reach validation and beyond, not only the parser.
    assert!(
        accepted > total / 10 && builds > 10,
        "{accepted} of {total} accepted, {builds} built"
    );
}
