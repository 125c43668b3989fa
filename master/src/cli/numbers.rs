//! Negative numbers in any notation as values on the command line.
//!
//! clap's `allow_negative_numbers` takes `-15000`, `-0.5` and `-1e3`, but not `-1.5e-3`,
//! `-5E+2` or `-.5`, which it reads as flags. Such an argument is rewritten in plain decimal
//! notation before parsing: Rust prints an `f64` in the shortest decimal that reads back to the
//! same value, so the number is unchanged to the last bit (`-1.5e-3` becomes `-0.0015`). No flag
//! of `qcar` starts with a digit or a dot, so nothing else is touched.

use std::ffi::OsString;

/// `args` with every negative number clap would mistake for a flag written in plain decimals.
pub fn plain_negative_numbers(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    args.into_iter()
        .map(|arg| match arg.to_str().and_then(rewritten) {
            Some(plain) => OsString::from(plain),
            None => arg,
        })
        .collect()
}

/// The plain form of `arg` if it is a finite negative number that clap would not take as is.
fn rewritten(arg: &str) -> Option<String> {
    let rest = arg.strip_prefix('-')?;
    let first = rest.chars().next()?;
    let clap_takes_it = rest.chars().all(|c| c.is_ascii_digit() || c == '.') && first != '.';
    if clap_takes_it || !(first.is_ascii_digit() || first == '.') {
        return None;
    }
    let value: f64 = arg.parse().ok()?;
    value.is_finite().then(|| value.to_string())
}

#[cfg(test)]
mod tests {
    use super::rewritten;

    #[test]
    fn exponents_and_leading_dots_become_plain_decimals_of_the_same_value() {
        let tiny = (-1e-300f64).to_string();
        for (arg, plain) in [
            ("-1.5e-3", "-0.0015"),
            ("-5E+2", "-500"),
            ("-.5", "-0.5"),
            ("-1e-300", tiny.as_str()),
        ] {
            let out = rewritten(arg).unwrap_or_default();
            assert_eq!(out, plain);
            assert_eq!(out.parse::<f64>().ok(), arg.parse::<f64>().ok());
        }
    }

    #[test]
    fn flags_plain_numbers_and_words_are_left_alone() {
        for arg in [
            "--stop-time",
            "-h",
            "-15000",
            "-0.5",
            "1e-3",
            "-inf",
            "-nan",
            "-x1",
            "-",
        ] {
            assert_eq!(rewritten(arg), None, "{arg}");
        }
    }
}
