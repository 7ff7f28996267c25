//! Stepping a built [`System`]: the run loop, one communication step (Gauss-Seidel or
//! Jacobi), setting inputs and reading outputs in batches through preallocated buffers.

use super::{Initialization, Rec, Src, System, TimeGrid};
use crate::error::{Error, Result};
use crate::observe::Observer;
use crate::scenario::Algorithm;
use fmi2_import::Status;
use std::sync::atomic::Ordering;
use std::time::Instant;

pub use super::{RunControl, RunStats};

impl System {
    /// Gather and set instance `i`'s inputs, one `fmi2Set*` call per type. String inputs (not
    /// in the thesis's systems) are passed as a `&str` list built per call.
    pub(super) fn apply_inputs(&mut self, i: usize) -> Result<Status> {
        let store = &self.store;
        let tv = &self.table_values;
        let slot = &mut self.slots[i];
        let mut st = Status::Ok;
        if !slot.in_real.vrs.is_empty() {
            for (b, s) in slot.in_real.buf.iter_mut().zip(&slot.in_real.src) {
                *b = match *s {
                    Src::Signal { index, .. } => store.reals[index],
                    Src::Table(j) => tv[j],
                };
            }
            st = st.max(slot.slave.set_real(&slot.in_real.vrs, &slot.in_real.buf)?);
        }
        if !slot.in_int.vrs.is_empty() {
            for (b, s) in slot.in_int.buf.iter_mut().zip(&slot.in_int.src) {
                *b = match *s {
                    Src::Signal { index, .. } => store.ints[index],
                    Src::Table(j) => tv[j].round() as i32,
                };
            }
            st = st.max(slot.slave.set_integer(&slot.in_int.vrs, &slot.in_int.buf)?);
        }
        if !slot.in_bool.vrs.is_empty() {
            for (b, s) in slot.in_bool.buf.iter_mut().zip(&slot.in_bool.src) {
                *b = match *s {
                    Src::Signal { index, .. } => store.bools[index],
                    Src::Table(j) => tv[j] != 0.0,
                };
            }
            st = st.max(slot.slave.set_boolean(&slot.in_bool.vrs, &slot.in_bool.buf)?);
        }
        if !slot.in_string.vrs.is_empty() {
            let texts = &self.table_texts;
            let values: Vec<&str> = slot
                .in_string
                .src
                .iter()
                .map(|s| match *s {
                    Src::Signal { index, .. } => store.strings[index].as_str(),
                    Src::Table(j) => texts[j].as_str(),
                })
                .collect();
            st = st.max(slot.slave.set_string(&slot.in_string.vrs, &values)?);
        }
        Ok(st)
    }

    /// Read instance `i`'s needed values into the store.
    #[inline]
    pub(super) fn fetch_outputs(&mut self, i: usize) -> Result<Status> {
        let slot = &mut self.slots[i];
        let mut st = Status::Ok;
        let o = &slot.out_real;
        if !o.vrs.is_empty() {
            st = st.max(slot.slave.get_real(&o.vrs, &mut self.store.reals[o.base..o.base + o.vrs.len()])?);
        }
        let o = &slot.out_int;
        if !o.vrs.is_empty() {
            st = st.max(slot.slave.get_integer(&o.vrs, &mut self.store.ints[o.base..o.base + o.vrs.len()])?);
        }
        let o = &slot.out_bool;
        if !o.vrs.is_empty() {
            st = st.max(slot.slave.get_boolean(&o.vrs, &mut self.store.bools[o.base..o.base + o.vrs.len()])?);
        }
        let o = &slot.out_string;
        if !o.vrs.is_empty() {
            st = st.max(slot.slave.get_string(&o.vrs, &mut slot.string_buf)?);
            for (dst, src) in self.store.strings[o.base..o.base + o.vrs.len()].iter_mut().zip(&slot.string_buf) {
                if dst != src {
                    dst.clone_from(src);
                }
            }
        }
        Ok(st)
    }

    pub(super) fn fill_row(&mut self) {
        let mut texts = self.row_strings.iter_mut();
        for (r, x) in self.record.iter().zip(self.row.iter_mut()) {
            *x = match *r {
                Rec::Real(k) => self.store.reals[k],
                Rec::Int(k) => self.store.ints[k] as f64,
                Rec::Bool(k) => self.store.bools[k] as i32 as f64,
                Rec::Str(k) => {
                    if let Some(t) = texts.next() {
                        if *t != self.store.strings[k] {
                            t.clone_from(&self.store.strings[k]);
                        }
                    }
                    f64::NAN
                }
            };
        }
    }

    /// Give the current row to the observers.
    fn emit_row(&mut self, observers: &mut [&mut dyn Observer], t: f64) -> Result<()> {
        self.fill_row();
        for o in observers.iter_mut() {
            if !self.row_strings.is_empty() {
                o.texts(&self.row_strings)?;
            }
            o.sample(t, &self.row)?;
        }
        Ok(())
    }

    /// `fmi2DoStep` of instance `i`. A `fmi2Discard` after which the instance reports
    /// `fmi2Terminated` (it asks to end the simulation) is no error: it is kept in
    /// `self.terminating` with the instance's last successful time, and the run ends
    /// after this step.
    #[inline]
    fn do_step(&mut self, i: usize, t: f64, h: f64) -> Result<Status> {
        match self.slots[i].slave.do_step(t, h) {
            Ok(s) => Ok(s),
            Err(e @ fmi2_import::Error::FmuCall { status: Status::Discard, .. }) => {
                let slave = &mut self.slots[i].slave;
                if !slave.terminated().unwrap_or(false) {
                    return Err(e.into());
                }
                let t_end = slave.last_successful_time().ok().filter(|x| x.is_finite()).unwrap_or(t + h);
                if let fmi2_import::Error::FmuCall { log, .. } = &e {
                    for l in &log.0 {
                        self.warning_count += 1;
                        if self.warnings.len() < super::MAX_WARNINGS {
                            self.warnings.push(format!("{}: {l}", self.slots[i].name));
                        }
                    }
                }
                if self.terminating.is_none() {
                    self.terminating = Some((i, t_end));
                }
                Ok(Status::Ok)
            }
            Err(e) => Err(e.into()),
        }
    }

    /// When instance `i` refused its inputs, find a non-finite value among them and blame the
    /// instance that produced it (a cold path: names are looked up here).
    fn blame(&self, i: usize, t: f64, e: Error) -> Error {
        let slot = &self.slots[i];
        for (k, s) in slot.in_real.src.iter().enumerate() {
            let Src::Signal { index, from } = *s else { continue };
            let x = self.store.reals[index];
            if x.is_finite() {
                continue;
            }
            let src = &self.slots[from];
            let vr = src.out_real.vrs[index - src.out_real.base];
            let name_of = |slot: &super::Slot, vr: u32| {
                let v = slot.info.variables.iter().find(|v| v.vr == vr && v.ty == fmi2_import::VarType::Real);
                format!("{}.{}", slot.name, v.map(|v| v.name.as_str()).unwrap_or("?"))
            };
            return Error::NonFinite {
                from: name_of(src, vr),
                producer: src.name.clone(),
                value: x,
                to: name_of(slot, slot.in_real.vrs[k]),
                time: t,
                source: Box::new(e),
            };
        }
        e
    }

    /// One communication step from `t` (Gauss-Seidel or Jacobi). When an instance asks to
    /// end the simulation, Gauss-Seidel stops after it (the instances after it in the order
    /// do not step); Jacobi completes the step of every instance.
    #[inline]
    fn step(&mut self, t: f64, h: f64) -> Result<()> {
        if !self.tables.is_empty() {
            self.eval_tables(t);
        }
        match self.scenario.algorithm {
            Algorithm::GaussSeidel => {
                for k in 0..self.scenario.order.len() {
                    let i = self.scenario.order[k];
                    let mut st = self.apply_inputs(i).map_err(|e| self.blame(i, t, e))?;
                    st = st.max(self.do_step(i, t, h)?);
                    st = st.max(self.fetch_outputs(i)?);
                    if st != Status::Ok {
                        self.note(i, st);
                    }
                    if self.terminating.is_some() {
                        break;
                    }
                }
            }
            Algorithm::Jacobi => {
                for i in 0..self.slots.len() {
                    let st = self.apply_inputs(i).map_err(|e| self.blame(i, t, e))?;
                    if st != Status::Ok {
                        self.note(i, st);
                    }
                }
                for i in 0..self.slots.len() {
                    let st = self.do_step(i, t, h)?;
                    if st != Status::Ok {
                        self.note(i, st);
                    }
                }
                for i in 0..self.slots.len() {
                    let st = self.fetch_outputs(i)?;
                    if st != Status::Ok {
                        self.note(i, st);
                    }
                }
            }
        }
        Ok(())
    }

    /// Time of communication point `k`: `start + k h` ([`TimeGrid::StepCount`], exact
    /// integer bookkeeping, no accumulated rounding) or `(start_ns + k h_ns) / 1e9`
    /// ([`TimeGrid::Nanoseconds`], libcosim's clock).
    #[inline]
    pub fn time_at(&self, k: u64) -> f64 {
        match self.scenario.time_grid {
            TimeGrid::StepCount => self.scenario.start_time + k as f64 * self.scenario.step,
            TimeGrid::Nanoseconds => (self.grid_ns.0 + k as i64 * self.grid_ns.1) as f64 / 1e9,
        }
    }

    /// The communication step size from point `k`: `h`, or on the nanosecond grid
    /// `t_{k+1} - t_k` (as libcosim passes it).
    #[inline]
    fn step_size_at(&self, k: u64) -> f64 {
        match self.scenario.time_grid {
            TimeGrid::StepCount => self.scenario.step,
            TimeGrid::Nanoseconds => self.time_at(k + 1) - self.time_at(k),
        }
    }

    // ----- interactive stepping: a program in the loop (a learning environment) -----

    /// Start interactive stepping at the start time: initialise (unless done since the build
    /// or the last [`System::reset`]); then [`System::advance`] steps, with
    /// [`System::set_external`] and [`System::sample`] between the calls.
    pub fn begin(&mut self) -> Result<()> {
        if !self.initialized {
            self.initialize()?;
        }
        self.cursor = 0;
        self.terminating = None;
        Ok(())
    }

    /// Take up to `n` communication steps from the current point (never past the stop
    /// time, nor past an instance's request to terminate); returns the steps taken. No
    /// observer is called and nothing is allocated.
    pub fn advance(&mut self, n: u64) -> Result<u64> {
        if !self.initialized {
            self.begin()?;
        }
        let mut taken = 0;
        while taken < n && self.cursor < self.scenario.steps && self.terminating.is_none() {
            let k = self.cursor;
            self.step(self.time_at(k), self.step_size_at(k))?;
            self.cursor += 1;
            taken += 1;
        }
        Ok(taken)
    }

    /// Whether interactive stepping reached the stop time or an instance asked to terminate.
    pub fn finished(&self) -> bool {
        self.cursor >= self.scenario.steps || self.terminating.is_some()
    }

    /// The time of the current communication point of interactive stepping.
    pub fn now(&self) -> f64 {
        self.time_at(self.cursor)
    }

    /// The current values of the recorded columns ([`System::columns`]; Integer and Boolean
    /// as numbers, String columns NaN).
    pub fn sample(&mut self) -> &[f64] {
        self.fill_row();
        &self.row
    }

    /// The index of a recorded column by name (`instance.variable`).
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// The index of an external input ([`crate::scenario::Scenario::external`]) by name.
    pub fn external_index(&self, name: &str) -> Option<usize> {
        self.externals.iter().position(|(n, _, _)| n == name)
    }

    /// The external inputs' names, in index order.
    pub fn external_names(&self) -> impl Iterator<Item = &str> {
        self.externals.iter().map(|(n, _, _)| n.as_str())
    }

    /// Set external input `k` for the following steps (an Integer input takes the value
    /// rounded, a Boolean one `value != 0`). A non-finite value is refused.
    pub fn set_external(&mut self, k: usize, value: f64) -> Result<()> {
        let Some(&(ref name, slot, ty)) = self.externals.get(k) else {
            return Err(Error::Tool { what: "external input", message: format!("no external input {k} (the system has {})", self.externals.len()) });
        };
        if !value.is_finite() {
            return Err(Error::Tool { what: "external input", message: format!("{name} = {value}: a value must be finite") });
        }
        if ty == fmi2_import::VarType::Integer && value.round().abs() > i32::MAX as f64 {
            return Err(Error::Tool { what: "external input", message: format!("{name} = {value}: an Integer input takes values within +-{}", i32::MAX) });
        }
        self.table_values[slot] = value;
        Ok(())
    }

    /// Initialise (unless done) and run to the stop time, giving every `record.every`-th
    /// sample (and the one at the start time) to the observers. A failure or interruption
    /// still calls `finish` on every observer, so what was recorded stays on disk.
    pub fn run(&mut self, observers: &mut [&mut dyn Observer], mut control: RunControl) -> Result<RunStats> {
        let wall = Instant::now();
        let mut stats = RunStats::default();
        for o in observers.iter_mut() {
            o.start(&self.columns)?;
        }
        let r = self.run_inner(observers, &mut control, &mut stats);
        let mut fin = Ok(());
        for o in observers.iter_mut() {
            let f = o.finish();
            if fin.is_ok() {
                fin = f;
            }
        }
        stats.wall_time = wall.elapsed();
        stats.warnings = std::mem::take(&mut self.warnings);
        stats.warning_count = std::mem::take(&mut self.warning_count);
        self.last_run = stats.clone();
        r?;
        fin?;
        Ok(stats)
    }

    fn run_inner(
        &mut self,
        observers: &mut [&mut dyn Observer],
        control: &mut RunControl,
        stats: &mut RunStats,
    ) -> Result<()> {
        if !self.initialized {
            self.initialize()?;
        }
        self.terminating = None;
        let n = self.scenario.steps;
        let every = self.scenario.record.every.max(1);
        stats.time = self.time_at(0);
        self.emit_row(observers, stats.time)?;
        stats.samples += 1;
        if self.scenario.initialization == Initialization::ZeroInputs {
            self.store.zero();
        }
        for k in 0..n {
            if k % 1024 == 0 && k > 0 {
                if let Some(p) = control.progress.as_mut() {
                    p(k, n);
                }
                if control.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                    return Err(Error::Interrupted { time: stats.time });
                }
            }
            let t = self.time_at(k);
            self.step(t, self.step_size_at(k))?;
            stats.steps = k + 1;
            stats.time = self.time_at(k + 1);
            if let Some((i, t_end)) = self.terminating {
                // The instance asked to end the simulation: its last row, then terminate.
                stats.time = t_end;
                stats.terminated_by = Some((self.slots[i].name.clone(), t_end));
                self.emit_row(observers, t_end)?;
                stats.samples += 1;
                break;
            }
            if (k + 1) % every == 0 {
                self.emit_row(observers, stats.time)?;
                stats.samples += 1;
            }
        }
        if let Some(p) = control.progress.as_mut() {
            p(stats.steps, n);
        }
        for i in 0..self.slots.len() {
            let st = self.slots[i].slave.terminate()?;
            self.note(i, st);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn integer_step_count_time_does_not_drift() {
        // 20 minutes at 5 ms: t_k = k * h is within one rounding of the exact k/200, where
        // accumulating t += h drifts by orders of magnitude more.
        let h = 0.005;
        let mut acc = 0.0;
        let mut worst: f64 = 0.0;
        for k in 1..=240_000u64 {
            acc += h;
            let t = k as f64 * h;
            let exact = k as f64 / 200.0;
            assert!((t - exact).abs() <= exact * f64::EPSILON, "k={k}");
            worst = worst.max((acc - exact).abs());
        }
        assert_eq!(240_000f64 * h, 1200.0);
        assert!(worst > 1e-10, "accumulation drifts ({worst}), the step count does not");
    }

}
