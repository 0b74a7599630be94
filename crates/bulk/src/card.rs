//! The `Card` trait and the `card!` macro that declares a typed card from its field layout.

use crate::diag::Diagnostic;
use crate::raw::RawCard;
use crate::value::Value;
use std::fmt::Debug;

/// A typed bulk-data card.
pub trait Card: Sized + Clone + PartialEq + Debug {
    /// The card name as written in field 1.
    const NAME: &'static str;
    /// Reads the card from its fields; every bad field is reported. Warnings go to `warn`.
    fn from_raw(c: &RawCard, warn: &mut Vec<Diagnostic>) -> Result<Self, Vec<Diagnostic>>;
    /// The data fields, slot 1 first (trailing blanks may be omitted).
    fn to_values(&self) -> Vec<Value>;
}

#[doc(hidden)]
#[macro_export]
macro_rules! __default_opt {
    () => {
        None
    };
    ($e:expr) => {
        Some($e.into())
    };
}

/// Declares a card whose fields sit at fixed slots.
///
/// ```text
/// card! {
///     /// doc
///     Name = "NAME" {
///         1 eid: Id,
///         2 pid: Id = eid.unwrap_or(1),   // default may use earlier fields (as Option)
///         5 x1: Real = 0.0,
///     }
///     check(card, raw, warn) { ...; Ok(()) }
/// }
/// ```
#[macro_export]
macro_rules! card {
    (
        $(#[$meta:meta])*
        $ty:ident = $cname:literal {
            $( $slot:literal $field:ident : $spec:ty $(= $def:expr)? ),* $(,)?
        }
        $(check($card:ident, $raw:ident, $warn:ident) $check:block)?
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq)]
        pub struct $ty {
            $( pub $field: <$spec as $crate::spec::FieldSpec>::Out, )*
        }

        impl $crate::card::Card for $ty {
            const NAME: &'static str = $cname;

            #[allow(unused_variables, clippy::redundant_closure_call)]
            fn from_raw(
                c: &$crate::raw::RawCard,
                warn: &mut Vec<$crate::diag::Diagnostic>,
            ) -> Result<Self, Vec<$crate::diag::Diagnostic>> {
                let mut errs: Vec<$crate::diag::Diagnostic> = Vec::new();
                let last_slot = 0usize $( .max($slot + <$spec as $crate::spec::FieldSpec>::WIDTH - 1) )*;
                let used = c.last_nonblank();
                if used > last_slot {
                    errs.push(c.field_error(used, "extra", format!(
                        "{} has {} data fields; this field holds '{}' beyond the last one",
                        $cname, last_slot, c.text(used)
                    )));
                }
                $(
                    let $field = match <$spec as $crate::spec::FieldSpec>::read(
                        c, $slot, stringify!($field), $crate::__default_opt!($($def)?)
                    ) {
                        Ok(v) => Some(v),
                        Err(e) => { errs.push(e); None }
                    };
                )*
                if !errs.is_empty() {
                    return Err(errs);
                }
                #[allow(clippy::unnecessary_literal_unwrap)]
                let card = $ty { $( $field: $field.unwrap(), )* };
                $(
                    {
                        let $card = &card;
                        let $raw = c;
                        let $warn = &mut *warn;
                        let r: Result<(), $crate::diag::Diagnostic> = (|| $check)();
                        r.map_err(|e| vec![e])?;
                    }
                )?
                Ok(card)
            }

            fn to_values(&self) -> Vec<$crate::value::Value> {
                let mut out = Vec::new();
                $( <$spec as $crate::spec::FieldSpec>::write(&self.$field, &mut out, $slot); )*
                out
            }
        }
    };
}
