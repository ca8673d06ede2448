//! FMU state save/restore (`fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`) and
//! its serialized form (`fmi2SerializedFMUstateSize`, `fmi2SerializeFMUstate`,
//! `fmi2DeSerializeFMUstate`), in safe Rust. [`crate::instance::Instance`] takes and
//! restores an [`FmuState`]; the C layer in [`crate::ffi`] boxes it behind `fmi2FMUstate`.
//!
//! # What a state holds
//!
//! Everything that determines the future behaviour of an instance, as a deep copy: the
//! mode, the time, the start and stop times, the last successful time, every value (by
//! value reference), the model (or its absence) and the outputs-stale flag. Not the logger,
//! the log filter, the instance name or the resource location: those belong to the
//! instance a state is restored into.
//!
//! A state saved in the `Error` state restores to the `Error` state (`fmi2SetFMUstate`
//! then returns `fmi2Warning` and says so): it is kept for diagnosis only, because the
//! standard lets a run continue only from a state saved in a non-erroneous state (FMI
//! 2.0.4 §2.1.3). Such a state cannot be serialized. `Fatal` is never saved (no function
//! but `fmi2FreeInstance` and `fmi2FreeFMUstate` is accepted there).
//!
//! # Serialized format, version 1
//!
//! Hand-written, little-endian, fixed-width, no padding, no pointers:
//!
//! | offset | bytes | field |
//! |---|---|---|
//! | 0 | 8 | magic: the model's [`Model::STATE_MAGIC`] (ASCII; `AUVCMGST` for this project's FMUs) |
//! | 8 | 4 | format version, `u32` = 1 |
//! | 12 | 4 | `g`: length of the GUID, `u32` |
//! | 16 | `g` | GUID, ASCII, as in `modelDescription.xml` |
//! | 16+`g` | 4 | `k`: length of the model identifier, `u32` |
//! | 20+`g` | `k` | model identifier, UTF-8 |
//! | `a` = 20+`g`+`k` | 1 | mode: 0 Instantiated, 1 InitializationMode, 2 StepComplete, 3 Terminated, 4 EventMode, 5 ContinuousTimeMode |
//! | `a`+1 | 1 | flags: bit 0 stop time defined, bit 1 model exists, bit 2 outputs stale; bits 3..7 zero |
//! | `a`+2 | 8 | start time, `f64` (IEEE 754 binary64) |
//! | `a`+10 | 8 | stop time, `f64` (0 when not defined) |
//! | `a`+18 | 8 | time, `f64` |
//! | `a`+26 | 8 | last successful time, `f64` |
//! | `a`+34 | 4 | `n`: number of values, `u32` = number of variables |
//! | `a`+38 | 8`n` | the values by value reference, `f64` |
//! | `b` = `a`+38+8`n` | 4 | `m`: number of model states, `u32` = `Model::state_names().len()` |
//! | `b`+4 | 8`m` | the model states, `f64` (zeros when there is no model) |
//! | `b`+4+8`m` | 32 | SHA-256 of all bytes before it |
//!
//! The size is a function of the model alone ([`serialized_size`]): 94 bytes, plus the
//! lengths of the GUID (38 characters) and of the model identifier, plus 8 per variable
//! and 8 per state; so `fmi2SerializedFMUstateSize` is exact for every state.
//!
//! Why hand-written rather than serde with `postcard` or `bincode`: the state is a flat list
//! of numbers and a few tags, so the layout above is about 100 lines of code and is fully
//! specified here; its size is fixed per model, whereas both crates' default encodings
//! write lengths and integers as varints, so the size would depend on the contents; the
//! model states come from [`Model::states`] as plain `f64`s, so a model type need not
//! implement `Serialize`; and the format is independent of any dependency's own format
//! stability policy. Why SHA-256 rather than CRC-32: `sha2` is already a dependency (for
//! the GUID), and any accidental change of the bytes is detected (CRC-32 guarantees more
//! only for bursts of up to 32 bits, and misses 1 in 2^32 of the rest); hashing a few
//! kilobytes costs microseconds. The checksum detects corruption, not forgery: it is not
//! keyed, so deserialization also validates every field as if the checksum were absent.
//!
//! Deserialization checks, in order, and refuses with a message naming what is wrong:
//! the length (exact), the checksum, the magic, the version, the model identifier and the
//! GUID, the mode, the flags, the times (finite; the stop time 0 when not defined), that
//! the mode and the model flag agree (StepComplete has a model, Instantiated has none), the value count, every value (finite; parameters and inputs
//! also of their type and within min/max), the state count, every state (finite; 0 when
//! there is no model), and that the model can be rebuilt (`Model::new` then
//! `Model::set_states`). So the bytes accepted are exactly the bytes `serialize` writes:
//! `serialize(deserialize(b)) == b`. The length comes first so that a truncated copy is reported as
//! such; the checksum second so that a single changed byte anywhere, header included, is
//! reported as corruption.

use sha2::{Digest, Sha256};

use super::Mode;
use crate::Model;
use crate::vars::{Causality, VarType, Variable};

/// The version of the layout documented in this module.
pub const FORMAT_VERSION: u32 = 1;
/// Length of the trailing SHA-256.
pub const CHECKSUM_LEN: usize = 32;

const FLAG_STOP_TIME: u8 = 1;
const FLAG_MODEL: u8 = 2;
const FLAG_OUTPUTS_STALE: u8 = 4;
const FLAGS_KNOWN: u8 = FLAG_STOP_TIME | FLAG_MODEL | FLAG_OUTPUTS_STALE;

/// A saved FMU state: a deep copy of everything that determines an instance's future
/// behaviour (see the module documentation). `Send`, like the instance.
#[derive(Clone)]
pub struct FmuState<M: Model> {
    pub(crate) mode: Mode,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) time: f64,
    pub(crate) last_successful_time: f64,
    pub(crate) values: Vec<f64>,
    pub(crate) model: Option<M>,
    pub(crate) outputs_stale: bool,
}

impl<M: Model> std::fmt::Debug for FmuState<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FmuState")
            .field("model", &M::INFO.model_identifier)
            .field("mode", &self.mode)
            .field("time", &self.time)
            .field("has_model", &self.model.is_some())
            .finish_non_exhaustive()
    }
}

impl<M: Model> FmuState<M> {
    /// The mode the instance was in when the state was saved (and returns to).
    pub fn mode(&self) -> Mode {
        self.mode
    }
    /// The simulation time of the state.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// All values by value reference.
    pub fn values(&self) -> &[f64] {
        &self.values
    }
    /// The model states, if the model existed.
    pub fn states(&self) -> Option<&[f64]> {
        self.model.as_ref().map(|m| m.states())
    }
}

/// The exact size of every serialized state of model `M` whose GUID is `guid`.
pub fn serialized_size<M: Model>(guid: &str) -> usize {
    8 + 4
        + 4
        + guid.len()
        + 4
        + M::INFO.model_identifier.len()
        + 1
        + 1
        + 4 * 8
        + 4
        + 8 * M::variables().len()
        + 4
        + 8 * M::state_names().len()
        + CHECKSUM_LEN
}

fn mode_code(mode: Mode) -> Option<u8> {
    match mode {
        Mode::Instantiated => Some(0),
        Mode::InitializationMode => Some(1),
        Mode::StepComplete => Some(2),
        Mode::Terminated => Some(3),
        Mode::EventMode => Some(4),
        Mode::ContinuousTimeMode => Some(5),
        Mode::Error | Mode::Fatal => None,
    }
}

fn mode_of(code: u8) -> Option<Mode> {
    [
        Mode::Instantiated,
        Mode::InitializationMode,
        Mode::StepComplete,
        Mode::Terminated,
        Mode::EventMode,
        Mode::ContinuousTimeMode,
    ]
    .get(code as usize)
    .copied()
}

/// Lowercase hex of some bytes.
fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Writes into a buffer already checked to be large enough.
struct Writer<'a> {
    buf: &'a mut [u8],
    pos: usize,
}

impl Writer<'_> {
    fn bytes(&mut self, b: &[u8]) {
        self.buf[self.pos..self.pos + b.len()].copy_from_slice(b);
        self.pos += b.len();
    }
    fn u8(&mut self, x: u8) {
        self.bytes(&[x]);
    }
    fn u32(&mut self, x: usize) {
        // Lengths of this project's tables and strings are far below 2^32.
        self.bytes(&(x as u32).to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.bytes(&x.to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.u32(s.len());
        self.bytes(s.as_bytes());
    }
}

/// Reads with bounds checks (the length is checked first, but a crafted length field
/// inside must still not make the reader panic).
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        match self.bytes.get(self.pos..self.pos.saturating_add(n)) {
            Some(b) => {
                self.pos += n;
                Ok(b)
            }
            None => Err(format!(
                "{what} ({n} bytes at offset {}) runs past the end of the data ({} bytes before the checksum)",
                self.pos,
                self.bytes.len()
            )),
        }
    }
    fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, what)?[0])
    }
    fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        let mut a = [0u8; 8];
        a.copy_from_slice(self.take(8, what)?);
        Ok(f64::from_le_bytes(a))
    }
    fn finite(&mut self, what: &str) -> Result<f64, String> {
        let x = self.f64(what)?;
        if x.is_finite() { Ok(x) } else { Err(format!("{what} = {x} is not finite")) }
    }
    fn str(&mut self, what: &str) -> Result<&'a str, String> {
        let n = self.u32(&format!("length of the {what}"))? as usize;
        let b = self.take(n, what)?;
        std::str::from_utf8(b).map_err(|e| format!("the {what} is not valid UTF-8 ({e})"))
    }
}

/// The first non-finite number of a state, described.
fn first_non_finite<M: Model>(s: &FmuState<M>) -> Option<String> {
    let times = [
        ("startTime", s.start_time),
        ("stopTime", s.stop_time.unwrap_or(0.0)),
        ("time", s.time),
        ("lastSuccessfulTime", s.last_successful_time),
    ];
    if let Some((name, x)) = times.iter().find(|(_, x)| !x.is_finite()) {
        return Some(format!("{name} = {x}"));
    }
    if let Some((i, x)) = s.values.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        let name = M::variables().get(i).map_or("?", |v| v.name);
        return Some(format!("value of {name} (vr {i}) = {x}"));
    }
    let states = s.model.as_ref().map_or(&[][..], |m| m.states());
    if let Some((i, x)) = states.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        let name = M::state_names().get(i).copied().unwrap_or("?");
        return Some(format!("state {name} = {x}"));
    }
    None
}

/// Serializes `s` into the start of `out` and returns the number of bytes written
/// ([`serialized_size`]). `Err` (nothing written) for a buffer that is too small, a state
/// saved in the Error state, or a state that breaks the model contract.
pub fn serialize<M: Model>(s: &FmuState<M>, guid: &str, out: &mut [u8]) -> Result<usize, String> {
    let size = serialized_size::<M>(guid);
    let Some(mode) = mode_code(s.mode) else {
        return Err(format!(
            "the state was saved in the {} state; only a state saved in a non-erroneous state can be continued from, so only such a state can be serialized",
            s.mode.name()
        ));
    };
    if out.len() < size {
        return Err(format!("the buffer has {} bytes, but the serialized state needs {size} bytes", out.len()));
    }
    let (nv, ns) = (M::variables().len(), M::state_names().len());
    if s.values.len() != nv {
        return Err(format!("internal: the state has {} values, the variable table {nv}", s.values.len()));
    }
    if let Some(m) = &s.model
        && m.states().len() != ns
    {
        return Err(format!(
            "internal: the model has {} states but names {ns} (Model::states and Model::state_names disagree)",
            m.states().len()
        ));
    }
    if let Some(what) = first_non_finite(s) {
        return Err(format!("{what} is not finite; a state with non-finite numbers cannot be serialized"));
    }
    let mut w = Writer { buf: &mut out[..size], pos: 0 };
    w.bytes(&M::STATE_MAGIC);
    w.bytes(&FORMAT_VERSION.to_le_bytes());
    w.str(guid);
    w.str(M::INFO.model_identifier);
    w.u8(mode);
    let mut flags = 0;
    if s.stop_time.is_some() {
        flags |= FLAG_STOP_TIME;
    }
    if s.model.is_some() {
        flags |= FLAG_MODEL;
    }
    if s.outputs_stale {
        flags |= FLAG_OUTPUTS_STALE;
    }
    w.u8(flags);
    w.f64(s.start_time);
    w.f64(s.stop_time.unwrap_or(0.0));
    w.f64(s.time);
    w.f64(s.last_successful_time);
    w.u32(nv);
    for &x in &s.values {
        w.f64(x);
    }
    w.u32(ns);
    match &s.model {
        Some(m) => m.states().iter().for_each(|&x| w.f64(x)),
        None => (0..ns).for_each(|_| w.f64(0.0)),
    }
    let digest = Sha256::digest(&w.buf[..w.pos]);
    w.bytes(&digest);
    debug_assert_eq!(w.pos, size);
    Ok(size)
}

/// What is wrong with `n` serialized bytes of the wrong length (`n != expected`), with what
/// the header tells about where they came from; `head` is the start of the bytes (all of
/// them, or the first `expected` when there are more: the C layer reads no further).
pub(crate) fn length_message<M: Model>(n: usize, head: &[u8], expected: usize, guid: &str) -> String {
    let what = if n < expected { "truncated" } else { "too long" };
    let mut msg = format!(
        "{what}: {n} bytes, but a serialized state of {} (format version {FORMAT_VERSION}, {} variables, {} states) has exactly {expected} bytes",
        M::INFO.model_identifier,
        M::variables().len(),
        M::state_names().len()
    );
    let mut r = Reader { bytes: head, pos: 0 };
    match r.take(8, "magic") {
        Err(_) => {}
        Ok(m) if m != M::STATE_MAGIC => msg.push_str(&format!(
            "; the bytes do not start with the magic \"{}\", so they are not an FMU state serialized by fmu-runtime",
            M::STATE_MAGIC.escape_ascii()
        )),
        Ok(_) => match r.u32("version") {
            Ok(v) if v != FORMAT_VERSION => msg.push_str(&format!("; they are in format version {v}")),
            Ok(_) => {
                if let (Ok(g), Ok(id)) = (r.str("GUID"), r.str("model identifier"))
                    && (g != guid || id != M::INFO.model_identifier)
                {
                    msg.push_str(&format!("; they hold a state of {id} with GUID {g}, this is GUID {guid}"));
                }
            }
            Err(_) => {}
        },
    }
    msg
}

/// Checks one deserialized value: finite; for parameters and inputs (the values the
/// setters check) also of its type and within its min/max.
fn check_value(v: &Variable, x: f64) -> Result<(), String> {
    if !x.is_finite() {
        return Err("is not finite".into());
    }
    if !matches!(v.causality, Causality::Parameter | Causality::Input) {
        return Ok(());
    }
    match v.ty {
        VarType::Boolean if x != 0.0 && x != 1.0 => return Err("is not a Boolean (0 or 1)".into()),
        VarType::Integer if x.fract() != 0.0 || x < f64::from(i32::MIN) || x > f64::from(i32::MAX) => {
            return Err("is not a 32-bit Integer".into());
        }
        _ => {}
    }
    if let Some(lo) = v.min
        && x < lo
    {
        return Err(format!("is below its min = {lo}"));
    }
    if let Some(hi) = v.max
        && x > hi
    {
        return Err(format!("is above its max = {hi}"));
    }
    Ok(())
}

/// Validates serialized bytes of model `M` with GUID `guid` and rebuilds the state.
pub fn deserialize<M: Model>(bytes: &[u8], guid: &str) -> Result<FmuState<M>, String> {
    let id = M::INFO.model_identifier;
    let expected = serialized_size::<M>(guid);
    if bytes.len() != expected {
        return Err(length_message::<M>(bytes.len(), bytes, expected, guid));
    }
    let (body, stored) = bytes.split_at(expected - CHECKSUM_LEN);
    let computed = Sha256::digest(body);
    if computed.as_slice() != stored {
        return Err(format!(
            "checksum mismatch: the SHA-256 stored in the last {CHECKSUM_LEN} bytes begins {}..., the {} bytes before it hash to {}...: the bytes were changed after fmi2SerializeFMUstate (corrupt copy, or not a serialized state of {id})",
            hex(&stored[..8]),
            body.len(),
            hex(&computed[..8])
        ));
    }
    let mut r = Reader { bytes: body, pos: 0 };
    let magic = r.take(8, "magic")?;
    if magic != M::STATE_MAGIC {
        return Err(format!(
            "wrong magic \"{}\" (hex {}), expected \"{}\": not an FMU state serialized by fmu-runtime",
            magic.escape_ascii(),
            hex(magic),
            M::STATE_MAGIC.escape_ascii()
        ));
    }
    let version = r.u32("format version")?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "wrong format version {version}: this binary of {id} reads format version {FORMAT_VERSION} only"
        ));
    }
    let their_guid = r.str("GUID")?;
    let their_id = r.str("model identifier")?;
    if their_id != id {
        return Err(format!(
            "wrong model: the bytes hold a state of {their_id} (GUID {their_guid}), this is {id} (GUID {guid})"
        ));
    }
    if their_guid != guid {
        return Err(format!(
            "wrong GUID {their_guid}, expected {guid}: the state was serialized by another build of {id}, and a state can only be restored into the build that saved it"
        ));
    }
    let code = r.u8("mode")?;
    let Some(mode) = mode_of(code) else {
        return Err(format!(
            "invalid mode {code}, expected 0 (Instantiated), 1 (InitializationMode), 2 (StepComplete), 3 (Terminated), 4 (EventMode) or 5 (ContinuousTimeMode)"
        ));
    };
    if matches!(mode, Mode::EventMode | Mode::ContinuousTimeMode) && M::INFO.model_exchange.is_none() {
        return Err(format!("mode {code} ({}) in a state of {id}, which supports Co-Simulation only", mode.name()));
    }
    let flags = r.u8("flags")?;
    if flags & !FLAGS_KNOWN != 0 {
        return Err(format!("invalid flags 0x{flags:02x}: bits 3 to 7 are reserved and must be 0"));
    }
    let start_time = r.finite("startTime")?;
    let stop_time = r.finite("stopTime")?;
    // The writer puts 0 there when no stop time is defined: anything else is not a state
    // this format can hold (and would not survive a round trip).
    if flags & FLAG_STOP_TIME == 0 && stop_time.to_bits() != 0 {
        return Err(format!(
            "stopTime = {stop_time:e}, but the flags say no stop time is defined (the field must then be 0)"
        ));
    }
    let has_model = flags & FLAG_MODEL != 0;
    match (mode, has_model) {
        // (Terminated may have none: fmi2Terminate is accepted straight after instantiate.)
        (Mode::StepComplete | Mode::EventMode | Mode::ContinuousTimeMode, false) => {
            return Err(format!("mode {} without a model (the flags say there is none)", mode.name()));
        }
        (Mode::Instantiated, true) => {
            return Err("mode Instantiated with a model (a model exists only from Initialization Mode on)".into());
        }
        _ => {}
    }
    let time = r.finite("time")?;
    let last_successful_time = r.finite("lastSuccessfulTime")?;
    let vars = M::variables();
    let nv = r.u32("value count")? as usize;
    if nv != vars.len() {
        return Err(format!("value count {nv} does not match the {} variables of {id}", vars.len()));
    }
    let mut values = Vec::with_capacity(nv);
    for v in vars {
        let x = r.f64("value")?;
        check_value(v, x).map_err(|e| format!("value of {} (vr {}) = {x} {e}", v.name, v.vr))?;
        values.push(x);
    }
    let names = M::state_names();
    let ns = r.u32("state count")? as usize;
    if ns != names.len() {
        return Err(format!("state count {ns} does not match the {} states of {id}", names.len()));
    }
    let mut states = Vec::with_capacity(ns);
    for name in names {
        let x = r.finite(&format!("state {name}"))?;
        // Without a model the writer puts zeros there.
        if !has_model && x.to_bits() != 0 {
            return Err(format!(
                "state {name} = {x:e}, but the flags say there is no model (the states must then be 0)"
            ));
        }
        states.push(x);
    }
    if r.pos != body.len() {
        return Err(format!("{} unexpected bytes before the checksum", body.len() - r.pos));
    }
    let model = if has_model {
        let mut m = M::new(&values, start_time).map_err(|e| format!("the model cannot be rebuilt: {e}"))?;
        if m.states().len() != ns {
            return Err(format!("internal: the rebuilt model has {} states, not {ns}", m.states().len()));
        }
        m.set_states(&states);
        Some(m)
    } else {
        None
    };
    Ok(FmuState {
        mode,
        start_time,
        stop_time: (flags & FLAG_STOP_TIME != 0).then_some(stop_time),
        time,
        last_successful_time,
        values,
        model,
        outputs_stale: flags & FLAG_OUTPUTS_STALE != 0,
    })
}

#[cfg(test)]
mod tests;
