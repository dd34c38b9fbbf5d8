//! A flow code's raster against the analytic field: the relative errors
//! `L1 = Σ|r − a| / Σ|a|`, `L2 = sqrt(Σ(r − a)² / Σa²)`, `max = max|r − a| / max|a|` over the cells
//! where the raster has data and either field is non-zero.
//!
//! The sums are taken of values scaled by their largest magnitude (the differences by the
//! largest difference, the analytic values by the largest analytic value), so that no square or
//! sum overflows or underflows on the way: a raster of values near the largest double gets its
//! errors, or the error that they exceed what a double holds, never `inf` or NaN.

use std::fmt;

/// The errors of one comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// The cells compared: with data, and non-zero in the raster or the analytic field.
    pub cells: usize,
    pub l1: f64,
    pub l2: f64,
    pub max: f64,
    /// `max |r − a|`, in the raster's unit.
    pub max_abs_difference: f64,
    /// `max |a|` over the cells compared.
    pub analytic_max: f64,
}

/// Why there are no errors to report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CompareError {
    /// Every cell of the raster is without data.
    NoData,
    /// The analytic field is 0 on every cell with data.
    NoOverlap,
    /// The relative errors exceed the largest double: the raster's values are far out of the
    /// analytic field's scale.
    OutOfScale { max_abs_difference: f64, analytic_max: f64 },
}

impl fmt::Display for CompareError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::model::table::short;
        match self {
            CompareError::NoData => {
                f.write_str("every cell of the raster is without data (NODATA): nothing to compare")
            }
            CompareError::NoOverlap => f.write_str("the analytic field is 0 on every cell with data"),
            CompareError::OutOfScale { max_abs_difference, analytic_max } => write!(
                f,
                "the raster differs from the analytic field by up to {} where the field reaches {}: the relative \
                 errors exceed what a double holds",
                short(*max_abs_difference),
                short(*analytic_max)
            ),
        }
    }
}

impl std::error::Error for CompareError {}

/// The errors of `raster` (`None` where a cell has no data) against `analytic`, cell by cell, and
/// the difference `r − a` per cell (0 where a cell is not compared).
///
/// # Panics
/// When the two have different lengths.
pub fn errors(raster: &[Option<f64>], analytic: &[f64]) -> Result<(Errors, Vec<f64>), CompareError> {
    assert_eq!(raster.len(), analytic.len(), "a raster and its analytic field have one grid");
    let compared = |i: usize| raster[i].filter(|&r| r != 0.0 || analytic[i] != 0.0).map(|r| (r, analytic[i]));
    if raster.iter().all(Option::is_none) {
        return Err(CompareError::NoData);
    }
    let mut diff = vec![0.0; raster.len()];
    let (mut cells, mut dmax, mut amax) = (0usize, 0.0f64, 0.0f64);
    for (i, d) in diff.iter_mut().enumerate() {
        if let Some((r, a)) = compared(i) {
            *d = r - a;
            cells += 1;
            dmax = dmax.max(d.abs());
            amax = amax.max(a.abs());
        }
    }
    if amax == 0.0 {
        return Err(CompareError::NoOverlap);
    }
    let out_of_scale = CompareError::OutOfScale { max_abs_difference: dmax, analytic_max: amax };
    if !dmax.is_finite() {
        return Err(out_of_scale);
    }
    let (mut d1, mut d2, mut a1, mut a2) = (0.0, 0.0, 0.0, 0.0);
    for (i, &d) in diff.iter().enumerate() {
        if let Some((_, a)) = compared(i) {
            let (ds, as_) = (if dmax > 0.0 { d / dmax } else { 0.0 }, a / amax);
            (d1, d2) = (d1 + ds.abs(), d2 + ds * ds);
            (a1, a2) = (a1 + as_.abs(), a2 + as_ * as_);
        }
    }
    let ratio = dmax / amax;
    let e = Errors {
        cells,
        l1: ratio * (d1 / a1),
        l2: ratio * (d2 / a2).sqrt(),
        max: ratio,
        max_abs_difference: dmax,
        analytic_max: amax,
    };
    if [e.l1, e.l2, e.max].iter().all(|v| v.is_finite()) { Ok((e, diff)) } else { Err(out_of_scale) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_errors_are_the_relative_norms_and_survive_values_near_the_largest_double() {
        let analytic = [1.0, 2.0, 0.0, 4.0, 0.0];
        let raster = [Some(1.5), Some(2.0), Some(0.5), None, Some(0.0)];
        let (e, diff) = errors(&raster, &analytic).unwrap();
        // Compared: cells 0, 1, 2 (cell 3 has no data, cell 4 is 0 in both).
        assert_eq!((e.cells, diff), (3, vec![0.5, 0.0, 0.5, 0.0, 0.0]));
        assert!((e.l1 - 1.0 / 3.0).abs() < 1e-15 && (e.l2 - (0.5f64 / 5.0).sqrt()).abs() < 1e-15, "{e:?}");
        assert!((e.max - 0.25).abs() < 1e-15);
        // The same at scales whose squares and sums overflow or underflow.
        for scale in [1e-200, 1e155, 1e300] {
            let a: Vec<f64> = analytic.iter().map(|v| v * scale).collect();
            let r: Vec<Option<f64>> = raster.iter().map(|v| v.map(|v| v * scale)).collect();
            let (s, _) = errors(&r, &a).unwrap();
            for (x, y) in [(s.l1, e.l1), (s.l2, e.l2), (s.max, e.max)] {
                assert!((x - y).abs() < 1e-14, "scale {scale}: {s:?}");
            }
        }
        let huge = [Some(f64::MAX), Some(-f64::MAX), Some(1.0), None, None];
        assert!(matches!(errors(&huge, &[1e-300, 1e-300, 1e-300, 0.0, 0.0]), Err(CompareError::OutOfScale { .. })));
        let (h, _) = errors(&huge, &analytic).unwrap();
        assert!(h.l2.is_finite() && h.max == f64::MAX / 2.0, "{h:?}");
        assert_eq!(errors(&[None, None], &[1.0, 2.0]).unwrap_err(), CompareError::NoData);
        assert_eq!(errors(&[Some(1.0), None], &[0.0, 2.0]).unwrap_err(), CompareError::NoOverlap);
    }
}
