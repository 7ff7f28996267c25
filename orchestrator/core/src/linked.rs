//! The monolithic path: the project's model crates linked into the master and driven
//! through [`fmi2_export::Instance`] (the same state machine the FMUs export), behind the
//! same [`Slave`] trait as an imported FMU, so the same master code runs both and any
//! difference between the two paths is the C ABI's.

use fmi2_export::{Instance, LogSink, Model, Status};
use fmi2_import::log::{LogLine, SharedLog};
use fmi2_import::slave::check;
use fmi2_import::{DisplayUnit, ModelInfo, Result, Slave, VarInfo};
use std::collections::HashMap;
use std::sync::Arc;

/// A model crate linked directly: [`fmi2_export::Instance`] with its log in a [`LogBuffer`](fmi2_import::LogBuffer).
pub struct Linked<M: Model> {
    inst: Instance<M>,
    log: SharedLog,
    name: String,
}

impl<M: Model> Linked<M> {
    /// A new instance (logging of informational messages off, as for the FMU path).
    pub fn new(name: &str) -> Self {
        let log: SharedLog = Arc::default();
        let sink_log = log.clone();
        let sink = LogSink::Callback(Box::new(move |status: Status, category: &str, message: &str| {
            if let Ok(mut l) = sink_log.lock() {
                l.push(LogLine { status: status as i32, category: category.to_string(), message: message.to_string(), fmi3: false });
            }
        }));
        Linked { inst: Instance::with_sink(name, None, sink, false), log, name: name.to_string() }
    }
    /// The wrapped instance.
    pub fn instance(&self) -> &Instance<M> {
        &self.inst
    }
}

impl<M: Model> Slave for Linked<M> {
    fn instance_name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<Status> {
        let s = self.inst.setup_experiment(start_time, stop_time);
        check(s, &self.name, "fmi2SetupExperiment", None, &self.log)
    }
    fn enter_initialization_mode(&mut self) -> Result<Status> {
        let s = self.inst.enter_initialization_mode();
        check(s, &self.name, "fmi2EnterInitializationMode", None, &self.log)
    }
    fn exit_initialization_mode(&mut self) -> Result<Status> {
        let s = self.inst.exit_initialization_mode();
        check(s, &self.name, "fmi2ExitInitializationMode", None, &self.log)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status> {
        let s = self.inst.set_real(vrs, values);
        check(s, &self.name, "fmi2SetReal", None, &self.log)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status> {
        let s = self.inst.set_integer(vrs, values);
        check(s, &self.name, "fmi2SetInteger", None, &self.log)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status> {
        let s = self.inst.set_boolean(vrs, values);
        check(s, &self.name, "fmi2SetBoolean", None, &self.log)
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status> {
        let s = self.inst.set_string(vrs, values);
        check(s, &self.name, "fmi2SetString", None, &self.log)
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status> {
        let s = self.inst.get_real(vrs, out);
        check(s, &self.name, "fmi2GetReal", None, &self.log)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<Status> {
        let s = self.inst.get_integer(vrs, out);
        check(s, &self.name, "fmi2GetInteger", None, &self.log)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<Status> {
        let s = self.inst.get_boolean(vrs, out);
        check(s, &self.name, "fmi2GetBoolean", None, &self.log)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        let s = self.inst.do_step(t, h);
        if s == Status::Ok {
            return Ok(s);
        }
        check(s, &self.name, "fmi2DoStep", Some(t), &self.log)
    }
    fn get_string(&mut self, vrs: &[u32], out: &mut Vec<String>) -> Result<Status> {
        let s = self.inst.get_string(vrs, out);
        check(s, &self.name, "fmi2GetString", None, &self.log)
    }
    fn terminated(&mut self) -> Result<bool> {
        match self.inst.terminated_status() {
            Ok(b) => Ok(b),
            Err(s) => check(s, &self.name, "fmi2GetBooleanStatus", None, &self.log).map(|_| false),
        }
    }
    fn last_successful_time(&mut self) -> Result<f64> {
        match self.inst.last_successful_time() {
            Ok(t) => Ok(t),
            Err(s) => check(s, &self.name, "fmi2GetRealStatus", None, &self.log).map(|_| f64::NAN),
        }
    }
    fn reset(&mut self) -> Result<Status> {
        let s = self.inst.reset();
        check(s, &self.name, "fmi2Reset", None, &self.log)
    }
    fn terminate(&mut self) -> Result<Status> {
        let s = self.inst.terminate();
        check(s, &self.name, "fmi2Terminate", None, &self.log)
    }
    fn take_log(&mut self) -> Vec<LogLine> {
        self.log.lock().map(|mut l| l.take()).unwrap_or_default()
    }
}

/// A model's variables and units from its Rust variable table, with the project's display
/// units ([`fmi2_export::md::DISPLAY_UNITS`], the same ones the modelDescriptions declare).
pub fn model_info<M: Model>() -> ModelInfo {
    let variables = M::VARIABLES
        .iter()
        .enumerate()
        .map(|(i, v)| VarInfo {
            name: v.name.to_string(),
            vr: v.vr,
            ty: v.ty,
            causality: v.causality,
            variability: v.variability,
            unit: v.unit.to_string(),
            display_unit: v.display_unit.to_string(),
            start: fmi2_export::md::start_text(&v.start),
            description: v.description.to_string(),
            min: v.min.is_finite().then_some(v.min),
            max: v.max.is_finite().then_some(v.max),
            items: v.items.iter().map(|i| (i.name.to_string(), i.value)).collect(),
            initial: v.initial_exact.then(|| "exact".to_string()),
            initial_dependencies: fmi2_export::md::initial_dependencies(M::VARIABLES, i)
                .map(|d| d.iter().map(|&k| M::VARIABLES[k - 1].name.to_string()).collect()),
        })
        .collect();
    let mut units: HashMap<String, Vec<DisplayUnit>> = HashMap::new();
    for v in M::VARIABLES.iter().filter(|v| !v.unit.is_empty()) {
        units.entry(v.unit.to_string()).or_insert_with(|| {
            fmi2_export::md::DISPLAY_UNITS
                .iter()
                .filter(|d| d.0 == v.unit)
                .map(|d| DisplayUnit { name: d.1.to_string(), factor: d.2, offset: 0.0 })
                .collect()
        });
    }
    ModelInfo::new(M::MODEL_IDENTIFIER.to_string(), M::GUID.to_string(), variables, units)
}

/// The project's models by modelIdentifier, for the monolithic path.
pub fn linked_model_info(model_identifier: &str) -> Option<ModelInfo> {
    Some(match model_identifier {
        "fes_bike" => model_info::<fmu_bike::fmu::BikeFmu>(),
        "fes_muscle" => model_info::<fmu_muscle::fmu::MuscleFmu>(),
        "fes_controller" => model_info::<fmu_controller::fmu::ControllerFmu>(),
        _ => return None,
    })
}

/// A linked (monolithic) instance of one of the project's models.
pub fn linked_slave(model_identifier: &str, instance_name: &str) -> Option<Box<dyn Slave>> {
    Some(match model_identifier {
        "fes_bike" => Box::new(Linked::<fmu_bike::fmu::BikeFmu>::new(instance_name)),
        "fes_muscle" => Box::new(Linked::<fmu_muscle::fmu::MuscleFmu>::new(instance_name)),
        "fes_controller" => Box::new(Linked::<fmu_controller::fmu::ControllerFmu>::new(instance_name)),
        _ => return None,
    })
}
