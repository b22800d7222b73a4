//! A setting's value as users write it, and what values a key takes.

use crate::names::UnknownName;

/// A setting's value as users write it: TOML's scalar types and lists.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// `true` / `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A floating-point number.
    Float(f64),
    /// A string (the names of choices).
    Str(String),
    /// A list (of AOV names).
    List(Vec<Value>),
}

impl Value {
    /// A value from its text as written after `key=` on the command line: a TOML literal
    /// (`4`, `true`, `"phong"`, `["depth"]`, `-1.5`) or, if it does not parse as one, the text
    /// itself as a string (`phong`).
    pub fn parse(text: &str) -> Value {
        let text = text.trim();
        toml::from_str::<toml::Table>(&format!("v = {text}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .and_then(|v| Value::from_toml(&v).ok())
            .unwrap_or_else(|| Value::Str(text.to_string()))
    }

    /// A value from TOML (tables and dates are not setting values).
    pub(crate) fn from_toml(v: &toml::Value) -> std::result::Result<Value, String> {
        Ok(match v {
            toml::Value::Boolean(b) => Value::Bool(*b),
            toml::Value::Integer(i) => Value::Int(*i),
            toml::Value::Float(f) => Value::Float(*f),
            toml::Value::String(s) => Value::Str(s.clone()),
            toml::Value::Array(a) => {
                Value::List(a.iter().map(Value::from_toml).collect::<std::result::Result<_, _>>()?)
            }
            toml::Value::Table(_) => return Err("a table is not a setting value".into()),
            toml::Value::Datetime(_) => return Err("a date is not a setting value".into()),
        })
    }

    fn type_name(&self) -> &'static str {
        match self {
            Value::Bool(_) => "a boolean",
            Value::Int(_) => "an integer",
            Value::Float(_) => "a number",
            Value::Str(_) => "a string",
            Value::List(_) => "a list",
        }
    }

    pub(super) fn expected(&self, what: &str) -> String {
        format!("expected {what}, found {} ({self})", self.type_name())
    }

    pub(super) fn bool(&self) -> std::result::Result<bool, String> {
        match self {
            Value::Bool(b) => Ok(*b),
            _ => Err(self.expected("true or false")),
        }
    }

    pub(super) fn int(&self, min: i64, max: i64) -> std::result::Result<i64, String> {
        match self {
            Value::Int(i) if (min..=max).contains(i) => Ok(*i),
            Value::Int(i) => Err(format!("{i} is not in {min}..={max}")),
            // Digits of an integer too large for i64 (from the command line, or `From<u64>`).
            Value::Str(s) if s.parse::<i128>().is_ok() => Err(format!("{s} is not in {min}..={max}")),
            _ => Err(self.expected("an integer")),
        }
    }

    /// A list of `N` integers in `min..=max`; `None` for the empty list.
    pub(super) fn ints<const N: usize>(&self, min: i64, max: i64) -> std::result::Result<Option<[i64; N]>, String> {
        let Value::List(items) = self else { return Err(self.expected(&format!("a list of {N} integers"))) };
        if items.is_empty() {
            return Ok(None);
        }
        if items.len() != N {
            return Err(format!("expected {N} integers or [], found {} ({self})", items.len()));
        }
        let mut out = [0; N];
        for (o, i) in out.iter_mut().zip(items) {
            *o = i.int(min, max)?;
        }
        Ok(Some(out))
    }

    pub(super) fn float(&self) -> std::result::Result<f32, String> {
        let v = match self {
            Value::Float(f) => *f as f32,
            Value::Int(i) => *i as f32,
            _ => return Err(self.expected("a number")),
        };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{v} is not finite"))
        }
    }

    pub(super) fn str(&self) -> std::result::Result<&str, String> {
        match self {
            Value::Str(s) => Ok(s),
            _ => Err(self.expected("a string")),
        }
    }

    pub(super) fn name<T: std::str::FromStr<Err = UnknownName>>(&self) -> std::result::Result<T, String> {
        self.str()?.parse().map_err(|e: UnknownName| e.to_string())
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Str(s) => write!(f, "\"{s}\""),
            Value::List(l) => {
                let items: Vec<String> = l.iter().map(|v| v.to_string()).collect();
                write!(f, "[{}]", items.join(", "))
            }
        }
    }
}

macro_rules! value_from {
    ($($t:ty => $variant:ident as $as:ty),* $(,)?) => {
        $(impl From<$t> for Value {
            fn from(v: $t) -> Self {
                Value::$variant(v as $as)
            }
        })*
    };
}
value_from!(bool => Bool as bool, i32 => Int as i64, i64 => Int as i64, u32 => Int as i64, f32 => Float as f64, f64 => Float as f64);

/// Integers beyond i64 (TOML's integer range) become their digits, which every integer key
/// then reports as out of its range (never silently clamped).
impl From<usize> for Value {
    fn from(v: usize) -> Self {
        i64::try_from(v).map_or_else(|_| Value::Str(v.to_string()), Value::Int)
    }
}

/// As for `usize`.
impl From<u64> for Value {
    fn from(v: u64) -> Self {
        i64::try_from(v).map_or_else(|_| Value::Str(v.to_string()), Value::Int)
    }
}

impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::Str(v.to_string())
    }
}

impl From<String> for Value {
    fn from(v: String) -> Self {
        Value::Str(v)
    }
}

impl<T: Into<Value>> From<Vec<T>> for Value {
    fn from(v: Vec<T>) -> Self {
        Value::List(v.into_iter().map(Into::into).collect())
    }
}
/// What values a key takes (for help texts and the docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Values {
    /// One of these names.
    Names(&'static [&'static str]),
    /// A list of these names.
    List(&'static [&'static str]),
    /// An integer in `min..=max`.
    Int {
        /// The smallest value.
        min: i64,
        /// The largest value.
        max: i64,
    },
    /// A list of `len` integers in `min..=max`, or the empty list for none.
    Ints {
        /// How many.
        len: usize,
        /// The smallest value.
        min: i64,
        /// The largest value.
        max: i64,
    },
    /// A finite number.
    Float,
    /// `true` or `false`.
    Bool,
}

impl std::fmt::Display for Values {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let quoted = |names: &[&str]| names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(" | ");
        match self {
            Values::Names(n) => f.write_str(&quoted(n)),
            Values::List(n) => write!(f, "list of {}", quoted(n)),
            Values::Int { min, max } => write!(f, "integer {min}..={max}"),
            Values::Ints { len, min, max } => write!(f, "list of {len} integers {min}..={max}, or []"),
            Values::Float => f.write_str("number"),
            Values::Bool => f.write_str("true | false"),
        }
    }
}
