#!/usr/bin/env python3
"""Fails when a source folder includes a project folder it must not depend on (README "Layout").

The layers: errors/ (the parameter-error type), process/ (child processes by argv) and archive/
(the checkpoint byte stream) may be included by every folder; geometry and gas
depend on nothing else of the project; mechanics (what both solvers share)
and contact on geometry; springmass and fem_reference on mechanics and geometry, never on each
other; apps on everything below it; verification on apps. Usage: check_layers.py SOURCE_DIR
"""
import pathlib
import re
import sys

ALLOWED = {
    "geometry": {"geometry"},
    "gas": {"gas"},
    "mechanics": {"mechanics", "geometry"},
    "contact": {"contact", "geometry"},
    "springmass": {"springmass", "mechanics", "geometry"},
    "fem_reference": {"fem_reference", "mechanics", "geometry"},
    "errors": set(),
    "process": set(),
    "archive": set(),
    "apps": {"apps", "springmass", "fem_reference", "mechanics", "contact", "gas", "geometry", "verification"},
}
# The programs (inflate, inflate_fem_mpi) run verification cases or annotate runs with exact
# solutions; nothing else in apps may see verification/.
APPS_MAY_SEE_VERIFICATION = {"apps/main.cpp", "apps/fem_mpi_main.cpp"}
for allowed in ALLOWED.values():
    allowed.update({"errors", "process", "archive"})
PROJECT_FOLDERS = set(ALLOWED) | {"verification", "tests", "bench", "errors", "process", "archive"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"/]+)/')


def main() -> int:
    root = pathlib.Path(sys.argv[1])
    bad = []
    checked = 0
    for folder, allowed in ALLOWED.items():
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".hpp", ".cpp", ".h"):
                continue
            rel = path.relative_to(root).as_posix()
            for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                m = INCLUDE.match(line)
                if not m or m.group(1) not in PROJECT_FOLDERS:
                    continue
                checked += 1
                target = m.group(1)
                ok = target in allowed
                if target == "verification" and folder == "apps":
                    ok = rel in APPS_MAY_SEE_VERIFICATION
                if not ok:
                    bad.append(f"{rel}:{n}: {folder}/ must not include {target}/ ({line.strip()})")
    for b in bad:
        print(b)
    print(f"check_layers: {checked} project includes checked, {len(bad)} against the layers")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
