//! Rasters of the field: depth, speed and pressure on a grid of cells at one time, and the peak
//! maps (each cell's maximum over the whole run, as the flow codes' `pft`, `pfv`, `ppr`).
//!
//! The raster frame: `X` down-slope, `Y` across, in metres on the inclined plane; the release
//! centre is at `(x0, y0)` of that frame (0, 0 unless a flow code's raster asks otherwise). Cells
//! are stored row by row from the top row (largest `Y`), as ESRI ASCII grids hold them; a cell's
//! value is the field at its centre.
//!
//! A peak-map cell is a point history ([`super::history`]): its maximum is located on the dense
//! output, not taken over a time sample. Rows are shared among the cores with `std::thread::scope`
//! (the cells are independent and a row's cost is even, so no work-stealing pool is needed).

use super::history::{Scan, Work};
use super::{FieldError, Snapshot, Units};

/// Most cells a raster may have (about 240 MB for the three peak maps).
pub const MAX_CELLS: usize = 10_000_000;

/// A raster's geometry: `ncols × nrows` square cells of side `cell` [m], lower-left corner at
/// `(xll, yll)` in the raster frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub ncols: usize,
    pub nrows: usize,
    pub xll: f64,
    pub yll: f64,
    pub cell: f64,
}

/// The raster's down-slope axis: distance on the inclined plane, or its horizontal projection
/// (the map frame of the flow codes and GIS), `X = x cos ζ`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Projection {
    #[default]
    Plane,
    Horizontal,
}

/// How a raster measures the depth: normal to the bed (the model's `h`), or vertically,
/// `h / cos ζ`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Thickness {
    #[default]
    Normal,
    Vertical,
}

/// The raster frame of a run: where the release centre lies in it [m], whether its down-slope
/// axis is on the plane or projected onto the horizontal, and how its depth is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub x0: f64,
    pub y0: f64,
    pub projection: Projection,
    pub thickness: Thickness,
    /// Raster `X` per metre down the plane: 1, or cos ζ projected.
    x_scale: f64,
    /// Raster depth per metre of depth normal to the bed: 1, or 1/cos ζ measured vertically.
    depth_scale: f64,
}

impl Default for Frame {
    fn default() -> Self {
        Frame::plane(0.0, 0.0)
    }
}

impl Frame {
    /// Coordinates on the plane, depth normal to the bed, the release centre at `(x0, y0)`.
    pub fn plane(x0: f64, y0: f64) -> Frame {
        Frame::new(x0, y0, Projection::Plane, Thickness::Normal, 0.0)
    }

    /// The frame of a run on a slope of `slope` [rad].
    pub fn new(x0: f64, y0: f64, projection: Projection, thickness: Thickness, slope: f64) -> Frame {
        let cos = slope.cos();
        let x_scale = if projection == Projection::Horizontal { cos } else { 1.0 };
        let depth_scale = if thickness == Thickness::Vertical { 1.0 / cos } else { 1.0 };
        Frame { x0, y0, projection, thickness, x_scale, depth_scale }
    }

    /// The raster `X` [m] of a point `x` metres down the plane from the release centre.
    #[inline]
    pub fn x_raster(&self, x_m: f64) -> f64 {
        self.x0 + self.x_scale * x_m
    }

    /// Metres down the plane from the release centre of the raster's `X` [m].
    #[inline]
    pub fn x_on_plane(&self, x_raster: f64) -> f64 {
        (x_raster - self.x0) / self.x_scale
    }

    /// The frame's down-slope distance from the release centre of `x_m` metres down the plane.
    #[inline]
    pub fn along(&self, x_m: f64) -> f64 {
        self.x_scale * x_m
    }

    /// Metres down the plane of the frame's down-slope distance `d` from the release centre.
    #[inline]
    pub fn plane_of(&self, d: f64) -> f64 {
        d / self.x_scale
    }

    /// The raster's depth [m] of a depth normal to the bed [m].
    #[inline]
    pub fn depth(&self, normal_m: f64) -> f64 {
        self.depth_scale * normal_m
    }

    /// The depth normal to the bed [m] of the raster's depth [m].
    #[inline]
    pub fn normal_depth(&self, raster_m: f64) -> f64 {
        raster_m / self.depth_scale
    }

    /// What a raster cell's area and depth sum to relative to the pile's volume: the volume is
    /// `Σ depth × cell area × volume_factor()`. On the plane with the depth normal to the bed it
    /// is 1; each of the projection (area × 1/cos ζ) and the vertical depth (× cos ζ) brings its
    /// factor, so the horizontal frame with vertical thickness is 1 again.
    pub fn volume_factor(&self) -> f64 {
        1.0 / (self.x_scale * self.depth_scale)
    }
}

/// An extent `[xmin, xmax] × [ymin, ymax]` in the raster frame [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extent {
    pub xmin: f64,
    pub xmax: f64,
    pub ymin: f64,
    pub ymax: f64,
}

/// `x0 + (i − ½)·cell`, the lower edge of cell `i` of the lattice of cells centred on
/// `x0 + k·cell`. When `x0` and `cell` are short decimals the edge is one too, and it is returned
/// as the double nearest to that decimal (`-1.775`, not the `-1.7750000000000001` the
/// floating-point product gives for `i = −35`, `cell = 0.05`), so that a raster's header shows
/// it as a person would write it; the two differ by an ulp.
fn lattice_corner(x0: f64, i: f64, cell: f64) -> f64 {
    let edge = x0 + (i - 0.5) * cell;
    let decimals = |v: f64| format!("{}", v.abs()).split_once('.').map_or(0, |(_, f)| f.len());
    let d = decimals(x0).max(decimals(cell) + 1);
    if d > 15 {
        return edge;
    }
    match format!("{edge:.d$}").parse::<f64>() {
        Ok(r) if (r - edge).abs() <= 1e-9 * cell => r,
        _ => edge,
    }
}

impl Grid {
    /// A grid, refused when a number is not finite, the cell not positive, or the cells more
    /// than [`MAX_CELLS`] (the error names the cell size that would fit).
    pub fn new(ncols: usize, nrows: usize, xll: f64, yll: f64, cell: f64) -> Result<Grid, FieldError> {
        if !(xll.is_finite() && yll.is_finite()) {
            return Err(FieldError::Bad(format!("the raster's corner ({xll}, {yll}) is not finite")));
        }
        if !(cell.is_finite() && cell > 0.0) {
            return Err(FieldError::Bad(format!("the cell size {cell} m is not a positive length")));
        }
        if ncols == 0 || nrows == 0 {
            return Err(FieldError::Bad(format!("a raster of {ncols} x {nrows} cells has no cell")));
        }
        check_cells(ncols as f64, nrows as f64, ncols as f64 * cell, nrows as f64 * cell)?;
        Ok(Grid { ncols, nrows, xll, yll, cell })
    }

    /// The grid of cells of side `cell` covering `extent`, with cell centres on the lattice
    /// `x0 + i·cell`, `y0 + j·cell`: the release centre is the centre of a cell.
    pub fn covering(extent: &Extent, cell: f64, frame: &Frame) -> Result<Grid, FieldError> {
        let Extent { xmin, xmax, ymin, ymax } = *extent;
        if !(xmin.is_finite() && xmax.is_finite() && ymin.is_finite() && ymax.is_finite()) {
            return Err(FieldError::Bad(format!("the extent {xmin},{xmax},{ymin},{ymax} is not finite")));
        }
        if !(xmin < xmax && ymin < ymax) {
            return Err(FieldError::Bad(format!(
                "the extent {xmin},{xmax},{ymin},{ymax} is empty: give XMIN < XMAX and YMIN < YMAX"
            )));
        }
        let (width, height) = (xmax - xmin, ymax - ymin);
        if !(width.is_finite() && height.is_finite()) {
            return Err(FieldError::Bad(format!(
                "the extent {xmin},{xmax},{ymin},{ymax} is too large: its width or height exceeds the largest \
                 number ({} m)",
                f64::MAX
            )));
        }
        if !(cell.is_finite() && cell > 0.0) {
            return Err(FieldError::Bad(format!("the cell size {cell} m is not a positive length")));
        }
        let (i0, i1) = (((xmin - frame.x0) / cell).floor(), ((xmax - frame.x0) / cell).ceil());
        let (j0, j1) = (((ymin - frame.y0) / cell).floor(), ((ymax - frame.y0) / cell).ceil());
        let (ncols, nrows) = (i1 - i0 + 1.0, j1 - j0 + 1.0);
        check_cells(ncols, nrows, width, height)?;
        Grid::new(
            ncols as usize,
            nrows as usize,
            lattice_corner(frame.x0, i0, cell),
            lattice_corner(frame.y0, j0, cell),
            cell,
        )
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.ncols * self.nrows
    }

    /// Whether the grid has no cell (never, for a grid made by [`Grid::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `X` of the centres of column `i`.
    pub fn x_centre(&self, i: usize) -> f64 {
        self.xll + (i as f64 + 0.5) * self.cell
    }

    /// `Y` of the centres of row `r` (row 0 is the top, largest `Y`).
    pub fn y_centre(&self, r: usize) -> f64 {
        self.yll + ((self.nrows - 1 - r) as f64 + 0.5) * self.cell
    }
}

/// Refuses more than [`MAX_CELLS`] cells (`ncols × nrows`, either possibly infinite) over an area
/// `width × height` [m], naming the cell size that would fit.
fn check_cells(ncols: f64, nrows: f64, width: f64, height: f64) -> Result<(), FieldError> {
    if ncols * nrows <= MAX_CELLS as f64 {
        return Ok(());
    }
    // The area stays; the cell that fits is the side of the area per allowed cell (taken as a
    // product of square roots, which does not overflow), rounded up to three significant digits,
    // with one more cell per axis for the snapping.
    let mut fit = width.sqrt() * height.sqrt() / (MAX_CELLS as f64).sqrt();
    if fit.is_finite() && fit > 0.0 {
        let p = 10f64.powf(fit.log10().floor() - 2.0);
        fit = (fit / p).ceil() * p;
        while (width / fit + 1.0) * (height / fit + 1.0) > MAX_CELLS as f64 {
            fit += p;
        }
    }
    Err(FieldError::TooManyCells { ncols, nrows, cell_that_fits: fit })
}

/// The area the pile covers over the run, in the raster frame [m], padded by 2 % of the pile's
/// largest semi-axes (the sampled footprints, which the margin moves little beyond between
/// samples).
pub fn footprint_extent(scan: &Scan, units: &Units, frame: &Frame) -> Extent {
    let (mut xmin, mut xmax, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    let (mut gmax, mut fmax) = (0.0f64, 0.0f64);
    for s in scan.snapshots() {
        xmin = xmin.min(s.xc() - s.g());
        xmax = xmax.max(s.xc() + s.g());
        ymax = ymax.max(s.f());
        gmax = gmax.max(s.g());
        fmax = fmax.max(s.f());
    }
    let (px, py) = (0.02 * gmax, 0.02 * fmax);
    Extent {
        xmin: frame.x_raster(units.x_m(xmin - px)),
        xmax: frame.x_raster(units.x_m(xmax + px)),
        ymin: frame.y0 - units.y_m(ymax + py),
        ymax: frame.y0 + units.y_m(ymax + py),
    }
}

/// A cell size of 1, 2 or 5 times a power of ten giving at most `cells` cells along the
/// longer side of `extent`.
pub fn auto_cell(extent: &Extent, cells: f64) -> f64 {
    let side = (extent.xmax - extent.xmin).max(extent.ymax - extent.ymin) / cells;
    let p = 10f64.powf(side.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * p).find(|c| *c >= side).unwrap_or(10.0 * p)
}

/// Depth [m], speed [m/s] and pressure [Pa] on a grid, row by row from the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Maps {
    pub grid: Grid,
    pub depth: Vec<f64>,
    pub speed: Vec<f64>,
    pub pressure: Vec<f64>,
}

/// Runs `cell(x, y) -> (depth, speed², …)` for every cell, rows shared among the cores.
fn per_cell<W: Default>(
    grid: &Grid,
    frame: &Frame,
    units: &Units,
    cell: &(impl Fn(f64, f64, &mut W) -> (f64, f64) + Sync),
) -> Maps {
    let n = grid.len();
    let (mut depth, mut speed_sq) = (vec![0.0; n], vec![0.0; n]);
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get()).min(grid.nrows);
    // Row r (its index, depth and squared-speed cells) goes to thread r mod threads.
    type Row<'a> = (usize, &'a mut [f64], &'a mut [f64]);
    let mut rows: Vec<Vec<Row>> = (0..threads).map(|_| Vec::new()).collect();
    for (r, (d, s)) in depth.chunks_mut(grid.ncols).zip(speed_sq.chunks_mut(grid.ncols)).enumerate() {
        rows[r % threads].push((r, d, s));
    }
    std::thread::scope(|scope| {
        for mine in rows {
            scope.spawn(move || {
                let mut work = W::default();
                for (r, d, s) in mine {
                    let y = units.y_of_m(grid.y_centre(r) - frame.y0);
                    for i in 0..grid.ncols {
                        let x = units.x_of_m(frame.x_on_plane(grid.x_centre(i)));
                        (d[i], s[i]) = cell(x, y, &mut work);
                    }
                }
            });
        }
    });
    let depth_m = depth.iter().map(|&h| frame.depth(units.depth_m(h))).collect();
    let speed = speed_sq.iter().map(|&s| units.speed_m_per_s(s)).collect();
    let pressure = speed_sq.iter().map(|&s| units.pressure_pa(s)).collect();
    Maps { grid: *grid, depth: depth_m, speed, pressure }
}

/// The field at one time on `grid`.
pub fn snapshot_maps(snap: &Snapshot, grid: &Grid, frame: &Frame, units: &Units) -> Maps {
    let eps_xy = units.eps_xy();
    per_cell::<()>(grid, frame, units, &|x, y, _| {
        let f = snap.at(x, y);
        (f.h, f.u * f.u + (eps_xy * f.v) * (eps_xy * f.v))
    })
}

/// The peak maps: each cell's maximum over the run of depth, speed and pressure (the pressure's
/// maximum is at the speed's), located on the dense output.
pub fn peak_maps(scan: &Scan, grid: &Grid, frame: &Frame, units: &Units) -> Maps {
    per_cell::<Work>(grid, frame, units, &|x, y, work| {
        let h = scan.analyse(x, y, work);
        (h.depth.map_or(0.0, |p| p.value), h.speed_sq.map_or(0.0, |p| p.value))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_release_centre_is_a_cell_centre_of_a_covering_grid() {
        let frame = Frame::plane(1000.0, -50.0);
        let ext = Extent { xmin: 890.0, xmax: 1333.0, ymin: -160.0, ymax: 61.0 };
        let g = Grid::covering(&ext, 5.0, &frame).unwrap();
        let i = ((frame.x0 - g.xll) / g.cell - 0.5).round() as usize;
        assert_eq!(g.x_centre(i), 1000.0);
        let r = (0..g.nrows).find(|&r| g.y_centre(r) == -50.0);
        assert!(r.is_some(), "a row through y0");
        assert!(g.xll <= ext.xmin && g.xll + g.ncols as f64 * g.cell >= ext.xmax);
        assert!(g.yll <= ext.ymin && g.yll + g.nrows as f64 * g.cell >= ext.ymax);
    }

    #[test]
    fn a_raster_of_too_many_cells_is_refused_with_a_cell_size_that_fits() {
        let ext = Extent { xmin: 0.0, xmax: 10000.0, ymin: 0.0, ymax: 10000.0 };
        let e = Grid::covering(&ext, 1.0, &Frame::default()).unwrap_err();
        let FieldError::TooManyCells { cell_that_fits, .. } = e else { panic!("{e:?}") };
        assert!(Grid::covering(&ext, cell_that_fits, &Frame::default()).is_ok(), "{cell_that_fits}");
        assert!(Grid::covering(&ext, cell_that_fits * 0.97, &Frame::default()).is_err());
        assert!(e.to_string().contains("choose a cell size of at least 3.17 m"), "{e}");
    }
}
