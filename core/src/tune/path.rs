//! Fields of a scenario named by their TOML path (`kinematic.k2`, `dynamic.k[1]`,
//! `disturbances[0].onset`), found in the scenario's TOML value tree ([`crate::Scenario::tree`]):
//! what a `[tune]` parameter, and Python's `s["dynamic.rho"]`, point at.

use toml::Value;

/// One element of a parsed path: a key, then indices.
struct Step<'a> {
    key: &'a str,
    indices: Vec<usize>,
}

fn parse_path(path: &str) -> Result<Vec<Step<'_>>, String> {
    if path.is_empty() {
        return Err("an empty path; name a field such as `kinematic.k2`".into());
    }
    path.split('.')
        .map(|seg| {
            let (key, mut rest) = match seg.find('[') {
                Some(i) => (&seg[..i], &seg[i..]),
                None => (seg, ""),
            };
            if key.is_empty() {
                return Err(format!("`{path}` has an empty key"));
            }
            let mut indices = Vec::new();
            while !rest.is_empty() {
                let close = rest
                    .find(']')
                    .filter(|_| rest.starts_with('['))
                    .ok_or_else(|| format!("`{path}`: write an element as `key[i]`"))?;
                let i = rest[1..close]
                    .parse::<usize>()
                    .map_err(|_| format!("`{path}`: `{}` is not an index", &rest[1..close]))?;
                indices.push(i);
                rest = &rest[close + 1..];
            }
            Ok(Step { key, indices })
        })
        .collect()
}

/// The value at `path` (`dynamic.rho`, `disturbances[0].amplitude[1]`) in `root`, a scenario's
/// TOML value tree; the error says which step of the path is missing and what is there.
pub fn locate<'v>(root: &'v mut Value, path: &str) -> Result<&'v mut Value, String> {
    let steps = parse_path(path)?;
    let mut v = root;
    let mut at = String::new();
    for step in steps {
        let name = if at.is_empty() {
            step.key.to_string()
        } else {
            format!("{at}.{}", step.key)
        };
        let table = match v {
            Value::Table(t) => t,
            _ => {
                return Err(format!(
                    "`{at}` is not a table, so it has no field `{}`",
                    step.key
                ))
            }
        };
        let known: Vec<String> = table.keys().map(|k| format!("`{k}`")).collect();
        v = table.get_mut(step.key).ok_or_else(|| {
            format!(
                "no field `{name}` in this scenario{}",
                if known.is_empty() {
                    String::new()
                } else {
                    format!(" (there: {})", known.join(", "))
                }
            )
        })?;
        at = name;
        for i in step.indices {
            let len = match v {
                Value::Array(a) => a.len(),
                _ => {
                    return Err(format!(
                        "`{at}` is not an array, so it has no element [{i}]"
                    ))
                }
            };
            if i >= len {
                return Err(format!("`{at}` has {len} elements, no element [{i}]"));
            }
            let Value::Array(a) = v else { unreachable!() };
            v = &mut a[i];
            at = format!("{at}[{i}]");
        }
    }
    Ok(v)
}

/// The value of the numeric field or tied array `v` (every element equal), or why not.
pub fn numeric(v: &Value, path: &str) -> Result<f64, String> {
    let not = |what: &str| {
        format!("`{path}` is {what}; only real-valued fields (or arrays of them) can be tuned")
    };
    match v {
        Value::Float(x) => Ok(*x),
        Value::Integer(_) => Err(not("a whole number")),
        Value::Array(a) if a.is_empty() => Err(not("an empty array")),
        Value::Array(a) => {
            let xs: Vec<f64> = a
                .iter()
                .map(|e| match e {
                    Value::Float(x) => Ok(*x),
                    _ => Err(not("an array of non-real values")),
                })
                .collect::<Result<_, _>>()?;
            if xs.iter().any(|x| *x != xs[0]) {
                return Err(format!(
                    "the elements of `{path}` differ ({xs:?}), so one decision variable cannot \
                     start at the scenario's values; tune each as `{path}[i]`"
                ));
            }
            Ok(xs[0])
        }
        Value::String(_) => Err(not("a string")),
        Value::Boolean(_) => Err(not("a boolean")),
        Value::Table(_) => Err(not("a table")),
        Value::Datetime(_) => Err(not("a date")),
    }
}

/// Sets the numeric field or every element of the array `v` to `x`.
pub fn set(v: &mut Value, x: f64) {
    match v {
        Value::Array(a) => a.iter_mut().for_each(|e| *e = Value::Float(x)),
        _ => *v = Value::Float(x),
    }
}
