# `deckloc run` arguments for the whole-run checks: every task thread unpinned. The configured
# placement (config/base.yaml: acquisition, lidar odometry and fusion on cpu 0) is the target's;
# on the simulator the acquisition thread renders the cameras and is the heaviest, and ctest runs
# several checks side by side, so with it pinned every check's renderer shared cpu 0 while cpu 1
# stood ~40% idle. Lock-step runs are deterministic whatever the placement.
set(DECKLOC_UNPINNED_THREADS --set loop.pin_threads=false)
