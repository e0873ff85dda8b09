#!/usr/bin/env python3
"""Checks docs/architecture.md against the build and the sources.

1. The mermaid picture's arrows are exactly the links between Furrow's
   targets (furrow_add_library in CMakeLists.txt, target_link_libraries of
   the executables in apps/CMakeLists.txt).
2. The table's external libraries are exactly each target's non-Furrow links.
3. Every `#include "furrow/<folder>/..."` in a target's sources and headers
   reaches a header of that target or of one it links (transitively).

Usage: architecture_doc_test.py SOURCE_DIR. Exit 0 when all hold, 1 with a
list of the differences otherwise.
"""
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
problems = []


def read(rel):
    with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
        return f.read()


# ---- the build's links -------------------------------------------------------
EXTERNAL = {
    "Eigen3::Eigen": "Eigen", "Ceres::ceres": "Ceres", "yaml-cpp": "yaml-cpp",
    "NLopt::nlopt_cxx": "NLopt", "Threads::Threads": "Threads",
    "urdfdom::urdfdom_model": "urdfdom", "LCM::lcm": "LCM", "fcl": "FCL",
    "nlohmann_json::nlohmann_json": "nlohmann-json", "PROJ::proj": "PROJ",
    # Linked only when the build has it (FURROW_WITH_MPI).
    "MPI::MPI_CXX": "MPI (optional)",
}


def external_name(dep):
    if dep.startswith("SUNDIALS::"):
        return "SUNDIALS"
    return EXTERNAL.get(dep)


cmake = read("CMakeLists.txt")
links = {}        # target -> set of Furrow targets it links
externals = {}    # target -> set of external library names
sources = {}      # target -> list of source files
for m in re.finditer(r"furrow_add_library\((\w+)(.*?)\)", cmake, re.S):
    name, body = "furrow_" + m.group(1), m.group(2)
    words = body.split()
    section = None
    links[name], externals[name], sources[name] = set(), set(), []
    for w in words:
        if w in ("SOURCES", "PUBLIC_LINKS", "PRIVATE_LINKS"):
            section = w
            continue
        if section == "SOURCES":
            sources[name].append(w)
        elif w.startswith("furrow::"):
            links[name].add("furrow_" + w[len("furrow::"):])
        elif w == "furrow_lcmtypes":
            links[name].add(w)
        elif w.startswith("${"):
            continue
        else:
            ext = external_name(w)
            if ext is None:
                problems.append(f"CMakeLists.txt: {name} links '{w}', unknown to this test")
            else:
                externals[name].add(ext)

# Links added to a layer after furrow_add_library (optional dependencies).
for m in re.finditer(r"target_link_libraries\((furrow_\w+)\s+(?:PUBLIC|PRIVATE)(.*?)\)",
                     cmake, re.S):
    name = m.group(1)
    if name not in externals:
        problems.append(f"CMakeLists.txt: target_link_libraries of unknown layer {name}")
        continue
    for w in m.group(2).split():
        ext = external_name(w)
        if ext is None:
            problems.append(f"CMakeLists.txt: {name} links '{w}', unknown to this test")
        else:
            externals[name].add(ext)

apps = read("apps/CMakeLists.txt")
APP_IDS = {"furrow": "furrow_app", "furrow-controller": "furrow_controller_app"}
for m in re.finditer(r"target_link_libraries\(([\w-]+)\s+PRIVATE(.*?)\)", apps, re.S):
    app = APP_IDS.get(m.group(1))
    if app is None:
        continue
    links[app] = {"furrow_" + w[len("furrow::"):] for w in m.group(2).split()
                  if w.startswith("furrow::")}

built_edges = {(a, b) for a, deps in links.items() for b in deps}

# ---- the picture ----------------------------------------------------------------
doc = read("docs/architecture.md")
blocks = re.findall(r"```mermaid\n(.*?)```", doc, re.S)
if len(blocks) != 1:
    problems.append(f"docs/architecture.md: expected one mermaid block, found {len(blocks)}")
drawn_edges = set()
for line in (blocks[0] if blocks else "").splitlines():
    m = re.match(r"\s*(\w+)(?:\[[^\]]*\])?\s*-->\s*(\w+)(?:\[[^\]]*\])?\s*$", line)
    if m:
        drawn_edges.add((m.group(1), m.group(2)))
for a, b in sorted(drawn_edges - built_edges):
    problems.append(f"picture draws {a} --> {b}, which the build does not link")
for a, b in sorted(built_edges - drawn_edges):
    problems.append(f"the build links {a} --> {b}, which the picture does not draw")
for a, b in drawn_edges:
    for node in (a, b):
        if node not in links and node != "furrow_lcmtypes":
            problems.append(f"picture names '{node}', which is not a target")

# ---- the table ------------------------------------------------------------------
folder_target = {}   # "control" -> "furrow_control"
table_targets = set()
for m in re.finditer(r"^\| `furrow::(\w+)` \| ([^|]*)\| [^|]*\| ([^|]*)\|$", doc, re.M):
    target = "furrow_" + m.group(1)
    table_targets.add(target)
    for folder in re.findall(r"`(\w+)`", m.group(2)):
        folder_target.setdefault(folder, target)
    listed = {x.strip() for x in m.group(3).split(",") if x.strip()}
    if target not in externals:
        problems.append(f"table lists furrow::{m.group(1)}, which is not a target")
    elif listed != externals[target]:
        problems.append(f"table: furrow::{m.group(1)} links {sorted(externals[target])}, "
                        f"the table says {sorted(listed)}")
for t in externals:
    if t not in table_targets:
        problems.append(f"table lacks {t}")


# ---- the includes ---------------------------------------------------------------
def header_target(path):
    """The target a header under include/furrow belongs to."""
    folder = path.split("/")[0]
    if folder == "deploy" and path.startswith("deploy/software_in_the_loop"):
        return "furrow_sil"
    return folder_target.get(folder)


def reach(target):
    seen, todo = {target}, [target]
    while todo:
        for d in links.get(todo.pop(), ()):
            if d not in seen:
                seen.add(d)
                todo.append(d)
    return seen


files = {}  # file -> owning target
for target, srcs in sources.items():
    for s in srcs:
        files[s] = target
inc_root = os.path.join(ROOT, "include", "furrow")
for dirpath, _, names in os.walk(inc_root):
    for n in names:
        rel = os.path.relpath(os.path.join(dirpath, n), inc_root)
        t = header_target(rel)
        if t is None:
            problems.append(f"include/furrow/{rel}: its folder is in no table row")
        else:
            files[os.path.join("include", "furrow", rel)] = t
for rel, target in sorted(files.items()):
    allowed = reach(target)
    text = read(rel)
    for inc in re.findall(r'#include "furrow/([\w/]+\.h)"', text):
        owner = header_target(inc)
        if owner is None or owner not in allowed:
            problems.append(f"{rel} ({target}) includes furrow/{inc} "
                            f"({owner}), which {target} does not link")

checked_includes = len(files)
if problems:
    print("docs/architecture.md disagrees with the build or the sources:")
    for p in problems:
        print("  " + p)
    sys.exit(1)
print(f"architecture: {len(drawn_edges)} links drawn and built, "
      f"{len(externals)} targets' external libraries, {checked_includes} files' includes: ok")
