//! Word-valued enums: the fidelity mode, the sensor placement, the rotation schedule and the
//! other settings that scenario files, command-line flags and summary rows spell as words.
//!
//! Each enum's words are written once, beside its variants, by `word_enum!`, which gives the
//! enum `ALL`, `WORDS` and `as_str`, [`core::fmt::Display`], [`core::str::FromStr`] (whose
//! error, [`UnknownWord`], lists the allowed words), the [`Word`] trait for code that handles
//! any of them, with the `serde` feature `Serialize`/`Deserialize` as the word, and with the
//! `clap` feature `clap::ValueEnum` for command-line flags.

use alloc::format;
use alloc::string::String;
use core::fmt;

/// An enum whose variants are written as words (see the module documentation).
pub trait Word: Copy + Sized + 'static {
    /// Every variant, in the order of [`Word::WORDS`].
    const ALL: &'static [Self];
    /// The word of each variant.
    const WORDS: &'static [&'static str];
    /// What the words name, in the plural, for messages ("fidelity modes").
    const KIND: &'static str;
    /// This variant's word.
    fn word(self) -> &'static str;
}

/// A word that is not one of an enum's words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownWord {
    /// The word as given.
    pub word: String,
    /// What the words name, in the plural ("fidelity modes").
    pub kind: &'static str,
    /// The allowed words, in order.
    pub allowed: &'static [&'static str],
}

impl UnknownWord {
    /// What is allowed, e.g. `one of the fidelity modes: equivalent, physical`.
    pub fn expected(&self) -> String {
        format!("one of the {}: {}", self.kind, self.allowed.join(", "))
    }
}

impl fmt::Display for UnknownWord {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "\"{}\" is not allowed: expected {}",
            self.word,
            self.expected()
        )
    }
}

impl core::error::Error for UnknownWord {}

/// The variant of `T` spelled `s`, or the error that lists `T`'s words.
pub fn parse<T: Word>(s: &str) -> Result<T, UnknownWord> {
    T::ALL
        .iter()
        .copied()
        .find(|v| v.word() == s)
        .ok_or_else(|| UnknownWord {
            word: s.into(),
            kind: T::KIND,
            allowed: T::WORDS,
        })
}

/// Reads a [`Word`] from a serde string.
#[cfg(feature = "serde")]
#[doc(hidden)]
pub struct WordVisitor<T>(pub core::marker::PhantomData<T>);

#[cfg(feature = "serde")]
impl<T: Word> serde::de::Visitor<'_> for WordVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "one of the {}: {}", T::KIND, T::WORDS.join(", "))
    }

    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<T, E> {
        parse(v).map_err(E::custom)
    }
}

/// Declares an enum whose variants are words: `Variant => "word",` for each, and the
/// plural noun for messages after the name (`enum FidelityMode: "fidelity modes"`).
macro_rules! word_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident : $kind:literal {
            $( $(#[$vmeta:meta])* $variant:ident => $word:literal, )+
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $( $(#[$vmeta])* $variant, )+
        }

        impl $name {
            /// Every variant, in the order of the words.
            pub const ALL: [$name; [$($word),+].len()] = [$($name::$variant),+];
            /// The word of each variant, as scenario files, flags and summaries spell it.
            pub const WORDS: [&'static str; [$($word),+].len()] = [$($word),+];

            /// The word of this variant.
            pub const fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $word,)+
                }
            }
        }

        impl $crate::model::words::Word for $name {
            const ALL: &'static [Self] = &$name::ALL;
            const WORDS: &'static [&'static str] = &$name::WORDS;
            const KIND: &'static str = $kind;
            fn word(self) -> &'static str {
                self.as_str()
            }
        }

        impl core::fmt::Display for $name {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl core::str::FromStr for $name {
            type Err = $crate::model::words::UnknownWord;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                $crate::model::words::parse(s)
            }
        }

        // Serialized as its word, so that serde's names are these too.
        #[cfg(feature = "serde")]
        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.as_str())
            }
        }

        #[cfg(feature = "serde")]
        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                d.deserialize_str($crate::model::words::WordVisitor(core::marker::PhantomData))
            }
        }

        #[cfg(feature = "clap")]
        impl clap::ValueEnum for $name {
            fn value_variants<'a>() -> &'a [Self] {
                &$name::ALL
            }
            fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
                Some(clap::builder::PossibleValue::new(self.as_str()))
            }
        }
    };
}
pub(crate) use word_enum;

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    word_enum! {
        /// A test enum.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        enum Colour: "colours" {
            /// Red.
            Red => "red",
            /// Light blue.
            LightBlue => "light-blue",
        }
    }

    #[test]
    fn the_words_are_those_declared() {
        assert_eq!(Colour::ALL, [Colour::Red, Colour::LightBlue]);
        assert_eq!(Colour::WORDS, ["red", "light-blue"]);
        assert_eq!(<Colour as Word>::WORDS, Colour::WORDS);
        assert_eq!(<Colour as Word>::KIND, "colours");
        assert_eq!(Colour::LightBlue.as_str(), "light-blue");
        assert_eq!(Colour::LightBlue.word(), "light-blue");
        assert_eq!(Colour::LightBlue.to_string(), "light-blue");
        assert_eq!("light-blue".parse::<Colour>(), Ok(Colour::LightBlue));
        assert_eq!(parse::<Colour>("red"), Ok(Colour::Red));
    }

    #[test]
    fn an_unknown_word_lists_the_allowed_ones() {
        let e = "blue".parse::<Colour>().unwrap_err();
        assert_eq!(
            e,
            UnknownWord {
                word: "blue".into(),
                kind: "colours",
                allowed: &["red", "light-blue"],
            }
        );
        assert_eq!(e.expected(), "one of the colours: red, light-blue");
        assert_eq!(
            e.to_string(),
            "\"blue\" is not allowed: expected one of the colours: red, light-blue"
        );
        // Words are exact: no other case, no surrounding space.
        assert!("Red".parse::<Colour>().is_err());
        assert!(" red".parse::<Colour>().is_err());
    }

    #[cfg(feature = "serde")]
    #[test]
    fn serde_writes_and_reads_the_word() {
        let json = serde_json::to_string(&[Colour::LightBlue, Colour::Red]).unwrap();
        assert_eq!(json, r#"["light-blue","red"]"#);
        let back: alloc::vec::Vec<Colour> = serde_json::from_str(&json).unwrap();
        assert_eq!(back, [Colour::LightBlue, Colour::Red]);
        let e = serde_json::from_str::<Colour>(r#""blue""#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("one of the colours: red, light-blue"), "{e}");
    }
}
