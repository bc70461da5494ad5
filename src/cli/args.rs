//! Hand-written argument parsing for the `epike` commands: positional
//! arguments, boolean flags, flags with a value, `-h`/`--help`, and `--`
//! (`docs/cli.md`). A flag with a value takes one value: giving it twice is
//! an error that names it; a boolean flag given twice is the flag.

/// The parsed arguments of one command.
#[derive(Debug, Default)]
pub struct Args {
    /// Positional arguments, in order.
    pub positional: Vec<String>,
    /// Boolean flags given, e.g. `--json`.
    pub flags: Vec<&'static str>,
    /// Flags with a value, e.g. `("--rounds", "100")`.
    pub values: Vec<(&'static str, String)>,
    /// `-h` or `--help` was given.
    pub help: bool,
}

impl Args {
    /// Parse `args` accepting the boolean `flags` and the flags with a value `valued`.
    pub fn parse(args: &[String], flags: &[&'static str], valued: &[&'static str]) -> Result<Args, String> {
        let mut out = Args::default();
        let mut i = 0;
        let mut options = true;
        while i < args.len() {
            let a = &args[i];
            i += 1;
            if !options || !a.starts_with('-') || a == "-" {
                out.positional.push(a.clone());
                continue;
            }
            if a == "--" {
                options = false;
                continue;
            }
            if a == "-h" || a == "--help" {
                out.help = true;
                continue;
            }
            if let Some(&f) = flags.iter().find(|&&f| f == a) {
                if !out.flags.contains(&f) {
                    out.flags.push(f);
                }
                continue;
            }
            let (name, inline) = match a.split_once('=') {
                Some((n, v)) => (n, Some(v.to_string())),
                None => (a.as_str(), None),
            };
            if let Some(&f) = valued.iter().find(|&&f| f == name) {
                let value = match inline {
                    Some(v) => v,
                    None if i < args.len() => {
                        i += 1;
                        args[i - 1].clone()
                    }
                    None => return Err(format!("{f} needs a value")),
                };
                if let Some((_, first)) = out.values.iter().find(|(g, _)| *g == f) {
                    return Err(format!("{f} is given twice ({first:?} and {value:?}): give it once"));
                }
                out.values.push((f, value));
                continue;
            }
            return Err(format!("unknown option {a}"));
        }
        Ok(out)
    }

    /// Was the boolean flag given?
    pub fn flag(&self, f: &str) -> bool {
        self.flags.contains(&f)
    }

    /// The value of a valued flag, if given.
    pub fn value(&self, f: &str) -> Option<&str> {
        self.values.iter().find(|(g, _)| *g == f).map(|(_, v)| v.as_str())
    }

    /// A valued flag as a number in `min..=max`, or `default` when absent.
    pub fn number(&self, f: &str, default: u64, min: u64, max: u64) -> Result<u64, String> {
        match self.value(f) {
            None => Ok(default),
            Some(v) => match v.parse::<u64>() {
                Ok(n) if (min..=max).contains(&n) => Ok(n),
                _ => Err(format!("{f} takes a whole number from {min} to {max}, not {v:?}")),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(xs: &[&str]) -> Vec<String> {
        xs.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn args_flags_values_and_positionals() {
        let a = Args::parse(
            &strings(&["m.json", "--json", "--rounds", "7", "--seed=3", "--", "--x"]),
            &["--json"],
            &["--rounds", "--seed"],
        )
        .unwrap();
        assert_eq!(a.positional, ["m.json", "--x"]);
        assert!(a.flag("--json"));
        assert_eq!(a.number("--rounds", 1, 1, 10), Ok(7));
        assert_eq!(a.value("--seed"), Some("3"));
        assert!(Args::parse(&strings(&["--bogus"]), &[], &[]).is_err());
        assert!(Args::parse(&strings(&["--rounds"]), &[], &["--rounds"]).is_err());
        assert!(a.number("--seed", 0, 5, 9).is_err());
    }

    #[test]
    fn args_a_valued_flag_given_twice_is_an_error_naming_it() {
        let e = Args::parse(&strings(&["--seed", "1", "--seed=2"]), &[], &["--seed"]).unwrap_err();
        assert_eq!(e, r#"--seed is given twice ("1" and "2"): give it once"#);
        assert!(Args::parse(&strings(&["--json", "--json"]), &["--json"], &[]).is_ok());
    }
}
