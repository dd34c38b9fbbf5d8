//! The serialized FMU state: a versioned, length-checked, checksummed byte format.
//!
//! ```text
//! offset  size  field
//!      0     8  magic "AVSIMFMU"
//!      8     4  format version, u32 little-endian
//!     12    16  GUID of the FMU (binary form of the modelDescription guid): foreign states fail
//!     28     8  payload length n, u64 little-endian
//!     36     n  payload: the instance's `Model` in postcard
//!   36+n     4  CRC-32 (IEEE) of bytes 0 .. 36+n, u32 little-endian
//! ```
//!
//! Reading checks every field, decodes the payload to its exact end and then checks the model's
//! values, so garbage, truncated, foreign or tampered bytes are an error, never a crash.

use crate::instance::Model;

pub const MAGIC: &[u8; 8] = b"AVSIMFMU";
pub const FORMAT_VERSION: u32 = 2;
const HEADER: usize = 8 + 4 + 16 + 8;
const TRAILER: usize = 4;

/// Serializes `model` for the FMU of GUID `guid`.
pub fn to_bytes(model: &Model, guid: &[u8; 16]) -> Result<Vec<u8>, String> {
    let payload = postcard::to_allocvec(model).map_err(|e| format!("cannot encode the FMU state: {e}"))?;
    let mut out = Vec::with_capacity(HEADER + payload.len() + TRAILER);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(guid);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

/// Reads a model serialized by [`to_bytes`] for the FMU of GUID `guid`.
pub fn from_bytes(bytes: &[u8], guid: &[u8; 16]) -> Result<Model, String> {
    if bytes.len() < HEADER + TRAILER {
        return Err(format!(
            "{} bytes are too few for a serialized FMU state (at least {})",
            bytes.len(),
            HEADER + TRAILER
        ));
    }
    if &bytes[0..8] != MAGIC {
        return Err("these bytes are not a serialized state of this FMU (wrong magic)".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().map_err(|_| "short version")?);
    if version != FORMAT_VERSION {
        return Err(format!("serialized state format version {version}, this FMU reads version {FORMAT_VERSION}"));
    }
    if &bytes[12..28] != guid {
        return Err("the serialized state belongs to another FMU (GUID differs)".into());
    }
    let n = u64::from_le_bytes(bytes[28..36].try_into().map_err(|_| "short length")?);
    let expected = (HEADER as u64).checked_add(n).and_then(|x| x.checked_add(TRAILER as u64));
    if expected != Some(bytes.len() as u64) {
        return Err(format!(
            "the serialized state says its payload has {n} bytes, but {} bytes were given in all",
            bytes.len()
        ));
    }
    let body_end = HEADER + n as usize;
    let crc = u32::from_le_bytes(bytes[body_end..].try_into().map_err(|_| "short checksum")?);
    if crc32fast::hash(&bytes[..body_end]) != crc {
        return Err("the serialized state's checksum does not match: the bytes were changed".into());
    }
    let (model, rest): (Model, &[u8]) = postcard::take_from_bytes(&bytes[HEADER..body_end])
        .map_err(|e| format!("cannot decode the serialized state: {e}"))?;
    if !rest.is_empty() {
        return Err(format!("the serialized state has {} bytes after its end", rest.len()));
    }
    model.check().map_err(|e| format!("the serialized state is inconsistent: {e}"))?;
    Ok(model)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Run;
    use crate::state_machine::{Interface, MachineState};

    const G: [u8; 16] = [7; 16];

    fn sample() -> Model {
        let mut m = Model::initial(Interface::Fmi2Cs);
        let (p, o) = m.settings.parameters(None).unwrap();
        let mut sim = avalanche_simsol::Simulation::new(p, o).unwrap();
        sim.advance_to(1.234).unwrap();
        m.run = Run::Cs(sim);
        m.time = 1.234 * p.scales.time();
        m.state = MachineState::StepComplete;
        m
    }

    #[test]
    fn round_trip_is_exact() {
        let m = sample();
        let b = to_bytes(&m, &G).unwrap();
        assert_eq!(from_bytes(&b, &G).unwrap(), m);
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_an_error() {
        let b = to_bytes(&sample(), &G).unwrap();
        for n in 0..b.len() {
            assert!(from_bytes(&b[..n], &G).is_err(), "truncated to {n} accepted");
        }
        for i in 0..b.len() {
            let mut c = b.clone();
            c[i] ^= 0x5a;
            assert!(from_bytes(&c, &G).is_err(), "byte {i} flipped accepted");
        }
        let mut longer = b.clone();
        longer.push(0);
        assert!(from_bytes(&longer, &G).is_err());
    }

    #[test]
    fn foreign_guid_and_garbage_are_errors() {
        let b = to_bytes(&sample(), &G).unwrap();
        let e = from_bytes(&b, &[8; 16]).unwrap_err();
        assert!(e.contains("another FMU"), "{e}");
        let garbage: Vec<u8> = (0..500u32).map(|i| (i.wrapping_mul(2654435761) >> 13) as u8).collect();
        assert!(from_bytes(&garbage, &G).is_err());
    }

    #[test]
    fn a_consistent_checksum_over_an_inconsistent_model_is_an_error() {
        let mut m = sample();
        m.run = Run::None;
        let b = to_bytes(&m, &G).unwrap();
        let e = from_bytes(&b, &G).unwrap_err();
        assert!(e.contains("inconsistent"), "{e}");
        let mut m = sample();
        m.settings.set(avalanche_simsol::model::ParamId::Gravity, -1.0);
        assert!(from_bytes(&to_bytes(&m, &G).unwrap(), &G).unwrap_err().contains("gravity"));
    }
}
