//! The checks of a simulation that came from outside (a deserialized FMU state): as strict as
//! those of a set of parameters.

use super::{Model, Motion, Options, Phase, Simulation, series_end};
use crate::model::{Coefficients, F, FD, G, GD, Parameters, Series, UC, XC, centre_closed_form};
use crate::solver::{Integrator, Method, auto};

impl Simulation {
    /// Checks a simulation that came from outside (a deserialized FMU state) as strictly as a set
    /// of parameters: valid parameters and options, the coefficients they give, a finite time and state with positive semi-axes, modes and phase consistent
    /// with each other, and the state equal to what its phase (series, closed form, the
    /// integrator's dense output) gives at its time.
    pub fn check(&self) -> Result<(), String> {
        let fail = |what: &str| Err(format!("inconsistent simulation: {what}"));
        check_settings(&self.params, &self.opts, &self.coef).or_else(|what| fail(&what))?;
        if !(self.t.is_finite() && self.t >= 0.0) || self.horizon.is_nan() {
            return fail("its time is not a finite time >= 0");
        }
        if !(self.y.iter().all(|v| v.is_finite()) && self.y[G] > 0.0 && self.y[F] > 0.0 && self.y[UC] >= 0.0) {
            return fail("its state is not finite with g, f > 0 and u_c >= 0");
        }
        self.validity.conditioning.check().or_else(&fail)?;
        let still_rates = self.y[GD] == 0.0 && self.y[FD] == 0.0;
        match (self.phase, self.motion) {
            (Phase::Still, Motion::Rest | Motion::Deposited) if still_rates && self.y[UC] == 0.0 => Ok(()),
            (Phase::Series { series, t0, t_handover, then }, Motion::Moving) => {
                let again = series_of_start(&self.coef, &self.opts, &series);
                let span =
                    t0.is_finite() && t_handover > 0.0 && t_handover <= 0.5 && (t0..=t0 + t_handover).contains(&self.t);
                let end = again.map(|s| series_end(&self.coef, &s, self.opts.tol));
                if again != Some(series)
                    || end != Some((t_handover, then))
                    || !span
                    || series.mode != self.deform
                    || series.eval(self.t - t0) != self.y
                {
                    return fail("its early-time series does not give its state");
                }
                Ok(())
            }
            (Phase::ClosedForm { t0, x0, u0 }, Motion::Moving) if self.opts.model == Model::Rigid => {
                let ok = t0.is_finite() && t0 <= self.t && x0.is_finite() && u0.is_finite() && u0 >= 0.0;
                let (x, u) = centre_closed_form(self.coef.u1(), self.coef.drag, x0, u0, self.t - t0);
                let near = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0);
                if !ok || !near(x, self.y[XC]) || !near(u, self.y[UC]) {
                    return fail("its closed form does not give its state");
                }
                Ok(())
            }
            (Phase::Integrating, Motion::Moving) if self.opts.model == Model::Spreading => self.check_integrator(),
            _ => fail("its phase and motion do not go together"),
        }
    }

    /// The integrator's part of [`Simulation::check`].
    fn check_integrator(&self) -> Result<(), String> {
        let integ = &self.integ;
        let (t0, t1, h) = (integ.t_prev(), integ.t(), integ.h_next());
        let fail = |what: &str| Err(format!("inconsistent simulation: {what}"));
        if !(t0.is_finite() && t1.is_finite() && t0 <= t1 && h.is_finite() && h > 0.0) {
            return fail("its integrator's step is not finite");
        }
        // `auto`'s explicit method follows the problem where the integration last restarted:
        // DOPRI5, or DOP853 where its tolerance lets any problem take it.
        let of_options = match (self.opts.method, integ) {
            (Method::Auto, Integrator::Dopri5(_)) => true,
            (Method::Auto, Integrator::Dop853(_)) => auto::takes_dop853(self.opts.tol.rtol, auto::Problem::default()),
            (m, _) => {
                std::mem::discriminant(integ)
                    == std::mem::discriminant(&Integrator::new(m, self.opts.tol, auto::Problem::default()))
            }
        };
        if !integ.uses(&self.opts.tol) || !of_options {
            return fail("its integrator is not the one of its options");
        }
        if self.pending.is_some_and(|(te, _)| !(te >= self.t && te <= t1))
            || self.pending_rear.is_some_and(|tr| !(tr >= t0 && tr <= t1))
        {
            return fail("a pending event lies outside the integrator's last step");
        }
        let at_t = if self.t >= t1 {
            *integ.y()
        } else if self.t >= t0 {
            integ.dense(self.t)
        } else {
            return fail("its time lies before the integrator's last step");
        };
        if at_t != self.y || !integ.f().iter().all(|v| v.is_finite()) {
            return fail("its integrator does not give its state");
        }
        Ok(())
    }
}

/// What every run restored from outside is checked for first (a simulation and a continuous
/// view): valid parameters and options (their error), and the coefficients they give (else what
/// is wrong, in words).
pub(crate) fn check_settings(params: &Parameters, opts: &Options, coef: &Coefficients) -> Result<(), String> {
    params.validate().map_err(|e| e.to_string())?;
    opts.validate().map_err(|e| e.to_string())?;
    if *coef != Coefficients::new(params) {
        return Err("the coefficients are not those of its parameters".into());
    }
    Ok(())
}

/// The early-time series that the start of `series` gives (its centre and semi-axes at rest) in a
/// run with options `opts`: the one a restored series must be.
pub(crate) fn series_of_start(coef: &Coefficients, opts: &Options, series: &Series) -> Option<Series> {
    let order = opts.series_order();
    Series::new(coef, series.coefficient(0, XC), series.coefficient(0, G), series.coefficient(0, F), order)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{DimensionlessInputs, ORDERS};

    /// A run of the Fig. 4 pile to `t`, as a restored state would hold it.
    fn at(t: f64) -> Simulation {
        let p = Parameters::from_dimensionless(&DimensionlessInputs::FIG4).unwrap();
        let mut s = Simulation::new(p, Options::default()).unwrap();
        s.advance_to(t).unwrap();
        s
    }

    #[test]
    fn a_simulation_passes_its_checks_at_every_phase_and_a_tampered_one_does_not() {
        for t in [0.0, 0.01, 0.5, 3.0, 20.0] {
            let s = at(t);
            assert_eq!(s.check(), Ok(()), "t = {t}");
            let mut moved = s;
            moved.y[XC] += 1e-3;
            assert!(moved.check().is_err(), "t = {t}: a state its phase does not give");
            let mut collapsed = s;
            collapsed.y[G] = -0.5;
            assert!(collapsed.check().is_err(), "t = {t}: a negative semi-axis");
            let mut later = s;
            later.t = f64::NAN;
            assert!(later.check().is_err(), "t = {t}: a time that is not finite");
        }
    }

    #[test]
    fn a_restored_series_of_another_order_than_its_options_take_is_refused() {
        let s = at(0.01);
        let Phase::Series { t0, t_handover, then, .. } = s.phase else { panic!("not on its series at t = 0.01") };
        for order in ORDERS.into_iter().filter(|&o| o != s.opts.series_order()) {
            // The same start and the state that series gives: only the order differs.
            let other = Series::new(&s.coef, 0.0, 1.0, 1.0, order).unwrap();
            let mut tampered = s;
            tampered.phase = Phase::Series { series: other, t0, t_handover, then };
            tampered.y = other.eval(s.t - t0);
            assert!(tampered.check().is_err(), "a series of order {order}");
        }
    }
}
