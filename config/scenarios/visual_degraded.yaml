# Scenario `visual_degraded`: the nominal run with a night stretch from 35 s to 60 s (the deck
# lights on, starlight ambient, a dark and grainy image), long enough to break visual tracking.
# The lidar is unaffected.
include: nominal.yaml

sim:
  scenario_name: visual_degraded
  faults:
    - {kind: lighting, start_s: 35, duration_s: 25, lighting: night}
