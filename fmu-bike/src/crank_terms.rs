//! The crank angle's terms of the plant equation, exact or tabulated.
//!
//! The legs and the crank form a closed chain with one degree of freedom, so every
//! configuration-dependent quantity of the crank's equation of motion (see
//! [`crate::dynamics`]) is a function of the crank angle theta alone for a given geometry and
//! passive model: the joint Jacobians `dphi_j/dtheta`, the crank-referred inertia `I(theta)`
//! and `dI/dtheta` (thesis eq. 5.3), the generalised elastic force `sum_j tau_el,j
//! dphi_j/dtheta` (thesis eq. 4.14 through the chain) and the gravity torque
//! `Q_gravity = -g d(sum m y)/dtheta`. These eight numbers are [`CrankTerms`].
//!
//! The outputs at a communication point need the joint angles and the legs' mass height
//! besides ([`Configuration`]), tabulated the same way.
//!
//! [`CrankTerms::exact`] computes them from the four-bar solution of
//! [`crate::kinematics`] (two `atan2` per leg, square roots, a sine and cosine) and the
//! Edrich exponentials: most of the cost of a Runge-Kutta stage. [`CrankTable`] samples them
//! once, at initialisation, at [`TABLE_NODES`] equally spaced crank angles over one
//! revolution and interpolates each with the quintic through the six nearest nodes
//! (periodic). Its error is at most `h^6 max|f^(6)| / 204` for node spacing `h` (the six-point
//! Lagrange remainder, `max |(t+2)(t+1)t(t-1)(t-2)(t-3)| / 6! = 3.52 / 720` in the middle
//! interval); measured over every node interval at the shipped geometries and the seat
//! sweep's extremes it is below 2e-12 relative to each term's range (tests below; the rounding
//! of the angle after 200 revolutions is part of it), far inside the Runge-Kutta error. With
//! the four-point cubic, 2048 nodes gave 1e-10, and that moved the most sensitive shipped
//! scenario's metrics (ch6.3-moga-thesis, near its stall) by up to 7e-5 relative; with this
//! table every shipped metric stays within 1e-6 of the exact path (test in
//! `orchestrator/core/tests/shipped_results.rs`).
//!
//! FMU parameter `kinematics`: `tabulated` (default) or `exact` (the direct computation in
//! every stage, as before the table).

use crate::kinematics::{Geometry, LegKinematics, Pose};
use crate::passive::PassiveParams;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use std::sync::Arc;

fmi2_export::modes! {
    /// How a Runge-Kutta stage gets the crank angle's terms (FMU parameter `kinematics`).
    #[derive(Serialize, Deserialize)]
    pub enum Kinematics {
        /// the closed-chain solution and the passive moments at every stage
        Exact = 0 => "exact",
        /// interpolated from a table over the revolution built at initialisation (quintic, 1024 nodes)
        Tabulated = 1 => "tabulated",
    }
}

/// Nodes of [`CrankTable`] over one revolution.
pub const TABLE_NODES: usize = 1024;
const _: () = assert!(TABLE_NODES.is_power_of_two());

/// The configuration-dependent terms of the crank's equation of motion at one crank angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CrankTerms {
    /// `dphi_j/dtheta` of right knee, right hip, left knee, left hip flexion.
    pub jac: [f64; 4],
    /// `I(theta)` of legs and crank assembly (kg m^2), without the flywheel.
    pub inertia: f64,
    /// `dI/dtheta` (kg m^2/rad).
    pub inertia_d: f64,
    /// `sum_j tau_el,j dphi_j/dtheta` (N m): the elastic joint moments referred to the crank.
    pub elastic: f64,
    /// `Q_gravity = -g d(sum m y)/dtheta` (N m).
    pub gravity: f64,
}

impl CrankTerms {
    /// The terms from the closed-chain solution at `theta`, with the pose they came from.
    pub fn exact(kin: &LegKinematics, passive: &PassiveParams, gravity: f64, theta: f64) -> (CrankTerms, Pose) {
        let pose = kin.pose(theta);
        let (r, l) = (&pose.right, &pose.left);
        let jac = [r.knee.d, r.hip.d, l.knee.d, l.hip.d];
        let (ekr, ehr) = passive.elastic(r.knee.v, r.hip.v);
        let (ekl, ehl) = passive.elastic(l.knee.v, l.hip.v);
        let elastic = ekr * jac[0] + ehr * jac[1] + ekl * jac[2] + ehl * jac[3];
        let terms = CrankTerms {
            jac,
            inertia: pose.inertia,
            inertia_d: pose.inertia_d,
            elastic,
            gravity: -gravity * pose.mass_height.d,
        };
        (terms, pose)
    }

    #[inline]
    fn to_array(self) -> [f64; 8] {
        let j = self.jac;
        [j[0], j[1], j[2], j[3], self.inertia, self.inertia_d, self.elastic, self.gravity]
    }

    #[inline]
    fn from_array(a: [f64; 8]) -> CrankTerms {
        CrankTerms { jac: [a[0], a[1], a[2], a[3]], inertia: a[4], inertia_d: a[5], elastic: a[6], gravity: a[7] }
    }
}

/// The configuration at one crank angle the outputs report beyond [`CrankTerms`]: the joint
/// angles (the muscles' inputs) and the legs' mass height (the potential energy).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Configuration {
    /// Right knee, right hip, left knee, left hip flexion (rad).
    pub angles: [f64; 4],
    /// `sum m y_com` of both legs (kg m).
    pub mass_height: f64,
}

impl Configuration {
    pub fn of(pose: &Pose) -> Configuration {
        let (r, l) = (&pose.right, &pose.left);
        Configuration { angles: [r.knee.v, r.hip.v, l.knee.v, l.hip.v], mass_height: pose.mass_height.v }
    }

    fn to_array(self) -> [f64; 5] {
        let a = self.angles;
        [a[0], a[1], a[2], a[3], self.mass_height]
    }
}

/// [`CrankTerms`] (for every Runge-Kutta stage) and [`Configuration`] (for the outputs)
/// sampled over one revolution, interpolated by periodic quintics.
#[derive(Clone, Debug, PartialEq)]
pub struct CrankTable {
    /// What it was built from.
    key: TableKey,
    /// Nodes per radian.
    scale: f64,
    /// Node `k` of the revolution at row `k + 2`; rows 0, 1 repeat nodes N - 2, N - 1 and rows
    /// N + 2 ..= N + 4 nodes 0 ..= 2, so the six rows around any interval are contiguous.
    terms: Box<[[f64; 8]]>,
    configuration: Box<[[f64; 5]]>,
}

/// Nodes of each interpolation stencil: the six nearest (quintic Lagrange).
const STENCIL: usize = 6;
/// Nodes of the stencil before the interval `[k, k + 1]` the angle is in.
const BEFORE: usize = STENCIL / 2 - 1;

/// The rows of one table from its nodes 0..N (see [`CrankTable`]'s layout).
fn periodic_rows<const C: usize>(nodes: Vec<[f64; C]>) -> Box<[[f64; C]]> {
    let n = nodes.len();
    let mut rows = Vec::with_capacity(n + STENCIL - 1);
    rows.extend_from_slice(&nodes[n - BEFORE..]);
    rows.extend_from_slice(&nodes);
    rows.extend_from_slice(&nodes[..STENCIL - 1 - BEFORE]);
    rows.into_boxed_slice()
}

/// What a table depends on, bit for bit: the geometry, the passive model (its elastic
/// moments; the damping is applied per stage, not tabulated) and gravity.
type TableKey = [u64; 11];

fn table_key(g: &Geometry, passive: &PassiveParams, gravity: f64) -> TableKey {
    let f = [
        g.body_height,
        g.body_mass,
        g.trunk_recline,
        g.crank_x,
        g.crank_y,
        g.crank_length,
        g.pedal_forward_offset,
        g.crank_assembly_inertia,
        g.min_knee_flexion,
        gravity,
    ];
    let mut k = [0u64; 11];
    for (o, x) in k.iter_mut().zip(f) {
        *o = x.to_bits();
    }
    k[10] = passive.model as u64;
    k
}

impl CrankTable {
    /// The table of this geometry, passive model and gravity: `previous` when it was built
    /// from the same three (the FMU keeps its table over `fmi2Reset`, so a sweep's next run
    /// does not build it again), else a new one. (Not a process-wide cache: statics of a
    /// library an importer unloads are never freed.)
    pub fn reuse_or_build(
        previous: Option<&Arc<CrankTable>>,
        g: &Geometry,
        passive: &PassiveParams,
        gravity: f64,
    ) -> Arc<CrankTable> {
        let key = table_key(g, passive, gravity);
        match previous {
            Some(t) if t.key == key => Arc::clone(t),
            _ => Arc::new(CrankTable::build(&LegKinematics::new(g), passive, gravity, key)),
        }
    }

    /// A new table.
    pub fn new(g: &Geometry, passive: &PassiveParams, gravity: f64) -> CrankTable {
        CrankTable::build(&LegKinematics::new(g), passive, gravity, table_key(g, passive, gravity))
    }

    fn build(kin: &LegKinematics, passive: &PassiveParams, gravity: f64, key: TableKey) -> CrankTable {
        let h = TAU / TABLE_NODES as f64;
        let (terms, configuration): (Vec<[f64; 8]>, Vec<[f64; 5]>) = (0..TABLE_NODES)
            .map(|k| {
                let (t, pose) = CrankTerms::exact(kin, passive, gravity, k as f64 * h);
                (t.to_array(), Configuration::of(&pose).to_array())
            })
            .unzip();
        CrankTable { key, scale: 1.0 / h, terms: periodic_rows(terms), configuration: periodic_rows(configuration) }
    }

    /// The first of the six rows around `theta` = node k + t (`0 <= t < 1`), and the
    /// Lagrange weights of the nodes k - 2 ..= k + 3 at it.
    #[inline]
    fn stencil(&self, theta: f64) -> (usize, [f64; STENCIL]) {
        let u = theta * self.scale;
        // floor(u) without a call to libm's floor (the baseline x86-64 target has no roundsd)
        let whole = u as i64;
        let cell = if whole as f64 > u { whole - 1 } else { whole };
        let t = u - cell as f64;
        // the node index modulo the (power of two) node count, for negative angles too
        // (a non-finite angle gives node 0 and a non-finite result, which the plant reports)
        let k = (cell & (TABLE_NODES as i64 - 1)) as usize;
        // w_j = prod_{m != j} (t - m) / (j - m), m, j in -2..=3: the products of the other
        // five factors from the prefix and suffix products
        let d = [t + 2.0, t + 1.0, t, t - 1.0, t - 2.0, t - 3.0];
        let mut prefix = [1.0; STENCIL];
        let mut suffix = [1.0; STENCIL];
        for j in 1..STENCIL {
            prefix[j] = prefix[j - 1] * d[j - 1];
            suffix[STENCIL - 1 - j] = suffix[STENCIL - j] * d[STENCIL - j];
        }
        const DENOMINATOR: [f64; STENCIL] = [-120.0, 24.0, -12.0, 12.0, -24.0, 120.0];
        let mut w = [0.0; STENCIL];
        for j in 0..STENCIL {
            w[j] = prefix[j] * suffix[j] / DENOMINATOR[j];
        }
        (k, w)
    }

    #[inline]
    fn interpolate<const C: usize>(rows: &[[f64; C]], k: usize, w: &[f64; STENCIL]) -> [f64; C] {
        let r = &rows[k..k + STENCIL];
        let mut out = [0.0; C];
        for (i, o) in out.iter_mut().enumerate() {
            *o = w[0] * r[0][i] + w[1] * r[1][i] + w[2] * r[2][i] + w[3] * r[3][i] + w[4] * r[4][i] + w[5] * r[5][i];
        }
        out
    }

    /// The terms at any crank angle (not wrapped).
    #[inline]
    pub fn at(&self, theta: f64) -> CrankTerms {
        let (k, w) = self.stencil(theta);
        CrankTerms::from_array(Self::interpolate(&self.terms, k, &w))
    }

    /// The configuration at any crank angle (not wrapped).
    pub fn configuration(&self, theta: f64) -> Configuration {
        let (k, w) = self.stencil(theta);
        let c = Self::interpolate(&self.configuration, k, &w);
        Configuration { angles: [c[0], c[1], c[2], c[3]], mass_height: c[4] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::passive::PassiveModel;

    /// Both tables' values side by side: the terms, then the configuration.
    fn channels(t: CrankTerms, c: Configuration) -> [f64; 13] {
        let mut a = [0.0; 13];
        a[..8].copy_from_slice(&t.to_array());
        a[8..].copy_from_slice(&c.to_array());
        a
    }

    /// Largest error of the table over every node interval (5 points inside each), relative
    /// to each channel's range over the revolution.
    fn worst_relative_error(g: &Geometry, passive: &PassiveParams) -> [f64; 13] {
        let kin = LegKinematics::new(g);
        let table = CrankTable::new(g, passive, 9.81);
        let samples: Vec<(f64, [f64; 13])> = (0..TABLE_NODES * 5)
            .map(|i| {
                let th = (i as f64 + 0.37) * TAU / (TABLE_NODES * 5) as f64;
                let (t, pose) = CrankTerms::exact(&kin, passive, 9.81, th);
                (th, channels(t, Configuration::of(&pose)))
            })
            .collect();
        let mut worst = [0.0f64; 13];
        for c in 0..13 {
            let (lo, hi) = samples.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| (lo.min(s.1[c]), hi.max(s.1[c])));
            let range = (hi - lo).max(1e-300);
            for (th, exact) in &samples {
                // also a few revolutions on and back: the table is periodic
                for turns in [0.0, 3.0, -2.0, 200.0] {
                    let th = th + turns * TAU;
                    let got = channels(table.at(th), table.configuration(th));
                    worst[c] = worst[c].max((got[c] - exact[c]).abs() / range);
                }
            }
        }
        worst
    }

    #[test]
    fn the_table_reproduces_the_exact_terms() {
        let edrich = PassiveParams { model: PassiveModel::Edrich, ..PassiveParams::default() };
        let geometries = [
            Geometry::default(),
            // the seat-position sweep's extremes (thesis 5.5.1) and an upright trunk
            Geometry { crank_x: 0.60, crank_y: -0.10, ..Default::default() },
            Geometry { crank_x: 0.75, crank_y: 0.10, ..Default::default() },
            Geometry { trunk_recline: 0.0, ..Default::default() },
        ];
        for g in &geometries {
            let worst = worst_relative_error(g, &edrich);
            for (c, w) in worst.iter().enumerate() {
                assert!(*w < 2e-12, "term {c} at {g:?}: relative error {w:e}");
            }
        }
    }

    #[test]
    fn a_table_is_reused_for_the_same_geometry_only() {
        let (g, passive) = (Geometry::default(), PassiveParams::default());
        let a = CrankTable::reuse_or_build(None, &g, &passive, 9.81);
        assert!(Arc::ptr_eq(&a, &CrankTable::reuse_or_build(Some(&a), &g, &passive, 9.81)));
        assert_eq!(*a, CrankTable::new(&g, &passive, 9.81));
        let g2 = Geometry { crank_x: 0.65, ..g };
        let c = CrankTable::reuse_or_build(Some(&a), &g2, &passive, 9.81);
        assert!(!Arc::ptr_eq(&a, &c) && *c == CrankTable::new(&g2, &passive, 9.81));
        assert!(!Arc::ptr_eq(&a, &CrankTable::reuse_or_build(Some(&a), &g, &passive, 0.0)));
        // the damping is not in the table
        let damped = PassiveParams { knee_damping: 3.0, ..passive };
        assert!(Arc::ptr_eq(&a, &CrankTable::reuse_or_build(Some(&a), &g, &damped, 9.81)));
        let none = PassiveParams { model: PassiveModel::None, ..passive };
        assert!(!Arc::ptr_eq(&a, &CrankTable::reuse_or_build(Some(&a), &g, &none, 9.81)));
    }

    #[test]
    fn a_node_gives_the_exact_value() {
        let kin = LegKinematics::new(&Geometry::default());
        let passive = PassiveParams::default();
        let table = CrankTable::new(&Geometry::default(), &passive, 9.81);
        for k in [0usize, 1, TABLE_NODES / 2, TABLE_NODES - 1] {
            let th = k as f64 * TAU / TABLE_NODES as f64;
            let (exact, pose) = CrankTerms::exact(&kin, &passive, 9.81, th);
            let got = channels(table.at(th), table.configuration(th));
            for (a, b) in got.iter().zip(channels(exact, Configuration::of(&pose))) {
                assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "node {k}: {a} vs {b}");
            }
        }
    }
}
