//! The serialized FMU state: a versioned, length-checked, checksummed byte format.
//!
//! ```text
//! offset  size  field
//!      0     8  magic "AVSIMFMU"
//!      8     4  format version, u32 little-endian
//!     12    16  GUID of the FMU (binary form of the modelDescription guid): foreign states fail
//!     28     8  payload length n, u64 little-endian
//!     36     n  payload: the instance's `FmuState` in postcard
//!   36+n     4  CRC-32 (IEEE) of bytes 0 .. 36+n, u32 little-endian
//! ```
//!
//! Reading checks every field, decodes the payload to its exact end and then checks the model's
//! values, so garbage, truncated, foreign or tampered bytes are an error, never a crash.

use crate::instance::FmuState;

pub const MAGIC: &[u8; 8] = b"AVSIMFMU";
/// The version of the byte format. The layout of the payload (every serialized type's fields and
/// variants) is pinned per version in `fmu/tests/data/state-layout-v<N>.txt`, and a test fails
/// when it changes: a new layout needs a new version.
pub const FORMAT_VERSION: u32 = 9;
const HEADER: usize = 8 + 4 + 16 + 8;
const TRAILER: usize = 4;

/// Serializes `model` for the FMU of GUID `guid`.
pub fn to_bytes(model: &FmuState, guid: &[u8; 16]) -> Result<Vec<u8>, String> {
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
pub fn from_bytes(bytes: &[u8], guid: &[u8; 16]) -> Result<FmuState, String> {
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
    let (model, rest): (FmuState, &[u8]) = postcard::take_from_bytes(&bytes[HEADER..body_end])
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
    use crate::variables::{SettingId, Settings};
    use avalanche_simsol::Simulation;
    use avalanche_simsol::continuous::Continuous;
    use avalanche_simsol::field::stations::Stations;
    use avalanche_simsol::simulation::{Budget, Options};

    const G: [u8; 16] = [7; 16];

    /// Probe 1's down-slope position [m]: a value found once in a serialized sample.
    const PROBE_1_X_M: f64 = 301.7;

    /// The default settings with two probes, one under the release and one 301.7 m down-slope and
    /// 20 m across, and a section 150 m down-slope.
    fn followed() -> Settings {
        use SettingId::*;
        let mut s = Settings::default();
        for (id, v) in
            [(ProbeCount, 2.0), (ProbeX(1), PROBE_1_X_M), (ProbeY(1), 20.0), (SectionCount, 1.0), (SectionX(0), 150.0)]
        {
            s.set(id, v);
        }
        s
    }

    /// `sim` advanced to `t`, the stations `st` followed on the way.
    fn follow(mut sim: Simulation, mut st: Stations, t: f64) -> (Simulation, Stations) {
        st.advance(&mut sim, t, &mut |_| {}, &Budget::default()).unwrap();
        (sim, st)
    }

    /// A fresh simulation of `p`, `o` with the stations of [`followed`].
    fn released(p: avalanche_simsol::Parameters, o: Options) -> (Simulation, Stations) {
        let sim = Simulation::new(p, o).unwrap();
        let plan = followed().plan(None).unwrap();
        let st = avalanche_simsol::runner::stations(&plan, &followed().field().unwrap(), &sim).unwrap();
        (sim, st)
    }

    fn sample() -> FmuState {
        let mut m = FmuState { settings: followed(), ..FmuState::initial(Interface::Fmi2Cs) };
        let plan = m.settings.plan(None).unwrap();
        let (p, o) = (plan.params, plan.options);
        let (sim, st) = released(p, o);
        let (sim, st) = follow(sim, st, 1.234);
        m.run = Run::Cs(sim, st);
        m.time = 1.234 * p.scales.time();
        m.state = MachineState::StepComplete;
        m
    }

    /// Snapshots of every interface, in every phase of a run and with every integrator, with
    /// probes reached and not.
    fn samples() -> Vec<FmuState> {
        let mut out = Vec::new();
        let base = FmuState { settings: followed(), ..FmuState::initial(Interface::Fmi2Cs) };
        out.push(FmuState {
            experiment: crate::instance::Experiment { tolerance: Some(1e-6), start: 0.0, stop: Some(10.0) },
            ..base
        });
        out.push(FmuState { interface: Interface::Fmi3Cs, ..base });
        let plan = base.settings.plan(None).unwrap();
        let (p, o) = (plan.params, plan.options);
        for method in avalanche_simsol::Method::ALL {
            for t in [0.0, 0.05, 2.0, 12.0] {
                let (sim, st) = released(p, Options { method, ..o });
                let (sim, st) = follow(sim, st, t);
                out.push(FmuState { run: Run::Cs(sim, st), state: MachineState::StepComplete, ..base });
            }
        }
        let mut gentle = p;
        gentle.tunables.zeta = 20f64.to_radians();
        let (sim, st) = released(gentle, o);
        out.push(FmuState { run: Run::Cs(sim, st), ..base });
        let (sim, st) = released(p, o);
        let (mut sim, st) = follow(sim, st, 2.0);
        sim.set_tunables(gentle.tunables).unwrap();
        let (sim, st) = follow(sim, st, 40.0);
        assert_eq!(sim.mode(), avalanche_simsol::Mode::Deposited);
        out.push(FmuState { run: Run::Cs(sim, st), ..base });
        for t in [0.0, 2.0] {
            let c = Continuous::new_with(p, o, t, &mut |_| {}).unwrap();
            let (sim, st) = released(p, o);
            let (_, st) = follow(sim, st, t);
            out.push(FmuState {
                interface: Interface::Fmi3Me,
                run: Run::Me(c, st),
                state: MachineState::EventMode,
                ..base
            });
        }
        out.push(FmuState {
            interface: Interface::Fmi2Me,
            run: Run::Me(Continuous::new_with(gentle, o, 0.0, &mut |_| {}).unwrap(), released(gentle, o).1),
            ..base
        });
        out
    }

    /// The formats of every type a serialized snapshot holds: traced from each sample (one trace
    /// per sample: formats are keyed by type name, and the instances of a generic type share
    /// one), each distinct format once; and every variant of each enum the FMU can name, traced
    /// from the type itself (serde's derive walks each variant), so that a variant no sample
    /// reaches, reordered, renamed or changed, changes the layout too.
    fn layout() -> String {
        use avalanche_simsol::model::Axis;
        use avalanche_simsol::simulation::Motion;
        use avalanche_simsol::{Method, Model};
        use serde_reflection::{Samples, Tracer, TracerConfig};
        let mut lines = std::collections::BTreeSet::new();
        for s in samples() {
            let mut tracer = Tracer::new(TracerConfig::default());
            tracer.trace_value(&mut Samples::new(), &s).unwrap();
            for (name, format) in tracer.registry_unchecked() {
                lines.insert(format!("{name}: {format:?}\n"));
            }
        }
        let mut tracer = Tracer::new(TracerConfig::default());
        tracer.trace_simple_type::<Interface>().unwrap();
        tracer.trace_simple_type::<MachineState>().unwrap();
        tracer.trace_simple_type::<Axis>().unwrap();
        tracer.trace_simple_type::<Motion>().unwrap();
        tracer.trace_simple_type::<Method>().unwrap();
        tracer.trace_simple_type::<Model>().unwrap();
        let registry = tracer.registry().unwrap_or_else(|e| panic!("an enum is not traced whole: {e}"));
        for (name, format) in registry {
            lines.insert(format!("{name}, all variants: {format:?}\n"));
        }
        lines.into_iter().collect()
    }

    #[test]
    fn the_serialized_layout_is_the_one_of_its_format_version() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
        let path = dir.join(format!("state-layout-v{FORMAT_VERSION}.txt"));
        let fresh = layout();
        if std::env::var_os("AVALANCHE_FMU_WRITE_LAYOUT").is_some() && !path.exists() {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &fresh).unwrap();
        }
        let pinned = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            pinned == fresh,
            "the layout of serialized FMU states differs from {}: a serialized type changed. Bump FORMAT_VERSION in \
             fmu/src/serialize.rs and pin the new layout with AVALANCHE_FMU_WRITE_LAYOUT=1 cargo test -p avalanche-fmu \
             --lib serialize (an existing version's file is never overwritten)",
            path.display()
        );
    }

    /// A state altered after serialization, its checksum recomputed so that only the values'
    /// validation can notice.
    fn altered(m: &FmuState) -> Vec<u8> {
        to_bytes(m, &G).unwrap()
    }

    #[test]
    fn a_state_with_a_nan_or_an_out_of_range_value_and_a_valid_checksum_is_refused() {
        let m = sample();
        let Run::Cs(sim, _) = m.run else { panic!() };
        // A NaN in the simulation's state: bytes patched in place, checksum recomputed.
        let good = to_bytes(&m, &G).unwrap();
        let x = sim.state()[1].to_le_bytes();
        let at = good.windows(8).position(|w| w == x).expect("u_c in the payload");
        let mut bad = good.clone();
        bad[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        let n = bad.len() - TRAILER;
        let crc = crc32fast::hash(&bad[..n]);
        bad[n..].copy_from_slice(&crc.to_le_bytes());
        let e = from_bytes(&bad, &G).unwrap_err();
        assert!(e.contains("inconsistent"), "{e}");
        // An out-of-range setting.
        let mut m2 = m;
        m2.settings.set(avalanche_simsol::model::ParamId::Slope, 1.6);
        let e = from_bytes(&altered(&m2), &G).unwrap_err();
        assert!(e.contains("`slope.angle`") && e.contains("out of range"), "{e}");
        // A time that is not finite.
        let e = from_bytes(&altered(&FmuState { time: f64::INFINITY, ..m }), &G).unwrap_err();
        assert!(e.contains("inconsistent"), "{e}");
        // Too many probes, or more than the settings ask for.
        let mut m2 = m;
        m2.settings.set(SettingId::ProbeCount, 5.0);
        let e = from_bytes(&altered(&m2), &G).unwrap_err();
        assert!(e.contains("`probe_count`") && e.contains("out of range"), "{e}");
        m2.settings.set(SettingId::ProbeCount, 1.0);
        let e = from_bytes(&altered(&m2), &G).unwrap_err();
        assert!(e.contains("probes and sections are not those of its settings"), "{e}");
    }

    /// `good` with the 8 bytes `was` (found once) replaced by `now` and the checksum recomputed.
    fn patched(good: &[u8], was: &[u8], at_offset: usize, now: &[u8]) -> Vec<u8> {
        let hits: Vec<usize> = good.windows(was.len()).enumerate().filter(|(_, w)| *w == was).map(|(i, _)| i).collect();
        assert_eq!(hits.len(), 1, "{was:?} once in the payload");
        let at = hits[0] + at_offset;
        let mut bad = good.to_vec();
        bad[at..at + now.len()].copy_from_slice(now);
        let n = bad.len() - TRAILER;
        let crc = crc32fast::hash(&bad[..n]);
        bad[n..].copy_from_slice(&crc.to_le_bytes());
        bad
    }

    #[test]
    fn a_state_with_stations_tampered_under_a_valid_checksum_is_refused_not_a_panic() {
        let m = sample();
        let good = to_bytes(&m, &G).unwrap();
        from_bytes(&good, &G).unwrap();
        let Run::Cs(sim, _) = m.run else { panic!() };
        let x1 = (PROBE_1_X_M / sim.params().scales.length_x).to_le_bytes();
        // A position that is not finite.
        let bad = patched(&good, &x1, 0, &f64::NAN.to_le_bytes());
        let e = from_bytes(&bad, &G).unwrap_err();
        assert!(e.contains("inconsistent") && e.contains("probes and sections"), "{e}");
        // The count of probes in use (after the four slots' positions, 16 bytes each; probe 1's
        // x is the third f64) raised to 5, past the slots.
        let count_at = 64 - 16;
        assert_eq!(good[good.windows(8).position(|w| w == x1).unwrap() + count_at], 2, "the count, 2, as one byte");
        let bad = patched(&good, &x1, count_at, &[5]);
        let e = from_bytes(&bad, &G).unwrap_err();
        assert!(e.contains("inconsistent") && e.contains("probes and sections"), "{e}");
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
        assert!(from_bytes(&to_bytes(&m, &G).unwrap(), &G).unwrap_err().contains("pile.gravity"));
    }
}
