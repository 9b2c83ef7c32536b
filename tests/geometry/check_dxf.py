"""Independent reader for the DXF written by geometry::write_dxf (tests/geometry/test_dxf.cpp).

Usage: check_dxf.py FILE.dxf OUT.txt
Reads FILE.dxf with ezdxf (strict readfile, then an audit) and writes OUT.txt with one line per
item, for the C++ test to compare:
  version <acad release, e.g. AC1015>
  audit_errors <count>
  layer <name> <number of entities on it> <number of 3DFACE entities on it>
      (every layer of the layer table, including "Defpoints", which ezdxf adds on loading)
  vertex <layer> <entity index on layer> <corner> <x> <y> <z>   (first 3DFACE of each layer,
                                                                 corners 0..3, repr precision)
Exit status 0 on success, 2 if ezdxf cannot read the file.
"""
import sys

import ezdxf


def main() -> int:
    path, out_path = sys.argv[1], sys.argv[2]
    try:
        doc = ezdxf.readfile(path)
    except Exception as exc:  # ezdxf.DXFStructureError, IOError, ...
        print(f"ezdxf cannot read {path}: {exc}", file=sys.stderr)
        return 2
    auditor = doc.audit()
    lines = [f"version {doc.dxfversion}", f"audit_errors {len(auditor.errors)}"]
    msp = doc.modelspace()
    per_layer = {}
    for e in msp:
        per_layer.setdefault(e.dxf.layer, []).append(e)
    for layer in doc.layers:
        name = layer.dxf.name
        entities = per_layer.get(name, [])
        faces = [e for e in entities if e.dxftype() == "3DFACE"]
        lines.append(f"layer {name} {len(entities)} {len(faces)}")
    for name, entities in per_layer.items():
        faces = [e for e in entities if e.dxftype() == "3DFACE"]
        if faces:
            for corner in range(4):
                v = faces[0].dxf.get(f"vtx{corner}")
                lines.append(f"vertex {name} 0 {corner} {v.x!r} {v.y!r} {v.z!r}")
    with open(out_path, "w", encoding="utf-8") as out:
        out.write("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
