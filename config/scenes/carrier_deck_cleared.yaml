# The carrier deck of carrier_deck.yaml cleared of parked aircraft and nearly all objects, for
# the lidar_degenerate scenario: with only the flat deck, the island and a couple of small
# objects in view, lidar edge/plane features become scarce and lidar odometry drifts (paper §5.3).
#
# Format: see the header of carrier_deck.yaml. `extends` loads that file first; the top-level
# keys given here (only `objects`) replace its keys, so materials, deck, paint, prototypes and
# the island structure are exactly the busy deck's.
extends: carrier_deck.yaml

objects:
  - {name: crate_1, prototype: crate, at: [-150, 15, 0]}
  - {name: crew_1, prototype: crew_member, at: [-135, -5, 0]}
