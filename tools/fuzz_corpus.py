#!/usr/bin/env python3
"""Seed corpora for the fuzz targets of tests/fuzz/ (docs/fuzzing.md), built from the shipped
models and test robots:

  fuzz_corpus.py OUT_DIR [TARGET...]

writes OUT_DIR/<target>/ for each target (all of them by default). Each seed is a file the
target's language really has, so that mutations start from deep inside the grammar:

  cd action skill task process workcell
      every model of that language under models/ and the test model folders
  urdf
      the URDFs of models/ and tests/verification/robots/, each also with its meshes pointed at
      the test meshes the fuzz target may read (relative and package:// paths)
  srdf
      the shipped SRDF and SRDFs made from the test robot arm_hand: all its adjacent link pairs,
      a group state of all its joints, and one that names links and joints it does not have
  scenario, outcome_stats
      the instance paths of the shipped processes, tasks and skills with their actions'
      outcomes, as scenario lines and as CSV lines with counts
  config
      the repository's lightrocks.toml and configurations using every key of pipeline/config.h

Seeds are named after their content's SHA-1, as libFuzzer names the inputs it adds, so a seed
that is already in a corpus is not added twice. Standard library only.
"""

import hashlib
import re
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODEL_DIRS = [ROOT / "models", ROOT / "tests/golden", ROOT / "tests/analysis/models",
              ROOT / "tests/sim/models"]
ROBOT_DIRS = [ROOT / "models", ROOT / "tests/verification/robots"]
EXTENSIONS = {"cd": ".cd", "action": ".action", "skill": ".skill", "task": ".task",
              "process": ".process", "workcell": ".workcell"}
TARGETS = list(EXTENSIONS) + ["urdf", "srdf", "scenario", "outcome_stats", "config"]
HAND = ROOT / "tests/verification/robots/hand_description"


def files(dirs, pattern):
    for folder in dirs:
        if folder.is_dir():
            yield from sorted(p for p in folder.rglob(pattern) if p.is_file())


def model_seeds(target):
    for path in files(MODEL_DIRS, "*" + EXTENSIONS[target]):
        yield path.read_bytes()


# --- nets: instance paths and outcomes, read with regular expressions (a seed needs no parser) ---

def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def read_models():
    """name -> (kind, nodes [(type, instance)], exits [outcome]) for every shipped model."""
    models = {}
    for path in files([ROOT / "models"], "*"):
        if path.suffix not in EXTENSIONS.values():
            continue
        text = strip_comments(path.read_text(errors="replace"))
        header = re.search(r"\b(classdiagram|action|skill|task|process|workcell)\s+(\w+)", text)
        if header is None:
            continue
        kind, name = header.groups()
        body = re.sub(r"\bparameters\s*\{[^}]*\}", " ", text[header.end():])
        nodes = re.findall(r"^\s*([A-Z]\w*)\s+(\w+)\s*;", body, flags=re.M)
        exits = re.findall(r"\bexit\s+(\w+)", body)
        models.setdefault(name, (kind, nodes, exits))
    return models


def action_paths(models, name, prefix=(), depth=0):
    """(path, outcomes) of every action instance below net `name`, depth first."""
    kind, nodes, exits = models[name]
    if kind == "action":
        yield prefix, exits
        return
    if depth > 6:
        return
    for type_name, instance in nodes:
        if type_name in models:
            yield from action_paths(models, type_name, prefix + (instance,), depth + 1)


def roots(models):
    return [n for n, (kind, _, _) in sorted(models.items()) if kind in ("process", "task", "skill")]


def scenario_seeds():
    models = read_models()
    for root in roots(models):
        paths = [(p, o) for p, o in action_paths(models, root) if o]
        if not paths:
            continue
        for pick, lead in ((0, ""), (-1, root + "/")):
            lines = ["# %s: the %s outcome of every action" % (root, "first" if pick == 0 else "last")]
            lines += ["%s%s %s" % (lead, "/".join(p), o[pick]) for p, o in paths]
            yield ("\n".join(lines) + "\n").encode()
        yield ("%s: %s\n" % ("/".join(paths[0][0]), paths[0][1][0])).encode()


def outcome_stats_seeds():
    models = read_models()
    for root in roots(models):
        paths = [(p, o) for p, o in action_paths(models, root) if o]
        if not paths:
            continue
        lines = ["path,outcome,count", "# counts from a made-up log of %s" % root]
        for index, (path, outcomes) in enumerate(paths):
            for rank, outcome in enumerate(outcomes):
                lines.append("%s/%s,%s,%d" % (root, "/".join(path), outcome, (index * 37 + 11) // (rank + 1)))
        yield ("\n".join(lines) + "\n").encode()


# --- robots ---

def urdf_seeds():
    for path in files(ROBOT_DIRS, "*.urdf"):
        text = path.read_text(errors="replace")
        yield text.encode()
        for mesh in ("../meshes/finger.obj", "package://hand_description/meshes/tetra.stl"):
            pointed = re.sub(r'filename="[^"]*"', 'filename="%s"' % mesh, text)
            if 'filename="' not in text:  # give the first collision a mesh
                pointed = re.sub(r"<(box|cylinder|sphere)\b[^>]*/>", '<mesh filename="%s"/>' % mesh,
                                 text, count=1)
            yield pointed.encode()
    for path in files(ROBOT_DIRS, "*.xacro"):
        yield path.read_bytes()


def srdf_seeds():
    for path in files(ROBOT_DIRS, "*.srdf"):
        yield path.read_bytes()
    robot = ElementTree.parse(HAND / "urdf/arm_hand.urdf").getroot()
    joints = robot.findall("joint")
    pairs = ['  <disable_collisions link1="%s" link2="%s" reason="Adjacent"/>'
             % (j.find("parent").get("link"), j.find("child").get("link")) for j in joints]
    moving = [j.get("name") for j in joints if j.get("type") != "fixed"]
    state = ['  <group_state name="zero" group="all">']
    state += ['    <joint name="%s" value="0"/>' % name for name in moving]
    state += ["  </group_state>"]
    head, tail = '<?xml version="1.0"?>\n<robot name="arm_hand">\n', "</robot>\n"
    yield (head + "\n".join(pairs) + "\n" + tail).encode()
    yield (head + "\n".join(state) + "\n" + tail).encode()
    yield (head + '  <disable_collisions link1="link9" link2="hnd" reason="Never"/>\n'
           '  <group_state name="bad" group="arm">\n    <joint name="j4" value="1"/>\n'
           '    <joint name="j1" value="nan"/>\n  </group_state>\n' + tail).encode()


def config_seeds():
    yield (ROOT / "lightrocks.toml").read_bytes()
    yield b'''roots = ["models"]
exclude = ["models/examples/faulty/**"]
[severity]
LR409 = "off"
LR101 = "warning"
LR404 = "note"
LR502 = "error"
[thresholds]
min_success_probability = 0.99
max_expected_cycle_time = "10 s"
success_outcomes = ["done", "assembled"]
[thresholds.ScrewAssembly]
min_success_probability = 0.95
max_expected_cycle_time = "500 ms"
'''
    yield b'[thresholds]\nmax_expected_cycle_time = "1.5e1 s"\n[thresholds.A]\nsuccess_outcomes = []\n'


SEEDS = {
    **{target: (lambda t: lambda: model_seeds(t))(target) for target in EXTENSIONS},
    "urdf": urdf_seeds,
    "srdf": srdf_seeds,
    "scenario": scenario_seeds,
    "outcome_stats": outcome_stats_seeds,
    "config": config_seeds,
}


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 2
    out = Path(argv[1])
    targets = argv[2:] or TARGETS
    for target in targets:
        if target not in SEEDS:
            print("fuzz_corpus.py: no target `%s` (targets: %s)" % (target, " ".join(TARGETS)),
                  file=sys.stderr)
            return 2
    for target in targets:
        folder = out / target
        folder.mkdir(parents=True, exist_ok=True)
        added = 0
        for seed in SEEDS[target]():
            path = folder / hashlib.sha1(seed).hexdigest()
            if not path.exists():
                path.write_bytes(seed)
                added += 1
        print("%-14s %4d seeds added (%d in %s)" % (target, added, len(list(folder.iterdir())), folder))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
