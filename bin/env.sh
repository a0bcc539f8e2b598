# Sourced by the bin/ scripts: where the catkin workspace lives and how to reach Debian's python.
# The image may put a pyenv python3 first on PATH; catkin and genmsg need Debian's /usr/bin/python3.
ASC_FISH_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ASC_FISH_WS="${ASC_FISH_WS:-$ASC_FISH_ROOT/.ws}"
export PATH="/usr/bin:/bin:$PATH"
export ROS_HOME="${ROS_HOME:-$ASC_FISH_WS/ros_home}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$ROS_HOME/log}"
asc_fish_source_ws() {
  # setup.bash reads unset variables; relax nounset while sourcing it.
  set +u
  # shellcheck disable=SC1091
  source "$ASC_FISH_WS/devel/setup.bash"
  set -u
}
