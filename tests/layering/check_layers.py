#!/usr/bin/env python3
"""The layering check: reads every #include "..." (and <uav/...>) of the tree and fails when a file reaches a
header of a layer its own layer may not use, when a public header (host/<layer>/include/uav/)
includes a private one, when two layers publish the same header name (the install merges them
into one include/uav/), or when a file names a host/ path. Usage: check_layers.py SOURCE_DIR.

Layers (docs/layers.md): core <- io <- {vision, nav, sim}; everything outside host/ (apps,
tests, bench, fuzz, examples) sits on top and may include any layer. kernels/ and fallback/
belong to core."""
import re
import sys
from pathlib import Path

# What each layer may include, itself included.
ALLOWED = {
    "core": {"core"},
    "io": {"core", "io"},
    "vision": {"core", "io", "vision"},
    "nav": {"core", "io", "nav"},
    "sim": {"core", "io", "sim"},
}
LAYERS = list(ALLOWED)
TOP = "top"  # apps/, tests/, bench/, fuzz/, examples/: above every layer

# Includes that cross the layers the wrong way on purpose: (including file, included file) ->
# why. Keep it empty unless a move would cost more than it gives.
EXCEPTIONS = {}

SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".inc", ".cc"}
SCANNED_DIRS = ["host", "fallback", "kernels", "apps", "tests", "bench", "fuzz", "examples"]
# "..." includes, and <uav/...> ones (the public headers, as users write them).
INCLUDE = re.compile(r'^\s*#\s*include\s+(?:"([^"]+)"|<(uav/[^>]+)>)', re.MULTILINE)


def layer_of(root, path):
    rel = path.relative_to(root).parts
    if rel[0] == "host" and len(rel) > 1 and rel[1] in ALLOWED:
        return rel[1]
    if rel[0] in ("fallback", "kernels"):
        return "core"
    return TOP


def is_public(root, path):
    rel = path.relative_to(root).parts
    return len(rel) > 3 and rel[0] == "host" and rel[2] == "include" and rel[3] == "uav"


def search_roots(root):
    """Every folder an include may be resolved against: each layer's public and private
    folder and the project root (for fallback/)."""
    roots = []
    for layer in LAYERS:
        roots += [root / "host" / layer / "include", root / "host" / layer]
    return roots + [root]


def resolve(root, roots, including, name):
    """All files `name` can mean from `including`: its own folder first (as the compiler
    does), else every root that has it."""
    local = including.parent / name
    if local.is_file():
        return [local.resolve()]
    return [r / name for r in roots if (r / name).is_file()]


def main():
    root = Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    roots = search_roots(root)
    problems = []

    published = {}
    for layer in LAYERS:
        for h in sorted((root / "host" / layer / "include" / "uav").glob("*.hpp")):
            published.setdefault(h.name, []).append(layer)
    for name, layers in sorted(published.items()):
        if len(layers) > 1:
            problems.append(f"uav/{name} is published by several layers: {', '.join(layers)}")

    files = [p for d in SCANNED_DIRS if (root / d).is_dir() for p in sorted((root / d).rglob("*"))
             if p.suffix in SOURCE_SUFFIXES and p.is_file()]
    edges = 0
    for f in files:
        src_layer = layer_of(root, f)
        rel_f = f.relative_to(root).as_posix()
        text = f.read_text(errors="replace")
        for m in INCLUDE.finditer(text):
            name = m.group(1) or m.group(2)
            line = text[: m.start()].count("\n") + 1
            where = f"{rel_f}:{line}: #include \"{name}\""
            if name.startswith("host/") or "/host/" in name:
                problems.append(f"{where}: names a host/ path (include a layer's header instead)")
                continue
            for target in resolve(root, roots, f, name):
                edges += 1
                dst_layer = layer_of(root, target)
                rel_t = target.relative_to(root).as_posix()
                if (rel_f, rel_t) in EXCEPTIONS:
                    continue
                if src_layer != TOP and dst_layer not in ALLOWED[src_layer]:
                    problems.append(f"{where}: layer {src_layer} reaches {rel_t} of layer "
                                    f"{dst_layer}")
                if is_public(root, f) and not is_public(root, target):
                    problems.append(f"{where}: a public header includes the private {rel_t}")
    for problem in problems:
        print(problem)
    print(f"check_layers: {len(files)} files, {edges} project includes, {len(problems)} problems, "
          f"{len(EXCEPTIONS)} listed exceptions")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
