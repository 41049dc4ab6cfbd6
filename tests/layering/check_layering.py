#!/usr/bin/env python3
"""The include order of wearsim's layers (tests/layering/layers.toml, ARCHITECTURE.md).

Reads every #include of the C++ files under kernels/, engine/ and tools/, resolves it as the
build does (the including file's directory for a quoted include of tools/, then the include
directories of layers.toml) and fails when

  - an include runs back up the layer order (a file includes a later layer, or a layer with
    `only` includes one it does not list; the front ends an engine header outside `internal`);
  - an engine or kernel header is included other than root-qualified (#include "stepper.hpp"
    for "step/stepper.hpp"), or a quoted include names no file of the repository;
  - a file is in no layer (a file left at the top of engine/src, a new folder not in the table);
  - ARCHITECTURE.md does not list the front ends' internal header set.

    check_layering.py [--root REPO]               the check
    check_layering.py [--root REPO] --self-test   the check must catch a bad include of each
                                                  kind, injected into the real tree in memory
"""
import argparse
import os
import re
import sys
import tomllib

SOURCES = ("kernels", "engine", "tools")
EXTENSIONS = (".cpp", ".hpp", ".h", ".cc", ".hh", ".cxx", ".inl")
INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*([<"])([^>"\n]+)[>"]', re.M)
BLOCK_COMMENT = re.compile(r"/\*.*?\*/", re.S)


class Layers:
    def __init__(self, table):
        self.include_dirs = list(table["include_dirs"])
        self.layers = table["layer"]
        self.index = {layer["name"]: i for i, layer in enumerate(self.layers)}
        for layer in self.layers:
            for name in layer.get("only", []):
                if name not in self.index:
                    raise SystemExit(f"layers.toml: {layer['name']}: unknown layer {name} in only")

    def layer_of(self, path):
        """The layer of a repository path (longest matching entry of `paths`), or None."""
        best, best_len = None, -1
        for layer in self.layers:
            for p in layer["paths"]:
                hit = path.startswith(p) if p.endswith("/") else path == p
                if hit and len(p) > best_len:
                    best, best_len = layer, len(p)
        return best

    def allowed(self, source, target, target_path):
        """Whether a file of layer `source` may include `target_path` of layer `target`."""
        if source is target:
            return True
        if target_path in source.get("internal", []):
            return True
        if "only" in source:
            return target["name"] in source["only"]
        return self.index[target["name"]] < self.index[source["name"]]


def read_tree(root):
    """{repository path: text} of every C++ file under SOURCES."""
    files = {}
    for top in SOURCES:
        for d, dirs, names in os.walk(os.path.join(root, top)):
            dirs[:] = sorted(x for x in dirs if not x.startswith("."))
            for n in sorted(names):
                if n.endswith(EXTENSIONS):
                    full = os.path.join(d, n)
                    rel = os.path.relpath(full, root).replace(os.sep, "/")
                    with open(full, encoding="utf-8", errors="replace") as f:
                        files[rel] = f.read()
    return files


def includes(text):
    """(line number, delimiter, name) of each #include outside block comments."""
    text = BLOCK_COMMENT.sub(lambda m: "\n" * m.group(0).count("\n"), text)
    for m in INCLUDE.finditer(text):
        yield text.count("\n", 0, m.start()) + 1, m.group(1), m.group(2).strip()


def norm(path):
    return os.path.normpath(path).replace(os.sep, "/")


def check(layers, files, exists, architecture):
    """The violations, one message each."""
    errors = []
    for path in sorted(files):
        source = layers.layer_of(path)
        if source is None:
            errors.append(f"{path}: in no layer of tests/layering/layers.toml")
            continue
        own_dir = os.path.dirname(path)
        dirs = layers.include_dirs + source.get("include_dirs", [])
        relative_first = "include_dirs" in source  # tools/: their own headers by directory
        for line, delim, name in includes(files[path]):
            where = f"{path}:{line}: #include {delim}{name}{'>' if delim == '<' else delim}"
            own = norm(os.path.join(own_dir, name))
            rooted = next((norm(os.path.join(d, name)) for d in dirs
                           if exists(norm(os.path.join(d, name)))), None)
            if delim == '"' and exists(own) and (relative_first or rooted == own):
                target_path = own
            elif delim == '"' and exists(own):
                errors.append(f"{where}: not root-qualified: write it as its path under one of "
                              f"{', '.join(layers.include_dirs)} (the file is {own})")
                continue
            elif rooted is not None:
                target_path = rooted
            elif delim == '"':
                errors.append(f"{where}: no such file in the repository (a system or third-party "
                              f"header is included with <>)")
                continue
            else:
                continue  # <...> of a system or third-party header
            target = layers.layer_of(target_path)
            if target is None:
                errors.append(f"{where}: {target_path} is in no layer of tests/layering/layers.toml")
            elif not layers.allowed(source, target, target_path):
                errors.append(f"{where}: runs back up the layers: {source['name']} may not include "
                              f"{target['name']} ({target_path})")
    for layer in layers.layers:
        for p in layer.get("internal", []):
            if p not in architecture:
                errors.append(f"ARCHITECTURE.md: does not list {p}, an internal header of the "
                              f"{layer['name']} layer's set")
            if not exists(p):
                errors.append(f"layers.toml: {layer['name']}: internal header {p} does not exist")
    return errors


def self_test(layers, files, exists, architecture):
    """Each kind of bad include, injected into one real file, must be reported (and only it)."""
    base = set(check(layers, files, exists, architecture))
    if base:
        print("self-test: the tree itself has violations:\n  " + "\n  ".join(sorted(base)))
        return 1
    cases = [
        ("lattice includes step", "engine/src/lattice/surface.hpp", '#include "step/stepper.hpp"'),
        ("step includes protocols", "engine/src/step/dispatch.hpp", '#include "protocols/impact_run.hpp"'),
        ("model includes io", "engine/src/model/clump.cpp", '#include "io/summary_json.hpp"'),
        ("state includes a protocol's API", "engine/src/state/state.hpp", '#include "wearsim/scratch.hpp"'),
        ("io includes protocols", "engine/src/io/vtk.cpp", '#include "protocols/impact_run.hpp"'),
        ("not root-qualified", "engine/src/step/step_driver.hpp", '#include "stepper.hpp"'),
        ("no such file", "engine/src/util/text.hpp", '#include "util/no_such_header.hpp"'),
        ("public header includes internal", "engine/include/wearsim/scene.hpp", '#include "lattice/surface.hpp"'),
        ("public type includes an entry point", "engine/include/wearsim/results.hpp", '#include "wearsim/impact.hpp"'),
        ("kernel includes the API", "kernels/include/wearsim/kernels/contact.hpp", '#include "wearsim/scene.hpp"'),
        ("CLI includes the step", "tools/wearsim_main.cpp", '#include "step/stepper.hpp"'),
        ("Python module includes a kernel", "tools/python/module.cpp", '#include <wearsim/kernels/simd.hpp>'),
    ]
    failed = 0
    for what, path, line in cases:
        if path not in files:
            print(f"self-test: {what}: {path} is not in the tree")
            failed += 1
            continue
        bad = dict(files)
        bad[path] = files[path] + "\n" + line + "\n"
        new = set(check(layers, bad, exists, architecture)) - base
        if len(new) == 1 and next(iter(new)).startswith(path + ":"):
            print(f"self-test: {what}: caught: {next(iter(new))}")
        else:
            print(f"self-test: {what}: NOT caught as one violation of {path}: {sorted(new)}")
            failed += 1
    unplaced = dict(files)
    unplaced["engine/src/loose.hpp"] = "#pragma once\n"
    new = set(check(layers, unplaced, lambda p: p == "engine/src/loose.hpp" or exists(p),
                    architecture)) - base
    if new == {"engine/src/loose.hpp: in no layer of tests/layering/layers.toml"}:
        print("self-test: a file at the top of engine/src: caught")
    else:
        print(f"self-test: a file at the top of engine/src: NOT caught: {sorted(new)}")
        failed += 1
    new = set(check(layers, files, exists, architecture.replace("io/summary_json.hpp", ""))) - base
    if len(new) == 1 and next(iter(new)).startswith("ARCHITECTURE.md:"):
        print("self-test: ARCHITECTURE.md without the front ends' set: caught")
    else:
        print(f"self-test: ARCHITECTURE.md without the front ends' set: NOT caught: {sorted(new)}")
        failed += 1
    print(f"self-test: {'FAILED' if failed else 'passed'} ({len(cases) + 2} cases, {failed} not caught)")
    return 1 if failed else 0


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", default=os.path.normpath(os.path.join(here, "..", "..")))
    ap.add_argument("--layers", default=os.path.join(here, "layers.toml"))
    ap.add_argument("--self-test", action="store_true")
    args = ap.parse_args()
    with open(args.layers, "rb") as f:
        layers = Layers(tomllib.load(f))
    files = read_tree(args.root)
    with open(os.path.join(args.root, "ARCHITECTURE.md"), encoding="utf-8") as f:
        architecture = f.read()
    exists = lambda p: os.path.isfile(os.path.join(args.root, p))  # noqa: E731
    if args.self_test:
        return self_test(layers, files, exists, architecture)
    errors = check(layers, files, exists, architecture)
    for e in errors:
        print(e)
    n = sum(1 for text in files.values() for _ in includes(text))
    print(f"check_layering: {len(files)} files, {n} includes, {len(errors)} violations")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
