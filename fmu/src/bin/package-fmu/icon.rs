//! The model icon, `model.png` (FMI 2.0) and `terminalsAndIcons/icon.png` (FMI 3.0): the pile, a
//! flat elliptic cap, resting on the slope, drawn here and written as a PNG (8-bit RGBA).

use flate2::Compression;
use flate2::write::ZlibEncoder;
use std::io::Write;

/// The icon's edge in pixels.
pub const SIZE: usize = 128;

/// Subsamples per pixel and axis (the edges are smoothed by averaging them).
const SUB: usize = 4;

/// The slope's angle in the picture [rad] (the default scenario's 40°, drawn at 30° to fit).
const SLOPE: f64 = 30.0 * std::f64::consts::PI / 180.0;

/// The colour at a point of the unit square (x right, y up): sky, slope, pile.
fn colour(x: f64, y: f64) -> [f64; 4] {
    // The slope falls from the top left to the bottom right through (0.5, 0.45).
    let (s, c) = SLOPE.sin_cos();
    let (x0, y0) = (0.5, 0.45);
    // Coordinates along the slope (u, down-slope) and across it (v, up from the ground).
    let (dx, dy) = (x - x0, y - y0);
    let u = dx * c - dy * s;
    let v = dx * s + dy * c;
    // The pile: the upper half of an ellipse of semi-axes 0.3 along and 0.12 up, centred on the
    // slope at u = 0.
    if v >= 0.0 && (u / 0.3).powi(2) + (v / 0.12).powi(2) <= 1.0 {
        return [0.93, 0.95, 0.99, 1.0];
    }
    if v < 0.0 {
        // The ground.
        return [0.45, 0.36, 0.27, 1.0];
    }
    [0.53, 0.71, 0.88, 1.0]
}

/// The icon's RGBA pixels, row by row from the top.
fn pixels() -> Vec<u8> {
    let mut out = Vec::with_capacity(SIZE * SIZE * 4);
    for row in 0..SIZE {
        for col in 0..SIZE {
            let mut sum = [0.0; 4];
            for a in 0..SUB {
                for b in 0..SUB {
                    let x = (col as f64 + (a as f64 + 0.5) / SUB as f64) / SIZE as f64;
                    let y = 1.0 - (row as f64 + (b as f64 + 0.5) / SUB as f64) / SIZE as f64;
                    for (s, c) in sum.iter_mut().zip(colour(x, y)) {
                        *s += c;
                    }
                }
            }
            out.extend(sum.map(|s| (s / (SUB * SUB) as f64 * 255.0).round() as u8));
        }
    }
    out
}

/// A PNG chunk: length, type, data, CRC-32 of type and data.
fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32fast::hash(&out[start..]);
    out.extend_from_slice(&crc.to_be_bytes());
}

/// The icon as a PNG file.
pub fn png() -> Result<Vec<u8>, String> {
    let mut raw = Vec::with_capacity(SIZE * (SIZE * 4 + 1));
    for line in pixels().chunks(SIZE * 4) {
        raw.push(0); // filter: none
        raw.extend_from_slice(line);
    }
    let mut z = ZlibEncoder::new(Vec::new(), Compression::best());
    z.write_all(&raw).map_err(|e| format!("the icon: {e}"))?;
    let idat = z.finish().map_err(|e| format!("the icon: {e}"))?;
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&(SIZE as u32).to_be_bytes());
    ihdr.extend_from_slice(&(SIZE as u32).to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]); // 8 bits, RGBA, deflate, adaptive, no interlace
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(&mut out, b"IDAT", &idat);
    chunk(&mut out, b"IEND", &[]);
    Ok(out)
}
