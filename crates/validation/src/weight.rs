//! The grid point weight generator (PARAM GRDPNT) against the MO matrix Nastran printed.

use std::path::Path;

/// Decks whose Nastran output holds a grid point weight table.
pub const CASES: &[(&str, &str)] = &[
    (
        "nastran/goland_femap/golandsimple/goland.bdf",
        "nastran/goland_femap/golandsimple/goland.f06",
    ),
    (
        "nastran/goland_femap/golandsimple/flutter.bdf",
        "nastran/goland_femap/golandsimple/flutter.f06",
    ),
    (
        "nastran/goland_femap/folandwing/flutterail.bdf",
        "nastran/goland_femap/folandwing/flutterail.f06",
    ),
    (
        "nastran/pazy_aepw3/01_TipMass1_2DAero/sol145.dat",
        "nastran/pazy_aepw3/01_TipMass1_2DAero/sol145.f06",
    ),
    (
        "nastran/pazy_aepw3/02_TipMass1_3DAero/sol145.dat",
        "nastran/pazy_aepw3/02_TipMass1_3DAero/sol145.f06",
    ),
    (
        "nastran/pazy_aepw3/03_TipMass0_2DAero/sol145.dat",
        "nastran/pazy_aepw3/03_TipMass0_2DAero/sol145.f06",
    ),
    (
        "nastran/pazy_aepw3/04_TipMass0_3DAero/sol145.dat",
        "nastran/pazy_aepw3/04_TipMass0_3DAero/sol145.f06",
    ),
];

/// The reference point and MO of the first grid point weight table of an F06.
pub fn reference_mo(text: &str) -> Option<(i32, [[f64; 6]; 6])> {
    let mut lines = text
        .lines()
        .skip_while(|l| !l.contains("G R I D   P O I N T   W E I G H T   G E N E R A T O R"));
    lines.next()?;
    let reference = lines
        .next()?
        .split_once("REFERENCE POINT =")?
        .1
        .trim()
        .parse()
        .ok()?;
    let mut mo = [[0.0; 6]; 6];
    let rows: Vec<Vec<f64>> = lines
        .skip_while(|l| l.trim() != "M O")
        .skip(1)
        .take(6)
        .map(|l| {
            l.replace('*', " ")
                .split_whitespace()
                .filter_map(|t| t.parse().ok())
                .collect()
        })
        .collect();
    if rows.len() != 6 || rows.iter().any(|r| r.len() != 6) {
        return None;
    }
    for (i, r) in rows.iter().enumerate() {
        mo[i].copy_from_slice(r);
    }
    Some((reference, mo))
}

/// Compares every case's MO; each entry within 1e-5 of √(MO_ii MO_jj). Returns (passed, failed).
pub fn run(root: &Path) -> (usize, usize) {
    let (mut pass, mut fail) = (0, 0);
    println!("\nGrid point weight generator against Nastran's MO (target: every entry within 1e-5 of √(MO_ii·MO_jj)).");
    for (deck_path, f06) in CASES {
        if !root.join(deck_path).is_file() || !root.join(f06).is_file() {
            println!("\n{deck_path}  SKIPPED: not in this copy of the validation data");
            continue;
        }
        let text = std::fs::read_to_string(root.join(f06)).unwrap_or_default();
        let Some((reference, mo_ref)) = reference_mo(&text) else {
            println!("\n{deck_path}  FAIL: no grid point weight table in {f06}");
            fail += 1;
            continue;
        };
        println!("\n{deck_path}  (reference {f06}, point {reference})");
        let result = aeroflutter_bulk::read_file(root.join(deck_path))
            .map_err(|e| e.to_string())
            .and_then(|deck| {
                let (model, _) = aeroflutter_model::build(&deck);
                let model = model.ok_or("the deck has errors")?;
                let sub = &deck.case.resolved_subcases()[0];
                let system = aeroflutter_structure::System::build(&deck, &model, &sub.requests)
                    .map_err(|e| e.first().map(ToString::to_string).unwrap_or_default())?;
                aeroflutter_structure::weight::grid_point_weight(&system, &model, reference)
                    .ok_or_else(|| format!("reference grid {reference} not in the model"))
            });
        let w = match result {
            Ok(w) => w,
            Err(e) => {
                println!("  FAIL: {e}");
                fail += 1;
                continue;
            }
        };
        let mut worst: f64 = 0.0;
        for i in 0..6 {
            for j in 0..6 {
                let scale = (mo_ref[i][i] * mo_ref[j][j]).abs().sqrt();
                if scale > 0.0 {
                    worst = worst.max((w.mo[i][j] - mo_ref[i][j]).abs() / scale);
                }
            }
        }
        println!("  {:>6} {:>16} {:>16}", "entry", "reference", "ours");
        for (i, label) in ["M", "M", "M", "Ixx", "Iyy", "Izz"].iter().enumerate() {
            println!(
                "  {:>6} {:>16.7e} {:>16.7e}",
                format!("{label}{}", i + 1),
                mo_ref[i][i],
                w.mo[i][i]
            );
        }
        for (i, j, label) in [(0, 4, "M z"), (1, 5, "M x"), (2, 3, "M y"), (3, 4, "Ixy")] {
            println!(
                "  {:>6} {:>16.7e} {:>16.7e}",
                label, mo_ref[i][j], w.mo[i][j]
            );
        }
        if worst <= 1e-5 {
            pass += 1;
            println!("  ok: largest difference {worst:.2e} of √(MO_ii·MO_jj)");
        } else {
            fail += 1;
            println!("  FAIL: largest difference {worst:.2e} of √(MO_ii·MO_jj)");
        }
    }
    (pass, fail)
}
