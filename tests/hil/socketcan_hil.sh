# The SocketCAN driver's HIL tests on vcan (run through toolchain/vm_run.sh). $1: the test binary.
set -e
"$1" --gtest_color=no
