# Sourced by the other scripts: paths of the catkin workspace and Debian's Python first.
export PATH="/usr/bin:/bin:${PATH}"
LAS_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
LAS_WS="${LAS_ROOT}/build/ws"
LAS_JOBS="${LAS_JOBS:-$(nproc)}"
export LAS_ROOT LAS_WS LAS_JOBS
# Tests and the simulator talk only to this machine, whatever its hostname resolves to.
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
