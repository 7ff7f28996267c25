//! The thesis's inertia measurement (eq. 5.3, ch. 5.2) reproduced through the FMU's inputs:
//! gravity off, crank at rest, 0.04 N m on the crank, I = 0.04 / crank acceleration.
//! Compared with `tests/data/crank_inertia_x0.70_y0.00.csv`, the thesis's I(theta) at the crank
//! position (0.70, 0.00) m (thesis Appendix B, Table B.3).

use crate::common::*;
use fmi2_export::{Instance, Status};
use fmu_bike::fmu::{vr, BikeFmu};

fn csv() -> Vec<(f64, f64)> {
    // The thesis's Table B.3 column for (0.70, 0.00), as printed there (see the file's header).
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/crank_inertia_x0.70_y0.00.csv");
    let text = std::fs::read_to_string(path).expect("reference CSV");
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("angle"))
        .map(|l| {
            let mut it = l.split(',');
            (it.next().unwrap().trim().parse().unwrap(), it.next().unwrap().trim().parse().unwrap())
        })
        .collect()
}

/// One measurement: (measured 0.04/|alpha|, FMU crank_inertia output at the start).
fn measure(inst: &mut Instance<BikeFmu>, angle_deg: f64) -> (f64, f64) {
    assert_eq!(inst.reset(), Status::Ok);
    let s = init(
        inst,
        &[
            P::R(vr::gravity, 0.0),
            P::I(vr::passive_model, 0),
            P::B(vr::flywheel_enabled, false),
            P::R(vr::initial_crank_angle, angle_deg.to_radians()),
            P::R(vr::initial_crank_speed, 0.0),
            P::R(vr::load_torque, 0.04),
        ],
    );
    assert_eq!(s, Status::Ok);
    let th0 = real(inst, vr::crank_angle_unwrapped);
    let i_out = real(inst, vr::crank_inertia);
    // short step: the crank hardly moves, so I(theta) is that of the start angle; the bearing
    // friction (regularised, zero at rest) stays far below 0.04 N m
    let h = 1e-4;
    assert_eq!(inst.do_step(0.0, h), Status::Ok);
    let dth = real(inst, vr::crank_angle_unwrapped) - th0;
    let alpha = 2.0 * dth / (h * h);
    (0.04 / alpha.abs(), i_out)
}

#[test]
fn inertia_matches_thesis_table_through_fmu_inputs() {
    let data = csv();
    assert_eq!(data.len(), 360);
    let mut inst = Instance::<BikeFmu>::new("bike");
    let mut meas = Vec::new();
    let mut worst_self: f64 = 0.0;
    for &(deg, _) in &data {
        let (i_meas, i_out) = measure(&mut inst, deg);
        worst_self = worst_self.max((i_out - i_meas).abs() / i_meas);
        meas.push(i_meas);
    }
    let refv: Vec<f64> = data.iter().map(|d| d.1).collect();
    let n = meas.len() as f64;
    let (mx, my) = (meas.iter().sum::<f64>() / n, refv.iter().sum::<f64>() / n);
    let cov: f64 = meas.iter().zip(&refv).map(|(x, y)| (x - mx) * (y - my)).sum();
    let vx: f64 = meas.iter().map(|x| (x - mx).powi(2)).sum();
    let vy: f64 = refv.iter().map(|y| (y - my).powi(2)).sum();
    let corr = cov / (vx * vy).sqrt();
    let rms = (meas.iter().zip(&refv).map(|(x, y)| ((x - y) / y).powi(2)).sum::<f64>() / n).sqrt();
    let (imin, imax) = meas.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    println!(
        "inertia vs thesis: correlation {corr:.4}, RMS relative difference {:.2} %, model range {imin:.4}..{imax:.4} kg m2, \
         FMU output vs measurement worst {:.4} %",
        rms * 100.0,
        worst_self * 100.0
    );
    assert!(corr > 0.99, "correlation {corr}");
    assert!(rms < 0.08, "RMS relative difference {rms}");
    assert!(worst_self < 1e-3, "FMU I(theta) output vs 0.04/alpha: {worst_self}");
}
