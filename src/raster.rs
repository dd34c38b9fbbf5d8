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

    /// Writes the raster to `path`: a GeoTIFF when its extension is `.tif` or `.tiff` (with the
    /// `geotiff` feature), else an ESRI ASCII grid.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        #[cfg(feature = "geotiff")]
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("tif") || e.eq_ignore_ascii_case("tiff")) {
            let file = std::fs::File::create(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            return self
                .write_tif(std::io::BufWriter::new(file))
                .map_err(|e| format!("writing {}: {e}", path.display()));
        }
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

/// GeoTIFF output (the `geotiff` feature).
#[cfg(feature = "geotiff")]
mod geotiff {
    use super::{NODATA, Raster};
    use tiff::encoder::{Compression, DeflateLevel, TiffEncoder, colortype::Gray64Float};
    use tiff::tags::Tag;

    // GeoTIFF 1.1 keys and codes (OGC 19-008r4): the model type, the raster type, the citation,
    // the projected coordinate system and its linear unit; the tag holding ASCII key values; a
    // user-defined value; the metre.
    const GT_MODEL_TYPE: u16 = 1024;
    const GT_RASTER_TYPE: u16 = 1025;
    const GT_CITATION: u16 = 1026;
    const PROJECTED_CS_TYPE: u16 = 3072;
    const PROJ_LINEAR_UNITS: u16 = 3076;
    const GEO_ASCII_PARAMS: u16 = 34737;
    const USER_DEFINED: u16 = 32767;
    const LINEAR_METRE: u16 = 9001;

    impl Raster {
        /// The raster as a GeoTIFF: one band of 64-bit floats, deflate-compressed, the top row first,
        /// georeferenced by the GeoTIFF tags ModelPixelScale (the cell size), ModelTiepoint (the
        /// upper-left corner of the upper-left cell) and GeoKeyDirectory: a projected frame in metres
        /// whose coordinate system is user-defined (the raster frame of [`crate::field::map`]: `X`
        /// down-slope, `Y` across, on the inclined plane), cells as areas; the no-data value in GDAL's
        /// tag.
        pub fn write_tif<W: std::io::Write + std::io::Seek>(&self, out: W) -> Result<(), String> {
            let g = &self.grid;
            let e = |e: tiff::TiffError| e.to_string();
            let (w, h) = (
                u32::try_from(g.ncols).map_err(|e| e.to_string())?,
                u32::try_from(g.nrows).map_err(|e| e.to_string())?,
            );
            let mut enc =
                TiffEncoder::new(out).map_err(e)?.with_compression(Compression::Deflate(DeflateLevel::Balanced));
            let mut image = enc.new_image::<Gray64Float>(w, h).map_err(e)?;
            let dir = image.encoder();
            let top = g.yll + g.nrows as f64 * g.cell;
            dir.write_tag(Tag::ModelPixelScaleTag, &[g.cell, g.cell, 0.0][..]).map_err(e)?;
            dir.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, g.xll, top, 0.0][..]).map_err(e)?;
            let citation = "avalanche-simsol raster frame: X down-slope, Y across, metres on the inclined plane|";
            #[rustfmt::skip]
            let keys: [u16; 24] = [
                1, 1, 0, 5,                                        // version 1.1.0, five keys
                GT_MODEL_TYPE, 0, 1, 1,                            // projected
                GT_RASTER_TYPE, 0, 1, 1,                           // a pixel is an area
                GT_CITATION, GEO_ASCII_PARAMS, citation.len() as u16, 0,
                PROJECTED_CS_TYPE, 0, 1, USER_DEFINED,             // no registered coordinate system
                PROJ_LINEAR_UNITS, 0, 1, LINEAR_METRE,
            ];
            dir.write_tag(Tag::GeoKeyDirectoryTag, &keys[..]).map_err(e)?;
            dir.write_tag(Tag::GeoAsciiParamsTag, citation).map_err(e)?;
            dir.write_tag(Tag::GdalNodata, format!("{}", self.nodata.unwrap_or(NODATA)).as_str()).map_err(e)?;
            image.write_data(&self.values).map_err(e)
        }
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
    fn header_numbers_are_the_short_decimals_of_the_grid_and_read_back_exactly() {
        use crate::field::map::{Extent, Frame};
        // The dimensionless Fig. 4 raster: cells of 0.05 from x = -1.75; the corner was written
        // as -1.7750000000000001.
        let ext = Extent { xmin: -1.74, xmax: 7.2, ymin: -1.64, ymax: 1.64 };
        let g = Grid::covering(&ext, 0.05, &Frame::default()).unwrap();
        let r = Raster { grid: g, nodata: None, values: vec![0.0; g.len()] };
        let text = r.to_asc();
        assert!(text.contains("\nxllcorner    -1.775\n") && text.contains("\nyllcorner    -1.675\n"), "{text:.120}");
        assert_eq!(Raster::parse(&text, "t.asc").unwrap().grid, g);
        // A seeded sweep of short-decimal frames and cells: every header number is the short
        // decimal (at most 12 significant digits), the grid reads back exactly and the release
        // centre stays a cell centre.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = |n: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % n
        };
        for _ in 0..500 {
            let cell = [0.01, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 20.0][next(9) as usize];
            let frame = Frame::plane((next(200_000) as f64 - 100_000.0) / 100.0, (next(2_000) as f64 - 1000.0) / 10.0);
            let lo = next(1000) as f64 / 7.0 * cell;
            let ext =
                Extent { xmin: frame.x0 - lo, xmax: frame.x0 + 3.0 * cell, ymin: frame.y0 - lo, ymax: frame.y0 + cell };
            let Ok(g) = Grid::covering(&ext, cell, &frame) else { continue };
            let r = Raster { grid: g, nodata: None, values: vec![0.0; g.len()] };
            let text = r.to_asc();
            for line in text.lines().take(5) {
                let v = line.split_whitespace().nth(1).unwrap();
                let digits = v.trim_start_matches('-').replace('.', "").trim_start_matches('0').len();
                assert!(digits <= 12, "{line} (cell {cell}, frame {frame:?})");
            }
            assert_eq!(Raster::parse(&text, "t.asc").unwrap().grid, g);
            let i = (frame.x0 - g.xll) / g.cell - 0.5;
            assert!((i - i.round()).abs() < 1e-9, "{i}");
        }
    }

    /// The GeoTIFF read back by the tiff crate's decoder: the same values bit for bit, row by row
    /// from the top, the cell size, the upper-left corner, the GeoKeys and the no-data value.
    #[cfg(feature = "geotiff")]
    #[test]
    fn a_geotiff_reads_back_with_its_values_and_georeferencing() {
        use tiff::decoder::{Decoder, DecodingResult};
        use tiff::tags::Tag;
        let grid = Grid::new(7, 3, -1.775, 250.5, 0.05).unwrap();
        let values: Vec<f64> =
            (0..grid.len()).map(|i| if i % 5 == 0 { 0.0 } else { (i as f64).sqrt() * 1e-3 }).collect();
        let r = Raster { grid, nodata: None, values: values.clone() };
        let mut bytes = std::io::Cursor::new(Vec::new());
        r.write_tif(&mut bytes).unwrap();
        let mut d = Decoder::new(std::io::Cursor::new(bytes.into_inner())).unwrap();
        assert_eq!(d.dimensions().unwrap(), (7, 3));
        match d.read_image().unwrap() {
            DecodingResult::F64(v) => assert_eq!(v, values),
            _ => panic!("not 64-bit floats"),
        }
        assert_eq!(d.get_tag_f64_vec(Tag::ModelPixelScaleTag).unwrap(), [0.05, 0.05, 0.0]);
        assert_eq!(d.get_tag_f64_vec(Tag::ModelTiepointTag).unwrap(), [0.0, 0.0, 0.0, -1.775, 250.5 + 3.0 * 0.05, 0.0]);
        let keys = d.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
        assert_eq!(keys[..4], [1, 1, 0, 5]);
        let key = |id: u16| keys[4..].chunks(4).find(|k| k[0] == id).map(|k| k[3]);
        assert_eq!((key(1024), key(1025), key(3072), key(3076)), (Some(1), Some(1), Some(32767), Some(9001)));
        assert!(d.get_tag_ascii_string(Tag::GeoAsciiParamsTag).unwrap().starts_with("avalanche-simsol raster frame"));
        assert_eq!(d.get_tag_ascii_string(Tag::GdalNodata).unwrap(), "-9999");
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
