#!/usr/bin/env python3
"""Variants of `qcar run` measured in interleaved rounds, as `cargo xtask bench` does: the CPU
time (user + system) of the whole process tree of a run (getrusage of the children: qcar waits
for its FMU children, so theirs is included) minus that of a one-step run, median of the rounds.

    scripts/isolate_rounds.py QCAR EXPERIMENT.toml '{"NAME": {ENV...}, ...}' [ROUNDS] [SPAN_S]

Per variant, ENV is added to the environment; the keys ISO ("0": run without --isolate),
BIN (another qcar binary) and TASKSET (a CPU list for `taskset -c`) are read by this script.
Prints per variant: steps per CPU second, CPU time per coupled step in us, steps per wall
second, and every run's CPU time per step. The steps are SPAN_S / 0.001 (1 ms steps)."""
import os, resource, subprocess, sys, time, statistics, json
qcar, exp = sys.argv[1], sys.argv[2]
configs = json.loads(sys.argv[3])  # {name: {env}}
rounds = int(sys.argv[4]) if len(sys.argv) > 4 else 5
span = float(sys.argv[5]) if len(sys.argv) > 5 else 10.0
def run(stop, env, iso):
    pre = ["taskset", "-c", env["TASKSET"]] if "TASKSET" in env else []
    args = pre + [env.get("BIN", qcar), "run", exp, "--stop-time", repr(stop)] + (["--isolate"] if iso else [])
    e = dict(os.environ); e.update({k: v for k, v in env.items() if k != "BIN"})
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN); w0 = time.perf_counter()
    p = subprocess.run(args, env=e, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    w = time.perf_counter() - w0; r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode: print(p.stderr.decode()[-500:]); sys.exit(1)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return cpu, w
res = {n: {"c1": [], "cN": [], "w1": [], "wN": []} for n in configs}
print(os.popen("uptime").read().strip())
for _ in range(rounds):
    for n, env in configs.items():
        iso = env.get("ISO", "1") == "1"
        c, w = run(0.001, env, iso); res[n]["c1"].append(c); res[n]["w1"].append(w)
        c, w = run(span, env, iso); res[n]["cN"].append(c); res[n]["wN"].append(w)
steps = span / 0.001
for n, r in res.items():
    m = statistics.median
    cpu = m(r["cN"]) - m(r["c1"]); wall = m(r["wN"]) - m(r["w1"])
    per = sorted((c - m(r["c1"])) / steps * 1e6 for c in r["cN"])
    print(f"{n:24s} {steps/cpu/1e3:9.1f} k steps/s CPU  {cpu/steps*1e6:7.2f} us/step CPU  {steps/wall/1e3:9.1f} k steps/s wall  runs us/step: {' '.join(f'{x:.1f}' for x in per)}")
print(os.popen("uptime").read().strip())
