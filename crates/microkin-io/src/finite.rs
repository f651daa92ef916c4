//! The last check before a result is reported: every number of it is finite.
//!
//! JSON has no NaN or infinity (serde_json prints them as `null`, indistinguishable from an
//! absent value), and a table would print `NaN`: either way garbage would be reported as
//! success. [`first_non_finite`] walks any `Serialize` value with a serializer that only
//! looks at the numbers and returns the path of the first non-finite one (`legs[2].rms`;
//! struct fields and string map keys by name, elements by index), which the command line
//! reports as a numerical failure (exit 1).
//!
//! ```
//! #[derive(serde::Serialize)]
//! struct Leg { rms: f64 }
//! let legs = vec![Leg { rms: 1.0 }, Leg { rms: f64::NAN }];
//! let found = microkin_io::first_non_finite(&legs).unwrap();
//! assert_eq!(found.path, "[1].rms");
//! assert!(found.value.is_nan());
//! ```

use std::fmt;

use serde::ser::{self, Serialize};

/// A non-finite number found in a value: where (the path) and what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct NonFinite {
    /// The path of the number (`legs[1].rms`; empty for a bare number).
    pub path: String,
    /// The number (NaN or ±∞).
    pub value: f64,
}

/// The first NaN or infinite number in `value` (in serialization order), or `None` when
/// every number is finite.
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<NonFinite> {
    let mut walker = Walker {
        path: Vec::new(),
        last_str: None,
    };
    match value.serialize(&mut walker) {
        Err(Found::NonFinite { path, value }) => Some(NonFinite { path, value }),
        // Serializing cannot fail otherwise: there is nothing to report.
        Ok(()) | Err(Found::Other(_)) => None,
    }
}

/// Why the walk stopped.
#[derive(Debug, thiserror::Error)]
enum Found {
    #[error("{path}: {value}")]
    NonFinite { path: String, value: f64 },
    #[error("{0}")]
    Other(String),
}

impl ser::Error for Found {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Self::Other(msg.to_string())
    }
}

/// Where the walk is: field names and element indices; the last string seen (a map key).
struct Walker {
    path: Vec<Segment>,
    last_str: Option<String>,
}

enum Segment {
    Field(&'static str),
    Key(String),
    Index(usize),
}

impl Walker {
    fn number(&self, value: f64) -> Result<(), Found> {
        if value.is_finite() {
            return Ok(());
        }
        let mut path = String::new();
        for segment in &self.path {
            match segment {
                Segment::Field(name) if path.is_empty() => path.push_str(name),
                Segment::Key(name) if path.is_empty() => path.push_str(name),
                Segment::Field(name) => {
                    path.push('.');
                    path.push_str(name);
                }
                Segment::Key(name) => {
                    path.push('.');
                    path.push_str(name);
                }
                Segment::Index(i) => path.push_str(&format!("[{i}]")),
            }
        }
        Err(Found::NonFinite { path, value })
    }

    fn element<T: Serialize + ?Sized>(&mut self, segment: Segment, value: &T) -> Result<(), Found> {
        self.path.push(segment);
        let result = value.serialize(&mut *self);
        self.path.pop();
        result
    }
}

/// A sequence, tuple, map or struct being walked: the walker and the next index.
struct Compound<'a> {
    walker: &'a mut Walker,
    index: usize,
}

impl Compound<'_> {
    fn next<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let index = self.index;
        self.index += 1;
        self.walker.element(Segment::Index(index), value)
    }
}

macro_rules! ignore {
    ($($method:ident($type:ty)),* $(,)?) => {
        $(fn $method(self, _: $type) -> Result<(), Found> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignore!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_char(char),
        serialize_bytes(&[u8]),
        serialize_unit_struct(&'static str),
    );

    fn serialize_str(self, v: &str) -> Result<(), Found> {
        self.last_str = Some(v.to_owned());
        Ok(())
    }

    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.number(f64::from(v))
    }

    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.number(v)
    }

    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }

    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }

    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }

    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Found> {
        Ok(())
    }

    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self)
    }

    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.element(Segment::Field(variant), value)
    }

    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            walker: self,
            index: 0,
        })
    }

    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }

    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }

    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }

    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }

    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }

    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Found> {
        self.serialize_seq(None)
    }
}

/// The compound serializers whose elements are positional (indexed) or named (fields).
macro_rules! compound {
    (indexed: $($trait:ident::$method:ident),*; named: $($named:ident),*) => {
        $(impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
                self.next(value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        })*
        $(impl ser::$named for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), Found> {
                self.walker.element(Segment::Field(key), value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        })*
    };
}

compound!(
    indexed: SerializeSeq::serialize_element, SerializeTuple::serialize_element,
        SerializeTupleStruct::serialize_field, SerializeTupleVariant::serialize_field;
    named: SerializeStruct, SerializeStructVariant
);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    /// A string key names the value that follows (a flattened struct's fields are map
    /// entries); any other key leaves it indexed.
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        self.walker.last_str = None;
        key.serialize(&mut *self.walker)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        match self.walker.last_str.take() {
            Some(key) => {
                self.index += 1;
                self.walker.element(Segment::Key(key), value)
            }
            None => self.next(value),
        }
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Leg {
        rms: f64,
        offset: Option<f64>,
    }

    #[derive(serde::Serialize)]
    struct Report {
        legs: Vec<Leg>,
        centre: [f64; 2],
    }

    fn report(rms: f64, centre: f64) -> Report {
        Report {
            legs: vec![
                Leg {
                    rms: 1.0,
                    offset: None,
                },
                Leg {
                    rms,
                    offset: Some(2.0),
                },
            ],
            centre: [0.0, centre],
        }
    }

    fn found(value: &impl Serialize) -> Option<(String, String)> {
        first_non_finite(value).map(|f| (f.path, f.value.to_string()))
    }

    fn named(path: &str, value: &str) -> Option<(String, String)> {
        Some((path.to_owned(), value.to_owned()))
    }

    #[test]
    fn finite_reports_pass_and_the_first_non_finite_number_is_named() {
        assert_eq!(found(&report(1.0, 2.0)), None);
        assert_eq!(
            found(&report(f64::INFINITY, f64::NAN)),
            named("legs[1].rms", "inf")
        );
        assert_eq!(found(&report(1.0, f64::NAN)), named("centre[1]", "NaN"));
    }

    #[test]
    fn flattened_fields_and_string_keys_are_named() {
        #[derive(serde::Serialize)]
        struct Outer {
            model: &'static str,
            #[serde(flatten)]
            report: Report,
        }
        let outer = Outer {
            model: "torsion",
            report: report(1.0, f64::NEG_INFINITY),
        };
        assert_eq!(found(&outer), named("centre[1]", "-inf"));
        let mut map = std::collections::BTreeMap::new();
        map.insert("a", vec![1.0, f64::NAN]);
        assert_eq!(found(&map), named("a[1]", "NaN"));
        let mut by_number = std::collections::BTreeMap::new();
        by_number.insert(7_u32, f64::NAN);
        assert_eq!(found(&by_number), named("[0]", "NaN"));
    }
}
