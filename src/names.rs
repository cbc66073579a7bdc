//! Enums whose variants have names (on the command line, in files, in output): one list of the
//! variants with their names gives the enum, every variant in order (`ALL`), each one's name,
//! `Display`, parsing (`FromStr`, with an error that lists the names) and serde, so the four
//! cannot drift apart. The command line's parsers are the `FromStr`s.
//!
//! ```
//! qmaze::names::named_enum! {
//!     /// A colour.
//!     #[derive(Debug, Clone, Copy, PartialEq, Eq)]
//!     pub enum Colour ("colour") {
//!         /// Red.
//!         Red = "red",
//!         /// Dark blue.
//!         DarkBlue = "dark-blue",
//!     }
//! }
//! assert_eq!(Colour::ALL, [Colour::Red, Colour::DarkBlue]);
//! assert_eq!("dark-blue".parse::<Colour>(), Ok(Colour::DarkBlue));
//! assert_eq!(Colour::Red.to_string(), "red");
//! let wrong = "green".parse::<Colour>().unwrap_err();
//! assert_eq!(wrong.to_string(), r#"unknown colour "green": use red or dark-blue"#);
//! ```
//!
//! An enum with variants that carry data and have no name (a mouse click, a typed character)
//! lists them after the named ones, behind `unnamed`: they are not in `ALL`, no text parses
//! to them, and `name` gives `None` for them.

/// A name that is none of an enum's.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} {given:?}: use {}", or_list(names))]
pub struct UnknownName {
    /// What the enum is (`algorithm`, `stopping rule`).
    pub what: &'static str,
    /// The text given.
    pub given: String,
    /// The names there are.
    pub names: &'static [&'static str],
}

/// Names as a sentence lists them: `a`, `a or b`, `a, b or c`.
#[must_use]
pub fn or_list(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [one] => (*one).to_owned(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// Declares an enum with its variants' names; see the [module](self).
#[macro_export]
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $ty:ident ($what:literal) {
            $( $(#[$vmeta:meta])* $variant:ident = $name:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis enum $ty {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $ty {
            /// Every variant, in the order declared.
            pub const ALL: [Self; [$($name),+].len()] = [$(Self::$variant),+];

            /// Every variant's name, in the same order.
            pub const NAMES: [&'static str; [$($name),+].len()] = [$($name),+];

            /// The name on the command line, in files and in output.
            #[must_use]
            pub const fn name(self) -> &'static str {
                match self {
                    $( Self::$variant => $name ),+
                }
            }
        }

        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        $crate::named_enum!(@parse $ty, $what);

        impl ::serde::Serialize for $ty {
            fn serialize<S: ::serde::Serializer>(&self, serializer: S) -> ::std::result::Result<S::Ok, S::Error> {
                serializer.serialize_str(self.name())
            }
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis enum $ty:ident ($what:literal) {
            $( $(#[$vmeta:meta])* $variant:ident = $name:literal ),+ $(,)?
        }
        unnamed {
            $( $(#[$ometa:meta])* $other:ident $( ( $($field:ty),+ ) )? ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis enum $ty {
            $( $(#[$vmeta])* $variant, )+
            $( $(#[$ometa])* $other $( ( $($field),+ ) )? ),+
        }

        impl $ty {
            /// Every variant that has a name, in the order declared.
            pub const ALL: [Self; [$($name),+].len()] = [$(Self::$variant),+];

            /// Every variant's name, in the same order.
            pub const NAMES: [&'static str; [$($name),+].len()] = [$($name),+];

            /// The name in files and messages, if the variant has one.
            #[must_use]
            pub const fn name(self) -> Option<&'static str> {
                match self {
                    $( Self::$variant => Some($name), )+
                    _ => None,
                }
            }
        }

        $crate::named_enum!(@parse $ty, $what);
    };
    (@parse $ty:ident, $what:literal) => {
        impl ::std::str::FromStr for $ty {
            type Err = $crate::names::UnknownName;
            fn from_str(s: &str) -> ::std::result::Result<Self, Self::Err> {
                Self::NAMES.iter().position(|&n| n == s).map(|i| Self::ALL[i]).ok_or_else(|| {
                    $crate::names::UnknownName { what: $what, given: s.to_owned(), names: &Self::NAMES }
                })
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $ty {
            fn deserialize<D: ::serde::Deserializer<'de>>(deserializer: D) -> ::std::result::Result<Self, D::Error> {
                let text = <::std::string::String as ::serde::Deserialize>::deserialize(deserializer)?;
                text.parse().map_err(::serde::de::Error::custom)
            }
        }
    };
}

pub use named_enum;

#[cfg(test)]
mod tests {
    use super::*;

    named_enum! {
        /// A test enum.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        enum Pace ("pace") {
            /// Slow.
            Slow = "slow",
            /// Quick.
            Quick = "quick-ish",
            /// Turbo.
            Turbo = "turbo",
        }
    }

    named_enum! {
        /// With unnamed variants.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        enum Input ("input") {
            /// Named.
            Go = "go",
        }
        unnamed {
            /// A character.
            Typed(char),
            /// A position.
            At(u16, u16),
            /// No data.
            Nothing,
        }
    }

    #[test]
    fn one_list_gives_the_names_the_parsing_the_listing_and_serde() {
        assert_eq!(Pace::ALL, [Pace::Slow, Pace::Quick, Pace::Turbo]);
        for p in Pace::ALL {
            assert_eq!(p.name().parse::<Pace>(), Ok(p));
            assert_eq!(serde_json::to_string(&p).expect("json"), format!("\"{p}\""));
            assert_eq!(serde_json::from_str::<Pace>(&format!("\"{}\"", p.name())).expect("json"), p);
        }
        let e = "fast".parse::<Pace>().expect_err("not a pace");
        assert_eq!(e.to_string(), r#"unknown pace "fast": use slow, quick-ish or turbo"#);
        let e = serde_json::from_str::<Pace>("\"fast\"").expect_err("not a pace");
        assert!(e.to_string().contains("unknown pace \"fast\""), "{e}");
        assert_eq!(Input::ALL, [Input::Go]);
        assert_eq!(Input::Go.name(), Some("go"));
        assert_eq!(Input::Typed('x').name(), None);
        assert_eq!(Input::At(1, 2).name(), None);
        assert_eq!(Input::Nothing.name(), None);
        assert!("Typed".parse::<Input>().is_err(), "an unnamed variant is never parsed");
        assert_eq!(or_list(&["a"]), "a");
        assert_eq!(or_list(&["a", "b"]), "a or b");
    }
}
