//! `cargo bench -p aeroflutter-model`: reading and cross-referencing speed and memory.
//!
//! 1. The Pazy wing `fem.bdf` (7007 GRID, ~8000 elements) from the shared validation data:
//!    read and cross-referenced; target under 50 ms.
//! 2. A generated deck of 1,000,000 GRID + 1,000,000 CQUAD4 (small field): read at ≥ 100 MB/s on one
//!    core with peak memory under 3× the file size.
//! 3. The same files through pyNastran's `read_bdf` (bench/pynastran_read.py), when Python has it,
//!    so that both are measured in one run. Set AEROFLUTTER_BENCH_NO_PYNASTRAN=1 to skip it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn status_kib(key: &str) -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find(|l| l.starts_with(key))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(0)
}

/// Resets the peak-RSS counter (Linux: writing 5 to clear_refs).
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

fn generate(path: &Path, n: usize) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
    // Bulk data only, as an INCLUDE file would be (pyNastran reads it with punch=True).
    writeln!(w, "$ generated: {n} x {n} grids on a torus of CQUAD4")?;
    writeln!(w, "MAT1    1       7.+10           .33     2700.\nPSHELL  1       1       .002    1               1")?;
    for i in 0..n {
        for j in 0..n {
            let id = i * n + j + 1;
            writeln!(
                w,
                "GRID    {id:<8}        {:<8}{:<8}0.",
                format!("{:.3}", i as f64 * 0.01),
                format!("{:.3}", j as f64 * 0.01)
            )?;
        }
    }
    for i in 0..n {
        for j in 0..n {
            let g = |a: usize, b: usize| (a % n) * n + (b % n) + 1;
            let eid = i * n + j + 1;
            writeln!(
                w,
                "CQUAD4  {eid:<8}1       {:<8}{:<8}{:<8}{:<8}",
                g(i, j),
                g(i + 1, j),
                g(i + 1, j + 1),
                g(i, j + 1)
            )?;
        }
    }
    writeln!(w, "ENDDATA")?;
    w.flush()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let workspace = manifest.join("../..");
    let shared = std::env::var_os("AEROFLUTTER_VALIDATION")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("../shared/validation"));
    let pazy = shared.join("nastran/pazy_aepw3/04_TipMass0_3DAero/fem.bdf");
    let mut files_for_python: Vec<PathBuf> = Vec::new();

    println!("== 1. Pazy fem.bdf: read + cross-reference (target < 50 ms)");
    if pazy.is_file() {
        let mut times = Vec::new();
        let mut ok = true;
        for _ in 0..20 {
            let t = Instant::now();
            let deck = aeroflutter_bulk::read_file(&pazy).expect("read");
            let (model, _) = aeroflutter_model::build(&deck);
            times.push(t.elapsed().as_secs_f64() * 1e3);
            ok &= model.is_some() && !deck.has_errors();
            std::hint::black_box(model);
        }
        let min = times.iter().cloned().fold(f64::INFINITY, f64::min);
        println!(
            "   aeroflutter: median {:.1} ms, min {:.1} ms over 20 runs ({}) -> {}",
            median(times.clone()),
            min,
            if ok { "no errors" } else { "ERRORS" },
            if median(times) < 50.0 {
                "meets target"
            } else {
                "MISSES target"
            }
        );
        files_for_python.push(pazy.clone());
    } else {
        println!("   SKIPPED: {} not found", pazy.display());
    }

    println!("== 2. Generated deck: 1,000,000 GRID + 1,000,000 CQUAD4 (targets >= 100 MB/s, peak memory < 3x file)");
    let dir = workspace.join("target/bench-data");
    std::fs::create_dir_all(&dir).expect("bench dir");
    let big = dir.join("grid_quad_1m.bdf");
    if !big.is_file() {
        let t = Instant::now();
        generate(&big, 1000).expect("generate");
        println!(
            "   generated {} in {:.1} s",
            big.display(),
            t.elapsed().as_secs_f64()
        );
    }
    let bytes = std::fs::metadata(&big).expect("size").len() as f64;
    let mut rates = Vec::new();
    let mut peak_ratio = 0.0f64;
    for run in 0..3 {
        reset_peak();
        let rss0 = status_kib("VmRSS:");
        let t = Instant::now();
        let deck = aeroflutter_bulk::read_file(&big).expect("read");
        let secs = t.elapsed().as_secs_f64();
        let peak = status_kib("VmHWM:").saturating_sub(rss0) as f64 * 1024.0;
        assert_eq!(
            (deck.bulk.grids.len(), deck.bulk.cquad4s.len()),
            (1_000_000, 1_000_000)
        );
        assert!(!deck.has_errors());
        let rate = bytes / secs / 1e6;
        rates.push(rate);
        peak_ratio = peak_ratio.max(peak / bytes);
        println!("   run {run}: read {:.0} MB in {:.2} s = {rate:.0} MB/s; peak memory {:.0} MB = {:.2}x file", bytes / 1e6, secs, peak / 1e6, peak / bytes);
        if run == 2 {
            let t = Instant::now();
            let (model, _) = aeroflutter_model::build(&deck);
            println!(
                "   cross-reference of the 2,000,000 cards: {:.2} s",
                t.elapsed().as_secs_f64()
            );
            std::hint::black_box(model);
        }
        drop(deck);
    }
    let r = median(rates);
    println!(
        "   aeroflutter: median {r:.0} MB/s -> {}; peak {peak_ratio:.2}x file -> {}",
        if r >= 100.0 {
            "meets target"
        } else {
            "MISSES target"
        },
        if peak_ratio < 3.0 {
            "meets target"
        } else {
            "MISSES target"
        }
    );
    files_for_python.push(big);

    println!("== 3. pyNastran read_bdf on the same files");
    if std::env::var_os("AEROFLUTTER_BENCH_NO_PYNASTRAN").is_some() {
        println!("   SKIPPED (AEROFLUTTER_BENCH_NO_PYNASTRAN is set)");
        return;
    }
    let script = workspace.join("bench/pynastran_read.py");
    // One Python process per file, so that each peak memory is that file's own.
    for f in &files_for_python {
        match std::process::Command::new("python3")
            .arg(&script)
            .arg(f)
            .status()
        {
            Ok(s) if s.success() => {}
            Ok(_) | Err(_) => {
                println!(
                    "   SKIPPED: python3 with pyNastran not available (pip install pyNastran)"
                );
                return;
            }
        }
    }
}
