#!/usr/bin/env python3
"""How fast the environments step (README "The environment"). Prints tables; asserts nothing.

    PYTHONPATH=build/python python3 tests/bench/env_bench.py [--seconds 1.0] [--threads 2]

1. OctorotorEnv.step from a Python loop: environment steps per second (one core), with
   control_steps 1 and 10, rotor thrusts as actions (the plant only).
2. VectorEnv at n = 1, 64, 1024, 4096: vehicle-steps per second (one vehicle-step = one control
   step of one vehicle, here one RK4 step of its plant, dt_control = dt_plant = 1 ms), with
   rotor thrusts as actions (the plant only) and with a position setpoint flown by the IT2
   controller (the whole cascade in the loop); on `--threads` threads against one (the
   sequential batch), and against a Python loop over n single OctorotorEnvs (at most 1024 of
   them). The "per CPU-s" columns count per second of the process's CPU time.
"""

import argparse
import time

import numpy as np

from octosim.env import OctorotorEnv, VectorEnv

HOVER = 1.6 * 9.81 / 8
# Hover at the target in still air, with episodes long enough that resets do not count (the
# thrusts hold the nominal plant still; the controller holds it at the setpoint).
CONFIG = {"scenario": "hover", "initial_state": {"z": 1.5}, "disturbances": {"wind": "none", "gusts": []}}
TERMINATION = {"max_episode_steps": 10 ** 9}


def action_of(level, n):
    if level == "thrusts":
        return np.full((n, 8), HOVER)
    return np.tile([0.0, 0.0, 1.5, 0.0], (n, 1))


def rate(step, seconds, cpu=None):
    """Calls of step() per wall-clock second over about `seconds` (after one warm-up call); with a
    list `cpu`, the calls per second of this process's CPU time are appended to it (on a machine
    others load, the wall-clock figure of one thread is its share of a core)."""
    step()
    calls, t0, c0 = 0, time.perf_counter(), time.process_time()
    while True:
        step()
        calls += 1
        dt = time.perf_counter() - t0
        if dt >= seconds:
            if cpu is not None:
                cpu.append(calls / (time.process_time() - c0))
            return calls / dt


def single(seconds):
    print("OctorotorEnv.step from a Python loop (thrusts, one core)")
    print(f"{'control_steps':>14} {'env steps/s':>14} {'per CPU-s':>14} {'vehicle-steps/s':>16}")
    for cs in (1, 10):
        env = OctorotorEnv(CONFIG, control_steps=cs, termination=TERMINATION)
        env.reset(seed=0)
        a = np.full(8, HOVER)

        def step():  # as an agent's loop: a new episode when one ends
            if any(env.step(a)[2:4]):
                env.reset()

        cpu = []
        r = rate(step, seconds, cpu)
        print(f"{cs:>14} {r:>14,.0f} {cpu[0]:>14,.0f} {r * cs:>16,.0f}")


def vector(seconds, threads, control_steps):
    print(f"\nVectorEnv.step, control_steps {control_steps}: vehicle-steps/s")
    head = (f"{'action':>9} {'n':>5} {f'{threads} threads':>13} {'1 thread':>13} {'per CPU-s':>13} "
            f"{'speed-up':>9} {'Python loop':>13} {'per CPU-s':>13} {'batched/loop':>13}")
    print(head)
    for level in ("thrusts", "position"):
        for n in (1, 64, 1024, 4096):
            per = n * control_steps
            out, cpu = {}, []
            for t in (threads, 1):
                venv = VectorEnv(n, CONFIG, threads=t, copy=False, action=level, control_steps=control_steps,
                                 termination=TERMINATION)
                venv.reset(seed=0)
                a = action_of(level, n)
                out[t] = rate(lambda: venv.step(a), seconds, cpu if t == 1 else None) * per
            envs = [OctorotorEnv(CONFIG, action=level, control_steps=control_steps, termination=TERMINATION)
                    for _ in range(min(n, 1024))]
            for i, e in enumerate(envs):
                e.reset(seed=i)
            a1 = action_of(level, 1)[0]

            def loop():
                for e in envs:
                    if any(e.step(a1)[2:4]):
                        e.reset()

            py = rate(loop, seconds, cpu) * len(envs) * control_steps
            one_cpu, py_cpu = cpu[0] * per, cpu[1] * len(envs) * control_steps
            print(f"{level:>9} {n:>5} {out[threads]:>13,.0f} {out[1]:>13,.0f} {one_cpu:>13,.0f} "
                  f"{out[threads] / out[1]:>8.2f}x {py:>13,.0f} {py_cpu:>13,.0f} {out[threads] / py:>12.1f}x")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=1.0, help="time per figure [s]")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--control-steps", type=int, default=10, help="control steps per VectorEnv step")
    args = ap.parse_args()
    single(args.seconds)
    vector(args.seconds, args.threads, args.control_steps)


if __name__ == "__main__":
    main()
