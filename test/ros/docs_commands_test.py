#!/usr/bin/env python3
"""Every command in README.md and docs/*.md works as typed, checked against the code.

A user types what the docs say on a real fish. This test extracts from the docs:
- `roslaunch asc_fish FILE a:=b ...`: FILE exists and declares every argument (roslaunch silently
  ignores an undeclared one; launch_check refuses it at run time, this finds it before);
- `rosrun asc_fish NODE _p:=v`: NODE is built, and its sources read parameter p;
- tool calls (`train_asc --flag`, `scripts/analyze --flag`, ...): each flag is in the tool's usage;
- parameter tables (`| ~name | type | default | ... |`) under a node's heading: the node reads name,
  and a default that is a plain number, word or list equals the node's config file, where it has one;
- topic tables (`| pub | fish/x |`) under a node's heading: the node's sources name the topic;
- task facts quoted in prose ("Task 1 ... reach radius 0.1 m"): equal to config/taskN.yaml;
- placeholder folders that no command makes (`/tmp/ws`, `task1_seed0`);
- every file under config/ that the docs name exists (a config moved to config/experiments/ is
  named there), placeholders in capitals (`config/TASK.yaml`, `config/taskN.yaml`) aside;
- every relative link (`[text](page.md)`, an image) names a file that exists, from the page's folder.
It prints how many commands it checked and every problem it found.
"""
import glob
import os
import re
import subprocess
import sys
import unittest

import rostest
import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
NODES = ["mujoco_fish_sim", "cpg_global", "sac_compensator", "servo_mux", "servo_driver", "trainer",
         "fish_markers", "fish_goal", "launch_check", "tracker_odom", "tank_tracker"]
NODE_CONFIG = {"mujoco_fish_sim": "sim.yaml", "cpg_global": "cpg_global.yaml", "sac_compensator": "sac.yaml",
               "servo_mux": "servo_mux.yaml", "servo_driver": "maestro.yaml"}
TOOLS = ["train_asc", "swim_gait", "evaluate_gait", "render_episode", "optimize_cpg", "fit_model", "sysid_synthetic",
         "simulate_fish_bag", "evaluate_robustness", "train_path", "evaluate_paths", "evaluate_family", "train_family",
         "swim_back_spread"]
SCRIPTS = {"scripts/analyze": "analyze", "scripts/summarize_experiments": "summarize_experiments"}


def doc_files():
    return [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))


def rel(path):
    return os.path.relpath(path, ROOT)


def launch_args(name):
    path = os.path.join(ROOT, "launch", name)
    if not os.path.exists(path):
        return None
    text = re.sub(r"<!--.*?-->", "", open(path).read(), flags=re.S)
    text = re.sub(r"<include\b[^>]*[^/]>.*?</include>", "", text, flags=re.S)  # args passed, not declared
    return set(re.findall(r'<arg\s+[^>]*?\bname\s*=\s*"([^"]+)"', text))


def node_sources(node):
    files = glob.glob(os.path.join(ROOT, "src", "ros", node + "_node.cpp")) + \
        glob.glob(os.path.join(ROOT, "include", "asc_fish", "ros", node + "_node.h"))
    if node in ("servo_mux", "servo_driver"):
        files += glob.glob(os.path.join(ROOT, "src", "ros", "servo_param_reader.cpp"))
    return "".join(open(f).read() for f in files)


def tool_flags(tool):
    if tool in SCRIPTS.values():
        cmd = ["/usr/bin/python3", os.path.join(ROOT, "scripts", tool), "--help"]
    else:
        exe = None
        for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
            cand = os.path.join(d, "lib", "asc_fish", tool)
            if os.path.exists(cand):
                exe = cand
                break
        if exe is None:
            return None
        cmd = [exe, "--help"]
    out = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=30).stdout
    flags = set(re.findall(r"(--[a-z][a-z0-9-]*)", out))
    return flags | {"--help"} if "usage" in out.lower() else flags


def code_spans(line):
    """The command-like text of a markdown line: inline code spans, or the line itself in a fence."""
    return re.findall(r"`([^`]+)`", line)


class DocsCommands(unittest.TestCase):
    def setUp(self):
        self.problems = []
        self.checked = 0

    def problem(self, path, lineno, what):
        self.problems.append("%s:%d: %s" % (rel(path), lineno, what))

    def commands(self):
        """(path, line number, command text) of every command in the docs: fenced lines and code spans."""
        for path in doc_files():
            fenced = False
            for n, line in enumerate(open(path), 1):
                if line.strip().startswith("```"):
                    fenced = not fenced
                    continue
                texts = [line.split("#")[0] if not line.lstrip().startswith("#") else ""] if fenced else code_spans(line)
                for t in texts:
                    yield path, n, t

    def check_roslaunch(self, path, n, text):
        for m in re.finditer(r"roslaunch asc_fish (\S+\.launch)((?:\s+\[?[\w/.-]+:=[^\s\]]*\]?)*)", text):
            declared = launch_args(m.group(1))
            self.checked += 1
            if declared is None:
                self.problem(path, n, "launch/%s does not exist" % m.group(1))
                continue
            for a in re.findall(r"([\w]+):=", m.group(2)):
                if a not in declared:
                    self.problem(path, n, "%s has no argument '%s' (roslaunch would ignore it)" % (m.group(1), a))

    def check_rosrun(self, path, n, text):
        for m in re.finditer(r"rosrun asc_fish (\w+)((?:\s+\S+)*)", text):
            node = m.group(1)
            self.checked += 1
            built = os.path.exists(os.path.join(ROOT, "src", "nodes", node + ".cpp")) or \
                os.path.exists(os.path.join(ROOT, "src", "tools", node + ".cpp")) or \
                os.path.exists(os.path.join(ROOT, "scripts", node)) or \
                os.path.exists(os.path.join(ROOT, "bench", node + ".cpp"))
            if not built:
                self.problem(path, n, "rosrun asc_fish %s: no such node, tool or script" % node)
                continue
            src = node_sources(node)
            for p in re.findall(r"\s_(\w+):=", m.group(2)):
                if '"%s"' % p not in src:
                    self.problem(path, n, "%s does not read a parameter ~%s" % (node, p))

    def check_tools(self, path, n, text, flags_of):
        for tool in TOOLS + list(SCRIPTS):
            name = SCRIPTS.get(tool, tool)
            for m in re.finditer(r"(?:^|[\s/])%s((?:\s+(?:--?[\w-]+|[^\s-][^\s]*|\\))*)" % re.escape(tool), text):
                used = re.findall(r"(?<!\S)(--[a-z][a-z0-9-]*)", m.group(1))
                if not used:
                    continue
                self.checked += 1
                known = flags_of(name)
                if known is None:
                    self.problem(path, n, "%s is not built" % name)
                    continue
                for f in used:
                    if f not in known:
                        self.problem(path, n, "%s has no option %s" % (name, f))

    def test_commands_match_the_code(self):
        cache = {}

        def flags_of(name):
            if name not in cache:
                cache[name] = tool_flags(name)
            return cache[name]

        for path, n, text in self.commands():
            self.check_roslaunch(path, n, text)
            self.check_rosrun(path, n, text)
            self.check_tools(path, n, text, flags_of)
        self.check_tables()
        self.check_nodes_table()
        self.check_bare_args()
        self.check_task_facts()
        self.check_placeholders()
        self.check_config_files()
        self.check_links()
        print("docs: %d commands and table rows checked, %d problems" % (self.checked, len(self.problems)))
        self.assertGreater(self.checked, 50, "the extraction found too little: it is broken")
        self.assertEqual(self.problems, [], "\n" + "\n".join(self.problems))

    def check_tables(self):
        for path in doc_files():
            node = None
            for n, line in enumerate(open(path), 1):
                if line.startswith("#"):
                    node = next((x for x in NODES if re.search(r"\b%s\b" % x, line)), None)
                    continue
                if node is None or not line.startswith("|"):
                    continue
                cells = [c.strip() for c in line.strip().strip("|").split("|")]
                src = node_sources(node)
                if len(cells) >= 2 and cells[0] in ("pub", "sub", "srv"):
                    for topic in re.findall(r"`([~/\w]+)`", cells[1]):
                        if topic in ("tf", "/tf", "/clock", "/diagnostics"):
                            continue
                        self.checked += 1
                        bare = topic.lstrip("~/")
                        if '"%s"' % bare not in src and '"/%s"' % bare not in src:
                            self.problem(path, n, "%s does not name %s %s" % (node, cells[0], topic))
                    continue
                names = re.findall(r"`~?(\w+)`", cells[0]) if cells else []
                if not names or len(cells) < 3 or cells[0].startswith("`--"):
                    continue
                for name in names:
                    if name in ("name", "parameter") or '"%s"' % name not in src and len(names) == 1 and cells[1] in ("", "type"):
                        continue
                    self.checked += 1
                    if '"%s"' % name not in src:
                        self.problem(path, n, "%s does not read a parameter ~%s" % (node, name))
                        continue
                    self.check_default(path, n, node, name, cells[2])

    def check_nodes_table(self):
        """README's Nodes table: every topic and service a row names exists, and none is missing."""
        path = os.path.join(ROOT, "README.md")
        for n, line in enumerate(open(path), 1):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) < 4 or not re.fullmatch(r"`(\w+)`", cells[0]) or cells[0].strip("`") not in NODES:
                continue
            node = cells[0].strip("`")
            src = node_sources(node)
            documented = set()
            for cell in cells[1:4]:
                for name in re.findall(r"`([~/\w]+)`", cell):
                    documented.add(name.lstrip("~/"))
            for name in sorted(documented):
                if name in ("tf", "clock", "diagnostics"):
                    continue
                self.checked += 1
                if '"%s"' % name not in src and '"/%s"' % name not in src:
                    self.problem(path, n, "Nodes table: %s does not name %s" % (node, name))
            used = re.findall(r'(?:advertise<[^>]*>|subscribe|advertiseService)\(\s*"([^"]+)"', src)
            for name in sorted(set(used)):
                self.checked += 1
                if name.lstrip("/") not in documented and name.lstrip("/") not in ("clock", "diagnostics"):
                    self.problem(path, n, "Nodes table: %s's row lacks %s" % (node, name))

    def check_bare_args(self):
        """A lone `name:=value` in the prose is a launch argument: some launch file must declare it."""
        declared = set()
        for f in glob.glob(os.path.join(ROOT, "launch", "*.launch")):
            declared |= launch_args(os.path.basename(f))
        for path in doc_files():
            for n, line in enumerate(open(path), 1):
                for span in code_spans(line):
                    m = re.fullmatch(r"([a-z]\w*):=\S*", span.strip())
                    if m:
                        self.checked += 1
                        if m.group(1) not in declared:
                            self.problem(path, n, "%s is written as a launch argument, but no launch file declares it" % span)

    def check_default(self, path, n, node, name, doc_default):
        cfg = NODE_CONFIG.get(node)
        if not cfg:
            return
        values = yaml.safe_load(open(os.path.join(ROOT, "config", cfg))) or {}
        if name not in values:
            return
        d = doc_default.strip("` ")
        if isinstance(values[name], list) and values[name] and all(v == values[name][0] for v in values[name]) \
                and not d.startswith("["):
            values = dict(values, **{name: values[name][0]})  # "6.0" documents [6.0, 6.0, 6.0, 6.0]
        try:
            documented = yaml.safe_load(d)
        except yaml.YAMLError:
            return
        if isinstance(documented, (int, float, bool, str, list)) and not isinstance(documented, str) or \
                (isinstance(documented, str) and re.fullmatch(r"[a-z_]+", documented)):
            if documented != values[name] and not (isinstance(documented, (int, float)) and
                                                    isinstance(values[name], (int, float)) and
                                                    abs(documented - values[name]) < 1e-9):
                self.problem(path, n, "%s ~%s: documented default %s, config/%s has %s" % (
                    node, name, d, cfg, values[name]))

    def check_task_facts(self):
        tasks = {int(os.path.basename(f)[4]): yaml.safe_load(open(f))
                 for f in glob.glob(os.path.join(ROOT, "config", "task[0-9].yaml"))}
        for path in doc_files():
            for n, line in enumerate(open(path), 1):
                for m in re.finditer(r"[Tt]ask[ _]?(\d)[^.;|]*?reach radius (?:of )?(\d+(?:\.\d+)?) ?m\b", line):
                    k, r = int(m.group(1)), float(m.group(2))
                    if k in tasks:
                        self.checked += 1
                        if abs(tasks[k]["reach_radius"] - r) > 1e-9:
                            self.problem(path, n, "task %d's reach radius is %s m in config/task%d.yaml, %s m here" % (
                                k, tasks[k]["reach_radius"], k, r))

    def check_placeholders(self):
        for path in doc_files():
            for n, line in enumerate(open(path), 1):
                for bad, why in ((r"cd /tmp/ws\b", "/tmp/ws is no folder the project makes (the workspace is .ws/)"),
                                 (r"\btask\d_seed0\b", "no command makes a seed-0 results folder (train.launch's seed is 1)")):
                    if re.search(bad, line):
                        self.checked += 1
                        self.problem(path, n, why)

    def check_config_files(self):
        for path in doc_files():
            for n, line in enumerate(open(path), 1):
                for name in re.findall(r"\bconfig/[\w/.-]*\w\.yaml\b", line):
                    if re.search(r"[A-Z]|task[A-Z]|taskN\b", name):
                        continue  # a placeholder
                    self.checked += 1
                    if not os.path.exists(os.path.join(ROOT, name)):
                        self.problem(path, n, "%s does not exist" % name)

    def check_links(self):
        for path in doc_files():
            for n, line in enumerate(open(path), 1):
                for target in re.findall(r"\]\(([^)\s]+)\)", line):
                    if re.match(r"[a-z]+://|#|mailto:", target):
                        continue
                    self.checked += 1
                    if not os.path.exists(os.path.join(os.path.dirname(path), target.split("#")[0])):
                        self.problem(path, n, "the link %s names no file" % target)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "docs_commands", DocsCommands, sys.argv)
