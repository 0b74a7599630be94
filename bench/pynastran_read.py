#!/usr/bin/env python3
"""Times pyNastran's read_bdf on the files given, for the Rust benchmark's comparison
(crates/model/benches/read.rs calls this with the same files). Exits 1 when pyNastran is missing.
Small files are read with cross-referencing (xref=True), large ones without, as in its own docs."""
import contextlib, io, os, resource, sys, time

try:
    from pyNastran.bdf.bdf import read_bdf
except ImportError:
    sys.exit(1)


def rss_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return 0


def read(path, xref):
    last = None
    for punch in (False, True):  # a bulk-only file needs punch=True, a full deck punch=False
        try:
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                return read_bdf(path, xref=xref, punch=punch, debug=None)
        except Exception as e:
            last = e
    raise last


for path in sys.argv[1:]:
    size = os.path.getsize(path)
    big = size > 50e6
    runs = 1 if big else 5
    base = rss_bytes()
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        model = read(path, xref=not big)
        times.append(time.perf_counter() - t)
        del model
    best = min(times)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - base
    what = "read (xref=False)" if big else "read + xref"
    print(f"   pyNastran {what}: {os.path.basename(path)} best {best * 1e3:.0f} ms of {runs} "
          f"= {size / best / 1e6:.1f} MB/s; peak memory above the interpreter's {peak / 1e6:.0f} MB "
          f"= {peak / size:.1f}x file", flush=True)
