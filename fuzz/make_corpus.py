#!/usr/bin/env python3
"""Writes the seed corpora of the scene readers into fuzz/corpus/{scene,gas_scene}/.

scene: every run or mesh scene of the repository (scenes/, verification/cases/*/, tests/cli/scenes/,
tests/solvers/scenes/) and every bad input the CLI tests make (the single-quoted Python edits of
tests/cli/*.sh applied to their base scene, as tests/cli/make_bad_scene.py does), plus a scene
on mesh.shape "file" (mesh.msh, which the fuzzer keeps beside the scene). gas_scene: the gas
scenes and the gas edits. Inputs above 64 KB (the fuzzers' -max_len) are left out. The .msh
corpus (fuzz/corpus/msh/) is written once by hand (fuzz/README.md). Files are named by content
(sha1), so rerunning adds only what is new; findings copied in by hand stay.
Usage: python3 fuzz/make_corpus.py
"""
import hashlib
import json
import pathlib
import re

root = pathlib.Path(__file__).resolve().parent.parent
out = {k: root / "fuzz" / "corpus" / k for k in ("scene", "gas_scene")}
for d in out.values():
    d.mkdir(parents=True, exist_ok=True)
written = {k: 0 for k in out}


def put(kind, text):
    if len(text) > 65536:
        return
    name = hashlib.sha1(text.encode()).hexdigest()[:16] + ".json"
    path = out[kind] / name
    if not path.exists():
        path.write_text(text)
        written[kind] += 1


def kind_of(scene):
    return "scene" if "mesh" in scene or "gas" not in scene else "gas_scene"


sources = sorted((root / "scenes").glob("*.json")) + sorted((root / "verification" / "cases").glob("*/*.json")) \
    + sorted((root / "tests" / "cli" / "scenes").glob("*.json")) + sorted((root / "tests" / "solvers" / "scenes").glob("*.json"))
for path in sources:
    text = path.read_text()
    try:
        put(kind_of(json.loads(text)), text)
    except ValueError:
        pass

bases = {
    "mesh_zfold": root / "tests/cli/scenes/mesh_zfold.json",
    "mesh_base": root / "tests/cli/scenes/mesh_zfold.json",
    "mesh_torus": root / "tests/cli/scenes/mesh_torus.json",
    "mesh_curve": root / "tests/cli/scenes/mesh_curve.json",
    "gas": root / "scenes/gas_two_chamber.json",
    "hencky": root / "scenes/hencky_disc.json",
    "one_fold": root / "scenes/one_fold_tube.json",
    "base": root / "tests/cli/scenes/base.json",
}
edit_text = re.compile(r"'((?:s\[|s\.|del s|import )[^']*)'")
for script in sorted((root / "tests" / "cli").glob("*.sh")):
    for line in script.read_text().splitlines():
        for m in edit_text.finditer(line):
            if "expect_bad_gas" in line or "$gas" in line or "gas_" in line:
                base = bases["gas"]
            else:
                base = next((p for k, p in bases.items() if k in line), bases["base"])
            s = json.loads(base.read_text())
            try:
                exec(m.group(1), {"s": s})
                text = json.dumps(s, indent=1)
            except Exception:
                continue
            put(kind_of(s), text)

# mesh.shape "file": the fuzzer's scratch folder holds mesh.msh (a disc with rim and centre)
put("scene", json.dumps({
    "mesh": {"shape": "file", "file": "mesh.msh"},
    "material": {"youngs_modulus": 1e6, "poisson_ratio": 0.3, "density": 1000, "thickness": 1e-3},
    "pressure": {"gauge": 100, "ramp_time": 1e-4}, "boundary": {"fixed": [{"group": "rim", "components": "xyz"}]},
    "contact": {"thickness": 2e-3}, "time": {"end": 1e-3}}, indent=1))
print("make_corpus: new inputs", written)
