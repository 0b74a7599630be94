#!/usr/bin/env python3
"""Times pyNastran's read_bdf (with cross-referencing) on the files given, for the Rust benchmark's
comparison (crates/model/benches/read.rs calls this). Exits 1 when pyNastran is not installed."""
import contextlib, io, os, resource, sys, time

try:
    from pyNastran.bdf.bdf import read_bdf
except ImportError:
    sys.exit(1)

for path in sys.argv[1:]:
    size = os.path.getsize(path)
    big = size > 50e6
    runs = 1 if big else 5
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()):
            model = read_bdf(path, xref=not big, punch=True, debug=None)
        times.append(time.perf_counter() - t)
        del model
    best = min(times)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    what = "read (xref=False)" if big else "read + xref"
    print(f"   pyNastran {what}: {os.path.basename(path)} best {best * 1e3:.0f} ms of {runs} "
          f"= {size / best / 1e6:.1f} MB/s; process peak memory {peak / 1e6:.0f} MB = {peak / size:.1f}x file")
