//! Synthetic signals with closed-form metrics, for the families' unit tests: 10 s at 5 ms, the
//! window from 2 s.

use super::{Metrics, Roles, RPM};
use crate::observe::Column;
use fmi2_import::VarType;
use serde_json::{Map, Value};
use std::f64::consts::{PI, TAU};

/// The recorded columns, in the order of the values [`run`] samples: instance `b` is the bike,
/// `c` the controller, `m1` and `m2` muscles (`m1` the first).
const COLUMNS: &[&str] = &[
    "b.crank_speed",
    "c.cadence_error",
    "c.cadence_reference",
    "c.reference_mode",
    "c.right_pulse_width",
    "c.left_pulse_width",
    "b.clutch_engaged",
    "b.clutch_engagements",
    "c.clutch_activation_time",
    "b.flywheel_power",
    "b.muscle_power",
    "m1.metabolic_power",
    "m2.metabolic_power",
    "m1.rf_fitness",
    "c.right_tracking_error",
    "c.left_tracking_error",
    "b.crank_angle_unwrapped",
    "b.crank_inertia",
    "b.crank_acceleration",
    "m1.d_thr",
];

pub fn roles() -> Roles {
    let columns: Vec<Column> = COLUMNS.iter().map(|n| Column { name: n.to_string(), ty: VarType::Real, unit: String::new() }).collect();
    let models: Vec<(String, String)> =
        [("b", "fes_bike"), ("c", "fes_controller"), ("m1", "fes_muscle"), ("m2", "fes_muscle")].iter().map(|(i, m)| (i.to_string(), m.to_string())).collect();
    Roles::from_columns(&columns, &models)
}

pub fn num(m: &Map<String, Value>, k: &str) -> f64 {
    m.get(k).and_then(Value::as_f64).unwrap_or_else(|| panic!("no {k} in {m:?}"))
}

/// The metrics of the synthetic run with the controller's `reference_mode` = `mode`.
pub fn run(mode: f64) -> Map<String, Value> {
    use crate::observe::Observer;
    let mut m = Metrics::new(roles(), 2.0);
    let h = 0.005;
    let w_ref = 35.0 / RPM;
    for k in 0..=2000u64 {
        let t = k as f64 * h;
        // Cadence error: 0.5 sin(2 pi t) rad/s (whole periods in [2, 10)), plus a big error
        // before the window that must not count.
        let e = if t < 2.0 { 100.0 } else { 0.5 * libm::sin(2.0 * PI * t) };
        // Right leg stimulated at 200 us for the first quarter of each second, left at 100 us
        // for the second quarter.
        let ph = k % 200;
        let rpw = if ph < 50 { 200.0 } else { 0.0 };
        let lpw = if (50..100).contains(&ph) { 100.0 } else { 0.0 };
        // Clutch engaged for the first 0.1 s of every 0.2 s from 3 s: 5 engagements per second,
        // counted by the bike from 3 s on; activation at 3 s.
        let engaged = k >= 600 && (k - 600) % 40 < 20;
        let count = if k >= 600 { ((k - 600) / 40 + 1) as f64 } else { 0.0 };
        let v = [
            w_ref - e,
            e,
            w_ref,
            mode,
            rpw,
            lpw,
            engaged as i32 as f64,
            count,
            3.0,
            if engaged { -4.0 } else { 7.0 },
            10.0,
            120.0,
            80.0,
            1.0 - 0.01 * t,
            0.2,
            -0.1,
            // one revolution per second
            TAU * t,
            0.15,
            // alpha = 2 sin(2 pi t): I alpha w positive half of the time
            2.0 * libm::sin(2.0 * PI * t),
            150.0,
        ];
        m.sample(t, &v).unwrap();
    }
    m.results()
}

#[test]
fn every_column_is_a_signal() {
    let r = roles();
    for k in 0..COLUMNS.len() {
        assert!(super::SIGNALS.iter().any(|&(s, _, _)| r.columns(s).contains(&k)), "{} is read by no signal", COLUMNS[k]);
    }
}
