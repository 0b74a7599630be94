//! Any bytes as a deck: the reader and the model builder must report problems, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let deck = aeroflutter_bulk::read_str("fuzz.bdf", &text, None);
    let (_model, diags) = aeroflutter_model::build(&deck);
    for d in deck.diagnostics.iter().chain(&diags) {
        let _ = d.to_string();
    }
    let mut out = Vec::new();
    let _ = aeroflutter_bulk::write_deck(&deck, &mut out, aeroflutter_bulk::Format::Small);
});
