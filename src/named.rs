//! Enums whose values are words in scenario files, on the command line and in outputs
//! (`model = "linear"`, `--integrator dopri5`, `"method": "rk4"`): each is defined once, by
//! [`named_enum!`], with its spellings beside its variants.

/// Define a unit enum named by words: the variants with their spellings, and from them
/// - serde's `Deserialize` and `Serialize` with those spellings (a bad value in a scenario is
///   serde's `unknown variant ..., expected ...` with the accepted names);
/// - `ALL` (every value, in the order given), `NAMES` (their spellings) and `name()`;
/// - `FromStr`, the command line's parser, whose error names the enum by the `what` given
///   (`` unknown integrator `x`, expected `rk4` or `dopri5` ``), and `Display` (the name).
///
/// ```ignore
/// named_enum! {
///     /// Doc of the enum.
///     #[derive(Default)]
///     pub enum Method: "integrator" {
///         /// Doc of the variant.
///         #[default]
///         Rk4 = "rk4",
///         Dopri5 = "dopri5",
///     }
/// }
/// ```
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident: $what:literal {
            $(
                $(#[$vmeta:meta])*
                $variant:ident = $text:literal
            ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Deserialize, serde::Serialize)]
        $vis enum $name {
            $(
                $(#[$vmeta])*
                #[serde(rename = $text)]
                $variant,
            )+
        }

        impl $name {
            /// Every value, in the order the docs list them.
            pub const ALL: [$name; [$($text),+].len()] = [$($name::$variant),+];

            /// The names of [`Self::ALL`], in that order.
            pub const NAMES: [&'static str; [$($text),+].len()] = [$($text),+];

            /// The value's name as written in scenarios, on the command line and in outputs.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)+
                }
            }
        }

        impl std::str::FromStr for $name {
            type Err = String;
            fn from_str(s: &str) -> std::result::Result<$name, String> {
                $name::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| {
                    format!(
                        "unknown {} `{s}`, expected {}",
                        $what,
                        $crate::named::one_of(&$name::NAMES)
                    )
                })
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

pub(crate) use named_enum;

/// The accepted names in a message: `` `a` ``, `` `a` or `b` ``, `` `a`, `b` or `c` ``.
pub(crate) fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, init)) => format!("{} or {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    named_enum! {
        /// Three values, one spelled with a dash.
        enum Probe: "probe" {
            /// The first.
            First = "first",
            /// The second.
            SecondOne = "second-one",
            /// The third.
            Third = "3rd",
        }
    }

    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Table {
        value: Probe,
    }

    #[test]
    fn every_value_reads_and_writes_by_its_name() {
        assert_eq!(Probe::ALL, [Probe::First, Probe::SecondOne, Probe::Third]);
        assert_eq!(Probe::NAMES, ["first", "second-one", "3rd"]);
        for (v, name) in Probe::ALL.into_iter().zip(Probe::NAMES) {
            assert_eq!(v.name(), name);
            assert_eq!(v.to_string(), name);
            assert_eq!(name.parse::<Probe>(), Ok(v));
            let t: Table = toml::from_str(&format!("value = \"{name}\"")).unwrap();
            assert_eq!(t.value, v);
            assert_eq!(serde_json::to_string(&v).unwrap(), format!("\"{name}\""));
        }
    }

    #[test]
    fn an_unknown_name_lists_the_accepted_ones() {
        assert_eq!(
            "second".parse::<Probe>(),
            Err("unknown probe `second`, expected `first`, `second-one` or `3rd`".to_string())
        );
        // In a scenario the message is serde's, as for any enum.
        let e = toml::from_str::<Table>("value = \"second\"").err().unwrap();
        assert!(
            e.to_string()
                .contains("unknown variant `second`, expected one of `first`, `second-one`, `3rd`"),
            "{e}"
        );
        assert_eq!(one_of(&["a"]), "`a`");
        assert_eq!(one_of(&["a", "b"]), "`a` or `b`");
    }
}
