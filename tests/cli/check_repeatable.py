"""check_repeatable.py INFLATE SCENE WORKDIR: byte-for-byte repeatability (issue #16 item 6).

Runs one gas-coupled scene with self-contact (the one-fold tube of the main job: gas inflow, velcro
opening, contact in the fold, DXF output) twice for a few hundred steps and compares every output
file byte for byte; summary.json may differ only in the wall times (machine_time.py). A short run: the point is that
nothing (thread scheduling, uninitialised memory, hash order, time stamps) makes two runs differ."""
import csv
import json
import os
import shutil
import subprocess
import sys

from machine_time import is_machine_key, same_outputs

inflate, base_scene, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
scene = json.load(open(base_scene))
scene["time"]["end"] = 2e-3  # ~450 steps, under a second
scene["output"] = {"interval": 5e-4, "dxf": True}
scene_path = os.path.join(work, "scene.json")
json.dump(scene, open(scene_path, "w"), indent=1)

dirs = [os.path.join(work, f"run{k}") for k in (1, 2)]
for d in dirs:
    subprocess.run([inflate, "run", scene_path, "-o", d, "--quiet"], check=True)


a = same_outputs(dirs[0], dirs[1], "two runs of the same scene")
assert "series.pvd" in a and "states.dxf" in a and len([f for f in a if f.startswith("states/")]) >= 4, a
# the scene exercises what it should: contact pairs and gas pressures
rows = list(csv.DictReader(open(os.path.join(dirs[0], "history.csv"))))
assert max(int(r["contact_pairs"]) for r in rows) > 0, "no contact in the run"
assert float(rows[-1]["p_gauge_c0"]) > 0, "no gas pressure in the run"

# the machine's measurements are there (and were left out above): the comparison saw the summary
sx = json.load(open(os.path.join(dirs[0], "summary.json")))
assert "wall_time_s" in sx and any(is_machine_key(k) for k in sx), sorted(sx)
print(f"repeatable: {len(a)} files identical in two runs ({len(rows)} history rows)")
