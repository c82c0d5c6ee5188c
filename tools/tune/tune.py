#!/usr/bin/env python3
"""Tunes a two-state SIMBICON gait table with CMA-ES against headless `biped2d simulate` runs.

How the shipped `walk`, `human16_walk`, `rough` and `human16_rough` tables were found (see
tools/tune/README.md). Not part of the build or the tests.

    python3 tools/tune/tune.py rough biped7 --start crates/simbicon/data/gaits/walk.toml
    python3 tools/tune/tune.py walk human16 --gains --start crates/simbicon/data/gaits/human16_walk.toml

The best table so far is written to `tuned_<mode>_<character>.toml` after every generation.
"""
import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import tempfile
import tomllib

import cma
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("BIPED2D", os.path.join(ROOT, "target", "release", "biped2d"))

# name, gait key, search scale, lower bound, upper bound (state 0 then state 1; `acd`/`acv`
# are shared by both states)
PARAMS = [
    ("dur0", "duration", 0.05, 0.15, 0.6),
    ("cd0", "com_distance_gain", 0.3, -1, 3),
    ("cv0", "com_velocity_gain", 0.2, -1, 2),
    ("swh0", "swing_hip", 0.2, -0.5, 1.5),
    ("swk0", "swing_knee", 0.3, -2.5, -0.05),
    ("swa0", "swing_ankle", 0.2, -0.6, 1.0),
    ("stk0", "stance_knee", 0.1, -1.0, -0.02),
    ("sta0", "stance_ankle", 0.1, -0.5, 0.6),
    ("tor0", "torso", 0.05, -0.3, 0.3),
    ("cd1", "com_distance_gain", 0.3, -1, 4),
    ("cv1", "com_velocity_gain", 0.2, -1, 2),
    ("swh1", "swing_hip", 0.2, -1.5, 1.0),
    ("swk1", "swing_knee", 0.2, -2.0, -0.02),
    ("swa1", "swing_ankle", 0.2, -0.6, 1.0),
    ("stk1", "stance_knee", 0.1, -1.0, -0.02),
    ("sta1", "stance_ankle", 0.1, -0.5, 0.6),
    ("tor1", "torso", 0.05, -0.3, 0.3),
    ("acd", "ankle_com_distance_gain", 0.3, -3, 3),
    ("acv", "ankle_com_velocity_gain", 0.2, -2, 2),
]
# kp (N m/rad) of these targets, kd = kp / 10, with --gains
GAINS = [
    ("torso", 300.0, 150.0, 4000.0),
    ("swing_knee", 50.0, 40.0, 600.0),
    ("swing_hip", 50.0, 80.0, 600.0),
    ("stance_knee", 50.0, 150.0, 900.0),
]
MASS = {"biped7": 90.0, "human16": 70.0}


def read_start(path):
    """The parameter vector of a two-state symmetric gait file, its other targets, its gains."""
    g = tomllib.load(open(path, "rb"))
    s0, s1 = g["states"]
    x = []
    for name, key, *_ in PARAMS:
        st = s0 if name.endswith("0") or name in ("acd", "acv") else s1
        if key == "duration":
            x.append(st["duration"])
        elif key in st:
            x.append(st[key])
        else:
            x.append(st["targets"].get(key, 0.0))
    rest = [
        {k: v for k, v in st["targets"].items() if k not in {p[1] for p in PARAMS}}
        for st in (s0, s1)
    ]
    gains = s0.get("gains", {})
    return x, rest, gains


def gait_text(x, rest, gains):
    v = {p[0]: round(min(max(xi, p[3]), p[4]), 3) for p, xi in zip(PARAMS, x)}
    g = dict(gains)
    for (key, _, lo, hi), kp in zip(GAINS, x[len(PARAMS):]):
        kp = round(min(max(kp, lo), hi), 1)
        g[key] = {"kp": kp, "kd": round(kp / 10, 2)}
    gains_line = ""
    if g:
        gains_line = "gains = { " + ", ".join(
            f"{k} = {{ kp = {o['kp']}, kd = {o['kd']} }}" for k, o in g.items()) + " }\n"
    t = 'name = "tuned"\nsymmetric = true\ninitial_speed = 0.3\n'
    for i, end in ((0, 'end = "time"\nduration = %s\n' % v["dur0"]), (1, 'end = "contact"\n')):
        targets = {k: v[f"{n}{i}"] for n, k in
                   (("tor", "torso"), ("swh", "swing_hip"), ("swk", "swing_knee"),
                    ("swa", "swing_ankle"), ("stk", "stance_knee"), ("sta", "stance_ankle"))}
        targets.update(rest[i])
        t += "\n[[states]]\n" + end
        t += f"com_distance_gain = {v[f'cd{i}']}\ncom_velocity_gain = {v[f'cv{i}']}\n"
        t += f"ankle_com_distance_gain = {v['acd']}\nankle_com_velocity_gain = {v['acv']}\n"
        t += "targets = { " + ", ".join(f"{k} = {val}" for k, val in targets.items()) + " }\n"
        t += gains_line
    return t


def simulate(text):
    fd, path = tempfile.mkstemp(suffix=".toml")
    os.write(fd, text.encode())
    os.close(fd)
    out = subprocess.run([BIN, "simulate", "--json", path], capture_output=True, text=True)
    os.unlink(path)
    try:
        return json.loads(out.stdout)
    except json.JSONDecodeError:
        return None


def scenario(character, gait, duration, extra=""):
    return f'duration = {duration}\ncharacter = "{character}"\ngait = "{gait}"\n{extra}'


def terrain(kind, start=2.0, **keys):
    return f'[terrain]\nkind = "{kind}"\nstart = {start}\n' + "".join(
        f"{k} = {v}\n" for k, v in keys.items())


def rough_cases():
    """(name, extra scenario text, duration, distance that counts as crossed)."""
    cases = [("flat", "", 30, 20), ("flat 60 s", "", 60, 40),
             ("slope 10", terrain("slope", angle_deg=10.0), 40, 22),
             ("slope 5", terrain("slope", angle_deg=5.0), 35, 22),
             ("slope -15", terrain("slope", angle_deg=-15.0), 40, 22),
             ("step 0.10", terrain("step", height=0.10), 20, 6),
             ("step -0.40", terrain("step", height=-0.40), 20, 6)]
    for rise in (0.10, -0.10, 0.15, -0.15):
        cases.append((f"stairs {rise}", terrain("stairs", rise=rise, run=0.30, count=10), 30, 8))
    for start in (2.07, 2.13, 2.2, 2.27, 2.33):
        cases += [(f"slope 10 @{start}", terrain("slope", start, angle_deg=10.0), 40, 22),
                  (f"slope -15 @{start}", terrain("slope", start, angle_deg=-15.0), 40, 22),
                  (f"step 0.10 @{start}", terrain("step", start, height=0.10), 20, 6),
                  (f"step -0.40 @{start}", terrain("step", start, height=-0.40), 20, 6)]
        for rise in (0.15, -0.15, 0.12, -0.12):
            cases.append((f"stairs {rise} @{start}",
                          terrain("stairs", start, rise=rise, run=0.30, count=10), 30, 8))
    for seed in range(1, 9):
        cases.append((f"random {seed}", f"seed = {seed}\n" + terrain(
            "random", max_height=0.06, min_length=0.5, max_length=1.0), 40, 30))
    return cases


def score_rough(character, gait_path):
    """Fraction of each course covered (0.9 at most if it fell); flat ground counts twice and
    its speed should stay within 0.25 m/s of 1 m/s."""
    total = 0.0
    for name, extra, duration, need in rough_cases():
        r = simulate(scenario(character, gait_path, duration, extra))
        if r is None:
            continue
        part = min(max(r["distance"], 0.0) / need, 1.0)
        if r["fell"]:
            part = min(part, 0.9)
        if name == "flat":
            part = 2 * part - 2 * max(0.0, abs(r["mean_speed"] - 1.0) - 0.25)
        total += part
    return total


def score_walk(character, gait_path, duration0, switches, in_place, stands):
    """Flat-ground speed near 1.05 m/s, cost of transport below 0.44, pushes of 1.05 and 0.7
    times 1.5 times the authors' demo (per kilogram) survived at 6 moments of the step both
    ways, gait switches to in_place, crouch_walk, run and rough (and back from rough) survived
    at `switches` moments of the stride, walk -> in_place at `in_place` more, and walk -> stand
    (entered within 2.8 s) -> walk at `stands` moments."""
    r = simulate(scenario(character, gait_path, 30))
    if r is None or r["fell"]:
        return -100.0
    total = -3 * max(0.0, abs(r["mean_speed"] - 1.05) - 0.15)
    total -= 10 * max(0.0, r["cost_of_transport"] - 0.44)
    scale = MASS[character] / 90.0
    passed = runs = 0
    for duration, force in ((0.1, 1271), (0.2, 665), (0.4, 333)):
        for phase in range(6):
            for direction in (1, -1):
                for factor in (1.05, 0.7):
                    push = (f"[[push]]\ntime = 4.0\nstate = 0\ndelay = {duration0 * phase / 6}\n"
                            f"force = [{direction * force * factor * scale}, 0.0]\n"
                            f"duration = {duration}\n")
                    rr = simulate(scenario(character, gait_path, 15.5 + duration, push))
                    passed += rr is not None and not rr["fell"]
                    runs += 1
    total += 10 * passed / runs
    passed = runs = 0
    for k in range(switches):
        t = 6.013 + 0.8 * k / switches
        for to in ("in_place", "crouch_walk", "run", "rough"):
            rr = simulate(scenario(character, gait_path, 12,
                                   f'[[command]]\ntime = {t}\ngait = "{to}"\n'))
            passed += rr is not None and not rr["fell"]
            runs += 1
        rr = simulate(scenario(character, "rough", 12,
                               f'[[command]]\ntime = {t}\ngait = "{gait_path}"\n'))
        passed += rr is not None and not rr["fell"]
        runs += 1
    if runs:
        total += 5 * passed / runs
    passed = 0
    for k in range(in_place):
        t = 6.01 + 0.8 * k / in_place
        rr = simulate(scenario(character, gait_path, 12,
                               f'[[command]]\ntime = {t}\ngait = "in_place"\n'))
        passed += rr is not None and not rr["fell"]
    if in_place:
        total += 5 * passed / in_place
    passed = 0
    for k in range(stands):
        t = 6.01 + 0.8 * k / stands
        rr = simulate(scenario(character, gait_path, 18,
                               f'sample_interval = 0.02\n[[command]]\ntime = {t}\ngait = "stand"\n'
                               f'[[command]]\ntime = 13.0\ngait = "{gait_path}"\n'))
        if rr is not None and not rr["fell"]:
            stand = [q["t"] for q in rr["samples"] if q["gait"] == "stand"]
            late = [q for q in rr["samples"] if q["t"] >= 15.0]
            speed = (late[-1]["com"][0] - late[0]["com"][0]) / (late[-1]["t"] - late[0]["t"])
            passed += bool(stand) and stand[0] - t < 2.8 and speed > 0.7
    if stands:
        total += 10 * passed / stands
    return total


def evaluate(job):
    mode, character, x, rest, gains, switches, in_place, stands = job
    text = gait_text(x, rest, gains)
    fd, path = tempfile.mkstemp(suffix=".toml")
    os.write(fd, text.encode())
    os.close(fd)
    try:
        if mode == "rough":
            return score_rough(character, path)
        duration0 = round(min(max(x[0], PARAMS[0][3]), PARAMS[0][4]), 3)
        return score_walk(character, path, duration0, switches, in_place, stands)
    finally:
        os.unlink(path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=["rough", "walk"])
    ap.add_argument("character", choices=sorted(MASS))
    ap.add_argument("--start", required=True, help="gait file to start from")
    ap.add_argument("--gains", action="store_true", help="also tune kp of torso, swing hip, knees")
    ap.add_argument("--sigma", type=float, default=1.0, help="initial step, in search scales")
    ap.add_argument("--generations", type=int, default=60)
    ap.add_argument("--switches", type=int, default=4, help="walk: moments per gait switch")
    ap.add_argument("--in-place", type=int, default=20, help="walk: moments of walk -> in_place")
    ap.add_argument("--stands", type=int, default=40, help="walk: moments of walk -> stand")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    x0, rest, gains = read_start(a.start)
    scales = [p[2] for p in PARAMS]
    if a.gains:
        for key, scale, *_ in GAINS:
            x0.append(gains.get(key, {"kp": 300.0})["kp"])
            scales.append(scale)
    x0, scales = np.array(x0), np.array(scales)
    es = cma.CMAEvolutionStrategy([0.0] * len(x0), a.sigma,
                                  {"popsize": 12, "seed": a.seed, "verb_disp": 0})
    best = (-np.inf, None)
    out = f"tuned_{a.mode}_{a.character}.toml"
    with cf.ProcessPoolExecutor(os.cpu_count()) as ex:
        for gen in range(a.generations):
            zs = es.ask()
            xs = [list(x0 + scales * np.array(z)) for z in zs]
            scores = list(ex.map(evaluate, [(a.mode, a.character, x, rest, gains,
                                             a.switches, a.in_place, a.stands)
                                            for x in xs]))
            es.tell(zs, [-s for s in scores])
            for x, s in zip(xs, scores):
                if s > best[0]:
                    best = (s, x)
                    with open(out, "w") as f:
                        f.write(gait_text(x, rest, gains))
            print(f"generation {gen}: best of generation {max(scores):.3f}, "
                  f"best so far {best[0]:.3f} ({out})", flush=True)


if __name__ == "__main__":
    main()
