#!/usr/bin/env bash
# Build and install the interfaces the way a user with only pip and a C compiler does: an isolated
# pip build (scikit-build-core pulls every build requirement itself) in a clean environment
# (env -i: an activated venv on PATH would hide a missing build requirement), into a fresh venv.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
python=${PYTHON:-python3}
work=$(mktemp -d -t adaptive_gripper_pip.XXXXXX)
trap 'rm -rf "$work"' EXIT
start=$(date +%s)
"$python" -m venv "$work/venv"
env -i HOME="$HOME" PATH=/usr/local/bin:/usr/bin:/bin \
  "$work/venv/bin/python" -m pip install -q --disable-pip-version-check \
  -c "$top/constraints.txt" "$top/adaptive_gripper_interfaces" > "$work/pip.log" 2>&1 \
  || { grep -v 'is ignored' "$work/pip.log" | tail -40; echo 'pip build check: FAILED'; exit 1; }
env -i HOME="$HOME" PATH=/usr/bin:/bin "$work/venv/bin/python" -c '
import rclpy
from adaptive_gripper_interfaces.action import Grasp
from adaptive_gripper_interfaces.msg import LocatingState
assert Grasp.Result.ERROR_STOPPED == 9 and LocatingState.STAGE_CLAMPED == 5
rclpy.init(); rclpy.shutdown()
print("pip build check: interfaces import in a fresh venv, with rclpy")
'
echo "pip build check: passed in $(( $(date +%s) - start )) s"
