#!/usr/bin/env python3
"""Tunes a two-state SIMBICON gait table with CMA-ES against headless `biped2d simulate` runs.

How the shipped `walk`, `human16_walk`, `rough` and `human16_rough` tables were found (see
tools/tune/README.md). Not part of the build or the tests.

    python3 tools/tune/tune.py rough biped7 --start crates/simbicon/data/gaits/walk.toml
    python3 tools/tune/tune.py walk human16 --gains --start crates/simbicon/data/gaits/human16_walk.toml
    python3 tools/tune/tune.py in_place human16 --start crates/simbicon/data/gaits/human16_in_place.toml

The best table so far is written to `tuned_<mode>_<character>.toml` after every generation.
"""
import argparse
import concurrent.futures as cf
import contextlib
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
# in_place and walk --speeds: the speed-tracking settings (speed_ramp, speed_stop_ramp and
# speed_cruise stay as in the start)
SPEED = [
    ("speed_integral_gain", 0.1, 0.0, 1.5),
    ("speed_integral_limit", 0.1, 0.0, 0.8),
    ("speed_integral_band", 0.1, 0.05, 2.0),
    ("speed_lean", 0.05, 0.0, 0.4),
    ("speed_cadence", 0.1, 0.0, 1.0),
    ("speed_feedforward", 0.1, -0.5, 1.5),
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
    header = {k: v for k, v in g.items() if k != "states"}
    return x, rest, gains, header


def gait_text(x, rest, gains, header=None, tune_gains=False, timed=False):
    """The gait file of parameter vector `x`: PARAMS, then GAINS' kp with `tune_gains`, then
    SPEED's values if `x` is longer; other top-level keys come from `header`. State 1 ends on
    contact, or with `timed` (a run) after state 0's duration too."""
    v = {p[0]: round(min(max(xi, p[3]), p[4]), 3) for p, xi in zip(PARAMS, x)}
    g = dict(gains)
    n = len(PARAMS)
    if tune_gains:
        for (key, _, lo, hi), kp in zip(GAINS, x[n:n + len(GAINS)]):
            kp = round(min(max(kp, lo), hi), 1)
            g[key] = {"kp": kp, "kd": round(kp / 10, 2)}
        n += len(GAINS)
    head = dict(header or {"name": "tuned", "symmetric": True, "initial_speed": 0.3})
    for (key, _, lo, hi), val in zip(SPEED, x[n:]):
        head[key] = round(min(max(val, lo), hi), 3)
    gains_line = ""
    if g:
        gains_line = "gains = { " + ", ".join(
            f"{k} = {{ kp = {o['kp']}, kd = {o['kd']} }}" for k, o in g.items()) + " }\n"
    t = "".join(f"{k} = {toml_value(val)}\n" for k, val in head.items())
    timed_end = 'end = "time"\nduration = %s\n' % v["dur0"]
    for i, end in ((0, timed_end), (1, timed_end if timed else 'end = "contact"\n')):
        targets = {k: v[f"{short}{i}"] for short, k in
                   (("tor", "torso"), ("swh", "swing_hip"), ("swk", "swing_knee"),
                    ("swa", "swing_ankle"), ("stk", "stance_knee"), ("sta", "stance_ankle"))}
        targets.update(rest[i])
        t += "\n[[states]]\n" + end
        t += f"com_distance_gain = {v[f'cd{i}']}\ncom_velocity_gain = {v[f'cv{i}']}\n"
        t += f"ankle_com_distance_gain = {v['acd']}\nankle_com_velocity_gain = {v['acv']}\n"
        t += "targets = { " + ", ".join(f"{k} = {val}" for k, val in targets.items()) + " }\n"
        t += gains_line
    return t


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(e) for e in v) + "]"
    return repr(float(v)) if not isinstance(v, int) else repr(v)


@contextlib.contextmanager
def temp_toml(text):
    """A temporary .toml file holding `text`, removed afterwards; yields its path."""
    fd, path = tempfile.mkstemp(suffix=".toml")
    os.write(fd, text.encode())
    os.close(fd)
    try:
        yield path
    finally:
        os.unlink(path)


def simulate(text):
    with temp_toml(text) as path:
        out = subprocess.run([BIN, "simulate", "--json", path], capture_output=True, text=True)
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


def score_walk(character, gait_path, duration0, switches, in_place, stands, slopes=False,
               slope_starts=1, speeds=None):
    """Flat-ground speed near 1.05 m/s, cost of transport below 0.44, pushes of 1.05 and 0.7
    times 1.5 times the authors' demo (per kilogram) survived at 6 moments of the step both
    ways, gait switches to in_place, crouch_walk, run and rough (and back from rough) survived
    at `switches` moments of the stride, walk -> in_place at `in_place` more, and walk -> stand
    (entered within 2.8 s) -> walk at `stands` moments; with `speeds` (a cost-of-transport
    weight), also `score_speeds`."""
    r = simulate(scenario(character, gait_path, 30))
    if r is None or r["fell"]:
        return -100.0
    total = -3 * max(0.0, abs(r["mean_speed"] - 1.05) - 0.15)
    total -= 10 * max(0.0, r["cost_of_transport"] - 0.44)
    if slopes:
        # 20 m along slopes of 3 and 5 degrees up and 10 down, 40 s each, from x = 2 m and
        # (with `slope_starts` > 1) from further on, so each is met at other moments of the
        # step: one start rewards a table that survives the descent by chance.
        for angle in (3.0, 5.0, -10.0):
            for k in range(slope_starts):
                start = round(2.0 + 0.067 * k, 3)
                rr = simulate(scenario(character, gait_path, 40,
                                       terrain("slope", start, angle_deg=angle)))
                if rr is not None:
                    need = start + 20.0 * np.cos(np.radians(angle))
                    part = min(max(rr["distance"], 0.0) / need, 1.0)
                    total += 3 * (min(part, 0.9) if rr["fell"] else part) / slope_starts
    total += 10 * pushes_survived(character, gait_path, duration0, (1.05, 0.7))
    if switches:
        pairs = [(gait_path, to) for to in ("in_place", "crouch_walk", "run", "rough")]
        pairs.append(("rough", gait_path))
        total += 5 * sum(switch_survival(character, a, b, switches, 12, first=6.013)
                         for a, b in pairs) / len(pairs)
    total += 5 * switch_survival(character, gait_path, "in_place", in_place, 12)
    total += 10 * stand_and_walk_again(character, gait_path, "stand", stands)
    if speeds is not None:
        total += score_speeds(character, gait_path, duration0, speeds)
    return total


def score_speeds(character, gait_path, duration0, cot_weight=30.0):
    """A walk that takes speed commands: tracks -0.5 to 1.5 m/s by 0.25 from the start (15 s
    each; the cost of transport at 1 m/s below 0.44, `cot_weight` per unit above), a plan of
    changing commands, and takes the pushes of `score_walk` (at 1.05 times 1.5 times the demo)
    while asked for 0.5 and 1.5 m/s."""
    total = 0.0
    speeds = [-0.5 + 0.25 * k for k in range(9)]
    for v in speeds:
        r = simulate(scenario(character, gait_path, 15,
                              f"sample_interval = 0.1\n[[command]]\ntime = 0.0\nspeed = {v}\n"))
        total += 10 / len(speeds) * tracking(r, [(v, 15.0)])[0]
        if v == 1.0 and r is not None and not r["fell"]:
            total -= cot_weight * max(0.0, r["cost_of_transport"] - 0.44)
    plan = [0.5, 1.0, 1.5, 1.0, 0.0, 0.5]
    r = simulate(scenario(character, gait_path, 15 * len(plan), "sample_interval = 0.1\n" + "".join(
        f"[[command]]\ntime = {15.0 * i}\nspeed = {v}\n" for i, v in enumerate(plan))))
    total += 3 * sum(tracking(r, [(v, 15.0 * (i + 1)) for i, v in enumerate(plan)])) / len(plan)
    total += 5 * sum(pushes_survived(character, gait_path, duration0, (1.05,),
                                     f"[[command]]\ntime = 0.0\nspeed = {speed}\n")
                     for speed in (0.5, 1.5))
    return total


def pushes_survived(character, gait_path, duration0, factors, extra=""):
    """Fraction survived of horizontal torso pushes of 0.1, 0.2 and 0.4 s at `factors` times 1.5
    times the authors' demo (per kilogram), at 6 moments of state 0 (lasting `duration0` s),
    both ways; `extra` scenario text (e.g. a speed command) goes before each push."""
    scale = MASS[character] / 90.0
    passed = runs = 0
    for duration, force in ((0.1, 1271), (0.2, 665), (0.4, 333)):
        for phase in range(6):
            for direction in (1, -1):
                for factor in factors:
                    push = (f"{extra}[[push]]\ntime = 4.0\nstate = 0\n"
                            f"delay = {duration0 * phase / 6}\n"
                            f"force = [{direction * force * factor * scale}, 0.0]\n"
                            f"duration = {duration}\n")
                    rr = simulate(scenario(character, gait_path, 15.5 + duration, push))
                    passed += rr is not None and not rr["fell"]
                    runs += 1
    return passed / runs


def switch_survival(character, start, to, moments, duration, first=6.01, speed=None):
    """Fraction of `duration` s runs of gait `start`, switched to `to` at `moments` moments of
    the stride (first + 0.8 k / moments s), asked for `speed` (m/s) then if given, that did
    not fall (0 for no moments)."""
    passed = 0
    command = "" if speed is None else f"speed = {speed}\n"
    for k in range(moments):
        t = first + 0.8 * k / moments
        rr = simulate(scenario(character, start, duration,
                               f'[[command]]\ntime = {t}\ngait = "{to}"\n{command}'))
        passed += rr is not None and not rr["fell"]
    return passed / moments if moments else 0.0


def stand_and_walk_again(character, walk, stand, moments):
    """Fraction of runs of `walk` switched to `stand` at `moments` moments of the stride that
    stood within 2.8 s and, asked to walk again at 13 s, walk faster than 0.7 m/s at 15-18 s."""
    passed = 0
    for k in range(moments):
        t = 6.01 + 0.8 * k / moments
        rr = simulate(scenario(character, walk, 18,
                               f'sample_interval = 0.02\n[[command]]\ntime = {t}\ngait = "{stand}"\n'
                               f'[[command]]\ntime = 13.0\ngait = "{walk}"\n'))
        start = stand_start(rr)
        passed += start is not None and start - t < 2.8 and mean_speed(rr, 15.0, 18.0) > 0.7
    return passed / moments if moments else 0.0


def stand_start(report):
    """When a run that did not fall first stood (s), or None."""
    if report is None or report["fell"]:
        return None
    return next((q["t"] for q in report["samples"] if q["gait"] == "stand"), None)


def mean_speed(report, t0, t1):
    inside = [q for q in report["samples"] if t0 - 1e-9 <= q["t"] <= t1 + 1e-9]
    return (inside[-1]["com"][0] - inside[0]["com"][0]) / (inside[-1]["t"] - inside[0]["t"])


def tracking(report, segments):
    """Per (command, end time) segment: 1 if the mean speed over its last 5 s is within
    0.07 m/s of the command, falling to 0 at 0.2 m/s off; 0 for all after a fall."""
    if report is None or report["fell"]:
        return [0.0] * len(segments)
    return [max(0.0, min(1.0, 1.0 - (abs(mean_speed(report, end - 5.0, end) - v) - 0.07) / 0.13))
            for v, end in segments]


def score_in_place(character, gait_path, walk, moments, stands, sources=(), source_speed=None):
    """A speed-taking stepping gait, also the approach of the stand: tracks -0.5, 0, 0.5, 1.0 and
    1.5 m/s from rest (15 s each), 0.5 m/s asked for at 5 moments, a plan of changing commands;
    `walk` -> it at `moments` moments of the stride, and each of `sources` -> it (asked for
    `source_speed` then, if given) at as many; walk -> stand (with it as the approach,
    entered within 2.8 s) -> walk at `stands` moments; stepping in place at rest -> stand
    (entered within 1.5 s, then still) at 5 moments."""
    total = 0.0
    for v in (-0.5, 0.0, 0.5, 1.0, 1.5):
        r = simulate(scenario(character, gait_path, 15,
                              f"sample_interval = 0.1\n[[command]]\ntime = 0.0\nspeed = {v}\n"))
        total += 2 * tracking(r, [(v, 15.0)])[0]
    for k in range(5):
        t = 5.0 + 0.2 * k
        r = simulate(scenario(character, gait_path, 20,
                              f"sample_interval = 0.1\n[[command]]\ntime = {t}\nspeed = 0.5\n"))
        total += 0.6 * tracking(r, [(0.5, 20.0)])[0]
    plan = [0.5, 1.0, 1.5, 1.0, 0.0, 0.5]
    r = simulate(scenario(character, gait_path, 15 * len(plan), "sample_interval = 0.1\n" + "".join(
        f"[[command]]\ntime = {15.0 * i}\nspeed = {v}\n" for i, v in enumerate(plan))))
    total += 3 * sum(tracking(r, [(v, 15.0 * (i + 1)) for i, v in enumerate(plan)])) / len(plan)
    total += 5 * switch_survival(character, walk, gait_path, moments, 14)
    for source in sources:
        total += 5 * switch_survival(character, source, gait_path, moments, 14, speed=source_speed)
    stand_text = open(os.path.join(ROOT, "crates", "simbicon", "data", "gaits", "stand.toml")).read()
    with temp_toml(stand_text.replace('approach = "in_place"',
                                      f"approach = {json.dumps(gait_path)}")) as stand:
        total += 10 * stand_and_walk_again(character, walk, stand, stands)
        passed = 0
        for k in range(5):
            t = 6.0 + 0.1 * k
            rr = simulate(scenario(character, gait_path, t + 6.0,
                                   f'sample_interval = 0.02\n[[command]]\ntime = {t}\ngait = "{stand}"\n'))
            start = stand_start(rr)
            passed += (start is not None and start - t < 1.4
                       and abs(mean_speed(rr, t + 2.5, t + 6.0)) < 0.003)
        total += 5 * passed / 5
    return total


def crouch_speed(report, t0, t1):
    """Mean speed over t0..t1 (s) and how bent the straighter knee is on average then (rad,
    negative is flexion), or None after a fall."""
    if report is None or report["fell"]:
        return None
    inside = [q for q in report["samples"] if t0 - 1e-9 <= q["t"] <= t1 + 1e-9]
    knee = sum(max(q["joints"]["left_knee"], q["joints"]["right_knee"]) for q in inside)
    return mean_speed(report, t0, t1), knee / len(inside)


def band(v, lo, hi, slack):
    """1 inside lo..hi, falling to 0 at `slack` outside."""
    return max(0.0, 1.0 - max(lo - v, v - hi, 0.0) / slack)


def switched_runs(character, sources, gait_path, moments):
    """Reports (sampled every 0.05 s) of 20 s runs of each of `sources`, switched to `gait_path`
    at `moments` moments of the stride (6.01 + 0.8 k / moments s)."""
    runs = []
    for source in sources:
        for k in range(moments):
            t = 6.01 + 0.8 * k / moments
            switch = f"[[command]]\ntime = {t}\ngait = {json.dumps(gait_path)}\n"
            runs.append(simulate(scenario(character, source, 20,
                                          "sample_interval = 0.05\n" + switch)))
    return runs


def score_crouch(character, gait_path, moments):
    """A crouch walk: from rest and switched from the walk at `moments` moments of the stride,
    the mean speed over the last 5 s inside 0.6-1.4 m/s, the straighter knee bent by 0.35 rad or
    more on average; back to the walk without a fall."""
    total = 0.0
    runs = [simulate(scenario(character, gait_path, 15, "sample_interval = 0.05\n"))]
    runs += switched_runs(character, ("walk",), gait_path, moments)
    for r in runs:
        got = crouch_speed(r, r["sim_time"] - 5.0, r["sim_time"]) if r else None
        if got is not None:
            v, knee = got
            total += band(v, 0.6, 1.4, 0.5) * (0.5 + 0.5 * band(-knee, 0.35, 3.0, 0.2))
    total = 10 * total / len(runs)
    total += 3 * switch_survival(character, gait_path, "walk", max(moments, 1), 12)
    return total


RUN_SOURCES = ("walk", "crouch_walk", "in_place", "backwards", "stand")


def score_run(character, gait_path, moments):
    """A run: from rest (initial speed 0, 15 s) and switched from each of RUN_SOURCES at
    `moments` moments of the stride (20 s), the speed over the last 5 s inside 1.6-3.0 m/s and
    at least 5 % of the run in flight (no foot down); back to the walk without a fall."""
    runs = [simulate(scenario(character, gait_path, 15,
                              "initial_speed = 0.0\nsample_interval = 0.05\n"))]
    runs += switched_runs(character, RUN_SOURCES, gait_path, moments)
    total = 0.0
    for r in runs:
        if r is None or r["fell"]:
            continue
        t1 = r["sim_time"]
        total += (band(mean_speed(r, t1 - 5.0, t1), 1.6, 3.0, 0.4)
                  * (0.5 + 0.5 * band(r["flight_fraction"], 0.05, 1.0, 0.05)))
    total = 10 * total / len(runs)
    total += 3 * switch_survival(character, gait_path, "walk", max(moments, 1), 12)
    return total


# Normal adult sagittal gait (capability 4 of issue 26): the ranges the natural walk aims at.
# (low, high, slack): each score falls to 0 at `slack` outside.
NATURAL = {"speed": (1.2, 1.4, 0.3), "step_length": (0.62, 0.80, 0.2),
           "cadence": (97.0, 120.0, 30.0), "stance_knee": (-5.0, 10.0, 25.0),
           "swing_knee": (50.0, 70.0, 25.0), "hip_excursion": (35.0, 50.0, 30.0),
           "torso": (0.0, 6.0, 10.0)}


def gait_figures(report, t0):
    """Sagittal figures of a run that did not fall, from `t0` (s) on: speed (m/s), step length
    (m), cadence (steps/min), the straightest and the most bent knee (flexion, degrees: the
    least of each knee's stride, the most of either), hip excursion (degrees, the larger leg's)
    and the torso's largest lean (degrees); None after a fall."""
    if report is None or report["fell"]:
        return None
    inside = [q for q in report["samples"] if q["t"] >= t0 - 1e-9]
    flex = {k: [-np.degrees(q["joints"][k]) for q in inside] for k in ("left_knee", "right_knee")}
    hips = {k: [np.degrees(q["joints"][k]) for q in inside] for k in ("left_hip", "right_hip")}
    return {"speed": mean_speed(report, t0, report["sim_time"]),
            "step_length": report["mean_step_length"],
            "cadence": 60.0 / report["mean_step_time"],
            "stance_knee": max(min(v) for v in flex.values()),
            "swing_knee": max(max(v) for v in flex.values()),
            "hip_excursion": max(max(v) - min(v) for v in hips.values()),
            "torso": max(abs(np.degrees(q["torso_angle"])) for q in inside)}


def score_natural(character, gait_path, moments):
    """A walk inside NATURAL's ranges over the last 15 s of 25 s (10 points), surviving the
    pushes of 0.7 times 1.5 times the demo (5) and switches to the walk and the stand at
    `moments` moments of the stride (3 each)."""
    figures = gait_figures(simulate(scenario(character, gait_path, 25,
                                             "sample_interval = 0.01\n")), 10.0)
    if figures is None:
        return -100.0
    total = 10 * np.mean([band(figures[k], *NATURAL[k]) for k in NATURAL])
    duration0 = tomllib.loads(open(gait_path).read())["states"][0]["duration"]
    total += 5 * pushes_survived(character, gait_path, duration0, (0.7,))
    total += 3 * switch_survival(character, gait_path, "walk", moments, 12)
    total += 3 * stand_and_walk_again(character, gait_path, "stand", moments)
    return total


def evaluate(job):
    mode, character, x, rest, gains, header, tune_gains, a = job
    with temp_toml(gait_text(x, rest, gains, header, tune_gains, a["timed"])) as path:
        if mode == "rough":
            return score_rough(character, path)
        if mode == "in_place":
            return score_in_place(character, path, a["walk"], a["in_place"], a["stands"],
                                  a["sources"], a["source_speed"])
        if mode == "run":
            return score_run(character, path, a["switches"])
        if mode == "crouch":
            return score_crouch(character, path, a["switches"])
        if mode == "natural":
            return score_natural(character, path, a["switches"])
        duration0 = round(min(max(x[0], PARAMS[0][3]), PARAMS[0][4]), 3)
        return score_walk(character, path, duration0, a["switches"], a["in_place"], a["stands"],
                          a["slopes"], a["slope_starts"], a["speeds"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=["rough", "walk", "in_place", "crouch", "run", "natural"])
    ap.add_argument("character", choices=sorted(MASS))
    ap.add_argument("--start", required=True, help="gait file to start from")
    ap.add_argument("--gains", action="store_true", help="also tune kp of torso, swing hip, knees")
    ap.add_argument("--sigma", type=float, default=1.0, help="initial step, in search scales")
    ap.add_argument("--generations", type=int, default=60)
    ap.add_argument("--switches", type=int, default=4, help="walk: moments per gait switch")
    ap.add_argument("--in-place", type=int, default=20,
                    help="walk, in_place: moments of walk -> in_place")
    ap.add_argument("--stands", type=int, default=40,
                    help="walk, in_place: moments of walk -> stand")
    ap.add_argument("--walk", default="walk", help="in_place: the walk it is switched from")
    ap.add_argument("--from", dest="sources", default="",
                    help="in_place: more gaits it is switched from, comma-separated")
    ap.add_argument("--from-speed", type=float, default=None,
                    help="in_place: the speed (m/s) asked for on those switches")
    ap.add_argument("--slopes", action="store_true",
                    help="walk: also 20 m up 3 and 5 degrees and down 10")
    ap.add_argument("--slope-starts", type=int, default=1,
                    help="walk: with --slopes, start each slope at this many places")
    ap.add_argument("--speeds", action="store_true",
                    help="walk: a speed-taking walk (the start's header kept): also tune its "
                         "speed settings against speed commands and pushes while commanded")
    ap.add_argument("--cot-weight", type=float, default=30.0,
                    help="walk --speeds: score lost per unit of cost of transport above 0.44 "
                         "at 1 m/s")
    ap.add_argument("--speed-only", action="store_true",
                    help="walk --speeds: tune only the speed settings, the table kept")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--ray", nargs="?", const=True, default=None, metavar="ADDRESS",
                    help="score each generation as Ray tasks: a local Ray, or the cluster at "
                         "ADDRESS (every node needs the biped2d binary at $BIPED2D)")
    a = ap.parse_args()
    x0, rest, gains, header = read_start(a.start)
    scales = [p[2] for p in PARAMS]
    if a.gains:
        for key, scale, *_ in GAINS:
            x0.append(gains.get(key, {"kp": 300.0})["kp"])
            scales.append(scale)
    # walk and rough candidates get a plain header; in_place keeps the start's (takes_speed,
    # ramps) and tunes the speed-tracking settings too.
    if a.mode == "in_place" or a.speeds:
        for key, scale, *_ in SPEED:
            # absent keys: the gait's defaults (a band of 2 m/s integrates every error)
            x0.append(header.get(key, 2.0 if key == "speed_integral_band" else 0.0))
            scales.append(scale)
    elif a.mode not in ("crouch", "run", "natural"):
        header = None
    timed = tomllib.load(open(a.start, "rb"))["states"][1]["end"] == "time"
    counts = {"timed": timed, "sources": [g for g in a.sources.split(",") if g],
              "source_speed": a.from_speed, "walk": a.walk, "switches": a.switches,
              "in_place": a.in_place, "stands": a.stands,
              "slopes": a.slopes, "slope_starts": a.slope_starts,
              "speeds": a.cot_weight if a.speeds else None}
    if a.speed_only:
        scales[:len(scales) - len(SPEED)] = [0.0] * (len(scales) - len(SPEED))
    x0, scales = np.array(x0), np.array(scales)
    free = np.flatnonzero(scales)
    es = cma.CMAEvolutionStrategy([0.0] * len(free), a.sigma,
                                  {"popsize": 12, "seed": a.seed, "verb_disp": 0})
    best = (-np.inf, None)
    out = f"tuned_{a.mode}_{a.character}.toml"
    if a.ray is not None:
        import ray

        ray.init(address=None if a.ray is True else a.ray, include_dashboard=False)
        task = ray.remote(evaluate)

        def score_all(jobs):
            # In order: the same scores, and so the same search, as on one machine.
            return ray.get([task.remote(job) for job in jobs])
    else:
        pool = cf.ProcessPoolExecutor(os.cpu_count())

        def score_all(jobs):
            return list(pool.map(evaluate, jobs))
    for gen in range(a.generations):
        zs = es.ask()
        xs = []
        for z in zs:
            step = np.zeros(len(x0))
            step[free] = z
            xs.append(list(x0 + scales * step))
        scores = score_all([(a.mode, a.character, x, rest, gains, header, a.gains, counts)
                            for x in xs])
        es.tell(zs, [-s for s in scores])
        for x, s in zip(xs, scores):
            if s > best[0]:
                best = (s, x)
                with open(out, "w") as f:
                    f.write(gait_text(x, rest, gains, header, a.gains, timed))
        print(f"generation {gen}: best of generation {max(scores):.3f}, "
              f"best so far {best[0]:.3f} ({out})", flush=True)


if __name__ == "__main__":
    main()
