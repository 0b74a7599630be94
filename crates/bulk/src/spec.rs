//! Field specifications: how one field is read (with its Nastran default and range check) and written.
//!
//! Each spec is a zero-sized type; [`FieldSpec::Out`] is what the typed card stores.

use crate::diag::Diagnostic;
use crate::raw::RawCard;
use crate::value::Value;
use serde::Serialize;
use std::fmt;

pub trait FieldSpec {
    type Out: Clone + PartialEq + fmt::Debug;
    /// The number of slots the field takes.
    const WIDTH: usize = 1;
    /// Reads the field in `slot`; `default` is the value for a blank field (`None`: the field is required).
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        default: Option<Self::Out>,
    ) -> Result<Self::Out, Diagnostic>;
    /// Writes the value into `out` at `slot` (1-based).
    fn write(v: &Self::Out, out: &mut Vec<Value>, slot: usize);
}

pub(crate) fn put(out: &mut Vec<Value>, slot: usize, v: Value) {
    if out.len() < slot {
        out.resize(slot, Value::Blank);
    }
    out[slot - 1] = v;
}

fn need<T>(
    c: &RawCard,
    slot: usize,
    name: &str,
    v: Option<T>,
    default: Option<T>,
    what: &str,
) -> Result<T, Diagnostic> {
    match v.or(default) {
        Some(x) => Ok(x),
        None => Err(c.field_error(slot, name, format!("{what} is required"))),
    }
}

/// Any integer.
pub struct Int;
impl FieldSpec for Int {
    type Out = i32;
    fn read(c: &RawCard, slot: usize, name: &str, default: Option<i32>) -> Result<i32, Diagnostic> {
        need(c, slot, name, c.opt_int(slot, name)?, default, "an integer")
    }
    fn write(v: &i32, out: &mut Vec<Value>, slot: usize) {
        put(out, slot, Value::Int(i64::from(*v)));
    }
}

/// An identification number: an integer > 0.
pub struct Id;
impl FieldSpec for Id {
    type Out = i32;
    fn read(c: &RawCard, slot: usize, name: &str, default: Option<i32>) -> Result<i32, Diagnostic> {
        let v = need(
            c,
            slot,
            name,
            c.opt_int(slot, name)?,
            default,
            "an integer > 0",
        )?;
        if v <= 0 {
            return Err(c.field_error(slot, name, format!("expected an integer > 0, found {v}")));
        }
        Ok(v)
    }
    fn write(v: &i32, out: &mut Vec<Value>, slot: usize) {
        Int::write(v, out, slot)
    }
}

/// An integer ≥ 0 (coordinate system IDs, counts).
pub struct NonNeg;
impl FieldSpec for NonNeg {
    type Out = i32;
    fn read(c: &RawCard, slot: usize, name: &str, default: Option<i32>) -> Result<i32, Diagnostic> {
        let v = need(
            c,
            slot,
            name,
            c.opt_int(slot, name)?,
            default,
            "an integer >= 0",
        )?;
        if v < 0 {
            return Err(c.field_error(slot, name, format!("expected an integer >= 0, found {v}")));
        }
        Ok(v)
    }
    fn write(v: &i32, out: &mut Vec<Value>, slot: usize) {
        Int::write(v, out, slot)
    }
}

/// An optional integer (blank is `None`, with a meaning the card gives).
pub struct OptInt;
impl FieldSpec for OptInt {
    type Out = Option<i32>;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        _: Option<Option<i32>>,
    ) -> Result<Option<i32>, Diagnostic> {
        c.opt_int(slot, name)
    }
    fn write(v: &Option<i32>, out: &mut Vec<Value>, slot: usize) {
        if let Some(i) = v {
            Int::write(i, out, slot)
        }
    }
}

/// An optional identification number (> 0 when given).
pub struct OptId;
impl FieldSpec for OptId {
    type Out = Option<i32>;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        _: Option<Option<i32>>,
    ) -> Result<Option<i32>, Diagnostic> {
        match c.opt_int(slot, name)? {
            Some(v) if v <= 0 => {
                Err(c.field_error(slot, name, format!("expected an integer > 0, found {v}")))
            }
            v => Ok(v),
        }
    }
    fn write(v: &Option<i32>, out: &mut Vec<Value>, slot: usize) {
        OptInt::write(v, out, slot)
    }
}

/// A real; an integer is accepted.
pub struct Real;
impl FieldSpec for Real {
    type Out = f64;
    fn read(c: &RawCard, slot: usize, name: &str, default: Option<f64>) -> Result<f64, Diagnostic> {
        need(
            c,
            slot,
            name,
            c.opt_real(slot, name)?,
            default,
            "a real number",
        )
    }
    fn write(v: &f64, out: &mut Vec<Value>, slot: usize) {
        put(out, slot, Value::Real(*v));
    }
}

/// An optional real (blank is `None`).
pub struct OptReal;
impl FieldSpec for OptReal {
    type Out = Option<f64>;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        _: Option<Option<f64>>,
    ) -> Result<Option<f64>, Diagnostic> {
        c.opt_real(slot, name)
    }
    fn write(v: &Option<f64>, out: &mut Vec<Value>, slot: usize) {
        if let Some(x) = v {
            Real::write(x, out, slot)
        }
    }
}

/// A character value (upper-cased).
pub struct Char;
impl FieldSpec for Char {
    type Out = String;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        default: Option<String>,
    ) -> Result<String, Diagnostic> {
        need(
            c,
            slot,
            name,
            c.opt_char(slot, name)?,
            default,
            "a character value",
        )
    }
    fn write(v: &String, out: &mut Vec<Value>, slot: usize) {
        put(out, slot, Value::Char(v.clone()));
    }
}

/// An optional character value.
pub struct OptChar;
impl FieldSpec for OptChar {
    type Out = Option<String>;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        _: Option<Option<String>>,
    ) -> Result<Option<String>, Diagnostic> {
        c.opt_char(slot, name)
    }
    fn write(v: &Option<String>, out: &mut Vec<Value>, slot: usize) {
        if let Some(s) = v {
            Char::write(s, out, slot)
        }
    }
}

/// Degree-of-freedom component numbers, such as `123456` or `0` (a scalar point).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Default, Serialize)]
pub struct Dofs(pub u8);

impl Dofs {
    pub const ALL: Dofs = Dofs(0b111_1110);
    /// Whether component `c` (1–6, or 0 for a scalar point) is in the set.
    pub fn contains(self, c: u8) -> bool {
        c <= 6 && self.0 & (1 << c) != 0
    }
    /// The components in ascending order.
    pub fn components(self) -> impl Iterator<Item = u8> {
        (0..=6u8).filter(move |&c| self.contains(c))
    }
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
    /// Parses the digits of a component field; each digit 0–6 at most once.
    pub fn parse(t: &str) -> Option<Dofs> {
        if t.is_empty() || t.len() > 7 {
            return None;
        }
        let mut m = 0u8;
        for b in t.bytes() {
            if !(b'0'..=b'6').contains(&b) {
                return None;
            }
            let bit = 1 << (b - b'0');
            if m & bit != 0 {
                return None;
            }
            m |= bit;
        }
        Some(Dofs(m))
    }
    pub fn to_int(self) -> i64 {
        self.components()
            .fold(0i64, |acc, c| acc * 10 + i64::from(c))
    }
}

impl fmt::Debug for Dofs {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Dofs({})", self.to_int())
    }
}

impl fmt::Display for Dofs {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for c in self.components() {
            write!(f, "{c}")?;
        }
        Ok(())
    }
}

pub(crate) fn read_dofs(c: &RawCard, slot: usize, name: &str) -> Result<Option<Dofs>, Diagnostic> {
    let t = c.text(slot);
    if t.is_empty() {
        return Ok(None);
    }
    Dofs::parse(t).map(Some).ok_or_else(|| {
        c.field_error(
            slot,
            name,
            format!(
                "expected component numbers (digits 1-6, each at most once, or 0), found '{t}'"
            ),
        )
    })
}

/// A field that holds an integer or a real, depending on another field (e.g. FLUTTER NVALUE/OMAX).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Number {
    Int(i32),
    Real(f64),
}

/// An optional integer or real.
pub struct OptNumber;
impl FieldSpec for OptNumber {
    type Out = Option<Number>;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        _: Option<Option<Number>>,
    ) -> Result<Option<Number>, Diagnostic> {
        let t = c.text(slot);
        if t.is_empty() {
            return Ok(None);
        }
        if crate::value::parse_int(t).is_some() {
            return Ok(c.opt_int(slot, name)?.map(Number::Int));
        }
        Ok(c.opt_real(slot, name)?.map(Number::Real))
    }
    fn write(v: &Option<Number>, out: &mut Vec<Value>, slot: usize) {
        match v {
            Some(Number::Int(i)) => put(out, slot, Value::Int(i64::from(*i))),
            Some(Number::Real(x)) => put(out, slot, Value::Real(*x)),
            None => {}
        }
    }
}

/// Component numbers (required unless defaulted).
pub struct Dof;
impl FieldSpec for Dof {
    type Out = Dofs;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        default: Option<Dofs>,
    ) -> Result<Dofs, Diagnostic> {
        need(
            c,
            slot,
            name,
            read_dofs(c, slot, name)?,
            default,
            "component numbers",
        )
    }
    fn write(v: &Dofs, out: &mut Vec<Value>, slot: usize) {
        put(out, slot, Value::Int(v.to_int()));
    }
}

/// Optional component numbers.
pub struct OptDof;
impl FieldSpec for OptDof {
    type Out = Option<Dofs>;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        _: Option<Option<Dofs>>,
    ) -> Result<Option<Dofs>, Diagnostic> {
        read_dofs(c, slot, name)
    }
    fn write(v: &Option<Dofs>, out: &mut Vec<Value>, slot: usize) {
        if let Some(d) = v {
            Dof::write(d, out, slot)
        }
    }
}

/// A field that is blank in the card's format (a reserved field); anything else in it is an error.
pub struct Blank;
impl FieldSpec for Blank {
    type Out = ();
    fn read(c: &RawCard, slot: usize, name: &str, _: Option<()>) -> Result<(), Diagnostic> {
        let t = c.text(slot);
        if t.is_empty() {
            Ok(())
        } else {
            Err(c.field_error(slot, name, format!("this field must be blank, found '{t}'")))
        }
    }
    fn write(_: &(), _: &mut Vec<Value>, _: usize) {}
}

/// Element orientation: the vector X1, X2, X3 (reals) or the grid G0 (an integer in the X1 field).
#[derive(Debug, Clone, PartialEq)]
pub enum Orientation {
    /// Blank: the element takes its orientation from a default card (BAROR/BEAMOR).
    Default,
    Vector([f64; 3]),
    Grid(i32),
}

impl Orientation {
    /// This orientation, or the default card's (BAROR/BEAMOR) when blank.
    pub fn or_default(&self, default: Option<&Orientation>) -> Orientation {
        match (self, default) {
            (Orientation::Default, Some(d)) => d.clone(),
            (o, _) => o.clone(),
        }
    }
}

/// Three slots: X1/G0, X2, X3.
pub struct Orient;
impl FieldSpec for Orient {
    type Out = Orientation;
    const WIDTH: usize = 3;
    fn read(
        c: &RawCard,
        slot: usize,
        _name: &str,
        _: Option<Orientation>,
    ) -> Result<Orientation, Diagnostic> {
        let t = c.text(slot);
        if t.is_empty() && c.is_blank(slot + 1) && c.is_blank(slot + 2) {
            return Ok(Orientation::Default);
        }
        if crate::value::parse_int(t).is_some() {
            let g = c.opt_int(slot, "G0")?.unwrap_or(0);
            if !c.is_blank(slot + 1) || !c.is_blank(slot + 2) {
                return Err(c.field_error(
                    slot + 1,
                    "X2",
                    "must be blank when field 6 holds the grid G0",
                ));
            }
            if g <= 0 {
                return Err(c.field_error(
                    slot,
                    "G0",
                    format!("expected a grid ID > 0, found {g}"),
                ));
            }
            return Ok(Orientation::Grid(g));
        }
        let x1 = c.opt_real(slot, "X1")?.unwrap_or(0.0);
        let x2 = c.opt_real(slot + 1, "X2")?.unwrap_or(0.0);
        let x3 = c.opt_real(slot + 2, "X3")?.unwrap_or(0.0);
        Ok(Orientation::Vector([x1, x2, x3]))
    }
    fn write(v: &Orientation, out: &mut Vec<Value>, slot: usize) {
        match v {
            Orientation::Default => {}
            Orientation::Grid(g) => put(out, slot, Value::Int(i64::from(*g))),
            Orientation::Vector(x) => {
                for (i, xi) in x.iter().enumerate() {
                    put(out, slot + i, Value::Real(*xi));
                }
            }
        }
    }
}

/// Shell material orientation: the angle THETA (real, degrees) or the coordinate system MCID (integer).
#[derive(Debug, Clone, PartialEq)]
pub enum MaterialAngle {
    Theta(f64),
    Mcid(i32),
}

pub struct ThetaMcid;
impl FieldSpec for ThetaMcid {
    type Out = MaterialAngle;
    fn read(
        c: &RawCard,
        slot: usize,
        name: &str,
        _: Option<MaterialAngle>,
    ) -> Result<MaterialAngle, Diagnostic> {
        let t = c.text(slot);
        if t.is_empty() {
            return Ok(MaterialAngle::Theta(0.0));
        }
        if crate::value::parse_int(t).is_some() {
            let m = c.opt_int(slot, "MCID")?.unwrap_or(0);
            if m < 0 {
                return Err(c.field_error(
                    slot,
                    "MCID",
                    format!("expected a coordinate system ID >= 0, found {m}"),
                ));
            }
            return Ok(MaterialAngle::Mcid(m));
        }
        Ok(MaterialAngle::Theta(c.opt_real(slot, name)?.unwrap_or(0.0)))
    }
    fn write(v: &MaterialAngle, out: &mut Vec<Value>, slot: usize) {
        match v {
            MaterialAngle::Theta(x) => put(out, slot, Value::Real(*x)),
            MaterialAngle::Mcid(m) => put(out, slot, Value::Int(i64::from(*m))),
        }
    }
}

/// A list of IDs kept as runs of consecutive IDs, so that `1 THRU 10000000` costs one entry.
/// Consecutive IDs always merge into one run: `1 2 3` and `1 THRU 3` are the same list.
#[derive(Clone, PartialEq, Eq, Default)]
pub struct IdList {
    runs: Vec<(i32, i32)>,
}

impl IdList {
    pub fn push(&mut self, id: i32) {
        self.push_range(id, id);
    }

    /// Appends `a..=b` (nothing when b < a).
    pub fn push_range(&mut self, a: i32, b: i32) {
        if b < a {
            return;
        }
        match self.runs.last_mut() {
            Some(last) if last.1 < i32::MAX && a == last.1 + 1 => last.1 = b,
            _ => self.runs.push((a, b)),
        }
    }

    /// The IDs in the order given.
    pub fn iter(&self) -> impl Iterator<Item = i32> + '_ {
        self.runs.iter().flat_map(|&(a, b)| a..=b)
    }

    /// The runs `(first, last)`, inclusive.
    pub fn runs(&self) -> &[(i32, i32)] {
        &self.runs
    }

    pub fn len(&self) -> usize {
        self.runs
            .iter()
            .map(|&(a, b)| (i64::from(b) - i64::from(a) + 1) as usize)
            .sum()
    }

    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }

    pub fn contains(&self, id: i32) -> bool {
        self.runs.iter().any(|&(a, b)| (a..=b).contains(&id))
    }

    pub fn to_vec(&self) -> Vec<i32> {
        self.iter().collect()
    }
}

impl fmt::Debug for IdList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut l = f.debug_list();
        for &(a, b) in &self.runs {
            if a == b {
                l.entry(&a);
            } else {
                l.entry(&format_args!("{a} THRU {b}"));
            }
        }
        l.finish()
    }
}

impl FromIterator<i32> for IdList {
    fn from_iter<I: IntoIterator<Item = i32>>(iter: I) -> Self {
        let mut l = IdList::default();
        for i in iter {
            l.push(i);
        }
        l
    }
}

/// Reads the IDs from `from` to the last field, skipping blanks, with `a THRU b` ranges.
pub fn read_id_runs(c: &RawCard, from: usize, name: &str) -> Result<IdList, Diagnostic> {
    let mut out = IdList::default();
    let last = c.last_nonblank();
    let mut prev: Option<i32> = None;
    let mut s = from;
    while s <= last {
        let t = c.text(s);
        if t.is_empty() {
            s += 1;
            continue;
        }
        if t == "THRU" {
            let Some(a) = prev else {
                return Err(c.field_error(s, name, "THRU must follow a first ID"));
            };
            let Some(b) = c.opt_int(s + 1, name)? else {
                return Err(c.field_error(s + 1, name, "THRU must be followed by a last ID"));
            };
            if b <= a {
                return Err(c.field_error(
                    s + 1,
                    name,
                    format!("THRU range {a} THRU {b} does not run upwards"),
                ));
            }
            out.push_range(a + 1, b);
            prev = None;
            s += 2;
            continue;
        }
        match c.opt_int(s, name)? {
            Some(v) if v > 0 => {
                out.push(v);
                prev = Some(v);
            }
            Some(v) => {
                return Err(c.field_error(s, name, format!("expected an ID > 0, found {v}")))
            }
            None => unreachable!("blank handled above"),
        }
        s += 1;
    }
    Ok(out)
}

/// Reads a list of IDs from `from` to the last field, skipping blanks (no THRU).
pub fn read_id_list(c: &RawCard, from: usize, name: &str) -> Result<Vec<i32>, Diagnostic> {
    let mut out = Vec::new();
    for s in from..=c.last_nonblank() {
        match c.opt_int(s, name)? {
            Some(v) if v > 0 => out.push(v),
            Some(v) => {
                return Err(c.field_error(s, name, format!("expected an ID > 0, found {v}")))
            }
            None => {}
        }
    }
    Ok(out)
}

/// How a list with runs is written back.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Thru {
    /// `THRU` anywhere in the list (SET1, AELIST, RBE2), never in the first or last data field of a line.
    Mixed,
    /// Only the alternate form `G1 THRU G2` as the whole list (SPC1, ASET1); otherwise every ID.
    WholeList,
}

/// Appends the IDs of `list` to `out` (whose length is the number of slots written so far).
pub(crate) fn push_id_list(out: &mut Vec<Value>, list: &IdList, thru: Thru) {
    let int = |i: i32| Value::Int(i64::from(i));
    let runs = list.runs();
    if thru == Thru::WholeList && runs.len() == 1 && runs[0].1 - runs[0].0 >= 2 {
        out.extend([int(runs[0].0), Value::Char("THRU".into()), int(runs[0].1)]);
        return;
    }
    for &(a, b) in runs {
        let mut next = a;
        if thru == Thru::Mixed {
            // The next value goes to data position p (1-8) of its line; "x THRU b" needs p <= 6.
            while i64::from(b) - i64::from(next) >= 3 && out.len() % 8 >= 6 {
                out.push(int(next));
                next += 1;
            }
            if i64::from(b) - i64::from(next) >= 3 {
                out.extend([int(next), Value::Char("THRU".into()), int(b)]);
                continue;
            }
        }
        for i in next..=b {
            out.push(int(i));
        }
    }
}

/// Reads the reals from `from` to the last field (blanks skipped).
pub fn read_real_list(c: &RawCard, from: usize, name: &str) -> Result<Vec<f64>, Diagnostic> {
    let mut out = Vec::new();
    for s in from..=c.last_nonblank() {
        if let Some(x) = c.opt_real(s, name)? {
            out.push(x);
        }
    }
    Ok(out)
}

pub(crate) fn push_ids(out: &mut Vec<Value>, ids: &[i32]) {
    out.extend(ids.iter().map(|&i| Value::Int(i64::from(i))));
}
