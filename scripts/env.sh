# Sourced by the other scripts: paths of the catkin workspace and Debian's Python first.
export PATH="/usr/bin:/bin:${PATH}"
LAS_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# SANITIZE=1 (make test SANITIZE=1): a second workspace built with AddressSanitizer and
# UndefinedBehaviorSanitizer, beside the Release one so that neither rebuilds the other.
LAS_SANITIZE="${SANITIZE:-0}"
if [ "${LAS_SANITIZE}" = 1 ]; then
  LAS_WS="${LAS_ROOT}/build/ws-asan"
else
  LAS_WS="${LAS_ROOT}/build/ws"
fi
LAS_JOBS="${LAS_JOBS:-$(nproc)}"
export LAS_ROOT LAS_WS LAS_JOBS LAS_SANITIZE
# Tests and the simulator talk only to this machine, whatever its hostname resolves to.
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
