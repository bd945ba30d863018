# The embedded default of `deckloc run` (no --config) and of the README's first command: the
# simulator's `nominal` scenario (config/scenarios/nominal.yaml: busy deck, daylight, moderate sea,
# the paper's sensors) for its first 40 s, with the camera at half resolution (960x540, the focal
# length scaled with it) so that it runs in about a minute and a half on two cores. The whole
# scenario at full size:
#   deckloc run --config config/scenarios/nominal.yaml --out DIR
include: scenarios/nominal.yaml

sim:
  duration_s: 40
  camera_scale: 0.5
