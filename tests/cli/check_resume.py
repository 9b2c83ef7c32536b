"""check_resume.py INFLATE SCENE WORKDIR: checkpoint and resume (issue #16 item 5).

The main job's scene (gas inflow through CVODE BDF, a Velcro opening, self-contact with the
velocity filter in the fold, a measured hinge, lids, DXF output), shortened, with the opening
ratio lowered so that the opening event fires early (step ~60). Every comparison is
machine_time.same_outputs: every output file byte for byte, summary.json without its wall times.
  (a) a short run (~450 steps) uninterrupted, and stopped after steps 0, 40 (before the opening),
      137, 300 and the last but one (--stop-after-step: a checkpoint, exit 3) then resumed; a run
      stopped three times (once right after resuming); the same for the FE solver; a staged run
      (cables, stage forces, held dofs, kinetic damping, an until_steady stage) stopped in each stage;
  (b) a longer run with a checkpoint every 0.05 s of wall time, uninterrupted (checkpoints at
      steps the clock picks change nothing), and stopped by SIGTERM, by SIGINT and killed by
      SIGKILL after a periodic checkpoint: each exits as documented (3: interrupted, summary.json
      complete false with the reason; SIGKILL: no summary), and each resumed gives the same bytes;
  (c) --resume refuses with exit 2 and FILE: KEY: problem, leaving the folder as it was: no
      checkpoint, no folder, another scene (given, or its checkpoint copied in), another format
      version, a changed byte, a cut file, not a checkpoint, another solver, -o beside --resume,
      a history.csv cut shorter than at the checkpoint."""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

from machine_time import output_files, same_outputs

inflate, base_scene, work = sys.argv[1:4]
inflate = os.path.abspath(inflate)
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


def write_scene(name, end, **output):
    s = json.load(open(base_scene))
    s["time"]["end"] = end
    s["output"] = output
    s["gas"]["connections"][0]["opening"]["ratio"] = 0.615  # opens at t = 0.27 ms (step ~60)
    path = os.path.join(work, name)
    json.dump(s, open(path, "w"), indent=1)
    return path


def run(*args, expect=0):
    p = subprocess.run([inflate, "run", *args, "--quiet"], capture_output=True, text=True)
    assert p.returncode == expect, (args, p.returncode, p.stderr)
    return p


def folder(name):
    return os.path.join(work, name)


def summary(d):
    return json.load(open(os.path.join(d, "summary.json")))


def interrupted(d, reason):
    s = summary(d)
    assert s["complete"] is False and s["status"] == "interrupted", (d, s["status"])
    assert reason in s["message"] and "--resume" in s["message"], s["message"]
    assert os.path.isfile(os.path.join(d, "checkpoint.bin")), d


# ---- (a) stopped at chosen steps and resumed
short = write_scene("short.json", 2e-3, interval=5e-4, dxf=True)
whole = folder("short_whole")
run(short, "-o", whole)
ws = summary(whole)
assert ws["gas_events"] and ws["gas_events"][0]["time"] < 5e-4, ws["gas_events"]  # the opening is in the run
assert max(int(r["contact_pairs"]) for r in csv.DictReader(open(os.path.join(whole, "history.csv")))) > 0, "no contact"
assert "checkpoint.bin" not in output_files(whole), "a finished run keeps no checkpoint"
last = ws["steps"] - 2  # the last step after which the loop can still stop
for k in (0, 40, 137, 300, last):
    d = folder(f"short_stop_{k}")
    run(short, "-o", d, "--stop-after-step", str(k), expect=3)
    interrupted(d, f"stopped after step {k}")
    if k == 137:
        shutil.copytree(d, folder("short_stop_137_kept"))  # for (c)
    run("--resume", d)
    same_outputs(whole, d, f"a run and the run stopped after step {k} and resumed")
twice = folder("short_twice")  # the second stop right after the first resumed step: no row between
run(short, "-o", twice, "--stop-after-step", "100", expect=3)
run("--resume", twice, "--stop-after-step", "101", expect=3)
interrupted(twice, "stopped after step 101")
run("--resume", twice, "--stop-after-step", "250", expect=3)
run("--resume", twice)
same_outputs(whole, twice, "a run and the run stopped three times")
fem_whole, fem_stop = folder("fem_whole"), folder("fem_stop")
run(short, "-o", fem_whole, "--solver", "fem")
run(short, "-o", fem_stop, "--solver", "fem", "--stop-after-step", "200", expect=3)
run("--resume", fem_stop)  # the solver comes from the checkpoint
same_outputs(fem_whole, fem_stop, "an FE run and the FE run stopped and resumed")

# a staged run (cables, held dofs, ramped stage forces, kinetic damping, an until_steady stage),
# stopped in each stage
staged = json.load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "scenes", "staged_cables.json")))
staged["stages"].append({"name": "settle", "until_steady": {"max_time": 0.01, "window": 0.002, "groups": ["patch"],
                                                             "tolerance": 1e-4}})
staged_path = os.path.join(work, "staged.json")
json.dump(staged, open(staged_path, "w"), indent=1)
staged_whole = folder("staged_whole")
run(staged_path, "-o", staged_whole)
ss = summary(staged_whole)
assert ss["stages_completed"] == 4 and ss["kinetic_damping_restarts"] > 0, ss
for st in ss["stages"]:
    k = st["steps"] // 2 + round(st["start_time"] / ss["dt"])  # the middle of the stage
    d = folder(f"staged_stop_{k}")
    run(staged_path, "-o", d, "--stop-after-step", str(k), expect=3)
    run("--resume", d)
    same_outputs(staged_whole, d, f"a staged run and the staged run stopped after step {k} (stage {st['name']})")

# ---- (b) signals, and checkpoints at the clock's steps
long_scene = write_scene("long.json", 0.03, interval=0.01, checkpoint_interval_s=0.05)
long_whole = folder("long_whole")
run(long_scene, "-o", long_whole)
assert summary(long_whole)["checkpoint_wall_time_s"] > 0, "the uninterrupted run wrote no checkpoint"


def start_and_wait(d, until):
    p = subprocess.Popen([inflate, "run", long_scene, "-o", d, "--quiet"], stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while not until(d):
        assert p.poll() is None, f"the run ended before it could be stopped ({d})"
        assert time.time() - t0 < 120, "no progress"
        time.sleep(0.01)
    return p


def rows(d, n):
    try:
        return len(open(os.path.join(d, "history.csv")).readlines()) > n
    except FileNotFoundError:
        return False


for sig, name in ((signal.SIGTERM, "SIGTERM"), (signal.SIGINT, "SIGINT")):
    d = folder(f"long_{name}")
    p = start_and_wait(d, lambda d: rows(d, 8))
    p.send_signal(sig)
    err = p.communicate(timeout=120)[1]
    assert p.returncode == 3, (name, p.returncode, err)
    assert f"stopped by {name}" in err, err
    interrupted(d, f"stopped by {name}")
    if sig == signal.SIGTERM:
        shutil.copy(os.path.join(d, "checkpoint.bin"), os.path.join(work, "long_checkpoint.bin"))  # for (c)
    run("--resume", d)
    same_outputs(long_whole, d, f"a run and the run stopped by {name} and resumed")
d = folder("long_SIGKILL")
p = start_and_wait(d, lambda d: os.path.isfile(os.path.join(d, "checkpoint.bin")) and rows(d, 14))
p.kill()
p.wait()
assert p.returncode == -signal.SIGKILL and summary(d)["status"] == "running"
run("--resume", d)  # history.csv cut back to the checkpoint's rows, the later states removed
same_outputs(long_whole, d, "a run and the run killed after a periodic checkpoint and resumed")

# ---- (c) refusals: exit 2, FILE: KEY: problem, the folder unchanged
kept = folder("short_stop_137_kept")


def snapshot(d):
    return {n: open(os.path.join(d, n), "rb").read() for n in output_files(d)}


def refused(args, message, d=None):
    before = snapshot(d) if d else None
    p = run(*args, expect=2)
    assert message in p.stderr, (args, p.stderr)
    if d:
        assert snapshot(d) == before, f"{args} changed {d}"


def variant(name, change):
    d = folder(name)
    shutil.copytree(kept, d)
    path = os.path.join(d, "checkpoint.bin")
    data = bytearray(open(path, "rb").read())
    open(path, "wb").write(change(data))
    return d


refused(["--resume", whole], f"{whole}/checkpoint.bin: no checkpoint here", whole)
refused(["--resume", folder("nowhere")], f"{folder('nowhere')}/checkpoint.bin: no checkpoint here")
refused([long_scene, "--resume", kept], f"{kept}/checkpoint.bin: scene_hash: written by another scene", kept)
d = folder("other_scene")
shutil.copytree(kept, d)
shutil.copy(os.path.join(work, "long_checkpoint.bin"), os.path.join(d, "checkpoint.bin"))
refused(["--resume", d], f"{d}/checkpoint.bin: scene_hash: written by another scene", d)
d = variant("other_format", lambda b: b[:8] + (99).to_bytes(4, "little") + b[12:])
refused(["--resume", d], f"{d}/checkpoint.bin: format_version: format 99, this inflate reads format", d)
d = variant("flipped", lambda b: b[:-1000] + bytes([b[-1000] ^ 0x10]) + b[-999:])
refused(["--resume", d], f"{d}/checkpoint.bin: checksum: the payload does not match its checksum", d)
d = variant("cut", lambda b: b[: len(b) // 2])
refused(["--resume", d], f"{d}/checkpoint.bin: payload_size:", d)
d = variant("garbage", lambda b: b"not a checkpoint at all")
refused(["--resume", d], f"{d}/checkpoint.bin: magic: not an inflate checkpoint", d)
refused(["--resume", kept, "--solver", "fem"], f"{kept}/checkpoint.bin: solver: written by --solver springmass, not fem", kept)
refused(["--resume", kept, "-o", folder("elsewhere")], "-o: not with --resume", kept)
assert not os.path.exists(folder("elsewhere"))
d = folder("short_history")
shutil.copytree(kept, d)
h = os.path.join(d, "history.csv")
open(h, "r+b").truncate(os.path.getsize(h) // 2)
refused(["--resume", d], f"{d}/history.csv: shorter", d)
print("resume: bit-identical after stops at 5 steps, a triple stop, FE, 4 stages, SIGTERM, SIGINT, SIGKILL; 11 refusals")
