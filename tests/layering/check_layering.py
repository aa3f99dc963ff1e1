#!/usr/bin/env python3
"""The layering the build declares, checked against the code.

Reads the folder targets CMake declared (build/layering/targets.txt: NAME FOLDER RECURSE
DEPENDS...) and fails, naming the file and line, when
  1. a source file includes a header of another folder whose target is not among its
     target's declared dependencies (directly or through them);
  2. a layer rule is broken:
     - proto/ (the common layer) reaches no render_server/ or dynamics_client/ target;
     - render_server/ targets reach no dynamics_client/ target;
     - the core client targets (all of dynamics_client/ but dataset, import and products, the
       products on top) reach no render_server/ target;
  3. the declared dependencies have a cycle.
It also checks itself: --self-test runs it on a synthetic tree with one forbidden
include and one forbidden dependency, which must both be reported.

Usage: check_layering.py --source-dir DIR --targets FILE   (exit 0 clean, 1 violations)
"""
import argparse
import os
import re
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
PRODUCTS = {"dataset", "import", "products"}  # dynamics_client/ products above the flight simulator


def read_targets(path):
    targets = {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            name, folder, recurse, deps = parts[0], parts[1], parts[2] == "1", parts[3:]
            targets[name] = {"folder": folder, "recurse": recurse, "deps": deps}
    return targets


def closure(targets, name):
    seen, stack = set(), list(targets[name]["deps"])
    while stack:
        dep = stack.pop()
        if dep in seen or dep not in targets:
            continue
        seen.add(dep)
        stack.extend(targets[dep]["deps"])
    return seen


def owner(targets, path):
    """The target whose folder holds `path` (the deepest folder wins)."""
    best = None
    folder = os.path.dirname(path)
    for name, t in targets.items():
        f = t["folder"]
        if folder == f or (t["recurse"] and folder.startswith(f + "/")):
            if best is None or len(f) > len(targets[best]["folder"]):
                best = name
    return best


def top(folder):
    return folder.split("/")[0]


def find_cycle(targets):
    state = {}

    def visit(name, trail):
        state[name] = 1
        for dep in targets[name]["deps"]:
            if dep not in targets:
                continue
            if state.get(dep) == 1:
                return trail + [name, dep]
            if dep not in state:
                found = visit(dep, trail + [name])
                if found:
                    return found
        state[name] = 2
        return None

    for name in sorted(targets):
        if name not in state:
            found = visit(name, [])
            if found:
                return found
    return None


def check(source_dir, targets, counts=None):
    problems = []
    for name, t in sorted(targets.items()):
        for dep in t["deps"]:
            if dep not in targets:
                problems.append(f"target {name}: declared dependency '{dep}' is not a folder target")
    cycle = find_cycle(targets)
    if cycle:
        problems.append("declared dependencies have a cycle: " + " -> ".join(cycle))
    for name, t in sorted(targets.items()):
        reach = closure(targets, name)
        layer = top(t["folder"])
        for dep in sorted(reach):
            dep_layer = top(targets[dep]["folder"])
            if layer == "proto" and dep_layer != "proto":
                problems.append(f"target {name} (proto/, the common layer) depends on {dep} ({dep_layer}/)")
            if layer == "render_server" and dep_layer == "dynamics_client":
                problems.append(f"target {name} (render_server/) depends on the client's {dep}")
            if layer == "dynamics_client" and name not in PRODUCTS and dep_layer == "render_server":
                problems.append(f"core client target {name} depends on render_server's {dep}")
    for name, t in sorted(targets.items()):
        folder = os.path.join(source_dir, t["folder"])
        allowed = closure(targets, name) | {name}
        for root, dirs, files in os.walk(folder):
            rel_root = os.path.relpath(root, source_dir)
            if not t["recurse"] and rel_root != t["folder"]:
                dirs[:] = []
                continue
            dirs[:] = [d for d in dirs if d not in ("web", "www", "node_modules")]
            for file in sorted(files):
                if not file.endswith((".h", ".cpp", ".c")):
                    continue
                rel = os.path.join(rel_root, file)
                if owner(targets, rel) != name:
                    continue
                with open(os.path.join(root, file), errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m or "/" not in m.group(1):
                            continue
                        included = m.group(1)
                        if not os.path.exists(os.path.join(source_dir, included)):
                            continue  # generated (bathyray/v1/*.pb.h) or third-party
                        target = owner(targets, included)
                        if counts is not None and target is not None and target != name:
                            counts[0] += 1
                        if target is None or target in allowed:
                            continue
                        problems.append(f"{rel}:{number}: includes {included} of target {target}, "
                                        f"which target {name} does not declare (DEPENDS)")
    return problems


def self_test():
    with tempfile.TemporaryDirectory() as tmp:
        def write(path, text):
            full = os.path.join(tmp, path)
            os.makedirs(os.path.dirname(full), exist_ok=True)
            with open(full, "w") as f:
                f.write(text)
        write("proto/a.h", "#pragma once\n")
        write("render_server/scene/s.h", '#include "proto/a.h"\n')
        write("dynamics_client/dynamics/d.h", '#include "proto/a.h"\n')
        write("dynamics_client/mission/m.cpp", '#include "dynamics_client/dynamics/d.h"\n'
              '#include "render_server/scene/s.h"\n')
        targets = {
            "proto": {"folder": "proto", "recurse": False, "deps": []},
            "scene": {"folder": "render_server/scene", "recurse": False, "deps": ["proto"]},
            "dynamics": {"folder": "dynamics_client/dynamics", "recurse": False, "deps": ["proto"]},
            "mission": {"folder": "dynamics_client/mission", "recurse": False, "deps": ["dynamics"]},
        }
        problems = check(tmp, targets)
        if not any("m.cpp:2: includes render_server/scene/s.h" in p for p in problems):
            return "the undeclared include was not reported: " + repr(problems)
        if len(problems) != 1:
            return "expected exactly one problem, got " + repr(problems)
        targets["mission"]["deps"].append("scene")
        problems = check(tmp, targets)
        if not any("core client target mission depends on render_server's scene" in p for p in problems):
            return "the forbidden dependency was not reported: " + repr(problems)
        targets["proto"]["deps"].append("mission")
        if not any("cycle" in p for p in check(tmp, targets)):
            return "the cycle was not reported"
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--source-dir")
    parser.add_argument("--targets")
    parser.add_argument("--self-test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        failure = self_test()
        if failure:
            print("check_layering self-test FAILED: " + failure)
            return 1
        print("check_layering self-test: an undeclared include, a forbidden dependency and a cycle are reported")
        return 0
    targets = read_targets(args.targets)
    if not targets:
        print(f"{args.targets}: no targets declared")
        return 1
    counts = [0]
    problems = check(args.source_dir, targets, counts)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} layering violation(s)")
        return 1
    print(f"layering: {len(targets)} folder targets; all {counts[0]} includes across folders are "
          "declared dependencies; layer rules kept")
    return 0


if __name__ == "__main__":
    sys.exit(main())
