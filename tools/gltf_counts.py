#!/usr/bin/env python3
"""Counts what scenes/models/models.json says about a glTF file, from the file alone.

Independent of umbra on purpose (models.json's "about": counted by a separate script, so
that the parity test checks umbra's loader against something it did not produce). Reads the
.gltf JSON or the JSON chunk of a .glb; no buffer is opened.

  triangles  the default scene's (`scene`, else scene 0; none without scenes): every node
             reachable from its roots, each time it is reached (instances counted), each
             mesh primitive by its mode: TRIANGLES count // 3, TRIANGLE_STRIP and
             TRIANGLE_FAN count - 2, POINTS and LINES* 0; count is the `indices`
             accessor's, else POSITION's.
  images     distinct images[] behind the materials' textures (every material of the
             file, used or not), through textures[].source (a texture without a source,
             e.g. KTX2 only, has none). --images chooses which textures count:
               base-emissive  baseColorTexture and emissiveTexture (models.json before v2)
               core           also normalTexture, occlusionTexture, metallicRoughnessTexture
               read           core and KHR_materials_transmission's transmissionTexture,
                              leaving out references to TEXCOORD_2 or above (their own, or
                              KHR_texture_transform's): what umbra reads (models.json)
               all            also every texture of a material extension
                              (KHR_materials_*: transmissionTexture, thicknessTexture, ...)
  large      triangles > 200,000 (models.json's "about": the sanitizer build skips them)

Usage:
  tools/gltf_counts.py FILE...              one models.json line per file (paths as given)
  tools/gltf_counts.py --check [MANIFEST]   every glTF entry of models.json (default
                                            scenes/models/models.json) against its file;
                                            exit 1 on any difference
"""
import argparse
import json
import struct
import sys
from pathlib import Path

LARGE = 200_000
CORE_EXTRA = ("normalTexture", "occlusionTexture")
PBR_EXTRA = ("metallicRoughnessTexture",)


def gltf_json(path):
    data = Path(path).read_bytes()
    if data[:4] != b"glTF":
        return json.loads(data.decode("utf-8"))
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    if version != 2:
        raise ValueError(f"{path}: glb version {version}")
    chunk_length, chunk_type = struct.unpack_from("<I4s", data, 12)
    if chunk_type != b"JSON":
        raise ValueError(f"{path}: the first chunk is not JSON")
    return json.loads(data[20:20 + chunk_length].decode("utf-8"))


def primitive_triangles(doc, primitive):
    mode = primitive.get("mode", 4)
    if "indices" in primitive:
        count = doc["accessors"][primitive["indices"]]["count"]
    else:
        count = doc["accessors"][primitive["attributes"]["POSITION"]]["count"]
    if mode == 4:
        return count // 3
    if mode in (5, 6):
        return max(count - 2, 0)
    return 0  # 0 points, 1 lines, 2 line loop, 3 line strip


def scene_triangles(doc):
    scenes = doc.get("scenes", [])
    if not scenes:
        return 0
    nodes = doc.get("nodes", [])
    meshes = doc.get("meshes", [])
    per_mesh = [sum(primitive_triangles(doc, p) for p in m["primitives"]) for m in meshes]
    total = 0
    stack = list(scenes[doc.get("scene", 0)].get("nodes", []))
    while stack:  # glTF node graphs are trees within a scene (§3.5.3): no cycle check needed
        node = nodes[stack.pop()]
        if "mesh" in node:
            total += per_mesh[node["mesh"]]
        stack.extend(node.get("children", []))
    return total


def texture_infos(value):
    """Every textureInfo-like object ({"index": n, ...} under a key ending in Texture)."""
    if isinstance(value, dict):
        for key, item in value.items():
            if key.endswith("Texture") and isinstance(item, dict) and "index" in item:
                yield item
            else:
                yield from texture_infos(item)
    elif isinstance(value, list):
        for item in value:
            yield from texture_infos(item)


def material_textures(material, which):
    pbr = material.get("pbrMetallicRoughness", {})
    slots = [pbr.get("baseColorTexture"), material.get("emissiveTexture")]
    if which in ("core", "read", "all"):
        slots += [material.get(k) for k in CORE_EXTRA] + [pbr.get(k) for k in PBR_EXTRA]
    if which == "read":
        transmission = material.get("extensions", {}).get("KHR_materials_transmission", {})
        slots.append(transmission.get("transmissionTexture"))
        slots = [s for s in slots if s is not None and coordinate_set(s) < 2]
    if which == "all":
        slots += list(texture_infos(material.get("extensions", {})))
    return [s["index"] for s in slots if s is not None]


def coordinate_set(info):
    transform = info.get("extensions", {}).get("KHR_texture_transform", {})
    return transform.get("texCoord", info.get("texCoord", 0))


def material_images(doc, which):
    textures = doc.get("textures", [])
    images = set()
    for material in doc.get("materials", []):
        for t in material_textures(material, which):
            if "source" in textures[t]:
                images.add(textures[t]["source"])
    return len(images)


def counts(path, which):
    doc = gltf_json(path)
    entry = {"triangles": scene_triangles(doc), "images": material_images(doc, which)}
    if entry["triangles"] > LARGE:
        entry["large"] = True
    return entry


def manifest_line(file, entry):
    text = f'{{"file": "{file}", "triangles": {entry["triangles"]}, "images": {entry["images"]}'
    return text + (', "large": true}' if entry.get("large") else "}")


def check(manifest, which):
    root = Path(manifest).parent
    bad = 0
    for model in json.loads(Path(manifest).read_text())["models"]:
        if not model["file"].endswith((".gltf", ".glb")):
            continue
        entry = counts(root / model["file"], which)
        listed = {k: model[k] for k in ("triangles", "images", "large") if k in model}
        if listed != entry:
            bad += 1
            print(f"{model['file']}: models.json says {listed}, the file {entry}")
    print(f"{bad} differences" if bad else "models.json agrees with every glTF file")
    return 1 if bad else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="*")
    parser.add_argument("--images", choices=("base-emissive", "core", "read", "all"),
                        default="read")
    parser.add_argument("--check", nargs="?", const="scenes/models/models.json",
                        metavar="MANIFEST")
    args = parser.parse_args()
    if args.check:
        return check(args.check, args.images)
    for file in args.files:
        print(manifest_line(file, counts(file, args.images)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
