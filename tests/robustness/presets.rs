//! The PFC-protocol presets (`scenes/paper_pfc/`, the floors issue): one per paper scene, the
//! same file name, and each is its physical twin with PFC's protocol and nothing else.

use loess_dem::scene::{Scene, overrides, validate};
use std::path::Path;

/// What the presets change (docs/reproduction.md, "Where the paper's floors come from").
const PFC: &[&str] = &[
    "carries_axial_load=true",
    "axial_links_bend=false",
    "bond_grains=true",
    "bonding_gap_ratio=0.5",
    "absolute_install=true",
    "bond_new_contacts=true",
];

#[test]
fn every_paper_scene_has_a_pfc_preset_that_differs_by_the_protocol_alone() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut names: Vec<_> = std::fs::read_dir(root.join("paper"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert!(names.len() >= 8, "the paper's scenes");
    for name in names {
        let (physical, preset) = (
            root.join("paper").join(&name),
            root.join("paper_pfc").join(&name),
        );
        let mut expected = Scene::load(&physical).unwrap();
        for set in PFC {
            overrides::apply(&mut expected, set, &physical).unwrap();
        }
        let pfc = Scene::load(&preset).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(pfc, expected, "{}", preset.display());
        validate::validate(&pfc, &preset).unwrap_or_else(|e| panic!("{e}"));
        if pfc.sweep.is_some() {
            for case in loess_dem::sweep::cases(&pfc, &preset).unwrap() {
                let s = loess_dem::sweep::case_scene(&pfc, &case, &preset).unwrap();
                validate::validate(&s, &preset).unwrap_or_else(|e| panic!("{e}"));
            }
        }
    }
    let presets = std::fs::read_dir(root.join("paper_pfc")).unwrap().count();
    let physical = std::fs::read_dir(root.join("paper")).unwrap().count();
    assert_eq!(presets, physical, "no preset without its physical twin");
}
