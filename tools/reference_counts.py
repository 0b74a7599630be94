#!/usr/bin/env python3
"""Writes crates/validation/data/bulk_counts.json: the card counts of every shared deck, read by an
independent reader (pyNastran's read_bdf; for COSMIC decks, which pyNastran rejects because of
`APP AERO`, the shared f06_tools/cards.py inventory). Run from the repository root:

    pip install pyNastran==1.4.1
    python3 tools/reference_counts.py ../shared/validation

The validation suite compares aeroflutter's counts with these.
"""
import contextlib, io, json, os, subprocess, sys

DECKS = [
    "nastran/swept15_tnd1824/msc_pt145/pt145.bdf",
    "nastran/swept15_tnd1824/nastran95/d10021a.inp",
    "nastran/swept15_tnd1824/nastran95/d10022a.inp",
    "nastran/swept15_tnd1824/nastran95/d10023a.inp",
    "nastran/two_mode_plate_0012/0012_flutter.bdf",
    "nastran/bah_plane_si/bah_plane.bdf",
    "nastran/bah_plane_si/bah_plane2.bdf",
    "nastran/bah_plane_si/bah_plane_qhh.bdf",
    "nastran/goland_femap/golandsimple/flutter.bdf",
    "nastran/goland_femap/golandsimple/goland.bdf",
    "nastran/goland_femap/folandwing/flutterail.bdf",
] + [f"nastran/pazy_aepw3/{d}/{f}" for d in ("01_TipMass1_2DAero", "02_TipMass1_3DAero",
     "03_TipMass0_2DAero", "04_TipMass0_3DAero") for f in ("sol145.dat", "fem.bdf")] + [
    "zaero/ha145_15deg_swept_wing/ha145e_structure_from_f06_echo.bdf",
    "zaero/ha145_15deg_swept_wing/ha145fb_structure_from_f06_echo.bdf",
    "zaero/ha145_15deg_swept_wing/ha145g_structure_from_f06_echo.bdf",
    "zaero/ha145_15deg_swept_wing/pt145_msc_tpl_beam_model.bdf",
    "structure/agard445/mystran_shell_model/aeroelastic.dat",
]


def pynastran_counts(path):
    from pyNastran.bdf.bdf import read_bdf
    last = None
    for punch in (False, True):
        try:
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                model = read_bdf(path, xref=False, punch=punch, debug=None)
            return {k: v for k, v in model.card_count.items() if k != "ENDDATA"}
        except Exception as e:  # pyNastran rejects some valid decks (COSMIC APP AERO)
            last = e
    raise last


def inventory_counts(root, path):
    tool = os.path.join(root, "nastran/f06_tools/cards.py")
    out = subprocess.run([sys.executable, tool, path], capture_output=True, text=True).stdout
    line = [l for l in out.splitlines() if ":" in l and not l.startswith("###")][0]
    return {k: int(v) for k, v in (t.split(":") for t in line.split())}


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "../shared/validation"
    result = {}
    for rel in DECKS:
        path = os.path.join(root, rel)
        try:
            counts, source = pynastran_counts(path), "pyNastran read_bdf"
        except Exception as e:
            counts, source = inventory_counts(root, path), f"f06_tools/cards.py (pyNastran: {str(e)[:60]})"
        result[rel] = {"source": source, "cards": dict(sorted(counts.items()))}
    out = os.path.join(os.path.dirname(__file__), "..", "crates/validation/data/bulk_counts.json")
    with open(out, "w") as f:
        json.dump(result, f, indent=1)
        f.write("\n")
    print(f"wrote {len(result)} decks to {os.path.normpath(out)}")


if __name__ == "__main__":
    main()
