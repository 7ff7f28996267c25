use crate::TomlFile;
use super::*;

fn parse(text: &str) -> Result<Scenario> {
    Scenario::from_str(text, Path::new("test.toml"))
}

const OK: &str = r#"
name = "t"
[simulation]
stop_time = 1.0
[instances]
a = "fes_bike.fmu"
b = "fes_controller.fmu"
[parameters.a]
gear_ratio = 0.5
initial_crank_angle = "10 deg"
[[connections]]
from = "a.crank_angle"
to = "b.crank_angle"
[record]
variables = ["a.crank_speed"]
"#;

#[test]
fn parses_a_small_scenario() {
    let s = parse(OK).unwrap();
    assert_eq!(s.steps, 200);
    assert_eq!(s.step, DEFAULT_STEP);
    assert_eq!(s.order, vec![0, 1]);
    assert_eq!(s.parameters.len(), 2);
    assert_eq!(s.parameters[1].value, ParamValue::Text("10 deg".into()));
    assert_eq!(s.parameters[1].at.line, 10);
    assert_eq!(s.connections[0].to.variable, "crank_angle");
}

#[test]
fn an_item_name_stays_text() {
    // An Integer variable with enumeration items is set by an item's name: the build
    // resolves it, so the parser must hand it over as written.
    let s = parse(&OK.replace("gear_ratio = 0.5", "gear_ratio = 0.5\nlaw = \"mamdani\"")).unwrap();
    assert_eq!(s.parameters[1].target.variable, "law");
    assert_eq!(s.parameters[1].value, ParamValue::Text("mamdani".into()));
}

#[test]
fn unknown_key_names_file_line_and_key() {
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nstop_tim = 2")).unwrap_err().to_string();
    assert!(e.starts_with("test.toml:5: key `simulation.stop_tim`: unknown key"), "{e}");
}

#[test]
fn unknown_key_in_array_table() {
    let e = parse(&OK.replace("to = \"b.crank_angle\"", "to = \"b.crank_angle\"\ngain = 2")).unwrap_err().to_string();
    assert!(e.starts_with("test.toml:14: key `connections[0].gain`: unknown key"), "{e}");
}

#[test]
fn wrong_type_names_the_key() {
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = \"soon\"")).unwrap_err().to_string();
    assert!(e.starts_with("test.toml:4: key `simulation.stop_time`: invalid type"), "{e}");
}

#[test]
fn missing_field_names_the_key() {
    let e = parse(&OK.replace("stop_time = 1.0", "step = 0.01")).unwrap_err().to_string();
    assert!(e.contains("test.toml:3: key `simulation.stop_time`: missing field"), "{e}");
}

#[test]
fn unknown_instance_in_connection() {
    let e = parse(&OK.replace("to = \"b.crank_angle\"", "to = \"c.crank_angle\"")).unwrap_err().to_string();
    assert_eq!(e, "test.toml:13: key `connections[0].to`: no instance 'c' in the scenario (its instances: a, b)");
}

#[test]
fn not_instance_dot_variable() {
    let e = parse(&OK.replace("variables = [\"a.crank_speed\"]", "variables = [\"a.crank.speed\"]")).unwrap_err().to_string();
    assert_eq!(e, "test.toml:15: key `record.variables[0]`: \"a.crank.speed\" is not instance.variable (one dot: variable names are flat)");
}

#[test]
fn bad_algorithm_and_step() {
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nalgorithm = \"euler\"")).unwrap_err().to_string();
    assert!(e.contains("key `simulation.algorithm`: unknown algorithm \"euler\" (use \"gauss-seidel\" or \"jacobi\")"), "{e}");
    let s = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nalgorithm = \"Gauss_Seidel\"")).unwrap();
    assert_eq!(s.algorithm, Algorithm::GaussSeidel);
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nstep = 0.3")).unwrap_err().to_string();
    assert!(e.contains(":5: key `simulation.step`: the run from 0 s to 1 s is not a whole number of steps of 0.3 s"), "{e}");
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0025")).unwrap_err().to_string();
    assert!(e.contains(":4: key `simulation.stop_time`: the run from 0 s to 1.0025 s is not a whole number of steps"), "{e}");
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nstep = -1")).unwrap_err().to_string();
    assert!(e.contains("key `simulation.step`: step must be a finite number > 0"), "{e}");
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\nstart_time = 1.0")).unwrap_err().to_string();
    assert!(e.contains(":4: key `simulation.stop_time`: stop_time must be a finite time after start_time (1 s), not 1"), "{e}");
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\ntime_grid = \"nanosecond\"")).unwrap_err().to_string();
    assert!(e.contains("unknown time_grid \"nanosecond\" (use \"step-count\" or \"nanoseconds\")"), "{e}");
}

#[test]
fn order_must_be_complete() {
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\norder = [\"a\"]")).unwrap_err().to_string();
    assert!(e.contains("missing: b"), "{e}");
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\norder = [\"a\", \"x\"]")).unwrap_err().to_string();
    assert!(e.contains("key `simulation.order[1]`: no instance 'x'"), "{e}");
    let e = parse(&OK.replace("stop_time = 1.0", "stop_time = 1.0\norder = [\"a\", \"a\"]")).unwrap_err().to_string();
    assert!(e.contains(":5: key `simulation.order[1]`: 'a' is listed twice in order"), "{e}");
}

#[test]
fn record_interval_is_a_whole_number_of_steps() {
    let s = parse(&OK.replace("[record]", "[record]\ninterval = 0.01")).unwrap();
    assert_eq!(s.record.every, 2);
    let e = parse(&OK.replace("[record]", "[record]\ninterval = 0.0075")).unwrap_err().to_string();
    assert!(e.contains("key `record.interval`: interval 0.0075 s is not a multiple of the step 0.005 s"), "{e}");
}

#[test]
fn toml_syntax_error_has_a_line() {
    let e = parse("name = \"x\"\n[simulation\n").unwrap_err().to_string();
    assert!(e.starts_with("test.toml:2:"), "{e}");
}

#[test]
fn set_step_keeps_record_interval() {
    let mut s = parse(OK).unwrap();
    s.record.every = 2;
    s.set_step(0.0005).unwrap();
    assert_eq!(s.steps, 2000);
    assert_eq!(s.record.every, 20);
    assert_eq!(s.set_step(0.3).unwrap_err().key, "step");
    // Recording every 0.01 s: a step of 0.004 s divides the 1 s run but not the interval.
    s.set_step(0.0005).unwrap();
    s.record.every = 20;
    let e = s.set_step(0.004).unwrap_err();
    assert_eq!(e.key, "record.interval", "{e}");
    assert!(e.message.contains("the recording interval 0.01 s is not a whole number of steps of 0.004 s"), "{e}");
    assert_eq!((s.step, s.steps, s.record.every), (0.0005, 2000, 20), "unchanged after an error");
    s.set_step(0.02).unwrap();
    assert_eq!((s.steps, s.record.every), (50, 1), "a step longer than the interval records every step");
}

#[test]
fn set_stop_time_checks_instead_of_rounding() {
    let mut s = parse(OK).unwrap();
    s.set_stop_time(2.0).unwrap();
    assert_eq!((s.stop_time, s.steps), (2.0, 400));
    let e = s.set_stop_time(2.0025).unwrap_err();
    assert_eq!(e.key, "stop_time");
    assert!(e.message.contains("is not a whole number of steps of 0.005 s"), "{e}");
    assert_eq!((s.stop_time, s.steps), (2.0, 400), "unchanged after an error");
    assert!(s.set_stop_time(-1.0).unwrap_err().message.starts_with("stop_time must be a finite time after start_time"));
}

#[test]
fn overrides_from_programs_name_what_they_set() {
    let s = parse(OK).unwrap();
    let at = Location { file: "<overrides>".into(), line: 0, key: "c.x".into() };
    let e = s.override_of("c.x", ParamValue::Integer(1), at).unwrap_err().to_string();
    assert_eq!(e, "<overrides>: key `c.x`: no instance 'c' in the scenario (its instances: a, b)");
    let o = s.override_of("b.law", ParamValue::from_text("mamdani"), Location::default()).unwrap();
    assert_eq!((o.target.to_string(), o.value), ("b.law".to_string(), ParamValue::Text("mamdani".into())));
}

/// Every key the parser accepts (read from its own shapes) is documented in the shipped
/// example, as a key of its table, in a line of its own or in a commented-out one.
#[test]
fn the_example_scenario_shows_every_key() {
    let path = crate::paths::workspace_root().join("orchestrator/scenarios/example.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let keys = keys();
    assert!(keys.len() > 25 && keys.contains(&"simulation.time_grid".to_string()), "{keys:?}");
    let missing: Vec<&String> = keys.iter().filter(|k| !documents(&text, k)).collect();
    assert!(missing.is_empty(), "{} does not show these keys: {missing:?}", path.display());
    assert!(!documents(&text, "simulation.no_such_key") && !documents(&text, "no_such_table"));
}

/// Whether `text` writes `key` (`table.key` or a top-level `key`), commented out or not.
fn documents(text: &str, key: &str) -> bool {
    let lines: Vec<&str> = text.lines().map(|l| l.trim_start_matches(['#', ' '])).collect();
    let is_key = |l: &str, k: &str| l.strip_prefix(k).is_some_and(|r| r.trim_start().starts_with('='));
    let header = |l: &str| l.starts_with('[');
    let opens = |l: &str, t: &str| l == format!("[{t}]") || l == format!("[[{t}]]") || l.starts_with(&format!("[{t}."));
    match key.split_once('.') {
        None => lines.iter().any(|l| opens(l, key)) || lines.iter().take_while(|l| !header(l)).any(|l| is_key(l, key)),
        Some((table, k)) => lines.iter().enumerate().filter(|(_, l)| opens(l, table)).any(|(i, _)| {
            lines[i + 1..].iter().take_while(|l| !header(l)).any(|l| is_key(l, k))
        }),
    }
}

#[test]
fn isolation_is_none_process_or_a_list_of_instances() {
    let with = |v: &str| parse(&OK.replace("stop_time = 1.0", &format!("stop_time = 1.0\nisolation = {v}")));
    assert_eq!(parse(OK).unwrap().isolation, Isolation::None);
    assert_eq!(with("\"process\"").unwrap().isolation, Isolation::Process);
    assert_eq!(with("\"none\"").unwrap().isolation, Isolation::None);
    let s = with("[\"b\"]").unwrap();
    assert_eq!(s.isolation, Isolation::Instances(vec![1]));
    assert!(!s.isolated(0) && s.isolated(1));
    let e = with("\"threads\"").unwrap_err().to_string();
    assert!(e.contains("simulation.isolation") && e.contains("unknown isolation \"threads\" (use \"none\", \"process\""), "{e}");
    let e = with("[\"c\"]").unwrap_err().to_string();
    assert!(e.contains("simulation.isolation[0]") && e.contains("no instance 'c'"), "{e}");
    let e = with(&format!("\"{}\"", "x".repeat(500))).unwrap_err().to_string();
    assert!(e.len() < 300 && e.contains("xxx..."), "the value is cut short: {e}");
}
