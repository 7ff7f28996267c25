//! SSP 1.0 export and import: a scenario written as an `.ssp` and read back runs byte for byte
//! as the scenario itself (the thesis's system, and the test FMU's features: enumerations,
//! Strings, state start values, input tables); every kind of bad SSP gives one message naming
//! the file, the line and the element.

use crate::common;

use fescycle::TomlFile;
use common::{fmu_dir, test_fmu_dir, Memory};
use fescycle::scenario::Scenario;
use fescycle::system::{BuildOptions, RunControl, System};
use std::io::{Read, Write};
use std::path::Path;

fn opts(dir: &Path) -> BuildOptions {
    BuildOptions { fmu_dir: dir.to_path_buf(), monolithic: false, metrics: false }
}

fn run(s: &Scenario, fmus: &Path) -> (Memory, Vec<String>) {
    let mut sys = System::build(s, &opts(fmus)).unwrap_or_else(|e| panic!("{e}"));
    let mut m = Memory::default();
    sys.run(&mut [&mut m], RunControl::default()).unwrap_or_else(|e| panic!("{e}"));
    let names = m.columns.iter().map(|c| c.name.clone()).collect();
    (m, names)
}

fn same(a: &Memory, b: &Memory) {
    assert_eq!(a.times, b.times);
    assert_eq!(format!("{:?}", a.rows), format!("{:?}", b.rows), "every recorded value, bit for bit");
    assert_eq!(a.texts, b.texts);
}

/// ch4.5.2 (2 s of it) exported as .ssp.
fn exported(dir: &Path) -> (Scenario, std::path::PathBuf) {
    let mut s = Scenario::from_file(&fescycle::paths::scenarios_dir().join("ch4.5.2.toml")).unwrap();
    s.set_stop_time(2.0).unwrap();
    let out = dir.join("system.ssp");
    let e = fescycle::ssp::export(&s, &fmu_dir(), &out).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((e.components, e.connections, e.tables), (4, s.connections.len(), 0));
    (s, out)
}

#[test]
fn the_thesis_system_round_trips_through_ssp_bit_for_bit() {
    let d = tempfile::tempdir().unwrap();
    let (s, ssp) = exported(d.path());
    let back = fescycle::ssp::load(&ssp).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((back.steps, back.step, back.algorithm), (s.steps, s.step, s.algorithm));
    assert_eq!(back.order, s.order);
    let (a, names_a) = run(&s, &fmu_dir());
    let (b, names_b) = run(&back, &fmu_dir());
    assert_eq!(names_a, names_b);
    same(&a, &b);
    // The unpacked directory and its .ssd read the same.
    let un = d.path().join("unpacked");
    zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap().extract(&un).unwrap();
    for p in [un.clone(), un.join("SystemStructure.ssd")] {
        let (c, _) = run(&fescycle::ssp::load(&p).unwrap_or_else(|e| panic!("{e}")), &fmu_dir());
        same(&a, &c);
    }
}

#[test]
fn the_test_fmus_features_round_trip_through_ssp() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("inputs.csv"), "time,u,level,enabled,command\n0,0,0,1,idle\n0.5,1,3,1,go\n0.5,2,5,0,run\n1.0,3,7,0,stop\n").unwrap();
    let text = r#"
name = "probe pair"
[simulation]
stop_time = 1.0
step = 0.1
algorithm = "jacobi"
order = ["b", "a"]
time_grid = "nanoseconds"
[instances]
a = "feature_probe.fmu"
b = "feature_probe.fmu"
[parameters.a]
mode = "grow"
gravity = "-9.0 m/s2"
x = 2.0
label = "A"
[parameters.b]
offset = 3
label = "B"
[[inputs]]
file = "inputs.csv"
interpolation = "linear"
columns = { u = "a.u", level = "a.level", command = "a.command" }
[[connections]]
from = "a.y"
to = "b.u"
[[connections]]
from = "a.echo"
to = "b.command"
[[connections]]
from = "a.enabled_out"
to = "b.enabled"
[record]
variables = ["a.x", "a.velocity", "b.y", "b.level_out", "b.echo", "a.mode_out", "b.enabled_out"]
"#;
    let path = d.path().join("pair.toml");
    std::fs::write(&path, text).unwrap();
    let s = Scenario::from_file(&path).unwrap();
    let out = d.path().join("pair.ssp");
    let e = fescycle::ssp::export(&s, &test_fmu_dir(), &out).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(e.tables, 1);
    assert!(e.notes.iter().any(|n| n.contains("libcosim and FMPy do not apply it")), "{:?}", e.notes);
    let mut ssd = String::new();
    zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap().by_name("SystemStructure.ssd").unwrap().read_to_string(&mut ssd).unwrap();
    assert!(ssd.contains("<ssv:Parameter name=\"mode\">\n                    <ssv:Integer value=\"2\"/>"), "enumerations by value: {ssd}");
    assert!(ssd.contains("<ssv:String value=\"A\"/>"));
    assert!(ssd.contains("<ssv:Real value=\"-9\" unit=\"m/s2\"/>"), "the declared type's unit");
    assert!(ssd.contains("<ssd:Connector name=\"echo\" kind=\"output\">\n            <ssc:String/>"));
    assert!(ssd.contains("<ssd:Connector name=\"mode_out\" kind=\"output\">\n            <ssc:Integer/>"), "enumerations as Integer");
    assert!(ssd.contains("<ssc:Unit name=\"m/s\">"));
    let back = fescycle::ssp::load(&out).unwrap_or_else(|e| panic!("{e}"));
    let (a, _) = run(&s, &test_fmu_dir());
    let (b, _) = run(&back, &test_fmu_dir());
    same(&a, &b);
    // Jacobi: b's echo at t_k shows a's echo at t_{k-1}, which shows the command at t_{k-2};
    // the command steps from idle to run at 0.5 (the later of the two rows at 0.5).
    assert_eq!((b.texts[6][0].as_str(), b.texts[7][0].as_str()), ("B:A:idle", "B:A:run"));
}

// ----- bad SSP files -----

/// The exported ch4.5.2 unpacked into `dir/u`, its SSD text changed by `edit`.
fn edited(dir: &Path, edit: impl Fn(&str) -> String) -> std::path::PathBuf {
    let (_, ssp) = exported(dir);
    let un = dir.join("u");
    zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap().extract(&un).unwrap();
    let p = un.join("SystemStructure.ssd");
    let text = std::fs::read_to_string(&p).unwrap();
    let changed = edit(&text);
    assert_ne!(changed, text, "the edit changed nothing");
    std::fs::write(&p, changed).unwrap();
    un
}

/// The error of reading `path` and building its system.
fn error(path: &Path) -> String {
    match fescycle::ssp::load(path).and_then(|s| System::build(&s, &opts(&fmu_dir())).map(|_| ())) {
        Ok(()) => panic!("{} was expected to fail", path.display()),
        Err(e) => e.to_string(),
    }
}

fn line_of(path: &Path, needle: &str) -> usize {
    let t = std::fs::read_to_string(path.join("SystemStructure.ssd")).unwrap();
    t.lines().position(|l| l.contains(needle)).unwrap_or_else(|| panic!("no {needle}")) + 1
}

#[test]
fn an_archive_without_its_ssd() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("empty.ssp");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
    z.start_file("resources/x.fmu", zip::write::SimpleFileOptions::default()).unwrap();
    z.write_all(b"x").unwrap();
    z.finish().unwrap();
    let e = error(&p);
    assert!(e.starts_with(&format!("{}: there is no SystemStructure.ssd at its root (found: resources/x.fmu)", p.display())), "{e}");
}

#[test]
fn malformed_xml_names_the_line() {
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| t.replacen("</ssd:Connectors>", "</ssd:Connector>", 1));
    let e = error(&u);
    assert!(e.starts_with(&format!("{}:", u.join("SystemStructure.ssd").display())) && e.contains("malformed XML"), "{e}");
    let line: usize = e.split(':').nth(1).unwrap().trim().parse().unwrap();
    assert!(line > 5, "{e}");
}

#[test]
fn two_components_with_one_name() {
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| t.replace("<ssd:Component name=\"muscle_left\"", "<ssd:Component name=\"muscle_right\""));
    let e = error(&u);
    let first = line_of(&u, "<ssd:Component name=\"muscle_right\"");
    assert!(e.contains("element <ssd:Component name=\"muscle_right\""), "{e}");
    assert!(e.contains(&format!("a second component named 'muscle_right' (the first is on line {first})")), "{e}");
}

#[test]
fn a_connection_to_a_connector_that_does_not_exist() {
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| t.replacen("endConnector=\"pulse_width\"", "endConnector=\"pulse_widht\"", 1));
    let e = error(&u);
    let line = line_of(&u, "pulse_widht");
    assert!(e.starts_with(&format!("{}:{line}: element <ssd:Connection", u.join("SystemStructure.ssd").display())), "{e}");
    assert!(e.contains("component 'muscle_right' has no connector 'pulse_widht' (its connectors: "), "{e}");
}

#[test]
fn a_connection_between_connectors_of_different_types() {
    let d = tempfile::tempdir().unwrap();
    // The bike's clutch_command connector declared Real: the FMU says Boolean.
    let u = edited(d.path(), |t| {
        let k = t.find("<ssd:Connector name=\"clutch_command\" kind=\"input\">").unwrap();
        let mut s = t.to_string();
        let rest = s[k..].replacen("<ssc:Boolean/>", "<ssc:Real/>", 1);
        s.replace_range(k.., &rest);
        s
    });
    let e = error(&u);
    assert!(e.contains("element <ssd:Connector name=\"clutch_command\">"), "{e}");
    assert!(e.contains("connector 'clutch_command' is Real in the SSD but the FMU's variable is Boolean"), "{e}");
    // And two connectors that agree with their FMUs but not with each other.
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| t.replacen("startConnector=\"clutch_command\"", "startConnector=\"right_phase\"", 1));
    let e = error(&u);
    assert!(e.contains("the connectors' types differ: controller.right_phase is Integer but bike.clutch_command is Boolean"), "{e}");
}

#[test]
fn a_binding_to_an_unknown_parameter() {
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| t.replacen("<ssv:Parameter name=\"gear_ratio\">", "<ssv:Parameter name=\"gear_ratioo\">", 1));
    let e = error(&u);
    let line = line_of(&u, "gear_ratioo");
    assert!(e.starts_with(&format!("{}:{line}: element <ssv:Parameter name=\"gear_ratioo\">", u.join("SystemStructure.ssd").display())), "{e}");
    assert!(e.contains("unknown variable 'gear_ratioo' of instance 'bike' (fes_bike)") && e.contains("gear_ratio"), "{e}");
}

#[test]
fn a_missing_fmu_in_resources() {
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| t.replace("resources/fes_bike.fmu", "resources/fes_bicycle.fmu"));
    let e = error(&u);
    assert!(e.contains("element <ssd:Component name=\"bike\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/fes_bicycle.fmu\">"), "{e}");
    assert!(e.contains("its FMU resources/fes_bicycle.fmu is missing (files: SystemStructure.ssd, resources/fes_bike.fmu"), "{e}");
}

#[test]
fn unsupported_parts_are_named() {
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| {
        t.replacen(
            "endConnector=\"pulse_width\"/>",
            "endConnector=\"pulse_width\"><ssc:LinearTransformation factor=\"2\"/></ssd:Connection>",
            1,
        )
    });
    assert!(error(&u).contains("connection transformations are not supported"));
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| t.replace("stopTime=\"2\"", ""));
    assert!(error(&u).contains("no stop time: fescycle needs <ssd:DefaultExperiment stopTime=\"...\">"));
    let d = tempfile::tempdir().unwrap();
    let u = edited(d.path(), |t| t.replace("version=\"1.0\" name=\"ch4.5.2", "version=\"2.0\" name=\"ch4.5.2"));
    assert!(error(&u).contains("SSP version \"2.0\" is not supported"));
}
