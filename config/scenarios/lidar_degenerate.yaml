# Scenario `lidar_degenerate`: the nominal route on a deck cleared of aircraft and almost every
# object (one crate and one crew member remain; the island stays). The lidar sees mostly the flat
# deck, where point-to-plane terms leave the along-deck motion unconstrained, so lidar odometry
# drifts along x as in the paper's Fig. 14; the camera still sees paint and the island.
include: nominal.yaml

sim:
  scenario_name: lidar_degenerate
  scene_file: ../scenes/carrier_deck_cleared.yaml
