#!/usr/bin/env python3
"""bin/install_deps installs every Debian package a command or Python module of the project comes from.

A machine that was provisioned before has packages that no list names (a Recommends pulled in by an
earlier install, a tool installed by hand), so a green build there proves nothing about a fresh
machine. This test asks dpkg which package owns each command the launch files, tests, scripts, bin/
and the docs call, and each module the Python files import, and asserts that the package is in
install_deps' list or reached from it through Depends/Pre-Depends (never Recommends, which
install_deps does not install), or is Essential. The optional tools (RViz, ffmpeg) must be in the
`--viz` list instead.
"""
import glob
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import unittest
import xml.etree.ElementTree as ET

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
DEBIAN_PATH = "/usr/bin:/bin:/usr/sbin:/sbin"

# The command-line tools this project may call (ROS 1's, the build's, and the optional ones). A
# token of this set anywhere in the scanned files counts as a call, including in a docs example.
TOOL_RE = re.compile(
    r"(?<![\w./-])(rosrun|rostopic|rosbag|rosparam|roslaunch|rostest|rosnode|rosservice|rosmsg|rossrv|"
    r"roscore|roswtf|rosclean|rosversion|rospack|catkin_make|catkin_test_results|catkin_find|"
    r"rviz|rqt\w*|ffmpeg|mpirun|mpiexec|stress-ng)(?![\w.-])")
# Tools left to `install_deps --viz`: what they are for, and the package that must be in that list.
OPTIONAL_TOOLS = {"rviz": "rviz", "ffmpeg": "ffmpeg"}
IMPORT_RE = re.compile(r"^\s*(?:import|from)\s+([A-Za-z_][\w]*)", re.M)


def run(cmd):
    env = dict(os.environ, PATH=DEBIAN_PATH + ":" + os.environ.get("PATH", ""))
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def install_list(viz=False):
    out = run([os.path.join(ROOT, "bin", "install_deps"), "--print"] + (["--viz"] if viz else []))
    assert out.returncode == 0, out.stderr
    return [p for p in out.stdout.split() if p]


def essential_packages():
    out = run(["dpkg-query", "-W", "-f=${Package} ${Essential} ${Priority}\n"]).stdout
    return {f[0] for f in (l.split() for l in out.splitlines()) if len(f) >= 3 and (f[1] == "yes" or f[2] == "required")}


def depends_closure(pkgs):
    """The packages reached from pkgs through Depends and Pre-Depends (apt-cache, no Recommends)."""
    out = run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests", "--no-conflicts",
               "--no-breaks", "--no-replaces", "--no-enhances"] + pkgs)
    assert out.returncode == 0, "apt-cache depends failed (run apt-get update once): " + out.stderr
    names = set()
    for line in out.stdout.splitlines():
        if line and not line[0].isspace():
            names.add(line.strip().strip("<>").split(":")[0])
    return names | set(pkgs)


def owner(path):
    """The Debian package that owns path (following a symlink, as dpkg records the real file)."""
    for p in (path, os.path.realpath(path)):
        out = run(["dpkg", "-S", p])
        if out.returncode == 0:
            return out.stdout.split(":")[0].split(",")[0].strip()
    return None


def scanned_files():
    pats = ["bin/*", ".ci/run", "scripts/*", "launch/*.launch", "test/ros/*.test", "test/ros/*.py",
            "test/*.py", "README.md", "docs/*.md", "CMakeLists.txt"]
    files = []
    for p in pats:
        files += [f for f in glob.glob(os.path.join(ROOT, p)) if os.path.isfile(f)]
    me = os.path.realpath(__file__)
    return sorted(f for f in set(files) if os.path.realpath(f) != me)


def first_places(regex, files):
    """{group 1 of each match of regex in files: the first file (relative to ROOT) that has it}."""
    found = {}
    for f in files:
        with open(f, errors="replace") as fh:
            for m in regex.finditer(fh.read()):
                found.setdefault(m.group(1), os.path.relpath(f, ROOT))
    return found


def is_python(path):
    if path.endswith(".py"):
        return True
    try:
        with open(path, errors="replace") as f:
            return "python" in f.readline()
    except OSError:
        return False


def launch_nodes():
    """(pkg, type, file) of every node or test of another package that a launch or test file runs."""
    nodes = []
    for f in glob.glob(os.path.join(ROOT, "launch", "*.launch")) + glob.glob(os.path.join(ROOT, "test", "ros", "*.test")):
        for el in ET.parse(f).getroot().iter():
            if el.tag in ("node", "test") and el.get("pkg") not in (None, "asc_fish"):
                nodes.append((el.get("pkg"), el.get("type"), os.path.relpath(f, ROOT)))
    return nodes


class InstallList(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.base = install_list()
        cls.viz = install_list(viz=True)
        essential = essential_packages()
        cls.closure = depends_closure(cls.base) | essential
        cls.viz_closure = depends_closure(cls.viz) | essential

    def assertInstalledBy(self, what, path, closure, listname):
        pkg = owner(path)
        self.assertIsNotNone(pkg, "%s (%s) belongs to no Debian package: install it from a package "
                             "install_deps names" % (what, path))
        self.assertIn(pkg, closure, "%s comes from Debian package %s, which %s neither names nor "
                      "reaches through Depends (a Recommends is not installed)" % (what, pkg, listname))
        return pkg

    def test_every_command_comes_from_the_install_list(self):
        found = first_places(TOOL_RE, scanned_files())
        self.assertIn("roslaunch", found, "the scan found no roslaunch call: the scan itself is broken")
        checked = []
        for tool, where in sorted(found.items()):
            path = shutil.which(tool, path=DEBIAN_PATH)
            if tool in OPTIONAL_TOOLS:
                self.assertIn(OPTIONAL_TOOLS[tool], self.viz, "%s (called in %s) is not in `install_deps --viz`" % (tool, where))
                if path:
                    self.assertInstalledBy("%s (called in %s)" % (tool, where), path, self.viz_closure, "install_deps --viz")
                continue
            self.assertIsNotNone(path, "%s is called in %s but is not installed: no package of install_deps "
                                 "provides it" % (tool, where))
            checked.append("%s <- %s" % (tool, self.assertInstalledBy("%s (called in %s)" % (tool, where), path, self.closure, "install_deps")))
        print("commands:", ", ".join(checked))

    def test_every_launched_executable_comes_from_the_install_list(self):
        import roslib.packages
        for pkg, typ, where in launch_nodes():
            if pkg in OPTIONAL_TOOLS:
                self.assertIn(OPTIONAL_TOOLS[pkg], self.viz, "%s/%s (in %s) is not in `install_deps --viz`" % (pkg, typ, where))
                continue
            try:
                paths = roslib.packages.find_node(pkg, typ)
            except Exception as e:  # an unknown package: rospack's own error
                paths, err = [], str(e)
            else:
                err = ""
            self.assertTrue(paths, "%s/%s (in %s) is not installed %s" % (pkg, typ, where, err))
            self.assertInstalledBy("%s/%s (in %s)" % (pkg, typ, where), paths[0], self.closure, "install_deps")

    def test_every_imported_module_comes_from_the_install_list(self):
        local = {os.path.splitext(os.path.basename(f))[0] for f in glob.glob(os.path.join(ROOT, "test", "**", "*.py"), recursive=True)}
        modules = first_places(IMPORT_RE, (f for f in scanned_files() if is_python(f) and f.startswith(os.path.join(ROOT, ""))))
        self.assertIn("rospy", modules, "the scan found no rospy import: the scan itself is broken")
        checked = []
        for mod, where in sorted(modules.items()):
            if mod in local or mod == "asc_fish":  # the project's own (asc_fish: its generated messages)
                continue
            out = run(["/usr/bin/python3", "-c", "import importlib.util as u; s = u.find_spec(%r); "
                       "print(s.origin if s else '')" % mod])
            origin = out.stdout.strip()
            self.assertTrue(out.returncode == 0 and origin, "module %s (imported in %s) is not importable by "
                            "/usr/bin/python3: no package of install_deps provides it" % (mod, where))
            if origin in ("built-in", "frozen"):
                continue
            checked.append("%s <- %s" % (mod, self.assertInstalledBy("module %s (imported in %s)" % (mod, where), origin, self.closure, "install_deps")))
        print("modules:", ", ".join(checked))

    def test_message_packages_have_their_python_side(self):
        # `rostopic echo` of a topic needs its message package's Python module (platform.md).
        keys = [el.text.strip() for el in ET.parse(os.path.join(ROOT, "package.xml")).getroot()
                if el.tag.endswith("depend") and el.text]
        msg_keys = [k for k in keys if k.endswith("_msgs") or k.endswith("_srvs") or k == "tf2_ros"]
        self.assertIn("sensor_msgs", msg_keys)
        for k in msg_keys:
            self.assertIn("python3-" + k.replace("_", "-"), self.base,
                          "package.xml depends on %s but install_deps lacks its Python side" % k)

    def test_package_xml_names_what_the_install_list_gives(self):
        keys = {el.text.strip() for el in ET.parse(os.path.join(ROOT, "package.xml")).getroot()
                if el.tag.endswith("depend") and el.text}
        # install_deps packages that carry commands or runtime pieces a rosdep user needs too.
        for deb, key in {"rosbash": "rosbash", "python3-rostest": "rostest", "python3-rosbag": "rosbag",
                         "python3-matplotlib": "python3-matplotlib", "python3-numpy": "python3-numpy",
                         "python3-yaml": "python3-yaml"}.items():
            self.assertIn(deb, self.base)
            self.assertIn(key, keys, "install_deps installs %s but package.xml has no %s key" % (deb, key))
        for key in keys:
            cands = {key, "ros-" + key.replace("_", "-"), "lib" + key.replace("_", "-") + "-dev",
                     "python3-" + key.replace("_", "-"), key.replace("_", "-"),
                     {"eigen": "libeigen3-dev", "boost": "libboost-system-dev", "gtest": "libgtest-dev",
                      "rosunit": "python3-rosunit"}.get(key, key)}
            self.assertTrue(cands & self.closure, "package.xml key %s has no Debian package in install_deps' "
                            "closure (looked for %s)" % (key, ", ".join(sorted(cands))))


if __name__ == "__main__":
    import rostest
    rostest.rosrun("asc_fish", "install_list", InstallList, sys.argv)
