//! Output excerpts: a `text` excerpt's lines must be lines of the output, in order, numbers
//! to the digits shown; a `json` excerpt is a subset of the JSON printed.

use crate::page::Step;

/// A line split into text and numbers (number tokens keep their text, for the digits).
#[derive(Debug, PartialEq)]
pub(crate) enum Token {
    Text(String),
    Number(String),
}

pub(crate) fn tokens(line: &str) -> Vec<Token> {
    let chars: Vec<char> = line.chars().collect();
    let mut out = Vec::new();
    let mut text = String::new();
    let mut i = 0;
    while i < chars.len() {
        let minus = (chars[i] == '-' || chars[i] == '−')
            && chars.get(i + 1).is_some_and(char::is_ascii_digit)
            && (i == 0 || !chars[i - 1].is_alphanumeric());
        if chars[i].is_ascii_digit() || minus {
            let start = i;
            i += 1;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i + 1 < chars.len() && chars[i] == '.' && chars[i + 1].is_ascii_digit() {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i + 1 < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if chars[j] == '-' || chars[j] == '+' {
                    j += 1;
                }
                if chars.get(j).is_some_and(char::is_ascii_digit) {
                    i = j;
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let normalised = text.split_whitespace().collect::<Vec<_>>().join(" ");
            out.push(Token::Text(normalised));
            text.clear();
            let number: String = chars[start..i].iter().collect();
            out.push(Token::Number(number.replace('−', "-")));
        } else {
            text.push(chars[i]);
            i += 1;
        }
    }
    out.push(Token::Text(
        text.split_whitespace().collect::<Vec<_>>().join(" "),
    ));
    out
}

/// Half a unit of the last digit `shown` has (its rounding interval's half-width).
pub(crate) fn half_unit(shown: &str) -> f64 {
    let (mantissa, exponent) = shown
        .split_once(['e', 'E'])
        .map_or((shown, 0), |(m, e)| (m, e.parse::<i32>().unwrap()));
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len() as i32);
    0.5 * 10f64.powi(exponent - decimals)
}

/// Whether the output's number rounds to the number shown.
pub(crate) fn rounds_to(actual: f64, shown: &str) -> bool {
    let value: f64 = shown.parse().unwrap();
    (actual - value).abs() <= half_unit(shown) * (1.0 + 1e-9) + 1e-300
}

pub(crate) fn line_matches(expected: &str, actual: &str) -> bool {
    let (e, a) = (tokens(expected), tokens(actual));
    e.len() == a.len()
        && e.iter().zip(&a).all(|pair| match pair {
            (Token::Text(x), Token::Text(y)) => x == y,
            (Token::Number(x), Token::Number(y)) => rounds_to(y.parse().unwrap(), x),
            _ => false,
        })
}

/// Every excerpt line found in the output, in order.
pub(crate) fn check_text(step: &Step, excerpt: &str, output: &str) {
    let lines: Vec<&str> = output.lines().collect();
    let mut at = 0;
    for expected in excerpt.lines() {
        if expected.trim().is_empty() || expected.trim() == "…" {
            continue;
        }
        match (at..lines.len()).find(|&j| line_matches(expected, lines[j])) {
            Some(j) => at = j + 1,
            None => panic!(
                "{}: the excerpt line\n  {expected}\nis not in the output of \
                 {:?} (after the lines already matched); the output was:\n{output}",
                step.place, step.commands
            ),
        }
    }
}

pub(crate) fn check_json(step: &Step, excerpt: &str, output: &str) {
    for token in tokens(excerpt) {
        if let Token::Number(n) = token {
            assert!(
                !(n.contains('.') && !n.contains(['e', 'E']) && n.ends_with('0')),
                "{}: write JSON excerpt numbers without trailing zeros ({n}): \
                 the digits shown are what is checked",
                step.place
            );
        }
    }
    let expected: serde_json::Value = serde_json::from_str(excerpt)
        .unwrap_or_else(|e| panic!("{}: excerpt is not JSON: {e}", step.place));
    let actual: serde_json::Value = serde_json::from_str(output).unwrap_or_else(|e| {
        panic!(
            "{}: {:?} did not print JSON: {e}",
            step.place, step.commands
        )
    });
    if let Err(path) = json_subset(&expected, &actual, String::new()) {
        panic!(
            "{}: the JSON excerpt differs from the output at `{path}`; the \
             output was:\n{output}",
            step.place
        );
    }
}

pub(crate) fn json_subset(
    e: &serde_json::Value,
    a: &serde_json::Value,
    path: String,
) -> Result<(), String> {
    use serde_json::Value;
    match (e, a) {
        (Value::Object(e), Value::Object(a)) => e.iter().try_for_each(|(k, v)| {
            let path = format!("{path}.{k}");
            a.get(k)
                .map_or(Err(path.clone()), |w| json_subset(v, w, path))
        }),
        (Value::Array(e), Value::Array(a)) if e.len() == a.len() => e
            .iter()
            .zip(a)
            .enumerate()
            .try_for_each(|(i, (v, w))| json_subset(v, w, format!("{path}[{i}]"))),
        (Value::Number(e), Value::Number(a)) => {
            let shown = e.to_string();
            if rounds_to(a.as_f64().unwrap(), &shown) {
                Ok(())
            } else {
                Err(path)
            }
        }
        _ if e == a => Ok(()),
        _ => Err(path),
    }
}
