#!/usr/bin/env python3
"""Summarises the push of mission traces (`felis mission --trace T.csv --json > T.json`), per
strategy: the foot sensor's idle reading, when the foot leaves the ground and meets the rock, how
fast it is then, the peak foot/rock force against the sensor's rise over idle, and how far the rock
went. Usage: scripts/push-traces.py DIR (files NAME-STRATEGY-SEED.csv with NAME-STRATEGY-SEED.json
beside them). Reads what `felis mission` wrote; computes nothing the metrics do not define."""
import csv, json, math, pathlib, statistics, sys
from collections import defaultdict

IDLE_WINDOW_S = 0.25  # mission::metrics::IDLE_WINDOW_S
TOUCH_N = 25.0

def trial(csv_path):
    rows = list(csv.DictReader(open(csv_path)))
    f = lambda r, k: float(r[k]) if r[k] not in ("", None) else None
    push = [i for i, r in enumerate(rows) if r["phase"] == "Push"]
    if not push:
        return None
    t0 = f(rows[push[0]], "t_s")
    idle = [f(r, "fr_foot_sensor_n") for r in rows[: push[0]] if r["phase"] == "Pedipulate" and f(r, "t_s") >= t0 - IDLE_WINDOW_S]
    idle = statistics.mean(idle) if idle else 0.0
    pr = [rows[i] for i in push]
    lift = next((f(r, "t_s") - t0 for r in pr if f(r, "fr_foot_sensor_n") < 2.0 and f(r, "fr_foot_rock_peak_n") < 2.0), None)
    k_contact = next((k for k, r in enumerate(pr) if f(r, "fr_foot_rock_peak_n") > 2.0), None)
    speed = None
    if k_contact is not None and k_contact > 0:
        a, b = pr[k_contact - 1], pr[k_contact]
        dt = f(b, "t_s") - f(a, "t_s")
        speed = math.dist([f(a, c) for c in ("foot_x", "foot_y", "foot_z")], [f(b, c) for c in ("foot_x", "foot_y", "foot_z")]) / dt
    def rock_w(r):
        yaw, bx, by = f(r, "yaw_rad"), f(r, "base_x_w"), f(r, "base_y_w")
        x, y = f(r, "rock_x"), f(r, "rock_y")
        return (bx + math.cos(yaw) * x - math.sin(yaw) * y, by + math.sin(yaw) * x + math.cos(yaw) * y)
    disp = math.dist(rock_w(pr[0]), rock_w(rows[-1]))
    foot_rock = max(f(r, "fr_foot_rock_peak_n") for r in pr)
    rise = max(f(r, "fr_foot_sensor_peak_n") for r in pr) - idle
    rep = json.load(open(csv_path.with_suffix(".json")))
    return {
        "idle_n": idle,
        "lift_s": lift,
        "contact_s": None if k_contact is None else f(pr[k_contact], "t_s") - t0,
        "speed_mps": speed,
        "foot_rock_n": foot_rock,
        "rise_n": rise,
        "disp_m": disp,
        "push_x_m": (rep.get("push_point_c") or [None])[0],
        "slide_n": (rep.get("rock") or {}).get("slide_force_n"),
        "touch": rep.get("touch"),
        "wp1_m": (rep.get("waypoint_errors_m") or [None, None])[1],
    }

def mean(v):
    v = [x for x in v if x is not None]
    return f"{statistics.mean(v):.3f}" if v else "-"

groups = defaultdict(list)
for p in sorted(pathlib.Path(sys.argv[1]).glob("*.csv")):
    name, rest = p.stem.split("-", 1)
    strategy = rest.rsplit("-", 1)[0]
    t = trial(p)
    if t:
        groups[(name, strategy)].append(t)
print("| run | strategy | pushed | touch | foot/rock >= 25 N | idle (N) | foot off ground (s) | meets rock (s) | foot speed then (m/s) | foot/rock peak (N) | sensor rise (N) | slides at (N) | rock disp (m) | push x (m) | WP1 (m) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (name, strategy), ts in sorted(groups.items()):
    print(f"| {name} | {strategy} | {len(ts)} | {sum(bool(t['touch']) for t in ts)} | {sum(t['foot_rock_n'] >= TOUCH_N for t in ts)} | "
          + " | ".join(mean([t[k] for t in ts]) for k in ("idle_n", "lift_s", "contact_s", "speed_mps", "foot_rock_n", "rise_n", "slide_n", "disp_m", "push_x_m", "wp1_m")) + " |")
