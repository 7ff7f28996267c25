//! Mode parameters by name: the FMUs declare their Integer mode parameters' items in the
//! modelDescription (a `fescycle` vendor annotation), so a scenario may write
//! `law = "mamdani"` (as the shipped scenarios do) or `law = 2`. Through the packaged FMUs and
//! the monolithic path, the named form runs exactly as the integer form; a name or an integer
//! that is not an item is refused before anything runs, with the items listed.

#[allow(dead_code)]
use crate::common;
use fescycle::TomlFile;
use common::*;
use fescycle::scenario::Scenario;
use fescycle::system::{RunControl, System};
use std::path::Path;

/// The example scenario (3 s) with its mode lines replaced by `replace` (pairs of exact lines).
fn example_with(replace: &[(&str, &str)]) -> Scenario {
    let mut text = std::fs::read_to_string(example_path()).unwrap();
    for (from, to) in replace {
        assert!(text.contains(from), "example.toml has no line {from:?}");
        text = text.replacen(from, to, 1);
    }
    let mut s = Scenario::from_str(&text, Path::new("named.toml")).unwrap_or_else(|e| panic!("{e}"));
    s.set_stop_time(3.0).unwrap();
    s
}

fn rows(s: &Scenario, monolithic: bool) -> Vec<Vec<f64>> {
    let mut m = Memory::default();
    let mut sys = System::build(s, &opts(monolithic)).unwrap_or_else(|e| panic!("{e}"));
    sys.run(&mut [&mut m], RunControl::default()).unwrap_or_else(|e| panic!("{e}"));
    m.rows
}

/// The example's named modes, each replaced by its integer.
const INTEGERS: &[(&str, &str)] = &[
    ("reference_mode = \"cadence\" ", "reference_mode = 2 "),
    ("law = \"mamdani\" ", "law = 2 "),
    ("clutch_logic = \"fuzzy_crank\" ", "clutch_logic = 2 "),
    ("model = \"riener\" ", "model = 2 "),
    ("stimulus_count_mode = \"phase\" ", "stimulus_count_mode = 1 "),
];

#[test]
fn named_modes_run_exactly_as_their_integers() {
    let named = example_with(&[]);
    let integers = example_with(INTEGERS);
    for monolithic in [false, true] {
        let a = rows(&integers, monolithic);
        assert!(a.len() > 500, "the run recorded its steps");
        assert_eq!(rows(&named, monolithic), a, "monolithic {monolithic}");
    }
    // and a different item is a different run (the name reaches the FMU)
    let pid = example_with(&[("law = \"mamdani\" ", "law = \"pid\" ")]);
    assert_ne!(rows(&pid, false), rows(&integers, false));
}

#[test]
fn a_name_or_an_integer_that_is_no_item_is_refused_with_the_items() {
    for (line, shown) in [("law = \"fuzzy\" ", "\"fuzzy\""), ("law = 7 ", "7")] {
        let s = example_with(&[("law = \"mamdani\" ", line)]);
        for monolithic in [false, true] {
            let e = System::build(&s, &opts(monolithic)).err().map(|e| e.to_string()).expect("refused");
            assert!(e.starts_with("named.toml:59: key `parameters.controller.law`: "), "{e}");
            assert!(e.contains(shown) && e.contains("pid = 1, mamdani = 2, pattern = 3"), "{e}");
        }
    }
}
