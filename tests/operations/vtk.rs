//! ParaView output: the frames parse back with `vtkio`, with a point per disc, the grains'
//! radii, and at the start of the test exactly the installed bonds intact.

use crate::common;
use crate::common::frames::{array, piece};
use loess_dem::job::{self, JobOptions};
use loess_dem::scene::VtkOutput;
use std::path::Path;

#[test]
fn frames_parse_back_with_the_discs_radii_and_bonds() {
    let mut scene = common::small_scene();
    scene.protocol.final_strain = 0.002;
    scene.output.vtk = Some(VtkOutput {
        every_strain: 0.0005,
    });
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let options = JobOptions {
        threads: Some(1),
        ..JobOptions::new(&out)
    };
    let summary = job::run(&scene, Path::new("<test>"), &options, &()).unwrap();
    let dir = out.join("vtk/test_100kpa");
    let pvd = std::fs::read_to_string(dir.join("series.pvd")).unwrap();
    let steps: Vec<f64> = pvd
        .lines()
        .filter(|l| l.contains("part=\"0\""))
        .map(|l| l.split('"').nth(1).unwrap().parse().unwrap())
        .collect();
    // Start, end of consolidation, every 0.05 % of the 0.2 % of shearing, end.
    assert!(steps.len() >= 5, "{pvd}");
    assert!(steps.windows(2).all(|w| w[0] <= w[1]), "{steps:?}");

    let grains = summary.particles;
    let first = piece(&dir.join("grains_0000.vtp"));
    let points = first.num_points();
    let membrane = array(&first.data.point, "membrane");
    assert_eq!(membrane.len(), points);
    assert_eq!(membrane.iter().filter(|&&m| m == 0.0).count(), grains);
    assert!(points > grains, "the membrane discs are points too");
    let radius = array(&first.data.point, "radius");
    let [lo, hi] = summary.specimen.radius_range_m;
    let grain_radii = &radius[..grains];
    assert_eq!(
        grain_radii.iter().copied().fold(f64::INFINITY, f64::min),
        lo
    );
    assert_eq!(grain_radii.iter().copied().fold(0.0, f64::max), hi);

    let contacts = piece(&dir.join("contacts_0000.vtp"));
    let bond = array(&contacts.data.cell, "bond");
    let intact = bond.iter().filter(|&&b| b == 1.0).count();
    assert_eq!(
        intact, summary.specimen.bonds.installed,
        "every installed bond, intact"
    );
    assert_eq!(contacts.lines.as_ref().unwrap().num_cells(), bond.len());
    let last = piece(&dir.join(format!("grains_{:04}.vtp", steps.len() - 1)));
    let moved = array(&last.data.point, "displacement");
    assert!(moved.iter().any(|&d| d != 0.0), "grains moved by the end");
}
