//! The switching rules of docs/model.md §6, once, as pure functions of the coefficients, the
//! deformation mode and the state: when a pile starts, which mode an axis takes when its rate
//! reaches 0 (extend, contract or stick), when it leaves stick, when it stops. The simulation
//! locates the switching functions' zeros on its integrator's dense output; the study's peers
//! and the FMU's Model Exchange event indicators call the same functions.
//!
//! Every switching function is oriented to **fall** through zero when its switch fires.

use super::equations::{Axis, Coefficients, Deformation, F, FD, G, GD, State, UC};
use serde::{Deserialize, Serialize};

/// Below this dimensionless speed a decelerating pile counts as stopped (docs/model.md §6.3).
pub const U_STOP: f64 = 1e-9;

/// The switches of docs/model.md §6.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Switch {
    /// The down-slope axis: g' reaching 0, or leaving stick.
    X,
    /// The cross-slope axis: f' reaching 0, or leaving stick.
    Y,
    /// The centre stopping (only when static friction can hold the pile).
    Stop,
}

impl Switch {
    pub const ALL: [Switch; 3] = [Switch::X, Switch::Y, Switch::Stop];
}

/// Whether a pile at rest starts to move: tan ζ > tan δ̄, i.e. `A − C > 0` by more than the
/// rounding of `A` and `C` themselves. `A − C` within rounding of 0 (as for ζ = δ̄ given
/// exactly) means the slope is at the friction threshold, where static friction holds: rest.
pub fn starts(c: &Coefficients) -> bool {
    start_value(c) < 0.0
}

/// The start's switching function: it falls through 0 where [`starts`] turns true (the slope
/// steepening, or the friction falling, past the threshold).
pub fn start_value(c: &Coefficients) -> f64 {
    threshold(c) - c.u1()
}

/// The rear's speed u_c − g' (docs/model.md §7): it falls through 0 when the rear begins to move
/// up-slope, where the similarity solution's assumption u ≥ 0 breaks.
pub fn rear_speed(y: &State) -> f64 {
    y[UC] - y[GD]
}

/// The rounding error bound of `A − C`: A = sin ζ and C = cos ζ tan δ̄ are each a few ulps off.
fn threshold(c: &Coefficients) -> f64 {
    16.0 * f64::EPSILON * c.a.abs().max(c.c.abs())
}

/// The rule of docs/model.md §6 for an axis whose rate is 0: the accelerations with active (`a`)
/// and passive (`p`) pressure decide extend, contract or stick; ties go to active.
pub fn decide(a: f64, p: f64) -> Axis {
    if a >= 0.0 {
        Axis::Extend
    } else if p < 0.0 {
        Axis::Contract
    } else {
        Axis::Stick
    }
}

/// The down-slope accelerations (a, p) at g' = 0 with active and passive pressure.
pub fn x_accel(c: &Coefficients, g: f64, f: f64) -> (f64, f64) {
    (c.gdd_at_rest(Axis::Extend, g, f), c.gdd_at_rest(Axis::Contract, g, f))
}

/// The cross-slope accelerations (a, p) at f' = 0, for the down-slope mode `x`.
pub fn y_accel(c: &Coefficients, x: Axis, g: f64, f: f64) -> (f64, f64) {
    (c.fdd_at_rest(x, Axis::Extend, g, f), c.fdd_at_rest(x, Axis::Contract, g, f))
}

/// The mode after a located switch of an axis in mode `from`. Leaving stick, the crossing says
/// which way (a rose through 0: extend; else p fell through 0: contract), so a tie at the root
/// cannot keep the pile stuck; a rate reaching 0 is decided by [`decide`].
pub fn leave(from: Axis, a: f64, p: f64) -> Axis {
    match from {
        Axis::Stick => {
            if a >= 0.0 {
                Axis::Extend
            } else {
                Axis::Contract
            }
        }
        _ => decide(a, p),
    }
}

/// The modes of a moving pile at state `y` when its right-hand side is chosen afresh (a start
/// with u0 > 0, a changed input): an axis with a non-zero rate goes by its sign, one at rate 0
/// by [`decide`].
pub fn modes(c: &Coefficients, y: &State) -> Deformation {
    let by_sign = |rate: f64| if rate > 0.0 { Axis::Extend } else { Axis::Contract };
    let x = if y[GD] == 0.0 {
        let (a, p) = x_accel(c, y[G], y[F]);
        decide(a, p)
    } else {
        by_sign(y[GD])
    };
    let ym = if y[FD] == 0.0 {
        let (a, p) = y_accel(c, x, y[G], y[F]);
        decide(a, p)
    } else {
        by_sign(y[FD])
    };
    Deformation { x, y: ym }
}

/// Whether switch `sw` can fire at all with these coefficients: the stop only where a pile at
/// rest would stay at rest.
pub fn armed(c: &Coefficients, sw: Switch) -> bool {
    sw != Switch::Stop || !starts(c)
}

/// The switching function of `sw` in mode `m` at state `y`; it falls through 0 when the switch
/// fires. Extend: g'; contract: −g'; stick: min(−a, p), which falls when a rises through 0 or p
/// falls through 0. The stop: u_c − [`U_STOP`].
pub fn value(c: &Coefficients, m: Deformation, sw: Switch, y: &State) -> f64 {
    match sw {
        Switch::Stop => y[UC] - U_STOP,
        Switch::X => match m.x {
            Axis::Extend => y[GD],
            Axis::Contract => -y[GD],
            Axis::Stick => {
                let (a, p) = x_accel(c, y[G], y[F]);
                (-a).min(p)
            }
        },
        Switch::Y => match m.y {
            Axis::Extend => y[FD],
            Axis::Contract => -y[FD],
            Axis::Stick => {
                let (a, p) = y_accel(c, m.x, y[G], y[F]);
                (-a).min(p)
            }
        },
    }
}

/// The gradient of [`value`] with respect to the state at `y`: how an error of the state moves
/// the switching function (and so the switch's time, by the error over [`rate`]).
pub fn gradient(c: &Coefficients, m: Deformation, sw: Switch, y: &State) -> State {
    let unit = |i: usize, sign: f64| State::from_fn(|k, _| if k == i { sign } else { 0.0 });
    let (g, f) = (y[G], y[F]);
    // ∇ of P/(g^i f^j) is −P/(g^i f^j) (i/g, j/f) in (g, f).
    let pressure = |v: f64, i: f64, j: f64, sign: f64| {
        let mut d = State::zeros();
        d[G] = -sign * v * i / g;
        d[F] = -sign * v * j / f;
        d
    };
    match sw {
        Switch::Stop => unit(UC, 1.0),
        Switch::X => match m.x {
            Axis::Extend => unit(GD, 1.0),
            Axis::Contract => unit(GD, -1.0),
            Axis::Stick => {
                let (a, p) = x_accel(c, g, f);
                // a + ΔC/2 and p + ΔC/2 are the pressure terms P/(g² f).
                let half = 0.5 * c.dc;
                if -a <= p { pressure(a + half, 2.0, 1.0, -1.0) } else { pressure(p + half, 2.0, 1.0, 1.0) }
            }
        },
        Switch::Y => match m.y {
            Axis::Extend => unit(FD, 1.0),
            Axis::Contract => unit(FD, -1.0),
            Axis::Stick => {
                let (a, p) = y_accel(c, m.x, g, f);
                if -a <= p { pressure(a, 1.0, 2.0, -1.0) } else { pressure(p, 1.0, 2.0, 1.0) }
            }
        },
    }
}

/// The time derivative of [`value`] at `y`, where `dy` is the right-hand side at `y`: its
/// [`gradient`] times `dy` (taken directly where the gradient is a unit vector).
pub fn rate(c: &Coefficients, m: Deformation, sw: Switch, y: &State, dy: &State) -> f64 {
    match (sw, m.x, m.y) {
        (Switch::Stop, _, _) => dy[UC],
        (Switch::X, Axis::Extend, _) => dy[GD],
        (Switch::X, Axis::Contract, _) => -dy[GD],
        (Switch::Y, _, Axis::Extend) => dy[FD],
        (Switch::Y, _, Axis::Contract) => -dy[FD],
        _ => gradient(c, m, sw, y).dot(dy),
    }
}

/// The switching functions of every switch (`+inf` for one that cannot fire): the event
/// indicators of a Model Exchange importer.
pub fn indicators(c: &Coefficients, m: Deformation, y: &State) -> [f64; 3] {
    Switch::ALL.map(|sw| if armed(c, sw) { value(c, m, sw, y) } else { f64::INFINITY })
}

/// What follows a switch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum After {
    /// The pile moves on in these modes (the same mode again: a rate that touched 0 and turned).
    Moving(Deformation),
    /// The pile stopped: it is deposited with all rates 0.
    Deposit,
}

/// Applies the rule of switch `sw`, located at state `y` in mode `m`: sets to 0 the rate that
/// reached it (all rates for a stop) and says what follows.
pub fn apply(c: &Coefficients, m: Deformation, sw: Switch, y: &mut State) -> After {
    match sw {
        Switch::Stop => {
            y[UC] = 0.0;
            y[GD] = 0.0;
            y[FD] = 0.0;
            After::Deposit
        }
        Switch::X => {
            y[GD] = 0.0;
            let (a, p) = x_accel(c, y[G], y[F]);
            After::Moving(Deformation { x: leave(m.x, a, p), ..m })
        }
        Switch::Y => {
            y[FD] = 0.0;
            let (a, p) = y_accel(c, m.x, y[G], y[F]);
            After::Moving(Deformation { y: leave(m.y, a, p), ..m })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::equations::rhs;
    use crate::model::params::{DimensionlessInputs, Parameters};

    fn coef(zeta: f64, front: f64, rear: f64) -> Coefficients {
        let d = DimensionlessInputs { eps_xy: 0.7, ..DimensionlessInputs::FIG4 };
        Coefficients::new(&Parameters::from_dimensionless(&d.with_degrees(zeta, 35.0, front, rear)).unwrap())
    }

    #[test]
    fn a_slope_at_the_friction_threshold_within_rounding_is_rest_and_just_above_it_moves() {
        for deg in [10.0, 25.0, 30.0, 34.0] {
            let c = coef(deg, deg, deg);
            assert!(!starts(&c), "{deg}: A - C = {:e}", c.u1());
            let c = coef(deg + 1e-9, deg, deg);
            assert!(starts(&c), "{deg} + 1e-9 deg: A - C = {:e}", c.u1());
        }
    }

    #[test]
    fn leaving_stick_follows_the_crossing_and_a_rate_at_zero_follows_the_rule() {
        assert_eq!(leave(Axis::Stick, 0.0, 1.0), Axis::Extend);
        assert_eq!(leave(Axis::Stick, -1e-300, 0.0), Axis::Contract);
        assert_eq!(leave(Axis::Extend, -1.0, 1.0), Axis::Stick);
        assert_eq!(leave(Axis::Contract, -2.0, -1.0), Axis::Contract);
        assert_eq!(decide(0.0, 1.0), Axis::Extend);
    }

    #[test]
    fn rates_and_gradients_are_the_derivatives_of_the_switching_functions() {
        let c = coef(40.0, 35.0, 25.0);
        let y = State::new(0.7, 0.45, 1.6, 0.3, 1.2, -0.05);
        for x in [Axis::Extend, Axis::Contract, Axis::Stick] {
            for ym in [Axis::Extend, Axis::Contract, Axis::Stick] {
                let m = Deformation { x, y: ym };
                let mut y = y;
                if x == Axis::Stick {
                    y[GD] = 0.0;
                }
                if ym == Axis::Stick {
                    y[FD] = 0.0;
                }
                let dy = rhs(&c, m, &y);
                for sw in Switch::ALL {
                    let h = 1e-6;
                    let fd = (value(&c, m, sw, &(y + dy * h)) - value(&c, m, sw, &(y - dy * h))) / (2.0 * h);
                    let r = rate(&c, m, sw, &y, &dy);
                    assert!((r - fd).abs() < 1e-6 * fd.abs().max(1.0), "{m:?} {sw:?}: {r} vs {fd}");
                    let along = gradient(&c, m, sw, &y).dot(&dy);
                    assert!((along - r).abs() <= 1e-14 * r.abs().max(1.0), "{m:?} {sw:?}: {along} vs {r}");
                    for k in 0..6 {
                        let mut e = State::zeros();
                        e[k] = 1e-7 * y[k].abs().max(1e-3);
                        let fd = (value(&c, m, sw, &(y + e)) - value(&c, m, sw, &(y - e))) / (2.0 * e[k]);
                        let d = gradient(&c, m, sw, &y)[k];
                        assert!((d - fd).abs() < 1e-6 * fd.abs().max(1.0), "{m:?} {sw:?} d/dy{k}: {d} vs {fd}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_stop_is_armed_only_where_a_pile_at_rest_stays_at_rest() {
        assert!(!armed(&coef(40.0, 30.0, 30.0), Switch::Stop));
        assert!(armed(&coef(20.0, 30.0, 30.0), Switch::Stop));
        assert_eq!(
            indicators(&coef(40.0, 30.0, 30.0), Deformation { x: Axis::Extend, y: Axis::Extend }, &State::zeros())[2],
            f64::INFINITY
        );
    }

    #[test]
    fn applying_a_switch_zeroes_the_rate_that_reached_zero() {
        let c = coef(40.0, 35.0, 25.0);
        let m = Deformation { x: Axis::Extend, y: Axis::Extend };
        let mut y = State::new(1.0, 0.5, 3.0, 1e-17, 2.0, 0.2);
        let after = apply(&c, m, Switch::X, &mut y);
        assert_eq!(y[GD], 0.0);
        let (a, p) = x_accel(&c, 3.0, 2.0);
        assert_eq!(after, After::Moving(Deformation { x: decide(a, p), y: Axis::Extend }));
        assert_eq!(apply(&c, m, Switch::Stop, &mut y), After::Deposit);
        assert_eq!((y[UC], y[GD], y[FD]), (0.0, 0.0, 0.0));
    }
}
