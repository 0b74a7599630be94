#!/usr/bin/env python3
"""Side by side with CalculiX on the same shell model: a cantilevered square aluminium plate
(1 m, t = 5 mm) of N x N four-node shells, lowest 20 modes. Writes the Nastran deck for aeroflutter and
the .inp for CalculiX (S4 shells), runs both under /usr/bin/time, and prints both frequency lists, the
differences, the wall times and the peak memories.

    cargo build --release -p aeroflutter
    apt-get install calculix-ccx        # provides ccx
    python3 bench/calculix_modes.py [N]  # N = 130: 17,161 grids, 102,960 free DOFs
"""
import os, re, subprocess, sys, tempfile

N = int(sys.argv[1]) if len(sys.argv) > 1 else 130
NMODES = 20
here = os.path.dirname(os.path.abspath(__file__))
exe = os.path.join(here, "..", "target", "release", "aeroflutter")
work = tempfile.mkdtemp(prefix="aeroflutter-ccx-")
nid = lambda i, j: i * (N + 1) + j + 1

bdf = ["SOL 103", "CEND", "METHOD = 1", "SPC = 1", "BEGIN BULK", f"EIGRL,1,,,{NMODES}"]
inp = ["*NODE"]
for i in range(N + 1):
    for j in range(N + 1):
        x, y = i / N, j / N
        bdf.append(f"GRID,{nid(i, j)},,{x!r},{y!r},0.")
        inp.append(f"{nid(i, j)}, {x!r}, {y!r}, 0.")
inp.append("*ELEMENT, TYPE=S4, ELSET=EALL")
for i in range(N):
    for j in range(N):
        e, c = i * N + j + 1, (nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1))
        bdf.append(f"CQUAD4,{e},1,{c[0]},{c[1]},{c[2]},{c[3]}")
        inp.append(f"{e}, {c[0]}, {c[1]}, {c[2]}, {c[3]}")
bdf += ["PSHELL,1,1,.005,1,,1", "MAT1,1,7.+10,,.3,2700.", f"SPC1,1,123456,1,THRU,{N + 1}", "ENDDATA"]
inp += ["*NSET, NSET=FIX"] + [f"{nid(0, j)}," for j in range(N + 1)]
inp += ["*BOUNDARY", "FIX, 1, 6", "*MATERIAL, NAME=AL", "*ELASTIC", "7.e10, 0.3", "*DENSITY", "2700.",
        "*SHELL SECTION, ELSET=EALL, MATERIAL=AL", "0.005", "*STEP", "*FREQUENCY", f"{NMODES}", "*END STEP"]
open(os.path.join(work, "plate.bdf"), "w").write("\n".join(bdf) + "\n")
open(os.path.join(work, "plate.inp"), "w").write("\n".join(inp) + "\n")


def timed(cmd):
    r = subprocess.run(["/usr/bin/time", "-v"] + cmd, cwd=work, capture_output=True, text=True)
    wall = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", r.stderr)
    secs = (int(wall.group(1) or 0) * 3600 + int(wall.group(2)) * 60 + float(wall.group(3))) if wall else float("nan")
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
    return r, secs, (int(rss.group(1)) / 1024 if rss else float("nan"))


r, t_ours, m_ours = timed([exe, "run", "plate.bdf", "--out", "."])
if r.returncode != 0:
    sys.exit(f"aeroflutter failed:\n{r.stdout}\n{r.stderr}")
ours = [float(x) for x in re.findall(r"mode\s+\d+\s+([\d.eE+-]+) Hz", r.stdout)]
free = re.search(r"(\d+) free DOFs", r.stdout).group(1)
r, t_ccx, m_ccx = timed(["ccx", "-i", "plate"])
dat = open(os.path.join(work, "plate.dat")).read()
block = dat.split("E I G E N V A L U E   O U T P U T")[1].split("P A R T I C I P A T I O N")[0]
ccx = [float(l.split()[3]) for l in block.splitlines() if re.match(r"\s+\d+\s+[\d.E+-]+\s", l)][:NMODES]

print(f"cantilever plate, {N} x {N} shells, {free} free DOFs (aeroflutter), lowest {NMODES} modes; files in {work}")
print(f"{'mode':>4} {'CalculiX Hz':>14} {'aeroflutter Hz':>15} {'diff %':>8}")
worst = 0.0
for i, (c, o) in enumerate(zip(ccx, ours)):
    d = 100 * (o - c) / c
    worst = max(worst, abs(d))
    print(f"{i + 1:>4} {c:>14.5f} {o:>15.5f} {d:>8.3f}")
print(f"largest difference {worst:.3f}%")
print(f"wall time: aeroflutter {t_ours:.1f} s, CalculiX {t_ccx:.1f} s (ratio {t_ccx / t_ours:.2f})")
print(f"peak memory: aeroflutter {m_ours:.0f} MB, CalculiX {m_ccx:.0f} MB")
