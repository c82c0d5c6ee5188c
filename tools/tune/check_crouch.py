#!/usr/bin/env python3
"""Held-out checks of a crouch table, on cases `tune.py crouch` never scores: 30 s from rest,
switched from the walk at 8 other moments, from run and in_place, random ground (3 seeds,
+-0.03 m), and back to the walk at 8 other moments. Prints the speed over the last 5 s and the
straighter knee's mean angle then, and whether each is in the band (0.5-1.5 m/s, knee below
-0.35 rad).

    python3 tools/tune/check_crouch.py human16 crates/simbicon/data/gaits/human16_crouch_walk.toml
"""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("BIPED2D", os.path.join(ROOT, "target", "release", "biped2d"))
char, gait = sys.argv[1], os.path.abspath(sys.argv[2])
def sim(text):
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(text)
    out = subprocess.run([BIN, "simulate", "--json", f.name], capture_output=True, text=True)
    os.unlink(f.name)
    return json.loads(out.stdout)
def sc(g, d, extra=""):
    return f'duration = {d}\ncharacter = "{char}"\ngait = {json.dumps(g)}\nsample_interval = 0.05\n{extra}'
def summary(r, name):
    if r["fell"]:
        print(f"{name:34s} FELL at {r['fall_time']:.1f}"); return False
    s = [q for q in r["samples"] if q["t"] >= r["sim_time"] - 5]
    v = (s[-1]["com"][0] - s[0]["com"][0]) / (s[-1]["t"] - s[0]["t"])
    k = sum(max(q["joints"]["left_knee"], q["joints"]["right_knee"]) for q in s) / len(s)
    ok = 0.5 <= v <= 1.5 and k < -0.35
    print(f"{name:34s} v {v:5.2f} m/s, straighter knee {k:6.2f} rad {'ok' if ok else 'OUT'}")
    return ok
good = total = 0
cases = [("rest 30 s", sc(gait, 30))]
for k in range(8):
    t = 7.03 + 0.1 * k
    cases.append((f"walk -> crouch at {t:.2f}", sc("walk", 20, f'[[command]]\ntime = {t}\ngait = {json.dumps(gait)}\n')))
for frm in ("run", "in_place"):
    cases.append((f"{frm} -> crouch at 6.5", sc(frm, 20, f'[[command]]\ntime = 6.5\ngait = {json.dumps(gait)}\n')))
for seed in (3, 7, 12):
    cases.append((f"random ground seed {seed}", sc(gait, 30, f'seed = {seed}\n[terrain]\nkind = "random"\nstart = 2.0\nmax_height = 0.03\nmin_length = 0.5\nmax_length = 1.0\n')))
for name, text in cases:
    total += 1; good += summary(sim(text), name)
back = 0
for k in range(8):
    t = 8.05 + 0.1 * k
    r = sim(sc(gait, 16, f'[[command]]\ntime = {t}\ngait = "walk"\n'))
    back += not r["fell"]
print(f"held out: {good} of {total} in band; crouch -> walk {back} of 8 without a fall")
