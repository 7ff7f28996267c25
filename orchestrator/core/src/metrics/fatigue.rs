//! The muscles' fatigue at the end of the run: key `final`, per muscle instance, the values
//! at the last sample of `rf_fitness` and `vs_fitness` (the fitness of rectus femoris and
//! vasti, thesis eq. 4.4) and `force_drop` (the force-drop indicator, thesis eq. 2.6, Table
//! 2.5), keyed `<instance>.<variable>`. Not in [`super::NAMES`]: sweeps and optimisations
//! see them as `final.<instance>.<variable>`.

use super::{Family, Report, Roles, Sample, Signal};
use crate::results::json_number;
use serde_json::{Map, Value};

#[derive(Clone, Debug)]
pub(super) struct Fatigue {
    /// (name `instance.variable`, column) of each value, in column order.
    columns: Vec<(String, usize)>,
    /// The values at the last sample.
    last: Vec<f64>,
}

impl Family for Fatigue {
    const NAMES: &'static [&'static str] = &[];
    const NEEDS: &'static [Signal] = &[Signal::RfFitness, Signal::VsFitness, Signal::ForceDrop];

    fn new(roles: &Roles) -> Self {
        let mut columns: Vec<(String, usize)> =
            Self::NEEDS.iter().flat_map(|&s| roles.columns(s)).map(|&k| (roles.name(k).to_string(), k)).collect();
        columns.sort_by_key(|c| c.1);
        let last = vec![f64::NAN; columns.len()];
        Fatigue { columns, last }
    }

    fn sample(&mut self, s: &Sample) {
        for (x, (_, k)) in self.last.iter_mut().zip(&self.columns) {
            *x = s.values[*k];
        }
    }

    fn report(&self, r: &mut Report) {
        if self.columns.is_empty() {
            return;
        }
        let mut f = Map::new();
        for ((name, _), x) in self.columns.iter().zip(&self.last) {
            f.insert(name.clone(), json_number(*x));
        }
        r.out.insert("final".into(), Value::Object(f));
    }
}

#[cfg(test)]
mod tests {
    use super::super::synthetic::run;

    #[test]
    fn fitness_at_the_last_sample() {
        let m = run(2.0);
        let f = m["final"].as_object().unwrap();
        assert!((f["m1.rf_fitness"].as_f64().unwrap() - 0.9).abs() < 1e-12);
        assert_eq!(f.len(), 1, "{f:?}");
    }
}
