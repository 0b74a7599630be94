//! Helpers shared by the structure crate's integration tests.

use aeroflutter_bulk::read_str;

/// The natural frequencies (Hz) of a deck given as text; the deck must be free of errors.
pub fn frequencies(deck: &str) -> Vec<f64> {
    let d = read_str("test.bdf", deck, None);
    assert!(!d.has_errors(), "{:?}", d.errors().collect::<Vec<_>>());
    let (model, diags) = aeroflutter_model::build(&d);
    assert!(model.is_some(), "{diags:?}");
    let sub = &d.case.resolved_subcases()[0];
    let m = aeroflutter_structure::normal_modes(&d, &model.unwrap(), &sub.requests).unwrap();
    m.modes.iter().map(|m| m.frequency_hz).collect()
}
