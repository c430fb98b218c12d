#!/usr/bin/env python3
"""Benchmarks of the Python package (`make bench-python`): what a `Controller.step` call costs
from Python against the Rust tick it runs, and MuJoCo's closed-loop real-time factor.

1. The control tick along the trajectory of benches/controller.rs
   (`tick_qp_generated_trajectory`): the body swaying 1 cm at 1 Hz with a sideways velocity
   error, 1 kHz, consecutive ticks warm-started. Per call: the wall time of `step` seen from
   Python (arrays in, a Tick out) and the tick's own time measured inside Rust
   (`Tick.tick_time_us`); their ratio is the binding's overhead (goal: under 2x).
2. The shipped scenarios on MuJoCo and on the project's compliant plant: simulated time over
   wall time, the controller in the loop.

Run it on a quiet machine; it prints a Markdown table.
"""

from __future__ import annotations

import os
import platform
import statistics
import time

import numpy as np

import quadbal
import quadbal.mujoco


def trajectory(nominal: np.ndarray):
    w = 2 * np.pi
    for k in range(1000):
        t = k * 1e-3
        q = nominal.copy()
        v = np.zeros(18)
        q[0] += 0.01 * np.sin(w * t)
        v[0] = 0.01 * w * np.cos(w * t)
        v[1] = -0.4
        yield q, v


def bench_step(stance: str, rounds: int = 5) -> tuple[float, float]:
    model = quadbal.Model.builtin("starleth")
    c = quadbal.Controller(model)
    ref = quadbal.Reference.at_rest(model.nominal_q)
    states = list(trajectory(model.nominal_q))
    for q, v in states:  # warm up: the first pass builds each set's active sets
        c.step(q, v, stance, ref)
    calls, inside = [], []
    for _ in range(rounds):
        rust = 0.0
        start = time.perf_counter_ns()
        for q, v in states:
            rust += c.step(q, v, stance, ref).tick_time_us
        calls.append((time.perf_counter_ns() - start) / 1e3 / len(states))
        inside.append(rust / len(states))
    return statistics.median(calls), statistics.median(inside)


def bench_loop(name: str, robot: str | None = None) -> tuple[float, float]:
    start = time.perf_counter()
    s = quadbal.mujoco.run(name, None, robot=robot, plots=False)
    mujoco_rtf = s["duration_s"] / (time.perf_counter() - start)
    scenario = quadbal.Scenario.load(name)
    if robot:
        scenario = scenario.with_robot(robot)
    scenario.plant = "compliant"
    start = time.perf_counter()
    c = quadbal.Simulation(scenario).run(plots=False)
    compliant_rtf = c["duration_s"] / (time.perf_counter() - start)
    return mujoco_rtf, compliant_rtf


def main() -> None:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    print(f"Machine: {cpu}, {os.cpu_count()} cores; Python {platform.python_version()}\n")
    print("| tick (starleth, trajectory) | Controller.step from Python (us) | the tick inside Rust (us) | ratio |")
    print("|---|---:|---:|---:|")
    for label, stance in [("four feet", "LF,RF,LH,RH"), ("three feet", "RF,LH,RH")]:
        call, inside = bench_step(stance)
        print(f"| {label} | {call:.1f} | {inside:.1f} | {call / inside:.2f}x |")
    print()
    print("| scenario (QP controller) | MuJoCo, real-time factor | compliant plant, real-time factor |")
    print("|---|---:|---:|")
    for name, robot in [("standing-push", None), ("oblique-push", None), ("walking-push", None),
                        ("standing-push", "go1")]:
        m, c = bench_loop(name, robot)
        print(f"| {name} ({robot or 'starleth'}) | {m:.1f}x | {c:.1f}x |")


if __name__ == "__main__":
    main()
