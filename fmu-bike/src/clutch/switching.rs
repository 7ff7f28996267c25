//! How the clutch changes between open, locked and slipping during a step of the plant.
//!
//! - A command applies at the start of a communication step ([`Plant::set_clutch_command`]);
//!   the rigid clutch locks or opens there ([`Plant::lock`]: momentum-conserving, the lost
//!   kinetic energy recorded).
//! - With a friction or electromagnetic clutch an internal step is split into intervals
//!   ([`Plant::friction_clutch_step`]): at an armature switch (solved exactly, `coil.rs`), at a
//!   break-away of the locked clutch (constraint torque above the capacity) and where the slip
//!   of a slipping clutch reaches zero (both located by [`crate::events::crossing`]).

use super::{ClutchModel, Coupling, LockJump};
use crate::dynamics::{Inputs, Plant, E_CL, TH, W, WF, W_DRV, X};
use crate::events;

/// Capacity below which the friction clutch counts as open (N m).
const CAP_EPS: f64 = 1e-9;
/// Most intervals an internal step is split into (mode changes); what is left after them is
/// finished in the current mode.
const MAX_INTERVALS: usize = 8;

impl Plant {
    /// Apply a new clutch command at the start of a communication step.
    pub fn set_clutch_command(&mut self, cmd: bool) {
        if !self.p.flywheel.enabled {
            return;
        }
        if cmd && !self.clutch.command {
            self.clutch.commands += 1;
        }
        self.clutch.command = cmd;
        if self.p.clutch.clutch_model == ClutchModel::Rigid {
            if cmd && self.clutch.coupling != Coupling::Locked {
                self.clutch.engagement = 1.0;
                self.clutch.engagements += 1;
                self.lock();
            } else if !cmd {
                self.clutch.engagement = 0.0;
                self.clutch.coupling = Coupling::Open;
            }
        }
    }

    /// Lock crank and flywheel conserving `I w + (I_f/R) w_f` (drive mode: the crank keeps its
    /// prescribed speed and the drive supplies the impulse). Records the loss.
    pub fn lock(&mut self) -> LockJump {
        let rr = self.p.flywheel.gear_ratio;
        let ic = self.terms(self.x[TH]).inertia;
        let (w, wf) = (self.x[W], self.x[WF]);
        let slip = w - rr * wf;
        let (w2, loss) = if self.p.driven() {
            let loss = 0.5 * self.i_fr * slip * slip;
            // drive work = impulse * speed = change of flywheel KE + loss
            self.x[W_DRV] += w * self.i_fr * slip;
            (w, loss)
        } else {
            let w2 = (ic * w + self.i_f / rr * wf) / (ic + self.i_fr);
            (w2, 0.5 * ic * self.i_fr / (ic + self.i_fr) * slip * slip)
        };
        let jump = LockJump {
            crank_inertia: ic,
            referred_flywheel_inertia: self.i_fr,
            crank_speed_before: w,
            flywheel_speed_before: wf,
            crank_speed_after: w2,
            flywheel_speed_after: w2 / rr,
            momentum_before: ic * w + self.i_f / rr * wf,
            momentum_after: ic * w2 + self.i_f / rr * (w2 / rr),
            energy_lost: loss,
        };
        self.x[W] = w2;
        self.x[WF] = w2 / rr;
        self.x[E_CL] += loss;
        self.clutch.coupling = Coupling::Locked;
        self.clutch.last_jump = Some(jump);
        jump
    }

    /// Constraint torque the locked clutch would carry at the current state.
    fn locked_torque(&self, u: &Inputs) -> f64 {
        self.eval(&self.x, Coupling::Locked, 0.0, u).clutch_torque
    }

    /// One internal step of length `h` with a friction or electromagnetic clutch, split at
    /// every armature switch, break-away and slip reversal (at most [`MAX_INTERVALS`]
    /// intervals); counts the friction clutch's engagements at its end.
    pub(crate) fn friction_clutch_step(&mut self, h: f64, u: &Inputs) {
        let mut left = h;
        for _ in 0..MAX_INTERVALS {
            if left <= 0.0 {
                break;
            }
            let e0 = self.clutch.engagement;
            // An armature switch inside the interval ends it there.
            let switch = self.clutch.armature_switch_in(&self.p.clutch, e0).filter(|&t| t < left);
            let span = switch.unwrap_or(left);
            let cap_end = self.capacity(e0, span);
            if self.capacity(e0, 0.0) < CAP_EPS && cap_end < CAP_EPS {
                self.clutch.coupling = Coupling::Open;
            } else if self.clutch.coupling == Coupling::Open {
                let slip = self.x[W] - self.p.flywheel.gear_ratio * self.x[WF];
                self.clutch.coupling = if slip > 0.0 {
                    Coupling::Slipping(1)
                } else if slip < 0.0 {
                    Coupling::Slipping(-1)
                } else {
                    Coupling::Locked
                };
            }
            let used = match self.clutch.coupling {
                Coupling::Open => {
                    if span > 0.0 {
                        let (x, _) = self.rk_step(&self.x, span, Coupling::Open, e0, u, false);
                        self.x = x;
                    }
                    span
                }
                Coupling::Locked => self.advance_locked(span, e0, u),
                Coupling::Slipping(s) => self.advance_slipping(span, e0, s, u),
            };
            self.clutch.engagement = self.engagement_after(e0, used);
            self.time += used;
            left -= used;
            if switch.is_some_and(|t| used >= t) {
                // The armature pulls in (a physical engagement) or drops out (torque gone).
                let c = &mut self.clutch;
                c.armature = !c.armature;
                if c.armature {
                    c.engagements += 1;
                    c.engagement = if c.command { self.p.clutch.clutch_pull_in_current } else { c.engagement };
                } else {
                    c.engagement = self.p.clutch.clutch_drop_out_current;
                    c.coupling = Coupling::Open;
                }
            }
        }
        if left > 0.0 {
            // pathological chattering: finish the interval in the current mode
            let (x, _) = self.rk_step(&self.x, left, self.clutch.coupling, self.clutch.engagement, u, false);
            self.x = x;
            self.clutch.engagement = self.engagement_after(self.clutch.engagement, left);
            self.time += left;
        }
        if self.p.clutch.clutch_model == ClutchModel::Friction {
            let engaged = self.engaged();
            let c = &mut self.clutch;
            if engaged && !c.engaged_before {
                c.engagements += 1;
            }
            c.engaged_before = engaged;
        }
    }

    /// Locked friction clutch: advance up to `h`; on break-away advance to it and switch to
    /// slipping. Returns the time used.
    fn advance_locked(&mut self, h: f64, e0: f64, u: &Inputs) -> f64 {
        let (x, ex) = self.rk_step(&self.x, h, Coupling::Locked, e0, u, true);
        if ex <= 0.0 {
            self.x = x;
            self.clutch.max_capacity_excess = self.clutch.max_capacity_excess.max(ex);
            return h;
        }
        // break-away inside the step: locate it on the sub-step length; advance to the
        // first failing length so the slip starts in the right direction
        let cap0 = self.capacity(e0, 0.0);
        let t0 = self.locked_torque(u);
        let (hi, x_hi) = if t0.abs() <= cap0 {
            let b = events::crossing(h, t0.abs() - cap0, ex, (x, ex), |s| {
                let (xm, exm) = self.rk_step(&self.x, s, Coupling::Locked, e0, u, true);
                (exm, (xm, exm))
            });
            let (xm, exm) = b.p_hi;
            self.clutch.max_capacity_excess = self.clutch.max_capacity_excess.max(exm);
            (b.hi, xm)
        } else {
            (0.0, self.x)
        };
        self.x = x_hi;
        self.x[WF] = self.x[W] / self.p.flywheel.gear_ratio;
        let tq = self.locked_torque(u);
        self.clutch.coupling = Coupling::Slipping(if tq >= 0.0 { 1 } else { -1 });
        hi
    }

    /// Slipping friction clutch: advance up to `h`; if the slip reaches zero, advance to that
    /// instant and lock (or reverse). Returns the time used.
    fn advance_slipping(&mut self, h: f64, e0: f64, sigma: i8, u: &Inputs) -> f64 {
        let rr = self.p.flywheel.gear_ratio;
        let sg = sigma as f64;
        let c = Coupling::Slipping(sigma);
        let (x, _) = self.rk_step(&self.x, h, c, e0, u, false);
        if sg * (x[W] - rr * x[WF]) > 0.0 {
            self.x = x;
            return h;
        }
        // g = -(slip in the slipping direction): <= 0 while slipping, > 0 once past zero
        let g_of = |x: &X| -sg * (x[W] - rr * x[WF]);
        let (g0, g_h) = (g_of(&self.x), g_of(&x));
        let start = self.x;
        // lo: the last length found still slipping the original way (within the tolerance)
        let b = events::crossing(h, g0, g_h, x, |s| {
            let (xm, _) = self.rk_step(&start, s, c, e0, u, false);
            (g_of(&xm), xm)
        });
        let lo = b.lo;
        self.x = b.p_lo.unwrap_or(start);
        // slip is now ~0 on the original side: lock (tiny loss recorded), then check capacity
        let cap = self.capacity(e0, lo);
        self.lock();
        let tq = self.locked_torque(u);
        if tq.abs() > cap {
            self.clutch.coupling = Coupling::Slipping(if tq >= 0.0 { 1 } else { -1 });
        }
        // never return 0 so the caller's loop always progresses
        lo.max(f64::MIN_POSITIVE)
    }
}
