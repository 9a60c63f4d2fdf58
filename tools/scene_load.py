#!/usr/bin/env python3
"""Measures scene loading with many entries of one model file, the benchmark row of issue 19.

Writes scenes of N entries that all name the same 12-triangle glTF (assimp-testmodels'
BoxTextured.gltf), loads each with `afterglow render SCENE --print-timings` five times, and saves
the reported scene-load times (parse, import, textures; before the GPU starts) and the whole
command's wall time as JSON: tools/scene_load.py MACHINE-NAME > bench/load/NAME.json.
tools/benchmarks.py puts them in BENCHMARKS.md."""
import datetime
import json
import os
import re
import subprocess
import sys
import tempfile
import time

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
exe = os.path.join(root, "build", "release", "afterglow")
model = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf"
rows = []
with tempfile.TemporaryDirectory() as tmp:
    for n in (1000, 5000):
        scene = os.path.join(tmp, f"many{n}.json")
        models = [{"path": model, "position": [(i % 50) * 1.5, (i // 50) * 1.5, 0]} for i in range(n)]
        with open(scene, "w") as f:
            json.dump({"models": models, "camera": {"position": [37, 50, -120], "target": [37, 50, 0], "far": 2000}}, f)
        loads, walls = [], []
        for _ in range(5):
            start = time.monotonic()
            out = subprocess.run([exe, "render", scene, "--width", "64", "--height", "36", "--print-timings"],
                                 check=True, capture_output=True, text=True).stdout
            walls.append(time.monotonic() - start)
            loads.append(int(re.search(r"scene load (\d+) ms", out).group(1)))
        rows.append({"entries": n, "scene_load_ms": loads, "command_s": [round(w, 2) for w in walls]})
json.dump({"machine": sys.argv[1] if len(sys.argv) > 1 else "unnamed", "model": model,
           "date": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"), "rows": rows}, sys.stdout, indent=2)
print()
