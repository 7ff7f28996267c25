//! Get and set of the four base types: which value references exist and may be set in which
//! state (FMI 2.0 section 4.2.4), the values' checks at the call that sets them (finite; a
//! parameter in its declared range, a mode parameter or an enumeration one of its items),
//! the same checks on the parameters at initialisation (start values), finite outputs after
//! every model call, and the outputs of Initialization Mode.

use super::{panic_text, Instance, State};
use crate::model::Model;
use crate::variables::{Causality, Num, Values, VarType, Variability, Variable};
use fmi2_spec::Status;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Position of each value reference's variable in `M::VARIABLES`, per base type.
#[derive(Clone)]
pub(super) struct VarIndex {
    by_type: [Vec<u32>; 4],
    /// Parameters with a declared `min` or `max`, or items (indices into the table).
    ranged: Vec<usize>,
    /// Real outputs (indices into the table), checked for finite values after every call.
    real_outputs: Vec<usize>,
    /// Every output (indices into the table).
    outputs: Vec<usize>,
}

const NONE: u32 = u32::MAX;

impl VarIndex {
    pub(super) fn new<M: Model>() -> Self {
        let n = M::VARIABLES.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
        let mut by_type = [vec![NONE; n], vec![NONE; n], vec![NONE; n], vec![NONE; n]];
        for (i, v) in M::VARIABLES.iter().enumerate() {
            by_type[v.ty.index()][v.vr as usize] = i as u32;
        }
        let ranged = (0..M::VARIABLES.len())
            .filter(|&i| {
                let v = &M::VARIABLES[i];
                v.causality == Causality::Parameter && (v.min.is_finite() || v.max.is_finite() || !v.items.is_empty())
            })
            .collect();
        let real_outputs = (0..M::VARIABLES.len())
            .filter(|&i| M::VARIABLES[i].causality == Causality::Output && M::VARIABLES[i].ty == VarType::Real)
            .collect();
        let outputs = (0..M::VARIABLES.len()).filter(|&i| M::VARIABLES[i].causality == Causality::Output).collect();
        VarIndex { by_type, ranged, real_outputs, outputs }
    }
    #[inline]
    fn get(&self, ty: VarType, vr: u32) -> Option<usize> {
        match self.by_type[ty.index()].get(vr as usize) {
            Some(&i) if i != NONE => Some(i as usize),
            _ => None,
        }
    }
}

impl<M: Model> Instance<M> {
    /// Getters are legal from Initialization Mode on, in `Error` too (for diagnosis; a failing
    /// getter in another state enters `Error`, as every fmi2Error does).
    fn check_get(&self) -> Result<(), String> {
        self.expect_state(&[State::InitializationMode, State::StepComplete, State::Terminated, State::Error])
    }

    /// The table index of a variable that may be set in the current state, else why not.
    fn settable(&self, ty: VarType, vr: u32) -> Result<usize, String> {
        let i = self
            .index
            .get(ty, vr)
            .ok_or_else(|| format!("unknown value reference {vr} for a {} variable", ty.xml_name()))?;
        let v = &M::VARIABLES[i];
        let ok = match (v.causality, self.state) {
            (Causality::Input, State::Instantiated | State::InitializationMode | State::StepComplete) => true,
            (Causality::Parameter, State::Instantiated | State::InitializationMode) => true,
            (Causality::Parameter, State::StepComplete) => v.variability == Variability::Tunable,
            // FMI 2.0 section 4.2.4: a variable with initial="exact" (a state's start value)
            // can be set until fmi2ExitInitializationMode.
            (_, State::Instantiated | State::InitializationMode) => v.initial_exact,
            _ => false,
        };
        if !ok {
            let why = match v.causality {
                Causality::Parameter => "a fixed parameter can only be set before fmi2ExitInitializationMode",
                Causality::Input => "inputs cannot be set in this state",
                _ if v.initial_exact => "the start value of a state can only be set before fmi2ExitInitializationMode",
                _ => "only parameters, inputs and start values of states (initial=\"exact\") can be set",
            };
            return Err(format!(
                "cannot set '{}' (vr {vr}, causality {}, variability {}) in state {}: {why}",
                v.name,
                v.causality.xml_name(),
                v.variability.xml_name(),
                self.state.name()
            ));
        }
        Ok(i)
    }

    /// Every parameter with a declared range or items has an allowed value (else one message
    /// naming each): `fmi2Set*` refuses such a value at the call, so this catches start values
    /// (and values restored from an FMU state of another build).
    pub(super) fn check_parameter_ranges(&self) -> Result<(), String> {
        let mut errs = Vec::new();
        for &i in &self.index.ranged {
            let v = &M::VARIABLES[i];
            let refusal = match v.ty {
                VarType::Real => v.real_refusal(self.values.real(v.vr)),
                VarType::Integer => v.integer_refusal(self.values.integer(v.vr)),
                _ => None,
            };
            errs.extend(refusal);
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(format!("invalid parameters: {}", errs.join("; ")))
        }
    }

    /// Every Real output is finite after a model call: a value that is not is an error
    /// naming the output, never a silent `fmi2OK`.
    #[inline]
    pub(super) fn check_outputs_finite(&self, t: f64) -> Result<(), String> {
        for &i in &self.index.real_outputs {
            let v = &M::VARIABLES[i];
            let x = self.values.real(v.vr);
            if !x.is_finite() {
                return Err(format!(
                    "output {} = {x} at t = {} is not a finite number (the model's state is no longer valid)",
                    v.name,
                    Num(t)
                ));
            }
        }
        Ok(())
    }

    /// In Initialization Mode, compute the outputs from the parameters and inputs set so far
    /// (FMI 2.0 section 4.2.4: the outputs and InitialUnknowns can be retrieved there), on a
    /// copy of the model, so `fmi2ExitInitializationMode` still starts from the untouched
    /// model; only after a set, so repeated gets cost nothing.
    fn refresh_initial_outputs(&mut self) -> Result<(), String> {
        if self.state != State::InitializationMode || !self.initial_outputs_stale {
            return Ok(());
        }
        self.check_parameter_ranges()?;
        let mut model = self.model.clone();
        let mut values = self.values.clone();
        let mut ctx = self.ctx.clone();
        ctx.take_messages();
        let t0 = self.start_time;
        match catch_unwind(AssertUnwindSafe(|| model.initialize(&mut values, t0, &mut ctx))) {
            Ok(Ok(())) => {}
            Ok(Err(msg)) => return Err(format!("the outputs cannot be computed from the values set so far: {msg}")),
            Err(p) => return Err(format!("internal error in the model: {}", panic_text(&p))),
        }
        for &i in &self.index.outputs {
            let vr = M::VARIABLES[i].vr;
            match M::VARIABLES[i].ty {
                VarType::Real => self.values.set_real(vr, values.real(vr)),
                VarType::Integer => self.values.set_integer(vr, values.integer(vr)),
                VarType::Boolean => self.values.set_boolean(vr, values.boolean(vr)),
                VarType::String => self.values.set_string(vr, values.string(vr)),
            }
        }
        self.check_outputs_finite(t0)?;
        self.initial_outputs_stale = false;
        Ok(())
    }

    fn after_set(&mut self, i: usize) {
        if self.state == State::InitializationMode {
            self.initial_outputs_stale = true;
        }
        if self.state == State::StepComplete && M::VARIABLES[i].causality == Causality::Parameter {
            self.parameters_dirty = true;
        }
    }

    fn check_lengths(n_vr: usize, n_values: usize) -> Result<(), String> {
        if n_vr != n_values {
            return Err(format!("{n_vr} value references but {n_values} values"));
        }
        Ok(())
    }

    /// The frame of every `fmi2Set*`: each value reference must be settable in this state and
    /// each value allowed (`refusal`: why not), all checked before any value is stored, so a
    /// refused call leaves every stored value as it was.
    fn set<T: Copy>(
        &mut self,
        function: &str,
        ty: VarType,
        (vrs, values): (&[u32], &[T]),
        refusal: impl Fn(&Variable, u32, T) -> Option<String>,
        store: impl Fn(&mut Values, u32, T),
    ) -> Status {
        let r = (|| {
            Self::check_lengths(vrs.len(), values.len())?;
            for (&vr, &x) in vrs.iter().zip(values) {
                let i = self.settable(ty, vr)?;
                if let Some(why) = refusal(&M::VARIABLES[i], vr, x) {
                    return Err(why);
                }
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                if let Some(i) = self.index.get(ty, vr) {
                    store(&mut self.values, vr, x);
                    self.after_set(i);
                }
            }
            Ok(Status::Ok)
        })();
        self.finish(function, r)
    }

    /// `fmi2SetReal`: NaN and infinite values are refused, and a parameter outside its
    /// declared `[min, max]`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let refusal = |v: &Variable, vr: u32, x: f64| {
            if !x.is_finite() {
                Some(format!("value {x} for '{}' (vr {vr}) is not a finite number", v.name))
            } else {
                (v.causality == Causality::Parameter).then(|| v.real_refusal(x)).flatten()
            }
        };
        self.set("fmi2SetReal", VarType::Real, (vrs, values), refusal, Values::set_real)
    }

    /// `fmi2SetInteger`: a value that is not an item of an enumeration is refused, and a
    /// parameter's value that is not one of its items (a mode parameter) or outside its
    /// declared `[min, max]`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        let refusal = |v: &Variable, _: u32, k: i32| {
            (v.causality == Causality::Parameter || v.enumeration).then(|| v.integer_refusal(k)).flatten()
        };
        self.set("fmi2SetInteger", VarType::Integer, (vrs, values), refusal, Values::set_integer)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        self.set("fmi2SetBoolean", VarType::Boolean, (vrs, values), |_, _, _| None, Values::set_boolean)
    }

    /// `fmi2SetString`.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Status {
        self.set("fmi2SetString", VarType::String, (vrs, values), |_, _, _| None, |v, vr, x| v.set_string(vr, x))
    }

    fn gettable(&self, ty: VarType, vr: u32) -> Result<(), String> {
        self.index
            .get(ty, vr)
            .map(|_| ())
            .ok_or_else(|| format!("unknown value reference {vr} for a {} variable", ty.xml_name()))
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let r = (|| {
            self.check_get()?;
            self.refresh_initial_outputs()?;
            Self::check_lengths(vrs.len(), out.len())?;
            for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
                self.gettable(VarType::Real, vr)?;
                *o = self.values.real(vr);
            }
            Ok(Status::Ok)
        })();
        self.finish("fmi2GetReal", r)
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        let r = (|| {
            self.check_get()?;
            self.refresh_initial_outputs()?;
            Self::check_lengths(vrs.len(), out.len())?;
            for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
                self.gettable(VarType::Integer, vr)?;
                *o = self.values.integer(vr);
            }
            Ok(Status::Ok)
        })();
        self.finish("fmi2GetInteger", r)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Status {
        let r = (|| {
            self.check_get()?;
            self.refresh_initial_outputs()?;
            Self::check_lengths(vrs.len(), out.len())?;
            for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
                self.gettable(VarType::Boolean, vr)?;
                *o = self.values.boolean(vr);
            }
            Ok(Status::Ok)
        })();
        self.finish("fmi2GetBoolean", r)
    }

    /// `fmi2GetString`: the strings stay valid until the instance changes them.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut Vec<String>) -> Status {
        let r = (|| {
            self.check_get()?;
            self.refresh_initial_outputs()?;
            out.clear();
            for &vr in vrs {
                self.gettable(VarType::String, vr)?;
                out.push(self.values.string(vr).to_string());
            }
            Ok(Status::Ok)
        })();
        self.finish("fmi2GetString", r)
    }
}
