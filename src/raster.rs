//! ESRI ASCII grids (`.asc`), the raster format AvaFrame, QGIS and GDAL read and write:
//!
//! ```text
//! ncols        4
//! nrows        3
//! xllcorner    -105.0      (or xllcenter: the centre of the lower-left cell)
//! yllcorner    -52.5       (or yllcenter)
//! cellsize     2.5
//! NODATA_value -9999       (optional)
//! v v v v                  (nrows lines of ncols values, the top row first)
//! ```
//!
//! Reading checks every header line and the count of values on every row, and says which file,
//! which line and what was expected. The field's rasters ([`crate::field::map`]) know nothing of
//! this format.

use crate::field::map::Grid;
use std::fmt::Write as _;
use std::path::Path;

/// A grid of values, row by row from the top row.
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    pub grid: Grid,
    /// The value marking a cell without data, if the file declares one.
    pub nodata: Option<f64>,
    pub values: Vec<f64>,
}

/// The value written for a cell without data.
pub const NODATA: f64 = -9999.0;

impl Raster {
    /// The value of a cell, `None` where it holds the no-data value.
    pub fn get(&self, i: usize) -> Option<f64> {
        let v = self.values[i];
        if self.nodata == Some(v) { None } else { Some(v) }
    }

    /// The file's text: the header and one line per row, values with 9 significant digits.
    pub fn to_asc(&self) -> String {
        let g = &self.grid;
        let mut s = String::with_capacity(g.len() * 16 + 200);
        let _ = writeln!(s, "ncols        {}", g.ncols);
        let _ = writeln!(s, "nrows        {}", g.nrows);
        let _ = writeln!(s, "xllcorner    {}", g.xll);
        let _ = writeln!(s, "yllcorner    {}", g.yll);
        let _ = writeln!(s, "cellsize     {}", g.cell);
        let _ = writeln!(s, "NODATA_value {}", self.nodata.unwrap_or(NODATA));
        for row in self.values.chunks(g.ncols) {
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    s.push(' ');
                }
                if *v == 0.0 {
                    s.push('0');
                } else {
                    let _ = write!(s, "{v:.8e}");
                }
            }
            s.push('\n');
        }
        s
    }

    /// Writes the raster to `path`.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        std::fs::write(path, self.to_asc()).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }

    /// Reads `path`: a regular file, whose header is read and checked first, so that the file is
    /// read whole only when it is no longer than the values its header declares can take.
    pub fn read(path: &Path) -> Result<Raster, String> {
        let name = path.display().to_string();
        let text = crate::files::read_text_sized(path, "raster (ESRI ASCII grid)", HEADER_BYTES, |head| {
            let head = String::from_utf8_lossy(head);
            let header = Header::parse(&mut lines(&head), &name).map_err(|e| {
                if head.len() as u64 == HEADER_BYTES {
                    format!("{name}: the header does not end within its first {HEADER_BYTES} bytes ({e})")
                } else {
                    e
                }
            })?;
            Ok(HEADER_BYTES + header.grid.len() as u64 * BYTES_PER_VALUE)
        })
        .map_err(|e| e.to_string())?;
        Raster::parse(&text, &name)
    }

    /// Parses the text of a grid; `name` names it in messages. A leading byte-order mark (some
    /// tools write one) is skipped.
    pub fn parse(text: &str, name: &str) -> Result<Raster, String> {
        let mut lines = lines(text);
        let Header { grid, nodata, last_line } = Header::parse(&mut lines, name)?;
        let (ncols, nrows) = (grid.ncols, grid.nrows);
        let mut values = Vec::with_capacity(grid.len());
        let mut last_line = last_line;
        for row in 0..nrows {
            let Some((n, line)) = lines.next() else {
                return Err(format!(
                    "{name}:{}: the file ends after {row} rows of values, expected nrows = {nrows}",
                    last_line + 1
                ));
            };
            last_line = n;
            let before = values.len();
            for (col, w) in line.split_whitespace().enumerate() {
                let v: f64 = w
                    .parse()
                    .map_err(|_| format!("{name}:{n}: `{w}` (row {}, column {}) is not a number", row + 1, col + 1))?;
                if !v.is_finite() && nodata != Some(v) {
                    return Err(format!("{name}:{n}: `{w}` (row {}, column {}) is not finite", row + 1, col + 1));
                }
                values.push(v);
            }
            let got = values.len() - before;
            if got != ncols {
                return Err(format!("{name}:{n}: row {} has {got} values, expected ncols = {ncols}", row + 1));
            }
        }
        if let Some((n, _)) = lines.next() {
            return Err(format!("{name}:{n}: more rows of values than nrows = {nrows}"));
        }
        Ok(Raster { grid, nodata, values })
    }
}

/// The most bytes of a grid's header (its six lines take about 100).
const HEADER_BYTES: u64 = 4096;
/// The most bytes a value of a grid may take with its separator (a double written in full
/// takes 24).
const BYTES_PER_VALUE: u64 = 40;

/// The non-blank lines of a grid's text with their numbers, a byte-order mark skipped.
fn lines(text: &str) -> impl Iterator<Item = (usize, &str)> + Clone {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    text.lines().enumerate().map(|(i, l)| (i + 1, l)).filter(|(_, l)| !l.trim().is_empty())
}

/// A grid's header: its geometry, its no-data value and the number of its last line.
struct Header {
    grid: Grid,
    nodata: Option<f64>,
    last_line: usize,
}

impl Header {
    /// Reads the header lines from `lines`, leaving it at the first row of values.
    fn parse<'a>(lines: &mut (impl Iterator<Item = (usize, &'a str)> + Clone), name: &str) -> Result<Header, String> {
        let mut next_header = |want: &[&str], optional: bool| -> Result<Option<(usize, String, f64)>, String> {
            let mut peek = lines.clone();
            let Some((n, line)) = peek.next() else {
                return if optional {
                    Ok(None)
                } else {
                    Err(format!("{name}: the file ends before the header line `{}`", want.join("` or `")))
                };
            };
            let mut words = line.split_whitespace();
            let key = words.next().unwrap_or("").to_ascii_lowercase();
            if !want.contains(&key.as_str()) {
                return if optional {
                    Ok(None)
                } else {
                    Err(format!(
                        "{name}:{n}: expected the header line `{} VALUE`, found `{}`",
                        want.join("` or `"),
                        line.trim().escape_debug()
                    ))
                };
            }
            let value = words.next().and_then(|w| w.parse::<f64>().ok()).filter(|v| v.is_finite());
            let (Some(value), None) = (value, words.next()) else {
                return Err(format!(
                    "{name}:{n}: `{}` needs one finite number, found `{}`",
                    want[0],
                    line.trim().escape_debug()
                ));
            };
            *lines = peek;
            Ok(Some((n, key, value)))
        };
        let count = |h: Option<(usize, String, f64)>| -> Result<usize, String> {
            let (n, key, v) = h.expect("a required header line");
            if v >= 1.0 && v.fract() == 0.0 && v <= 1e9 {
                Ok(v as usize)
            } else {
                Err(format!("{name}:{n}: `{key}` must be a whole number >= 1, found {v}"))
            }
        };
        let ncols = count(next_header(&["ncols"], false)?)?;
        let nrows = count(next_header(&["nrows"], false)?)?;
        let (_, xkey, x) = next_header(&["xllcorner", "xllcenter"], false)?.expect("required");
        let (_, ykey, y) = next_header(&["yllcorner", "yllcenter"], false)?.expect("required");
        let (cn, _, cell) = next_header(&["cellsize"], false)?.expect("required");
        if !(cell > 0.0) {
            return Err(format!("{name}:{cn}: `cellsize` must be positive, found {cell}"));
        }
        let nodata = next_header(&["nodata_value"], true)?;
        let last_line = nodata.as_ref().map_or(cn, |(n, _, _)| *n);
        let xll = if xkey == "xllcenter" { x - 0.5 * cell } else { x };
        let yll = if ykey == "yllcenter" { y - 0.5 * cell } else { y };
        let grid = Grid::new(ncols, nrows, xll, yll, cell).map_err(|e| format!("{name}: {e}"))?;
        Ok(Header { grid, nodata: nodata.map(|(_, _, v)| v), last_line })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raster() -> Raster {
        Raster {
            grid: Grid::new(3, 2, -1.5, 10.0, 0.5).unwrap(),
            nodata: Some(NODATA),
            values: vec![0.0, 1.25, 3.0e-7, NODATA, 2.0, 1e6],
        }
    }

    #[test]
    fn a_written_grid_reads_back_the_same() {
        let r = raster();
        assert_eq!(Raster::parse(&r.to_asc(), "t.asc").unwrap(), r);
    }

    #[test]
    fn cell_centre_corners_are_converted_to_corners() {
        let text = "ncols 1\nnrows 1\nxllcenter 5\nyllcenter 7\ncellsize 2\n3.5\n";
        let r = Raster::parse(text, "c.asc").unwrap();
        assert_eq!((r.grid.xll, r.grid.yll, r.values[0], r.nodata), (4.0, 6.0, 3.5, None));
    }

    #[test]
    fn malformed_headers_and_wrong_counts_name_the_file_the_line_and_what_was_expected() {
        let good = raster().to_asc();
        for (text, want) in [
            (
                good.replace("ncols", "ncolumns"),
                "b.asc:1: expected the header line `ncols VALUE`, found `ncolumns        3`",
            ),
            (
                good.replace("nrows        2", "nrows        2.5"),
                "b.asc:2: `nrows` must be a whole number >= 1, found 2.5",
            ),
            (good.replace("cellsize     0.5", "cellsize     -1"), "b.asc:5: `cellsize` must be positive, found -1"),
            (
                good.replace("cellsize     0.5", "cellsize     x"),
                "b.asc:5: `cellsize` needs one finite number, found `cellsize     x`",
            ),
            (good.replace("1.25000000e0 ", ""), "b.asc:7: row 1 has 2 values, expected ncols = 3"),
            (good.replace("1.25000000e0", "abc"), "b.asc:7: `abc` (row 1, column 2) is not a number"),
            (good.replace("1.25000000e0", "nan"), "b.asc:7: `nan` (row 1, column 2) is not finite"),
            (
                good.lines().take(7).collect::<Vec<_>>().join("\n"),
                "b.asc:8: the file ends after 1 rows of values, expected nrows = 2",
            ),
            (format!("{good}1 2 3\n"), "b.asc:9: more rows of values than nrows = 2"),
            ("ncols 3\n".into(), "b.asc: the file ends before the header line `nrows`"),
        ] {
            assert_eq!(Raster::parse(&text, "b.asc").unwrap_err(), want);
        }
    }
}
