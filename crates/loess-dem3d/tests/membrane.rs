//! The 3D membrane's shell of spheres against closed forms: Eq. 14's pressure over its
//! triangulation, the volume it encloses, and its links.

use loess_dem3d::math::Vector;
use loess_dem3d::step::membrane_pressure;
use loess_dem3d::world::Wrench;
use loess_dem3d::world::discs::Disc;
use loess_dem3d::world::membrane::Membrane;
use std::f64::consts::PI;

const AROUND: usize = 24;
const RINGS: usize = 9;
/// Centre radius of the shell's spheres \[m\].
const R_C: f64 = 0.02;
/// Their radius \[m\].
const R_M: f64 = 1.0e-3;
/// The height between the platens \[m\].
const H: f64 = 0.04;
const SIGMA: f64 = 1.0e5;
const K_LINK: f64 = 1.0e6;

/// A perfect shell: `AROUND` columns, `RINGS` rings from `y = 0` to `H`, about the axis
/// through `(R_C, ·, R_C)`, each sphere at rest at its place.
fn shell() -> (Membrane, Vec<Disc>) {
    let fractions = (0..RINGS).map(|j| j as f64 / (RINGS - 1) as f64).collect();
    let axis = Vector::new(R_C, 0.5 * H, R_C);
    let m = Membrane::new(0, AROUND, fractions, axis, R_M, K_LINK, 0.0);
    let mut discs = Vec::new();
    for &s in &m.fractions {
        for &u in &m.directions {
            let p = axis + u * R_C;
            discs.push(Disc::new(Vector::new(p.x, s * H, p.z), R_M, 2700.0));
        }
    }
    (m, discs)
}

fn forces(m: &mut Membrane, discs: &[Disc]) -> Vec<Wrench> {
    let mut f = vec![Wrench::default(); discs.len()];
    membrane_pressure::apply(discs, m, &mut f);
    f
}

/// Each face of the inner surface's prism (radius `R = R_C − R_M`), a rectangle
/// `2 R sin(π/n)` wide and `H` high at angle `π/n` from its corners' radii, pushes its
/// corners inward by `σ3 A cos(π/n)` along their radii in all: the shell takes
/// `σ3 n H R sin(2π/n)`, which tends to `2π R H σ3`.
#[test]
fn pressure_sums_to_sigma3_over_the_prism() {
    let (mut m, discs) = shell();
    m.pressure = SIGMA;
    let f = forces(&mut m, &discs);
    let n = AROUND as f64;
    let radial: f64 = (0..discs.len())
        .map(|i| f[i].force.dot(&m.direction(i)))
        .sum();
    let expected = -SIGMA * n * H * (R_C - R_M) * (2.0 * PI / n).sin();
    assert!(
        (radial - expected).abs() < 1e-12 * expected.abs(),
        "{radial} vs {expected}"
    );
    // The net force of a closed ring is zero, and an inner ring's spheres take equal shares.
    let net: Vector = f.iter().map(|w| w.force).sum();
    assert!(
        net.x.abs() + net.z.abs() < 1e-9 * expected.abs(),
        "net {net:?}"
    );
    let share = |i: usize| f[i].force.dot(&m.direction(i));
    let inner = m.at(RINGS / 2, 0);
    for k in 1..AROUND {
        let other = share(m.at(RINGS / 2, k));
        assert!((other - share(inner)).abs() < 1e-9 * share(inner).abs());
    }
    // An end ring has half the tributary height of an inner one.
    assert!((share(m.at(0, 3)) - 0.5 * share(inner)).abs() < 1e-9 * share(inner).abs());
}

/// The volume inside the inner surface is the prism's: `(n/2) r² sin(2π/n) H`, with `r` the
/// centre radius less the sphere radius.
#[test]
fn enclosed_volume_is_the_prism() {
    let (m, discs) = shell();
    let n = AROUND as f64;
    let r = R_C - R_M;
    let expected = 0.5 * n * r * r * (2.0 * PI / n).sin() * H;
    let v = m.enclosed_volume(&discs, 0.0, H);
    assert!((v - expected).abs() < 1e-12 * expected, "{v} vs {expected}");
    let mean = m.mean_inner_radius(&discs);
    assert!((mean - r).abs() < 1e-15, "{mean} vs {r}");
}

/// One sphere pushed out by `δ`: its four links pull it back by `4 k δ`, each neighbour is
/// pulled out by `k δ`, and the links sum to nothing.
#[test]
fn links_pull_a_bulge_back_and_sum_to_nothing() {
    let (mut m, mut discs) = shell();
    let delta = 1.0e-5;
    let (j, k) = (RINGS / 2, 5);
    let i = m.at(j, k);
    discs[i].pos += m.direction(k) * delta;
    let f = forces(&mut m, &discs);
    let radial = |i: usize| f[i].force.dot(&m.direction(i));
    let tol = 1e-9 * K_LINK * delta;
    assert!(
        (radial(i) + 4.0 * K_LINK * delta).abs() < tol,
        "{}",
        radial(i)
    );
    for n in [
        m.at(j - 1, k),
        m.at(j + 1, k),
        m.at(j, k - 1),
        m.at(j, k + 1),
    ] {
        assert!((radial(n) - K_LINK * delta).abs() < tol, "{}", radial(n));
    }
    let sum: f64 = (0..discs.len()).map(radial).sum();
    assert!(sum.abs() < tol, "{sum}");
}
