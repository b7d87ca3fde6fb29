//! The contact table: what a neighbour refresh keeps of it, what a file may hold, and a step
//! that refuses a table naming bodies its world does not have (the disc pass reads discs
//! unchecked on the table's word).

use crate::common;

use loess_dem::Error;
use loess_dem::protocol::step_params;
use loess_dem::step::StepPipeline;
use loess_dem::world::contacts::{Bond, Contact, ContactTable, DiscId, Pair};

/// Pair `(i, j)` of discs.
fn pair(i: u32, j: u32) -> Pair {
    Pair {
        i: DiscId(i),
        j: DiscId(j),
    }
}

/// A record carrying shear history `force_s`, bonded or not.
fn record(force_s: f64, bonded: bool) -> Contact {
    Contact {
        force_n: 1.0,
        force_s,
        bond: match bonded {
            true => Bond::Intact {
                gap0: 0.0,
                tension: 1.0,
                shear: 1.0,
                friction: 0.0,
            },
            false => Bond::None,
        },
        ..Contact::new(1e6, 5e5, 0.5, 0.0, 0.0)
    }
}

#[test]
fn a_refresh_keeps_history_and_intact_bonds_and_drops_the_rest() {
    let mut table = ContactTable::default();
    table.merge(vec![
        (pair(1, 2), record(3.0, false)),
        (pair(0, 1), record(1.0, false)),
        (pair(0, 2), record(2.0, true)),
    ]);
    let first = table.revision();
    // The next refresh lists (0, 1) again and (2, 3) for the first time, in no order.
    table.merge(vec![
        (pair(2, 3), record(0.0, false)),
        (pair(0, 1), record(0.0, false)),
    ]);
    let kept: Vec<(Pair, f64)> = table.iter().map(|(p, c)| (p, c.force_s)).collect();
    assert_eq!(
        kept,
        [
            (pair(0, 1), 1.0), // listed again: its history stays
            (pair(0, 2), 2.0), // not listed, but bonded: kept
            (pair(2, 3), 0.0), // new
        ],
        "(1, 2), neither listed nor bonded, is dropped"
    );
    assert_eq!(table.disc_bound(), 4);
    assert_ne!(table.revision(), first, "new pairs, new revision");
}

#[test]
fn a_table_read_from_a_file_is_checked() {
    let mut table = ContactTable::default();
    table.merge(vec![
        (pair(0, 1), record(1.0, false)),
        (pair(0, 2), record(2.0, true)),
    ]);
    let text = ron::to_string(&table).unwrap();
    let back: ContactTable = ron::from_str(&text).unwrap();
    assert!(
        back == table && back.disc_bound() == 3,
        "a valid table reads back"
    );
    let bad = |from: &str, to: &str, expect: &str| {
        let edited = text.replacen(from, to, 1);
        assert_ne!(edited, text, "the edit `{from}` → `{to}` applies");
        let e = ron::from_str::<ContactTable>(&edited)
            .unwrap_err()
            .to_string();
        assert!(e.contains(expect), "`{from}` → `{to}`: {e}");
    };
    // Out of order: the second pair (0, 2) becomes (0, 0), or the first (0, 1) becomes
    // (2, 3); not ordered i < j: (0, 2) becomes (2, 2); and a pair without its record.
    bad("(i:0,j:2)", "(i:0,j:0)", "out of order");
    bad("(i:0,j:1)", "(i:2,j:3)", "out of order");
    bad("(i:0,j:2)", "(i:2,j:2)", "not ordered i < j");
    bad(
        "(i:0,j:2)]",
        "(i:0,j:2),(i:0,j:3)]",
        "3 pairs but 2 records",
    );
}

#[test]
fn a_step_refuses_a_table_that_names_a_missing_disc() {
    let params = common::params(&common::small_scene());
    let r = 1.0e-3;
    let mut world = common::head_on_pair(r, 0.0);
    let sp = step_params(&params, r);
    let mut pipeline = StepPipeline::new();
    pipeline.refresh(&mut world, &sp, 1e-5);
    let (_, contacts) = world.contacts.records_mut();
    assert_eq!(contacts.len(), 1, "the pair is listed");
    // Stress-free at the pair's 1-µm gap, and too strong to break.
    contacts[0].bond = Bond::Intact {
        gap0: 1.0e-6,
        tension: 1e12,
        shear: 1e12,
        friction: 0.0,
    };
    pipeline.step(&mut world, &sp).unwrap();
    // A bond outlives the refresh that no longer finds its pair, here because disc 1 is gone.
    world.discs.discs.pop();
    world.discs.grains = 1;
    match pipeline.step(&mut world, &sp) {
        Err(e @ Error::State(_)) => assert!(
            e.to_string()
                .contains("table names disc 1, beyond the world's disc count 1"),
            "{e}"
        ),
        other => panic!("the step must refuse the world: {other:?}"),
    }
}

/// The disc pass reads discs on the table's word, so a refresh that hands the table a disc
/// pair out of order (here 3 before 1) is refused in every build, not only in debug ones.
#[test]
#[should_panic(expected = "not ordered i < j")]
fn a_merge_refuses_a_pair_out_of_order() {
    ContactTable::default().merge(vec![(pair(3, 1), record(0.0, false))]);
}

#[test]
#[should_panic(expected = "out of order")]
fn a_merge_refuses_a_pair_given_twice() {
    ContactTable::default().merge(vec![
        (pair(0, 1), record(0.0, false)),
        (pair(0, 1), record(1.0, false)),
    ]);
}
