//! Property tests: random cards written in all three formats read back unchanged, and arbitrary
//! text never makes the reader panic.

use aeroflutter_bulk::raw::RawCard;
use aeroflutter_bulk::{read_str, write_card, Card, Format, Value};
use proptest::prelude::*;

/// Any finite real, or a short decimal such as decks hold.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-999_999i64..999_999, -12i32..12).prop_map(|(m, e)| format!("{m}e{e}").parse().unwrap()),
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        Just(0.0),
    ]
}

fn id() -> impl Strategy<Value = i64> {
    1i64..100_000_000
}

fn opt<T: std::fmt::Debug + Clone + 'static>(
    s: impl Strategy<Value = T> + 'static,
    f: fn(T) -> Value,
) -> BoxedStrategy<Value> {
    prop_oneof![Just(Value::Blank), s.prop_map(f)].boxed()
}

/// Field values of a few card types, in their slot order.
fn card_values() -> impl Strategy<Value = (&'static str, Vec<Value>)> {
    let grid = (
        id(),
        opt(0i64..100, Value::Int),
        real(),
        real(),
        real(),
        opt(0i64..100, Value::Int),
    )
        .prop_map(|(i, cp, x, y, z, cd)| {
            (
                "GRID",
                vec![
                    Value::Int(i),
                    cp,
                    Value::Real(x),
                    Value::Real(y),
                    Value::Real(z),
                    cd,
                ],
            )
        });
    let quad = (
        id(),
        id(),
        prop::collection::hash_set(id(), 4),
        opt(real(), Value::Real),
        opt(real(), Value::Real),
    )
        .prop_map(|(e, p, g, th, z)| {
            let mut v = vec![Value::Int(e), Value::Int(p)];
            v.extend(g.into_iter().map(Value::Int));
            v.extend([th, z]);
            ("CQUAD4", v)
        });
    let set1 = (id(), prop::collection::vec(id(), 1..40)).prop_map(|(s, ids)| {
        (
            "SET1",
            std::iter::once(s).chain(ids).map(Value::Int).collect(),
        )
    });
    let flfact = (id(), prop::collection::vec(real(), 1..30)).prop_map(|(s, v)| {
        (
            "FLFACT",
            std::iter::once(Value::Int(s))
                .chain(v.into_iter().map(Value::Real))
                .collect(),
        )
    });
    let caero = (
        id(),
        id(),
        1i64..50,
        1i64..50,
        prop::collection::vec(real(), 8),
        0.0f64..10.0,
        0.1f64..10.0,
    )
        .prop_map(|(e, p, ns, nc, pts, x12, x43)| {
            let mut v = vec![
                Value::Int(e),
                Value::Int(p),
                Value::Int(0),
                Value::Int(ns),
                Value::Int(nc),
                Value::Blank,
                Value::Blank,
                Value::Int(1),
            ];
            v.extend(pts.into_iter().map(Value::Real));
            v[11] = Value::Real(x12);
            v[15] = Value::Real(x43);
            ("CAERO1", v)
        });
    let param = (
        "[A-Z][A-Z0-9]{0,7}",
        prop_oneof![
            any::<i32>().prop_map(|i| Value::Int(i.into())),
            real().prop_map(Value::Real),
            "[A-Z][A-Z0-9]{0,7}".prop_map(Value::Char)
        ],
    )
        .prop_map(|(n, v)| ("PARAM", vec![Value::Char(n), v]));
    prop_oneof![grid, quad, set1, flfact, caero, param]
}

fn typed_round_trip<T: Card>(values: &[Value], format: Format) -> Result<(), TestCaseError> {
    let raw = RawCard::from_values(T::NAME, values);
    let Ok(card) = T::from_raw(&raw, &mut Vec::new()) else {
        return Ok(()); // not a valid card of that type (e.g. a zero orientation); nothing to compare
    };
    let mut text = String::new();
    write_card(&mut text, T::NAME, &card.to_values(), format);
    let deck = read_str("prop.bdf", &text, None);
    prop_assert!(
        !deck.has_errors(),
        "{:?}\n{}",
        deck.errors().collect::<Vec<_>>(),
        text
    );
    let mut again: Option<T> = None;
    deck.bulk.for_each(&mut |name, _, vals| {
        if name == T::NAME {
            again = T::from_raw(&RawCard::from_values(name, &vals), &mut Vec::new()).ok();
        }
    });
    prop_assert_eq!(again.as_ref(), Some(&card), "{}", text);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn cards_read_back_unchanged(cv in card_values(), f in 0usize..3) {
        use aeroflutter_bulk::cards::*;
        let format = [Format::Small, Format::Large, Format::Free][f];
        let (name, values) = cv;
        match name {
            "GRID" => typed_round_trip::<Grid>(&values, format)?,
            "CQUAD4" => typed_round_trip::<Cquad4>(&values, format)?,
            "SET1" => typed_round_trip::<Set1>(&values, format)?,
            "FLFACT" => typed_round_trip::<Flfact>(&values, format)?,
            "CAERO1" => typed_round_trip::<Caero1>(&values, format)?,
            "PARAM" => typed_round_trip::<Param>(&values, format)?,
            _ => unreachable!(),
        }
    }

    #[test]
    fn reader_never_panics(lines in prop::collection::vec(
        prop_oneof![
            "[ -~\t]{0,90}",
            "(GRID|CBAR|CQUAD4|PBEAM|RBE3|SET1|FLFACT|PARAM|CAERO1|DMIG|EIGC|TABDMP1|PCOMP|SPLINE2)[*,]?[ ,0-9.+\\-*A-Z\t]{0,80}",
            "[+*,][ ,0-9.+\\-A-Z]{0,80}",
            "(SOL 145|CEND|BEGIN BULK|ENDDATA|SUBCASE 1|METHOD = 1|OUTPUT\\(PLOT\\)|INCLUDE 'x)",
        ], 0..30)) {
        let text = lines.join("\n");
        let deck = read_str("fuzz.bdf", &text, None);
        for d in &deck.diagnostics {
            prop_assert!(!d.to_string().is_empty());
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Nastran reals read exactly as the full decimal parser reads the same number.
    #[test]
    fn nastran_reals_parse_exactly(int in "[0-9]{0,9}", frac in "[0-9]{0,9}", e in -40i32..40, form in 0usize..4, neg in any::<bool>()) {
        prop_assume!(!(int.is_empty() && frac.is_empty()));
        let sign = if neg { "-" } else { "" };
        let mant = format!("{sign}{int}.{frac}");
        let esign = if e < 0 { "-" } else { "+" };
        let text = match form {
            0 => mant.clone(),
            1 => format!("{mant}{esign}{}", e.abs()),
            2 => format!("{mant}D{e}"),
            _ => format!("{mant}E{e}"),
        };
        let std_text = if form == 0 { format!("{mant}e0") } else { format!("{mant}e{e}") };
        let expected: f64 = std_text.parse().unwrap();
        prop_assert_eq!(aeroflutter_bulk::value::parse_real(&text), Some(expected), "{}", text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Lists with THRU runs read back unchanged in every format, and THRU is never written in the
    /// first or last data field of a line (where MSC Nastran does not allow it).
    #[test]
    fn id_runs_write_thru_where_nastran_allows_it(
        runs in prop::collection::vec((1i32..1000, 0i32..20), 1..12), f in 0usize..3, card in 0usize..4,
    ) {
        use aeroflutter_bulk::cards::*;
        let mut next = 1;
        let mut values = vec![Value::Int(7)];
        let name = ["SET1", "AELIST", "SPC1", "RBE2"][card];
        if name == "SPC1" { values.push(Value::Int(123)); }
        if name == "RBE2" { values = vec![Value::Int(7), Value::Int(99_999_999), Value::Int(123456)]; }
        for (gap, len) in runs {
            let a = next + gap;
            values.push(Value::Int(a.into()));
            if len > 0 {
                values.push(Value::Char("THRU".into()));
                values.push(Value::Int((a + len).into()));
            }
            next = a + len + 1;
        }
        let format = [Format::Small, Format::Large, Format::Free][f];
        match name {
            "SET1" => typed_round_trip::<Set1>(&values, format)?,
            "AELIST" => typed_round_trip::<Aelist>(&values, format)?,
            "SPC1" => typed_round_trip::<Spc1>(&values, format)?,
            _ => typed_round_trip::<Rbe2>(&values, format)?,
        }
        let raw = RawCard::from_values(name, &values);
        let vals = match name {
            "SET1" => Set1::from_raw(&raw, &mut Vec::new()).unwrap().to_values(),
            "AELIST" => Aelist::from_raw(&raw, &mut Vec::new()).unwrap().to_values(),
            "SPC1" => Spc1::from_raw(&raw, &mut Vec::new()).unwrap().to_values(),
            _ => Rbe2::from_raw(&raw, &mut Vec::new()).unwrap().to_values(),
        };
        for (i, v) in vals.iter().enumerate() {
            if *v == Value::Char("THRU".into()) {
                let pos = i % 8 + 1;
                prop_assert!((2..=7).contains(&pos), "THRU at data position {} of its line: {:?}", pos, vals);
            }
        }
    }
}
