#!/usr/bin/env python3
"""A soak of processes mode: one long trial (default 100 000 ticks, 30 agent
processes) under everything at once: bursty link loss ([comms] burst),
planned crashes (real SIGKILLs the coordinator sends at random ticks),
SIGKILLs this script sends at random moments (unplanned deaths the world
must detect), and SIGSTOP/SIGCONT stalls of random agents and of the world
(shorter than the deadline, so nobody is declared for a stall). Every few
seconds it samples the open fds and RSS of the coordinator, the world and
every agent, and the run's shared-memory and iceoryx2 files; at the end it
prints a summary, says whether each series stayed flat after warm-up, and
checks that the run left no file behind. samples.csv is written as the run
goes, so an interrupted soak keeps what it sampled.

Not part of the test suite (it runs for many minutes):

    cargo build --release
    nice -n 10 python3 tests/soak/soak.py                  # the README's figures
    python3 tests/soak/soak.py --ticks 5000 --agents 5      # a quick look
    python3 tests/soak/soak.py --judge target/soak/samples.csv  # judge saved samples again

Writes samples.csv, summary.txt and the run's output under --out
(default target/soak). Exit 0 when the run succeeded, every series is flat
and nothing was left; 1 otherwise.
"""

import argparse
import csv
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

SCENARIO = """# The soak's scenario (tests/soak/soak.py writes it).
seed = {seed}
trials = 1
ticks = {ticks}
warmup = 1000

[area]
r_sensor = 0.02

[uav]
count = {agents}
speed = 0.04

[policy]
policy = "mrp"

[comms]
loss = {{ model = "burst", p_enter = 0.02, p_exit = 0.2, rate_bad = 1.0 }}

[runtime]
deadline_ms = {deadline_ms}
{failures}"""


def failures(rng, agents, ticks, count, spared):
    """`count` planned crashes of distinct UAVs at random ticks."""
    uavs = rng.sample([u for u in range(agents) if u not in spared], count)
    out = []
    for u in sorted(uavs):
        tick = rng.randrange(ticks // 20, ticks - ticks // 20)
        out.append(f'\n[[failures]]\nuav = {u}\ntick = {tick}\nkind = "crash"\n')
    return "".join(out), set(uavs)


def children(ppid):
    """(pid, role, uav) of the processes whose parent is `ppid`."""
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            stat = Path(f"/proc/{d}/stat").read_text()
            parent = int(stat.rsplit(")", 1)[1].split()[1])
            if parent != ppid:
                continue
            argv = Path(f"/proc/{d}/cmdline").read_bytes().split(b"\0")
        except (OSError, IndexError, ValueError):
            continue
        argv = [a.decode(errors="replace") for a in argv]
        role = argv[argv.index("--role") + 1] if "--role" in argv else "?"
        uav = int(argv[argv.index("--uav") + 1]) if "--uav" in argv else None
        out.append((int(d), role, uav))
    return out


def fds_and_rss(pid):
    """Open fds and resident set size (KiB) of `pid`, or None if gone."""
    try:
        fds = len(os.listdir(f"/proc/{pid}/fd"))
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return fds, int(line.split()[1])
    except OSError:
        pass
    return None


def run_files(prefix):
    """The run's files: shared memory under /dev/shm, and iceoryx2's own
    files under the temporary directory, recognised by the run's prefix."""
    shm = [f for f in os.listdir("/dev/shm") if f.startswith(prefix)]
    iox = []
    base = Path("/tmp/iceoryx2")
    if base.is_dir():
        for dirpath, _, files in os.walk(base):
            iox += [os.path.join(dirpath, f) for f in files if prefix in f]
    return shm, iox


def run_dirs():
    tmp = Path(os.environ.get("TMPDIR", "/tmp"))
    return {p.name for p in tmp.glob("surveil-run-*")}


class Stall:
    """A process stopped with SIGSTOP, to be continued at `until`."""

    def __init__(self, pid, until):
        self.pid, self.until = pid, until


def signal_quietly(pid, sig):
    try:
        os.kill(pid, sig)
        return True
    except ProcessLookupError:
        return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ticks", type=int, default=100_000)
    ap.add_argument("--agents", type=int, default=30)
    ap.add_argument("--seed", type=int, default=28)
    ap.add_argument("--crashes", type=int, default=4, help="planned crashes (the coordinator's SIGKILLs)")
    ap.add_argument("--kills", type=int, default=4, help="SIGKILLs sent by this script")
    ap.add_argument("--kill-every", type=float, default=45.0, help="seconds between them")
    ap.add_argument("--stall-every", type=float, default=1.5, help="mean seconds between stalls")
    ap.add_argument("--stall-max", type=float, default=0.8, help="longest stall, seconds")
    ap.add_argument("--deadline-ms", type=int, default=5000)
    ap.add_argument("--interval", type=float, default=2.0, help="seconds between samples")
    ap.add_argument("--surveil", default=str(ROOT / "target/release/surveil"))
    ap.add_argument("--out", default=str(ROOT / "target/soak"))
    ap.add_argument("--judge", metavar="SAMPLES_CSV",
                    help="run nothing: judge the samples of an earlier soak (give its --ticks)")
    args = ap.parse_args()
    if args.judge:
        sys.exit(judge(args))
    assert args.stall_max * 1000 < args.deadline_ms, "a stall must stay shorter than the deadline"

    rng = random.Random(args.seed)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    # Agents the script kills are chosen among those the scenario spares.
    text, planned = failures(rng, args.agents, args.ticks, args.crashes, spared=set())
    scenario = out / "soak.toml"
    scenario.write_text(
        SCENARIO.format(
            seed=args.seed,
            ticks=args.ticks,
            agents=args.agents,
            deadline_ms=args.deadline_ms,
            failures=text,
        )
    )
    prefix = f"soak{os.getpid()}_"
    dirs_before = run_dirs()
    env = dict(os.environ, SURVEIL_IOX_PREFIX=prefix)
    cmd = [args.surveil, "run", str(scenario), "--mode", "processes", "--quiet", "--out", str(out / "run")]
    start = time.monotonic()
    coord = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    print(f"soak: {args.agents} agents, {args.ticks} ticks, planned crashes of {sorted(planned)}; "
          f"coordinator pid {coord.pid}, files {prefix}*", flush=True)

    rows, stalls, killed, events = [], [], [], {"stalls": 0, "world_stalls": 0}
    # Written as it goes, so a run cut short keeps its samples.
    samples = open(out / "samples.csv", "w", newline="")
    writer = None
    next_sample = next_kill = start
    next_kill += args.kill_every
    next_stall = start + rng.expovariate(1.0 / args.stall_every)
    try:
        while coord.poll() is None:
            now = time.monotonic()
            for s in [s for s in stalls if s.until <= now]:
                signal_quietly(s.pid, signal.SIGCONT)
                stalls.remove(s)
            kids = children(coord.pid)
            world = [p for p, role, _ in kids if role == "world"]
            agents = [(p, u) for p, role, u in kids if role == "agent"]
            if now >= next_stall and (agents or world):
                next_stall = now + rng.expovariate(1.0 / args.stall_every)
                stalled = {s.pid for s in stalls}
                if world and rng.random() < 0.1:
                    pid = world[0]
                    events["world_stalls"] += 1
                else:
                    pid = rng.choice(agents)[0] if agents else world[0]
                if pid not in stalled and signal_quietly(pid, signal.SIGSTOP):
                    events["stalls"] += 1
                    stalls.append(Stall(pid, now + rng.uniform(0.02, args.stall_max)))
            if now >= next_kill and len(killed) < args.kills:
                next_kill = now + args.kill_every
                spared = [(p, u) for p, u in agents if u not in planned and u not in {k for _, k in killed}]
                if spared:
                    pid, uav = rng.choice(spared)
                    if signal_quietly(pid, signal.SIGKILL):
                        killed.append((round(now - start, 1), uav))
            if now >= next_sample:
                next_sample = now + args.interval
                row = {"seconds": round(now - start, 1)}
                for name, pids in [("coordinator", [coord.pid]), ("world", world), ("agents", [p for p, _ in agents])]:
                    got = [x for x in (fds_and_rss(p) for p in pids) if x]
                    row[f"{name}_n"] = len(got)
                    row[f"{name}_fds_max"] = max((f for f, _ in got), default=0)
                    row[f"{name}_rss_kib_max"] = max((r for _, r in got), default=0)
                    row[f"{name}_fds_sum"] = sum(f for f, _ in got)
                shm, iox = run_files(prefix)
                row["shm_files"], row["iox_files"] = len(shm), len(iox)
                rows.append(row)
                if writer is None:
                    writer = csv.DictWriter(samples, fieldnames=list(row.keys()))
                    writer.writeheader()
                writer.writerow(row)
                samples.flush()
            time.sleep(0.02)
    finally:
        for s in stalls:
            signal_quietly(s.pid, signal.SIGCONT)
        if coord.poll() is None:
            coord.kill()
        samples.close()
    stdout, stderr = coord.communicate()
    wall = time.monotonic() - start
    time.sleep(1.0)
    shm, iox = run_files(prefix)
    left_dirs = sorted(run_dirs() - dirs_before)

    lines, flat = summary(rows, args, coord.returncode, wall, killed, events, shm, iox, left_dirs, stderr)
    (out / "summary.txt").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    ok = coord.returncode == 0 and flat and not (shm or iox or left_dirs)
    sys.exit(0 if ok else 1)


# Series that must stay flat after warm-up, and how much a series may rise
# above its warm-up level and still count as flat: memory by what the run's
# per-tick records take (the world keeps each tick's max and mean age and its
# latency: 24 bytes a tick) plus 5 %; fds by nothing in their level, and by
# PROBE_FDS in a single sample (below).
FLAT = ["coordinator_fds_max", "world_fds_max", "agents_fds_max", "coordinator_rss_kib_max",
        "world_rss_kib_max", "agents_rss_kib_max", "shm_files", "iox_files"]


# An agent that waits longer than 100 ms for its tick (the iceoryx2
# transport's WORLD_CHECK) asks iceoryx2 whether the world's node is still
# alive, and iceoryx2 opens that node's details file and its three monitor
# files to tell, closing them at once (`strace -f -e trace=openat` of a
# 5-agent, 6000-tick processes run: about 880 such opens per agent). A
# sample taken inside such a probe sees up to 4 more fds than the agent
# holds; a leak shows as the level rising instead. So an fd series is flat
# when the median of its last tenth is at most its warm-up level and no
# sample exceeds that level by more than PROBE_FDS.
PROBE_FDS = 4


def fds_flat(after, k, warm):
    tail = sorted(r[k] for r in after[-max(1, len(after) // 10):])
    return tail[len(tail) // 2] <= warm and max(r[k] for r in after) <= warm + PROBE_FDS


def judge(args):
    """Prints the flatness table of saved samples; 0 when every series is flat."""
    with open(args.judge, newline="") as f:
        rows = [{k: float(v) if "." in v else int(v) for k, v in r.items()} for r in csv.DictReader(f)]
    lines, flat = summary(rows, args, 0, rows[-1]["seconds"], [], {"stalls": "?", "world_stalls": "?"},
                          [], [], [], "")
    print("\n".join(l for l in lines if not l.startswith(("exit code", "left behind"))))
    return 0 if flat else 1


def summary(rows, args, rc, wall, killed, events, shm, iox, left_dirs, stderr):
    # While the world runs: after it, the coordinator writes the outputs
    # and every child is gone.
    running = [r for r in rows if r["world_n"] > 0] or rows
    warm = running[max(1, len(running) // 10)] if len(running) > 1 else running[0]
    last = running[-1]
    lines = [
        f"surveil soak: {args.agents} agents, {args.ticks} ticks, processes mode; {wall:.0f} s wall, "
        f"{len(rows)} samples every {args.interval} s",
        f"exit code {rc}; planned crashes {args.crashes} (coordinator SIGKILLs), "
        f"unplanned SIGKILLs {len(killed)} {killed}, stalls {events['stalls']} "
        f"({events['world_stalls']} of the world)",
        "",
        f"| series | after warm-up ({warm['seconds']} s) | max after | at the end ({last['seconds']} s) | flat |",
        "|---|---:|---:|---:|---|",
    ]
    flat_all = True
    after = running[running.index(warm):]
    for k in FLAT:
        top = max(r[k] for r in after)
        allowance = 0
        if k == "world_rss_kib_max":
            allowance = 24 * args.ticks // 1024
        if "rss" in k:
            allowance += warm[k] // 20
        # Agents and files fall as processes die; only a rise counts.
        if "fds" in k:
            flat = fds_flat(after, k, warm[k])
        else:
            flat = top <= warm[k] + allowance
        flat_all &= flat
        lines.append(f"| {k} | {warm[k]} | {top} | {last[k]} | {'yes' if flat else 'NO'} |")
    lines += [
        "",
        f"left behind: {len(shm)} shared-memory files, {len(iox)} iceoryx2 files, run folders {left_dirs}",
    ]
    if rc != 0:
        lines.append("stderr: " + stderr.strip()[-2000:])
    return lines, flat_all


if __name__ == "__main__":
    main()
