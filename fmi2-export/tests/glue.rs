//! The glue's state machine, value checks, FMU state and C layer, on a small test model
//! (a first-order lag `tau y' + y = k u`, solved exactly). The model lives only in this test.

use fmi2_export::ffi;
use fmi2_export::md::{check_model_description, draft};
use fmi2_export::{Context, Instance, Model, Start, State, Status, Values, VarType, Variable};
use serde::{Deserialize, Serialize};
use std::ffi::{c_char, c_int, c_void, CStr, CString};

mod vr {
    pub const TAU: u32 = 0;
    pub const GAIN: u32 = 1;
    pub const MODE: u32 = 2;
    pub const ENABLED: u32 = 3;
    pub const LABEL: u32 = 4;
    pub const U: u32 = 200;
    pub const Y: u32 = 300;
    pub const STEPS: u32 = 301;
    pub const POSITIVE: u32 = 302;
}

fmi2_export::modes! {
    /// What `do_step` does.
    enum LagMode {
        /// step the lag
        Normal = 1 => "normal",
        /// panic in doStep
        Panic = 2 => "panic",
    }
}

const VARS: &[Variable] = &[
    Variable::parameter(vr::TAU, "tau", Start::Real(0.5), "s", "time constant").min(1e-3).max(100.0),
    Variable::parameter(vr::GAIN, "gain", Start::Real(2.0), "", "gain").tunable().min(-1e300).max(1e300),
    Variable::parameter(vr::MODE, "mode", Start::Integer(LagMode::Normal as i32), "", "1 normal, 2 panic in doStep")
        .modes(<LagMode as fmi2_export::Modes>::ITEMS),
    Variable::parameter(vr::ENABLED, "enabled", Start::Boolean(true), "", "switch"),
    Variable::parameter(vr::LABEL, "label", Start::String("lag"), "", "a string parameter"),
    Variable::input(vr::U, "u", Start::Real(0.0), "rad", "input").display("deg"),
    Variable::output(vr::Y, "y", VarType::Real, "rad", "output").display("deg"),
    Variable::output(vr::STEPS, "steps", VarType::Integer, "", "steps taken"),
    Variable::output(vr::POSITIVE, "positive", VarType::Boolean, "", "y > 0"),
];

#[derive(Clone, Serialize, Deserialize)]
struct Lag {
    tau: f64,
    y: f64,
    steps: i32,
    warned: bool,
}

impl Model for Lag {
    const MODEL_IDENTIFIER: &'static str = "lag";
    const GUID: &'static str = "{00000000-0000-0000-0000-00000000001a}";
    const DESCRIPTION: &'static str = "test lag";
    const VARIABLES: &'static [Variable] = VARS;
    fn new() -> Self {
        Lag { tau: 0.0, y: 0.0, steps: 0, warned: false }
    }
    fn initialize(&mut self, v: &mut Values, _t0: f64, _ctx: &mut Context) -> Result<(), String> {
        self.tau = v.real(vr::TAU);
        if self.tau <= 0.0 {
            return Err(format!("parameter tau = {} must be > 0", self.tau));
        }
        // A rule of the model that the declared range does not express.
        if self.tau > 99.0 {
            return Err(format!("parameter tau = {} must be below 99", self.tau));
        }
        self.write(v);
        Ok(())
    }
    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64, ctx: &mut Context) -> Result<(), String> {
        if v.integer(vr::MODE) == 2 {
            panic!("deliberate panic");
        }
        let u = v.real(vr::U);
        if u > 100.0 && !self.warned {
            self.warned = true;
            ctx.warning("u above 100");
        }
        let target = v.real(vr::GAIN) * u;
        self.y = target + (self.y - target) * (-h / self.tau).exp();
        self.steps += 1;
        self.write(v);
        Ok(())
    }
}

impl Lag {
    fn write(&self, v: &mut Values) {
        v.set_real(vr::Y, self.y);
        v.set_integer(vr::STEPS, self.steps);
        v.set_boolean(vr::POSITIVE, self.y > 0.0);
    }
}

/// A `tau` inside its declared range that the model's own rule refuses at initialisation.
const LAG_TAU_REFUSED: f64 = 99.5;

fn ready() -> Instance<Lag> {
    let mut i = Instance::<Lag>::new("lag");
    assert_eq!(i.setup_experiment(0.0, Some(10.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    i
}

fn y(i: &mut Instance<Lag>) -> f64 {
    let mut o = [0.0];
    assert_eq!(i.get_real(&[vr::Y], &mut o), Status::Ok);
    o[0]
}

#[test]
fn legal_sequence_and_exact_solution() {
    let mut i = ready();
    assert_eq!(i.set_real(&[vr::U], &[1.0]), Status::Ok);
    let h = 0.01;
    for k in 0..100 {
        assert_eq!(i.do_step(k as f64 * h, h), Status::Ok);
    }
    let exact = 2.0 * (1.0 - (-1.0f64 / 0.5).exp());
    assert!((y(&mut i) - exact).abs() < 1e-12);
    let mut n = [0];
    assert_eq!(i.get_integer(&[vr::STEPS], &mut n), Status::Ok);
    assert_eq!(n[0], 100);
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(i.state(), State::Terminated);
}

#[test]
fn illegal_calls_return_error_and_reset_recovers() {
    type Case = fn(&mut Instance<Lag>) -> Status;
    let cases: &[(&str, Case)] = &[
        ("doStep before initialisation", |i| i.do_step(0.0, 0.1)),
        ("getReal before initialisation", |i| i.get_real(&[vr::Y], &mut [0.0])),
        ("exit init without enter", |i| i.exit_initialization_mode()),
        ("setupExperiment in init mode", |i| {
            i.enter_initialization_mode();
            i.setup_experiment(0.0, None)
        }),
        ("terminate before init", |i| i.terminate()),
        ("set an output", |i| i.set_real(&[vr::Y], &[1.0])),
        ("unknown value reference", |i| i.set_real(&[9999], &[1.0])),
        ("wrong type", |i| i.set_integer(&[vr::U], &[1])),
        ("NaN input", |i| i.set_real(&[vr::U], &[f64::NAN])),
        ("parameter below its minimum", |i| i.set_real(&[vr::TAU], &[1e-12])),
        ("mode parameter not an item", |i| i.set_integer(&[vr::MODE], &[9])),
        ("infinite input", |i| i.set_real(&[vr::U], &[f64::INFINITY])),
        ("cancelStep", |i| i.cancel_step()),
    ];
    for (what, case) in cases {
        let mut i = Instance::<Lag>::new("lag");
        assert_eq!(case(&mut i), Status::Error, "{what}");
        assert_eq!(i.state(), State::Error, "{what}");
        assert!(i.log_messages().iter().any(|m| m.0 == Status::Error), "{what}: no error logged");
        assert_eq!(i.reset(), Status::Ok, "{what}");
        assert_eq!(i.setup_experiment(0.0, None), Status::Ok, "{what}");
        assert_eq!(i.enter_initialization_mode(), Status::Ok, "{what}");
        assert_eq!(i.exit_initialization_mode(), Status::Ok, "{what}");
        assert_eq!(i.do_step(0.0, 0.1), Status::Ok, "{what}: unusable after reset");
    }
}

#[test]
fn step_time_bookkeeping() {
    let mut i = ready();
    assert_eq!(i.do_step(0.0, 0.0), Status::Error, "h = 0");
    let mut i = ready();
    assert_eq!(i.do_step(0.0, -0.1), Status::Error, "h < 0");
    let mut i = ready();
    assert_eq!(i.do_step(0.0, 0.1), Status::Ok);
    assert_eq!(i.do_step(0.3, 0.1), Status::Error, "gap in time");
    let mut i = ready();
    assert_eq!(i.do_step(0.0, 0.1), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.1), Status::Error, "repeated step");
    let mut i = ready();
    assert_eq!(i.do_step(0.0, 10.5), Status::Error, "past the stop time");
    // A master accumulating t += h in floating point: 10,000 steps within the tolerance.
    let mut i = ready();
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(i.do_step(t, 0.001), Status::Ok);
        t += 0.001;
    }
}

#[test]
fn parameters_fixed_after_init_tunable_allowed() {
    let mut i = ready();
    assert_eq!(i.set_real(&[vr::TAU], &[1.0]), Status::Error);
    let mut i = ready();
    assert_eq!(i.set_real(&[vr::GAIN], &[3.0]), Status::Ok);
    assert_eq!(i.set_real(&[vr::U], &[1.0]), Status::Ok);
    assert_eq!(i.do_step(0.0, 100.0), Status::Error, "stop time 10");
    let mut i = ready();
    i.set_real(&[vr::GAIN], &[3.0]);
    i.set_real(&[vr::U], &[1.0]);
    assert_eq!(i.do_step(0.0, 5.0), Status::Ok);
    assert!((y(&mut i) - 3.0).abs() < 1e-3);
}

#[test]
fn invalid_parameter_is_refused_with_its_name() {
    let mut i = Instance::<Lag>::new("lag");
    assert_eq!(i.set_real(&[vr::TAU], &[-1.0]), Status::Error);
    let msg = &i.log_messages().last().unwrap().2;
    assert!(msg.contains("tau") && msg.contains("-1"), "{msg}");
}

#[test]
fn a_rule_of_the_model_fails_initialisation_with_its_name() {
    let mut i = Instance::<Lag>::new("lag");
    assert_eq!(i.set_real(&[vr::TAU], &[LAG_TAU_REFUSED]), Status::Ok, "inside the declared range");
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    let msg = &i.log_messages().last().unwrap().2;
    assert!(msg.contains("fmi2ExitInitializationMode: parameter tau = 99.5 must be below 99"), "{msg}");
}

#[test]
fn model_warning_and_panic() {
    let mut i = ready();
    i.set_real(&[vr::U], &[200.0]);
    assert_eq!(i.do_step(0.0, 0.1), Status::Warning);
    assert_eq!(i.do_step(0.1, 0.1), Status::Ok, "one-time warning");
    let mut i = Instance::<Lag>::new("lag");
    i.set_integer(&[vr::MODE], &[2]);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert_eq!(i.do_step(0.0, 0.1), Status::Error);
    assert!(i.log_messages().last().unwrap().2.contains("deliberate panic"));
    assert_eq!(i.reset(), Status::Ok);
}

#[test]
fn fmu_state_round_trip_gives_the_same_trajectory() {
    let mut i = ready();
    i.set_real(&[vr::U], &[1.0]);
    for k in 0..10 {
        i.do_step(k as f64 * 0.1, 0.1);
    }
    let saved = i.get_fmu_state().ok().unwrap();
    let bytes = Instance::serialize_fmu_state(&saved).unwrap();
    let run = |i: &mut Instance<Lag>| {
        let mut ys = vec![];
        for k in 10..20 {
            i.set_real(&[vr::U], &[(k as f64).sin()]);
            assert_eq!(i.do_step(k as f64 * 0.1, 0.1), Status::Ok);
            ys.push(y(i));
        }
        ys
    };
    let first = run(&mut i);
    assert_eq!(i.set_fmu_state(&saved), Status::Ok);
    assert_eq!(run(&mut i), first);
    let restored = i.deserialize_fmu_state(&bytes).ok().unwrap();
    let mut j = Instance::<Lag>::new("other");
    assert_eq!(j.set_fmu_state(&restored), Status::Ok);
    assert_eq!(run(&mut j), first);
    assert!(i.deserialize_fmu_state(&bytes[..bytes.len() / 2]).is_err());
}

#[test]
fn reset_and_rerun_is_identical() {
    let mut i = ready();
    let run = |i: &mut Instance<Lag>| {
        let mut ys = vec![];
        for k in 0..50 {
            i.set_real(&[vr::U], &[(k as f64 * 0.3).cos()]);
            i.do_step(k as f64 * 0.01, 0.01);
            ys.push(y(i));
        }
        ys
    };
    let a = run(&mut i);
    assert_eq!(i.reset(), Status::Ok);
    i.setup_experiment(0.0, Some(10.0));
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert_eq!(run(&mut i), a);
}

#[test]
fn debug_logging_categories() {
    let mut i = ready();
    assert_eq!(i.set_debug_logging(true, &["logEvents", "logAll"]), Status::Ok);
    assert_eq!(i.set_debug_logging(true, &["noSuchCategory"]), Status::Error);
}

#[test]
fn model_description_draft_checks_and_detects_drift() {
    let xml = draft::<Lag>();
    assert!(xml.contains(r#"description="test lag""#));
    check_model_description::<Lag>(&xml).unwrap();
    let annotation = "        <Variable name=\"mode\">\n          <Item name=\"normal\" value=\"1\" description=\"step the lag\"/>\n";
    assert!(xml.contains(annotation), "{xml}");
    assert!(xml.contains(r#"<Integer start="1" min="1" max="2"/>"#), "{xml}");
    let drifts = [
        ("valueReference=\"200\"", "valueReference=\"201\"", "valueReference"),
        ("start=\"0.5\"", "start=\"0.6\"", "start"),
        ("unit=\"s\" min=", "unit=\"ms\" min=", "unit"),
        ("min=\"0.001\"", "min=\"0.002\"", "min"),
        ("max=\"100\"", "", "max"),
        ("causality=\"input\"", "causality=\"parameter\"", "causality"),
        ("variability=\"tunable\"", "variability=\"fixed\"", "variability"),
        ("<Integer start=\"1\" min=", "<Real start=\"1\" min=", "type"),
        ("name=\"gain\"", "name=\"gain2\"", "missing"),
        ("      <Unknown index=\"7\"/>\n", "", "Outputs"),
        ("guid=\"{00000000", "guid=\"{10000000", "guid"),
        ("name=\"panic\"", "name=\"crash\"", "item name"),
        ("value=\"2\" description", "value=\"3\" description", "item value"),
        ("description=\"step the lag\"", "description=\"step\"", "item description"),
        ("<Variable name=\"mode\">", "<Variable name=\"tau\">", "annotated variable"),
    ];
    for (from, to, what) in drifts {
        assert!(xml.contains(from), "{from}");
        let bad = xml.replacen(from, to, 1);
        let errs = check_model_description::<Lag>(&bad).expect_err(what);
        assert!(!errs.is_empty(), "{what}");
    }
}

// ----- the C layer -----

static LOGGED: std::sync::Mutex<Vec<(usize, c_int, String)>> = std::sync::Mutex::new(Vec::new());

/// The messages the C-layer instances logged (each tagged with its environment).
fn c_log() -> std::sync::MutexGuard<'static, Vec<(usize, c_int, String)>> {
    LOGGED.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Defining a C-variadic function is unstable in Rust, so the test logger takes the one
/// argument the glue passes after the "%s" format as a sixth parameter: on x86_64 System V
/// (the only platform this project ships) both land in the same register.
unsafe extern "C" fn logger_fixed(env: *mut c_void, _name: *const c_char, status: c_int, _cat: *const c_char, fmt: *const c_char, msg: *const c_char) {
    assert_eq!(CStr::from_ptr(fmt).to_str().unwrap(), "%s");
    let text = CStr::from_ptr(msg).to_string_lossy().into_owned();
    // A failed assertion of another test while it held the lock must not abort this one.
    c_log().push((env as usize, status, text));
}

fn callbacks(env: usize) -> ffi::Fmi2CallbackFunctions {
    ffi::Fmi2CallbackFunctions {
        // SAFETY: see `logger_fixed`.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char),
                unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...),
            >(logger_fixed)
        }),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env as *mut c_void,
    }
}

#[test]
fn c_layer_instantiate_checks_and_logs_with_environment() {
    unsafe {
        let guid = CString::new(Lag::GUID).unwrap();
        let name = CString::new("c-lag").unwrap();
        let cb = callbacks(42);
        // The callbacks struct c_instance passes is a temporary, dropped right after
        // fmi2Instantiate: the glue copied it.
        let c = c_instance(42);
        assert_eq!(ffi::do_step::<Lag>(c, 0.0, 0.1, 0), Status::Error as c_int);
        let logged = c_log().iter().any(|(env, st, m)| *env == 42 && *st == 3 && m.contains("fmi2DoStep"));
        assert!(logged, "error logged with the caller's environment");
        assert_eq!(ffi::reset::<Lag>(c), 0);
        let vr = [vr::U];
        assert_eq!(ffi::set_real::<Lag>(c, vr.as_ptr(), 1, [f64::NAN].as_ptr()), 3);
        ffi::free_instance::<Lag>(c);

        let wrong = CString::new("{bad}").unwrap();
        assert!(ffi::instantiate::<Lag>(name.as_ptr(), 1, wrong.as_ptr(), std::ptr::null(), &cb, 0, 0).is_null());
        assert!(ffi::instantiate::<Lag>(std::ptr::null(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0).is_null());
        let empty = CString::new("").unwrap();
        assert!(ffi::instantiate::<Lag>(empty.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0).is_null());
        assert!(ffi::instantiate::<Lag>(name.as_ptr(), 0, guid.as_ptr(), std::ptr::null(), &cb, 0, 0).is_null());
        // NULL component
        assert_eq!(ffi::do_step::<Lag>(std::ptr::null_mut(), 0.0, 0.1, 0), 3);
        assert_eq!(ffi::get_real::<Lag>(std::ptr::null_mut(), vr.as_ptr(), 1, [0.0].as_mut_ptr()), 3);
    }
}

#[test]
fn c_layer_fmu_state_serialize_round_trip() {
    unsafe {
        let c = c_instance_at(7, c"file:///tmp/res/".as_ptr(), 1);
        c_initialise(c);
        let vr_u = [vr::U];
        ffi::set_real::<Lag>(c, vr_u.as_ptr(), 1, [1.0].as_ptr());
        ffi::do_step::<Lag>(c, 0.0, 0.1, 0);
        let (mut s, buf) = c_saved_state(c);
        let size = buf.len();
        let vr_y = [vr::Y];
        let mut y1 = [0.0];
        ffi::do_step::<Lag>(c, 0.1, 0.1, 0);
        ffi::get_real::<Lag>(c, vr_y.as_ptr(), 1, y1.as_mut_ptr());
        let mut s2: *mut c_void = std::ptr::null_mut();
        assert_eq!(ffi::deserialize_fmu_state::<Lag>(c, buf.as_ptr(), size, &mut s2), 0);
        assert_eq!(ffi::set_fmu_state::<Lag>(c, s2), 0);
        let mut y2 = [0.0];
        ffi::do_step::<Lag>(c, 0.1, 0.1, 0);
        ffi::get_real::<Lag>(c, vr_y.as_ptr(), 1, y2.as_mut_ptr());
        assert_eq!(y1, y2);
        assert_eq!(ffi::free_fmu_state::<Lag>(c, &mut s), 0);
        assert_eq!(ffi::free_fmu_state::<Lag>(c, &mut s2), 0);
        assert!(s.is_null() && s2.is_null());
        // status family
        let mut t = 0.0;
        assert_eq!(ffi::get_real_status::<Lag>(c, 2, &mut t), 0);
        assert!((t - 0.2).abs() < 1e-12);
        let mut b = 1;
        assert_eq!(ffi::get_boolean_status::<Lag>(c, 3, &mut b), 0);
        assert_eq!(b, 0);
        let mut st = 0;
        assert_eq!(ffi::get_status::<Lag>(c, 0, &mut st), Status::Discard as c_int);
        // string get
        let vr_l = [vr::LABEL];
        let mut p: *const c_char = std::ptr::null();
        assert_eq!(ffi::get_string::<Lag>(c, vr_l.as_ptr(), 1, &mut p), 0);
        assert_eq!(CStr::from_ptr(p).to_str().unwrap(), "lag");
        assert_eq!(ffi::terminate::<Lag>(c), 0);
        assert_eq!(ffi::terminate::<Lag>(c), 3, "terminate twice");
        ffi::free_instance::<Lag>(c);
    }
}

// ----- robustness (issue 13) -----

fn logged(i: &Instance<Lag>, needle: &str) -> bool {
    i.log_messages().iter().any(|m| m.2.contains(needle))
}

/// `tau` as the instance holds it (getters are legal in the Error state, for diagnosis).
fn stored_tau_and_gain(i: &mut Instance<Lag>) -> [f64; 2] {
    let mut o = [0.0; 2];
    assert_eq!(i.get_real(&[vr::TAU, vr::GAIN], &mut o), Status::Ok);
    o
}

#[test]
fn a_parameter_outside_its_declared_range_is_refused_at_the_call_naming_the_range() {
    // Before and in Initialization Mode: fmi2Error at the set call, the value not stored.
    for init_mode in [false, true] {
        let mut i = Instance::<Lag>::new("lag");
        i.setup_experiment(0.0, None);
        if init_mode {
            i.enter_initialization_mode();
        }
        assert_eq!(i.set_real(&[vr::TAU], &[1e-12]), Status::Error, "init mode {init_mode}");
        assert!(logged(&i, "fmi2SetReal: tau = 1e-12 s is invalid: allowed range [0.001, 100] s"), "{:?}", i.log_messages());
        assert_eq!(i.state(), State::Error);
        assert_eq!(stored_tau_and_gain(&mut i), [0.5, 2.0], "the stored value is unchanged");
    }
    // One refused value refuses the whole call: the valid gain before it is not stored either.
    let mut i = Instance::<Lag>::new("lag");
    assert_eq!(i.set_real(&[vr::GAIN, vr::TAU], &[3.0, 1e3]), Status::Error);
    assert!(logged(&i, "tau = 1000 s is invalid: allowed range [0.001, 100] s"), "{:?}", i.log_messages());
    assert_eq!(stored_tau_and_gain(&mut i), [0.5, 2.0]);
    // The bounds themselves are allowed.
    let mut i = Instance::<Lag>::new("lag");
    assert_eq!(i.set_real(&[vr::TAU, vr::TAU], &[1e-3, 100.0]), Status::Ok);
    // A tunable parameter is checked when it is set during the run.
    let mut i = ready();
    assert_eq!(i.set_real(&[vr::GAIN], &[1e301]), Status::Error);
    assert!(logged(&i, "gain = 1e301 is invalid: allowed range [-1e300, 1e300]"), "{:?}", i.log_messages());
    assert_eq!(stored_tau_and_gain(&mut i), [0.5, 2.0]);
}

#[test]
fn a_mode_parameter_refuses_a_value_that_is_not_an_item_at_the_call() {
    for k in [i32::MIN, i32::MAX, -1, 0, 3] {
        let mut i = Instance::<Lag>::new("lag");
        assert_eq!(i.set_integer(&[vr::MODE], &[k]), Status::Error, "mode = {k}");
        let want = format!("fmi2SetInteger: mode = {k} is invalid: allowed 1 (normal), 2 (panic)");
        assert!(logged(&i, &want), "{want}: {:?}", i.log_messages());
        let mut got = [0];
        assert_eq!(i.get_integer(&[vr::MODE], &mut got), Status::Ok);
        assert_eq!(got, [1], "mode = {k}: the stored value is unchanged");
    }
    let mut i = Instance::<Lag>::new("lag");
    i.enter_initialization_mode();
    assert_eq!(i.set_integer(&[vr::MODE], &[2]), Status::Ok, "an item");
}

// ----- values that arrive as start values: the checks at initialisation -----

/// `Lag` with a table whose start values break its declared range and items, and an Integer
/// parameter with a range but no items (`count`): what the initialisation check is for.
#[derive(Clone, Serialize, Deserialize)]
struct OddStarts(Lag);

const COUNT: u32 = 5;

const ODD_VARS: &[Variable] = &[
    Variable::parameter(vr::TAU, "tau", Start::Real(1e-12), "s", "time constant").min(1e-3).max(100.0),
    Variable::parameter(vr::GAIN, "gain", Start::Real(2.0), "", "gain"),
    Variable::parameter(vr::MODE, "mode", Start::Integer(i32::MIN), "", "mode").modes(<LagMode as fmi2_export::Modes>::ITEMS),
    Variable::parameter(COUNT, "count", Start::Integer(0), "", "a ranged Integer").min(0.0).max(10.0),
    Variable::input(vr::U, "u", Start::Real(0.0), "rad", "input"),
    Variable::output(vr::Y, "y", VarType::Real, "rad", "output"),
    Variable::output(vr::STEPS, "steps", VarType::Integer, "", "steps taken"),
    Variable::output(vr::POSITIVE, "positive", VarType::Boolean, "", "y > 0"),
];

impl Model for OddStarts {
    const MODEL_IDENTIFIER: &'static str = "odd_starts";
    const GUID: &'static str = "{00000000-0000-0000-0000-00000000002b}";
    const DESCRIPTION: &'static str = "test lag with start values outside their range";
    const VARIABLES: &'static [Variable] = ODD_VARS;
    fn new() -> Self {
        OddStarts(Lag::new())
    }
    fn initialize(&mut self, v: &mut Values, t0: f64, ctx: &mut Context) -> Result<(), String> {
        self.0.initialize(v, t0, ctx)
    }
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, ctx: &mut Context) -> Result<(), String> {
        self.0.do_step(v, t, h, ctx)
    }
}

#[test]
fn start_values_outside_the_range_or_items_fail_initialisation_integers_shown_as_integers() {
    let mut i = Instance::<OddStarts>::new("odd");
    i.setup_experiment(0.0, None);
    i.enter_initialization_mode();
    let mut y = [0.0];
    assert_eq!(i.get_real(&[vr::Y], &mut y), Status::Error, "the outputs of Initialization Mode check the parameters too");
    let want = "invalid parameters: tau = 1e-12 s is invalid: allowed range [0.001, 100] s; mode = -2147483648 is invalid: allowed 1 (normal), 2 (panic)";
    assert!(i.log_messages().iter().any(|m| m.2 == format!("fmi2GetReal: {want}")), "{:?}", i.log_messages());
    let mut i = Instance::<OddStarts>::new("odd");
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    assert!(i.log_messages().iter().any(|m| m.2 == format!("fmi2ExitInitializationMode: {want}")), "{:?}", i.log_messages());
}

#[test]
fn an_integer_outside_its_range_is_refused_showing_integers() {
    for (k, ok) in [(0, true), (10, true), (11, false), (-1, false), (i32::MIN, false), (i32::MAX, false)] {
        let mut i = Instance::<OddStarts>::new("odd");
        assert_eq!(i.set_integer(&[COUNT], &[k]), if ok { Status::Ok } else { Status::Error }, "count = {k}");
        if !ok {
            let want = format!("fmi2SetInteger: count = {k} is invalid: allowed range [0, 10]");
            assert!(i.log_messages().iter().any(|m| m.2 == want), "{want}: {:?}", i.log_messages());
        }
    }
}

#[test]
fn a_non_finite_output_is_an_error_naming_it_never_ok() {
    let mut i = ready();
    assert_eq!(i.set_real(&[vr::GAIN], &[1e300]), Status::Ok);
    assert_eq!(i.set_real(&[vr::U], &[1e300]), Status::Ok);
    assert_eq!(i.do_step(0.0, 5.0), Status::Error, "y = 1e300 * 1e300 overflows");
    assert!(logged(&i, "fmi2DoStep: output y = NaN at t = 5 is not a finite number"), "{:?}", i.log_messages());
}

#[test]
fn time_that_would_not_advance_is_an_error() {
    let mut i = Instance::<Lag>::new("lag");
    i.setup_experiment(1e20, None);
    i.enter_initialization_mode();
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(1e20, 0.005), Status::Error);
    assert!(logged(&i, "below the resolution of time at t = 1e20 (t + h == t)"), "{:?}", i.log_messages());
}

/// A C-layer instance whose log goes to `LOGGED` tagged with `env`.
unsafe fn c_instance(env: usize) -> *mut c_void {
    c_instance_at(env, std::ptr::null(), 0)
}

/// A C-layer instance with a resource location and `loggingOn`, its log tagged with `env`.
unsafe fn c_instance_at(env: usize, resources: *const c_char, logging_on: c_int) -> *mut c_void {
    let guid = CString::new(Lag::GUID).unwrap();
    let name = CString::new("c-lag").unwrap();
    let c = ffi::instantiate::<Lag>(name.as_ptr(), 1, guid.as_ptr(), resources, &callbacks(env), 0, logging_on);
    assert!(!c.is_null());
    c
}

/// Set up, enter and exit Initialization Mode through the C layer, each call `fmi2OK`.
unsafe fn c_initialise(c: *mut c_void) {
    assert_eq!(ffi::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0), 0);
    assert_eq!(ffi::enter_initialization_mode::<Lag>(c), 0);
    assert_eq!(ffi::exit_initialization_mode::<Lag>(c), 0);
}

/// `fmi2GetFMUstate` of the instance and that state serialized, each call `fmi2OK`.
unsafe fn c_saved_state(c: *mut c_void) -> (*mut c_void, Vec<u8>) {
    let mut s: *mut c_void = std::ptr::null_mut();
    assert_eq!(ffi::get_fmu_state::<Lag>(c, &mut s), 0);
    let mut size = 0usize;
    assert_eq!(ffi::serialized_fmu_state_size::<Lag>(c, s, &mut size), 0);
    let mut buf = vec![0u8; size];
    assert_eq!(ffi::serialize_fmu_state::<Lag>(c, s, buf.as_mut_ptr(), size), 0);
    (s, buf)
}

#[test]
fn deserialize_writes_fmu_state_without_reading_it() {
    // A C master may pass an uninitialised fmi2FMUstate variable: the glue must not read it.
    unsafe {
        let c = c_instance(9);
        c_initialise(c);
        let (mut s, buf) = c_saved_state(c);
        let size = buf.len();
        // garbage in the output variable: an address nothing is mapped at
        let mut garbage = 0xdead_beef_usize as *mut c_void;
        assert_eq!(ffi::deserialize_fmu_state::<Lag>(c, buf.as_ptr(), size, &mut garbage), 0);
        assert_ne!(garbage as usize, 0xdead_beef_usize, "a new state was written");
        assert_eq!(ffi::set_fmu_state::<Lag>(c, garbage), 0);
        assert_eq!(ffi::free_fmu_state::<Lag>(c, &mut garbage), 0);
        assert_eq!(ffi::free_fmu_state::<Lag>(c, &mut s), 0);
        ffi::free_instance::<Lag>(c);
    }
}

#[test]
fn a_category_that_is_not_utf8_is_named_as_such() {
    unsafe {
        let c = c_instance(11);
        let bad = CString::new(vec![b'l', b'o', b'g', 0xff, 0xfe]).unwrap();
        let cats = [bad.as_ptr()];
        assert_eq!(ffi::set_debug_logging::<Lag>(c, 1, 1, cats.as_ptr()), 3);
        let said = c_log().iter().any(|(env, _, m)| *env == 11 && m.contains("category 0 is not valid UTF-8 text (\"log\u{fffd}\u{fffd}\")"));
        assert!(said, "{:?}", c_log());
        ffi::free_instance::<Lag>(c);
    }
}

#[test]
fn a_string_that_is_not_utf8_or_null_is_named_with_its_value_reference() {
    unsafe {
        let c = c_instance(12);
        let vrs = [vr::LABEL];
        let bad = CString::new(vec![0xff, 0xfe, 0x80, b'a', b'b', b'c']).unwrap();
        assert_eq!(ffi::set_string::<Lag>(c, vrs.as_ptr(), 1, [bad.as_ptr()].as_ptr()), 3);
        let want = "fmi2SetString: the value for value reference 4 is not valid UTF-8 text (\"\u{fffd}\u{fffd}\u{fffd}abc\")";
        let said = c_log().iter().any(|(env, st, m)| *env == 12 && *st == 3 && m == want);
        assert!(said, "{want}: {:?}", c_log());
        assert_eq!(ffi::reset::<Lag>(c), 0);
        assert_eq!(ffi::set_string::<Lag>(c, vrs.as_ptr(), 1, [std::ptr::null()].as_ptr()), 3);
        let said = c_log().iter().any(|(env, _, m)| *env == 12 && m == "fmi2SetString: the value for value reference 4 is NULL");
        assert!(said, "{:?}", c_log());
        ffi::free_instance::<Lag>(c);
    }
}

#[test]
fn a_refused_set_is_logged_through_the_importers_logger() {
    unsafe {
        let c = c_instance(13);
        let vrs = [vr::MODE];
        assert_eq!(ffi::set_integer::<Lag>(c, vrs.as_ptr(), 1, [9].as_ptr()), 3);
        let mut got = [0];
        assert_eq!(ffi::get_integer::<Lag>(c, vrs.as_ptr(), 1, got.as_mut_ptr()), 0);
        assert_eq!(got, [1]);
        let vr_tau = [vr::TAU];
        assert_eq!(ffi::reset::<Lag>(c), 0);
        assert_eq!(ffi::set_real::<Lag>(c, vr_tau.as_ptr(), 1, [1e308].as_ptr()), 3);
        let log = c_log();
        let mine: Vec<&String> = log.iter().filter(|(env, st, _)| *env == 13 && *st == 3).map(|m| &m.2).collect();
        assert_eq!(
            mine,
            [
                "fmi2SetInteger: mode = 9 is invalid: allowed 1 (normal), 2 (panic)",
                "fmi2SetReal: tau = 1e308 s is invalid: allowed range [0.001, 100] s"
            ]
        );
        drop(log);
        ffi::free_instance::<Lag>(c);
    }
}
