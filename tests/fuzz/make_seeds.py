#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz/corpus/<target>/ from the project's own scenes and
models (README "Fuzzing"): small ones only, external files packed after the model with
fuzz_files.h's separator and their names rewritten to "1".."4". Seeds named hand-* are
written by hand (or, the JPEGs, by stb_image_write) and kept. Run it again after changing
the list; the output is committed."""
import json
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests/fuzz/corpus"
SEP = b"\n%%umbra-fuzz-file%%\n"
MAX_SEED = 48 * 1024
GLTF = ROOT / "scenes/models/gltf"


def write(target, name, data):
    if len(data) > MAX_SEED:
        return
    (OUT / target).mkdir(parents=True, exist_ok=True)
    (OUT / target / name).write_bytes(data)


def gltf_seed(path):
    """A .gltf with its external buffers and images as parts 1..4, or None."""
    model = json.loads(path.read_text())
    files = []
    for key in ("buffers", "images"):
        for item in model.get(key, []):
            uri = item.get("uri")
            if uri is None or uri.startswith("data:"):
                continue
            if len(files) == 4:
                return None
            files.append((path.parent / uri).read_bytes())
            item["uri"] = str(len(files))
    text = json.dumps(model, separators=(",", ":")).encode()
    return SEP.join([text] + files)


def main():
    for target in ("scene_json", "gltf", "obj", "image"):
        (OUT / target).mkdir(parents=True, exist_ok=True)
        for old in (OUT / target).iterdir():
            if not old.name.startswith("hand-"):
                old.unlink()

    for scene in sorted((ROOT / "scenes").glob("*.json")) + sorted(
            (ROOT / "scenes/bench").glob("*.json")):
        prefix = "bench-" if scene.parent.name == "bench" else ""
        write("scene_json", prefix + scene.stem, scene.read_bytes())

    for model in sorted(GLTF.glob("*/glTF*/*")):
        name = model.parent.parent.name + "-" + model.parent.name.replace("glTF", "gltf")
        if model.suffix == ".glb":
            write("gltf", name + "-glb", model.read_bytes())
        elif model.suffix == ".gltf":
            seed = gltf_seed(model)
            if seed is not None:
                write("gltf", name, seed)

    objs = [ROOT / "scenes/models/odedstein-cube/cube.obj"] + sorted(
        (ROOT / "scenes/models/CornellBox").glob("*.obj"))
    for obj in objs:
        text = obj.read_bytes()
        parts = [text]
        for lib in re.findall(rb"^mtllib\s+(\S+)", text, re.M)[:1]:
            mtl = obj.parent / lib.decode()
            if mtl.exists():
                parts.append(mtl.read_bytes())
                text = re.sub(rb"^mtllib\s+\S+", b"mtllib 1", text, flags=re.M)
        parts[0] = text
        write("obj", obj.parent.name + "-" + obj.stem, SEP.join(parts))

    images = sorted(GLTF.glob("*/glTF/*.png")) + sorted(GLTF.glob("*/glTF/*.jp*g"))
    for image in images:
        if image.stat().st_size > 16 * 1024:
            continue
        write("image", image.parent.parent.name + "-" + image.name, image.read_bytes())


if __name__ == "__main__":
    main()
