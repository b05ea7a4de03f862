//! Reading a scenario's TOML tables: every value is checked where it is read, every problem
//! names its key path (`obstacles[2].radius`), and a key that was not read is refused by name.

use super::ScenarioError;
use toml::{Table as TomlTable, Value};

/// The parser's result type.
pub(super) type Res<T> = std::result::Result<T, ScenarioError>;

/// An error at key path `key`.
pub(super) fn err(key: impl Into<String>, problem: impl Into<String>) -> ScenarioError {
    ScenarioError::new(key, problem)
}

/// The TOML name of a value's type (for "expected a number, got string").
pub(super) fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Boolean(_) => "boolean",
        Value::Integer(_) => "integer",
        Value::Float(_) => "float",
        Value::String(_) => "string",
        Value::Table(_) => "table",
        Value::Array(_) => "array",
        Value::Datetime(_) => "date/time",
    }
}

/// A float as an error message shows it: the shortest text that reads back as the same
/// number, with a decimal point or an exponent (`2.0`, `-0.3`, `1e-07`, `inf`, `nan`).
pub(crate) fn fmt_f(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    let s = format!("{x:?}");
    match s.split_once('e') {
        Some((m, e)) => {
            let (sign, digits) = match e.strip_prefix('-') {
                Some(d) => ('-', d),
                None => ('+', e),
            };
            format!("{m}e{sign}{digits:0>2}")
        }
        None => s,
    }
}

/// A float with 6 significant digits and no trailing zeros (`4800`, `0.25`, `1.2e+06`).
pub(super) fn fmt_g(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return fmt_f(x).trim_end_matches(".0").to_string();
    }
    let sci = format!("{x:.5e}");
    let (m, e) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = e.parse().unwrap_or(0);
    let trim = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if !(-4..6).contains(&exp) {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(m), exp.abs())
    } else {
        trim(&format!("{x:.*}", (5 - exp).max(0) as usize))
    }
}

/// Radians to degrees, rounded to 12 significant digits so that a value written in degrees
/// (60 -> 1.0471975511965976 rad) reads back as written.
pub(crate) fn to_deg(rad: f64) -> f64 {
    format!("{:.11e}", rad.to_degrees())
        .parse()
        .unwrap_or(rad.to_degrees())
}

/// A finite number (integer or float, not a boolean).
pub(super) fn number(v: &Value, key: &str) -> Res<f64> {
    let x = match v {
        Value::Integer(i) => *i as f64,
        Value::Float(f) => *f,
        other => {
            return Err(err(
                key,
                format!("expected a number, got {}", type_name(other)),
            ))
        }
    };
    if !x.is_finite() {
        return Err(err(key, format!("must be finite, got {}", fmt_f(x))));
    }
    Ok(x)
}

/// An `[x, y]` array of two finite numbers.
pub(super) fn pair(v: &Value, key: &str) -> Res<[f64; 2]> {
    numbers(v, key, "[x, y]")
}

/// An array of `N` finite numbers; `shape` names them in the error (`[lo, hi]`).
pub(super) fn numbers<const N: usize>(v: &Value, key: &str, shape: &str) -> Res<[f64; N]> {
    let a = match v {
        Value::Array(a) => a,
        other => {
            return Err(err(
                key,
                format!(
                    "expected an array {shape} of {N} numbers, got {}",
                    type_name(other)
                ),
            ))
        }
    };
    if a.len() != N {
        return Err(err(
            key,
            format!(
                "expected an array {shape} of {N} numbers, got {} elements",
                a.len()
            ),
        ));
    }
    let mut out = [0.0; N];
    for (j, x) in out.iter_mut().enumerate() {
        *x = number(&a[j], &format!("{key}[{j}]"))?;
    }
    Ok(out)
}

/// `value` if `ok(value)`, else `<key>: must be <rule>, got <value>`. An angle (in radians) is
/// shown as the user wrote it: in degrees under a `_deg` key, else in radians with the degrees
/// beside it.
pub(super) fn check(key: &str, value: f64, ok: bool, rule: &str, angle: bool) -> Res<f64> {
    if ok {
        return Ok(value);
    }
    let got = if angle && key.ends_with("_deg") {
        fmt_f(to_deg(value))
    } else if angle {
        format!("{} rad ({} deg)", fmt_f(value), fmt_f(to_deg(value)))
    } else {
        fmt_f(value)
    };
    Err(err(key, format!("must be {rule}, got {got}")))
}

/// `v > 0`.
pub(super) fn positive(key: &str, v: f64) -> Res<f64> {
    check(key, v, v > 0.0, "> 0", false)
}

/// `v >= 0`.
pub(super) fn non_negative(key: &str, v: f64) -> Res<f64> {
    check(key, v, v >= 0.0, ">= 0", false)
}

/// A table being validated: it reads keys, remembers which were read, and refuses the rest.
pub(super) struct Table<'a> {
    d: Option<&'a TomlTable>,
    path: String,
    used: Vec<String>,
}

impl<'a> Table<'a> {
    /// The table `v` at key path `path` ("" for the top level).
    pub(super) fn new(v: &'a Value, path: impl Into<String>) -> Res<Self> {
        let path = path.into();
        match v {
            Value::Table(t) => Ok(Table::of(t, path)),
            other => Err(err(
                if path.is_empty() { "scenario" } else { &path },
                format!("expected a table, got {}", type_name(other)),
            )),
        }
    }

    /// The table `t` at key path `path`.
    pub(super) fn of(t: &'a TomlTable, path: impl Into<String>) -> Self {
        Table {
            d: Some(t),
            path: path.into(),
            used: Vec::new(),
        }
    }

    /// The key path of `k` in this table.
    pub(super) fn key(&self, k: &str) -> String {
        if self.path.is_empty() {
            k.to_string()
        } else {
            format!("{}.{k}", self.path)
        }
    }

    /// Whether `k` is present.
    pub(super) fn has(&self, k: &str) -> bool {
        self.d.is_some_and(|d| d.contains_key(k))
    }

    /// The value of `k`, if present (marked as read either way).
    pub(super) fn raw(&mut self, k: &str) -> Option<&'a Value> {
        self.mark(k);
        self.d.and_then(|d| d.get(k))
    }

    fn mark(&mut self, k: &str) {
        if !self.used.iter().any(|u| u == k) {
            self.used.push(k.to_string());
        }
    }

    /// The value of `k`; `k: missing` when absent.
    pub(super) fn required(&mut self, k: &str) -> Res<&'a Value> {
        match self.raw(k) {
            Some(v) => Ok(v),
            None => Err(err(self.key(k), "missing")),
        }
    }

    /// A finite number; `default` when absent.
    pub(super) fn number(&mut self, k: &str, default: f64) -> Res<f64> {
        match self.raw(k) {
            Some(v) => number(v, &self.key(k)),
            None => Ok(default),
        }
    }

    /// A finite number that must be given.
    pub(super) fn number_req(&mut self, k: &str) -> Res<f64> {
        let v = self.required(k)?;
        number(v, &self.key(k))
    }

    /// An integer (an integral float is accepted); `default` when absent.
    pub(super) fn integer(&mut self, k: &str, default: i64) -> Res<i64> {
        let key = self.key(k);
        match self.raw(k) {
            None => Ok(default),
            Some(Value::Integer(i)) => Ok(*i),
            Some(Value::Float(f)) if f.is_finite() && f.fract() == 0.0 && f.abs() < 9.2e18 => {
                Ok(*f as i64)
            }
            Some(Value::Float(f)) => {
                Err(err(key, format!("expected an integer, got {}", fmt_f(*f))))
            }
            Some(other) => Err(err(
                key,
                format!("expected an integer, got {}", type_name(other)),
            )),
        }
    }

    /// A boolean; `default` when absent.
    pub(super) fn boolean(&mut self, k: &str, default: bool) -> Res<bool> {
        match self.raw(k) {
            None => Ok(default),
            Some(Value::Boolean(b)) => Ok(*b),
            Some(other) => Err(err(
                self.key(k),
                format!("expected true or false, got {}", type_name(other)),
            )),
        }
    }

    /// A string; `default` when absent.
    pub(super) fn string(&mut self, k: &str, default: &str) -> Res<String> {
        match self.raw(k) {
            None => Ok(default.to_string()),
            Some(v) => as_string(v, &self.key(k)),
        }
    }

    /// An angle in radians, given as `k` (radians) or `k_deg` (degrees), not both.
    pub(super) fn angle(&mut self, k: &str, default: f64) -> Res<f64> {
        let deg = format!("{k}_deg");
        if self.has(k) && self.has(&deg) {
            return Err(err(
                self.key(k),
                format!("give {k} (radians) or {deg} (degrees), not both"),
            ));
        }
        if self.has(&deg) {
            self.mark(k);
            return Ok(self.number(&deg, 0.0)?.to_radians());
        }
        self.mark(&deg);
        self.number(k, default)
    }

    /// The key path under which angle `k` was given (for messages).
    pub(super) fn angle_key(&self, k: &str) -> String {
        let deg = format!("{k}_deg");
        if self.has(&deg) {
            self.key(&deg)
        } else {
            self.key(k)
        }
    }

    /// An `[x, y]` pair; `default` when absent.
    pub(super) fn point(&mut self, k: &str, default: [f64; 2]) -> Res<[f64; 2]> {
        match self.raw(k) {
            Some(v) => pair(v, &self.key(k)),
            None => Ok(default),
        }
    }

    /// An `[x, y]` pair that must be given.
    pub(super) fn point_req(&mut self, k: &str) -> Res<[f64; 2]> {
        let v = self.required(k)?;
        pair(v, &self.key(k))
    }

    /// A sub-table (empty when absent).
    pub(super) fn table(&mut self, k: &str) -> Res<Table<'a>> {
        let key = self.key(k);
        match self.raw(k) {
            Some(v) => Table::new(v, key),
            None => Ok(Table {
                d: None,
                path: key,
                used: Vec::new(),
            }),
        }
    }

    /// An array of `[x, y]` points (empty when absent); errors name the point (`k[i]`).
    pub(super) fn points(&mut self, k: &str) -> Res<Vec<[f64; 2]>> {
        let key = self.key(k);
        self.array(k)?
            .iter()
            .enumerate()
            .map(|(i, p)| pair(p, &format!("{key}[{i}]")))
            .collect()
    }

    /// An array (empty when absent).
    pub(super) fn array(&mut self, k: &str) -> Res<&'a [Value]> {
        match self.raw(k) {
            None => Ok(&[]),
            Some(Value::Array(a)) => Ok(a),
            Some(other) => Err(err(
                self.key(k),
                format!("expected an array, got {}", type_name(other)),
            )),
        }
    }

    /// Refuse every key that was not read.
    pub(super) fn finish(&self) -> Res<()> {
        let used: Vec<&str> = self.used.iter().map(String::as_str).collect();
        self.finish_with(&used, "")
    }

    /// Refuse every key not in `allowed`; `what` qualifies the message (` for kind "box"`).
    pub(super) fn finish_with(&self, allowed: &[&str], what: &str) -> Res<()> {
        let Some(d) = self.d else { return Ok(()) };
        let unknown: Vec<&str> = d
            .keys()
            .map(String::as_str)
            .filter(|k| !allowed.contains(k))
            .collect();
        let Some(first) = unknown.first() else {
            return Ok(());
        };
        let mut ok: Vec<&str> = allowed.to_vec();
        ok.sort_unstable();
        ok.dedup();
        let allowed_list = if ok.is_empty() {
            "none".to_string()
        } else {
            ok.join(", ")
        };
        let others = if unknown.len() > 1 {
            format!(" (also unknown: {})", unknown[1..].join(", "))
        } else {
            String::new()
        };
        let where_ = if self.path.is_empty() {
            "unknown top-level key"
        } else {
            "unknown key"
        };
        Err(err(
            self.key(first),
            format!("{where_}{what}{others}; allowed keys: {allowed_list}"),
        ))
    }
}

/// A string value.
pub(super) fn as_string(v: &Value, key: &str) -> Res<String> {
    match v {
        Value::String(s) => Ok(s.clone()),
        other => Err(err(
            key,
            format!("expected a string, got {}", type_name(other)),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_as_they_read_back() {
        assert_eq!(fmt_f(2.0), "2.0");
        assert_eq!(fmt_f(-0.3), "-0.3");
        assert_eq!(fmt_f(1e-7), "1e-07");
        assert_eq!(fmt_f(1.5e16), "1.5e+16");
        assert_eq!(fmt_f(f64::NAN), "nan");
        assert_eq!(fmt_f(f64::NEG_INFINITY), "-inf");
        assert_eq!(fmt_g(4800.0), "4800");
        assert_eq!(fmt_g(0.25), "0.25");
        assert_eq!(fmt_g(1.2e6), "1.2e+06");
        assert_eq!(fmt_g(4096.5), "4096.5");
        assert_eq!(to_deg(60f64.to_radians()), 60.0);
    }
}
