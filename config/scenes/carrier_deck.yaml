# Busy carrier flight deck (paper §5: island, runway lines, parking marks, crates, deck crew,
# parked aircraft), Nimitz-class size: 330 m x 76 m overall. Read by DeckWorld::load.
#
# Frame D (DESIGN.md): x to the bow, y to port, z up; origin on the ship's centre line near
# midships, deck top at z = 0. Lengths in metres, angles in degrees. The sea is not geometry:
# it is the SeaSurface plane (~18 m below) passed with every ray, drawn with material `sea`.
#
# Scene file format (unknown keys, unknown names and out-of-range values are errors):
#   extends: other.yaml        optional; load that file first, then every top-level key given
#                              here replaces the base's key of the same name (see *_cleared.yaml)
#   materials:                 map name -> material; a material named `sea` of kind sea must exist
#     NAME: {kind, albedo, reflectivity, texture_contrast, texture_scale_m, specular}
#       kind: deck | paint | structure | object | crew | aircraft | sea
#       albedo, reflectivity, texture_contrast, specular in [0, 1]; texture_scale_m > 0
#       (kind, albedo, reflectivity required; the others default to 0, 1 m, 0)
#   deck:
#     top_z_m, thickness_m     deck top height and slab thickness (> 0); below it is open
#     surface: MATERIAL        top face wherever no paint is (non-skid)
#     edge: MATERIAL           side walls and underside
#     slabs: [{name, outline: [[x, y], ...]}]   convex pieces, any winding, may overlap
#   paint:                     2D marks on the deck top, later marks painted over earlier ones
#     - {name, material, line: [[x, y], ...], width_m}   polyline brushed width_m wide
#     - {name, material, polygon: [[x, y], ...]}         filled convex polygon
#   prototypes:                reusable solids: NAME: {kind, parts: [PART, ...]}
#   structures: [SOLID, ...]   fixed superstructure (the island)
#   objects: [SOLID, ...]      things on deck (crates, tractors, crew, parked aircraft)
#     SOLID: {name (unique), at: [x, y, yaw_deg], prototype: NAME}
#        or: {name, at: [x, y, yaw_deg], kind, parts: [PART, ...]}
#     PART: {material, center: [x, y, z], size: [x, y, z] (> 0), yaw_deg (optional)}
#       a box in the solid's frame, whose origin sits on the deck top at `at`

materials:
  non_skid:       {kind: deck, albedo: 0.22, reflectivity: 0.10, texture_contrast: 0.40, texture_scale_m: 0.5, specular: 0.05}
  deck_edge:      {kind: structure, albedo: 0.30, reflectivity: 0.25, texture_contrast: 0.10, texture_scale_m: 2.0, specular: 0.10}
  paint_white:    {kind: paint, albedo: 0.75, reflectivity: 0.60, texture_contrast: 0.05, texture_scale_m: 0.3, specular: 0.10}
  paint_yellow:   {kind: paint, albedo: 0.55, reflectivity: 0.50, texture_contrast: 0.05, texture_scale_m: 0.3, specular: 0.10}
  paint_red:      {kind: paint, albedo: 0.30, reflectivity: 0.40, texture_contrast: 0.05, texture_scale_m: 0.3, specular: 0.10}
  catapult_track: {kind: structure, albedo: 0.25, reflectivity: 0.45, texture_contrast: 0.10, texture_scale_m: 0.2, specular: 0.30}
  island_metal:   {kind: structure, albedo: 0.40, reflectivity: 0.35, texture_contrast: 0.15, texture_scale_m: 1.5, specular: 0.20}
  island_glass:   {kind: structure, albedo: 0.10, reflectivity: 0.05, texture_contrast: 0.02, texture_scale_m: 1.0, specular: 0.80}
  crate_wood:     {kind: object, albedo: 0.45, reflectivity: 0.30, texture_contrast: 0.30, texture_scale_m: 0.15}
  tractor_paint:  {kind: object, albedo: 0.50, reflectivity: 0.45, texture_contrast: 0.10, texture_scale_m: 0.5, specular: 0.20}
  crew_jersey:    {kind: crew, albedo: 0.55, reflectivity: 0.40, texture_contrast: 0.20, texture_scale_m: 0.2}
  aircraft_skin:  {kind: aircraft, albedo: 0.45, reflectivity: 0.35, texture_contrast: 0.05, texture_scale_m: 2.0, specular: 0.30}
  canopy_glass:   {kind: aircraft, albedo: 0.12, reflectivity: 0.08, texture_contrast: 0.02, texture_scale_m: 1.0, specular: 0.90}
  sea:            {kind: sea, albedo: 0.08, reflectivity: 0.02, texture_contrast: 0.40, texture_scale_m: 6.0, specular: 0.30}

deck:
  top_z_m: 0.0
  thickness_m: 1.0
  surface: non_skid
  edge: deck_edge
  slabs:
    - name: main_deck
      outline: [[-160, -30], [120, -30], [120, 22], [-160, 22]]
    - name: bow
      outline: [[120, -30], [155, -24], [170, -12], [170, 10], [155, 18], [120, 22]]
    - name: angled_deck_sponson   # the landing area overhangs the hull to port
      outline: [[-160, 22], [60, 22], [40, 40], [-20, 46], [-110, 40], [-160, 30]]

paint:
  - {name: centre_line, material: paint_white, width_m: 0.3, line: [[-155, 0], [165, 0]]}
  # Landing area: centre line 9 deg to port from the stern, foul line 12 m to starboard of it.
  - {name: angled_centre_line, material: paint_white, width_m: 0.45, line: [[-158, 8], [30, 37.8]]}
  - {name: foul_line, material: paint_red, width_m: 0.45, line: [[-156.1, -3.85], [31.9, 25.95]]}
  - {name: starboard_edge_aft, material: paint_yellow, width_m: 0.3, line: [[-158, -28.5], [-2, -28.5]]}
  - {name: starboard_edge_fwd, material: paint_yellow, width_m: 0.3, line: [[48, -28.5], [118, -28.5]]}
  - {name: catapult_1, material: catapult_track, width_m: 0.6, line: [[95, 4], [165, 4]]}
  - {name: catapult_2, material: catapult_track, width_m: 0.6, line: [[90, -12], [158, -12]]}
  - {name: catapult_3, material: catapult_track, width_m: 0.6, line: [[-30, 31], [38, 37]]}
  # Parking spots: yellow rectangles where the aircraft stand, T-marks at the bow.
  - {name: spot_1, material: paint_yellow, width_m: 0.25, line: [[-149, -27], [-131, -27], [-131, -13], [-149, -13], [-149, -27]]}
  - {name: spot_2, material: paint_yellow, width_m: 0.25, line: [[-127, -27], [-109, -27], [-109, -13], [-127, -13], [-127, -27]]}
  - {name: spot_3, material: paint_yellow, width_m: 0.25, line: [[-105, -27], [-87, -27], [-87, -13], [-105, -13], [-105, -27]]}
  - {name: spot_4, material: paint_yellow, width_m: 0.25, line: [[66, -27], [84, -27], [84, -13], [66, -13], [66, -27]]}
  - {name: t_mark_1_bar, material: paint_white, width_m: 0.4, line: [[100, 10], [100, 18]]}
  - {name: t_mark_1_stem, material: paint_white, width_m: 0.4, line: [[100, 14], [92, 14]]}
  - {name: t_mark_2_bar, material: paint_white, width_m: 0.4, line: [[60, -10], [60, -18]]}
  - {name: t_mark_2_stem, material: paint_white, width_m: 0.4, line: [[60, -14], [52, -14]]}
  # Hull number "68" on the bow, 10 m tall, read facing the bow (digit up = +x, right = -y).
  - {name: digit_6, material: paint_white, width_m: 1.0, line: [[145, 10], [145, 16], [135, 16], [135, 10], [140, 10], [140, 16]]}
  - {name: digit_8_outline, material: paint_white, width_m: 1.0, line: [[135, 2], [145, 2], [145, 8], [135, 8], [135, 2]]}
  - {name: digit_8_middle, material: paint_white, width_m: 1.0, line: [[140, 2], [140, 8]]}

prototypes:
  crate:
    kind: object
    parts:
      - {material: crate_wood, center: [0, 0, 0.5], size: [1.2, 1.2, 1.0]}
  tow_tractor:
    kind: object
    parts:
      - {material: tractor_paint, center: [0, 0, 0.6], size: [3.0, 1.8, 1.2]}
      - {material: tractor_paint, center: [-0.9, 0, 1.5], size: [1.0, 1.6, 0.6]}
  crew_member:
    kind: crew
    parts:
      - {material: crew_jersey, center: [0, 0, 0.9], size: [0.35, 0.5, 1.8]}
  parked_aircraft:   # ~17 m long strike fighter, wings spread; nose to +x
    kind: aircraft
    parts:
      - {material: aircraft_skin, center: [0, 0, 2.1], size: [16, 2.0, 2.2]}        # fuselage
      - {material: aircraft_skin, center: [-1, 0, 2.0], size: [5, 13, 0.3]}         # wings
      - {material: aircraft_skin, center: [-7, 0, 2.2], size: [2.5, 6, 0.25]}       # stabilisers
      - {material: aircraft_skin, center: [-6.5, 0, 4.5], size: [3, 0.3, 2.8]}      # fin
      - {material: canopy_glass, center: [4, 0, 3.5], size: [3, 1.0, 0.8]}          # canopy
      - {material: aircraft_skin, center: [0, 0, 0.5], size: [1.0, 3.0, 1.0]}       # main gear

structures:
  - name: island
    at: [0, 0, 0]
    kind: structure
    parts:
      - {material: island_metal, center: [22, -25, 6], size: [44, 9, 12]}     # hangar-level block
      - {material: island_metal, center: [24, -25.5, 15], size: [30, 7, 6]}   # upper decks
      - {material: island_glass, center: [18, -25, 19.5], size: [12, 8, 3]}   # bridge windows
      - {material: island_metal, center: [28, -25.5, 29], size: [2, 2, 18]}   # mast
      - {material: island_metal, center: [28, -25.5, 34], size: [1, 6, 1.5]}  # radar yard

objects:
  - {name: parked_aircraft_1, prototype: parked_aircraft, at: [-140, -20, 0]}
  - {name: parked_aircraft_2, prototype: parked_aircraft, at: [-118, -20, 0]}
  - {name: parked_aircraft_3, prototype: parked_aircraft, at: [-96, -20, 0]}
  - {name: parked_aircraft_4, prototype: parked_aircraft, at: [75, -20, 0]}
  - {name: parked_aircraft_5, prototype: parked_aircraft, at: [95, 14, 180]}
  - {name: parked_aircraft_6, prototype: parked_aircraft, at: [140, -16, 30]}
  - {name: crate_1, prototype: crate, at: [-50, 10, 0]}
  - {name: crate_2, prototype: crate, at: [-48, 11.5, 15]}
  - {name: crate_3, prototype: crate, at: [-30, -24, 0]}
  - {name: crate_4, prototype: crate, at: [-29, -22.5, 0]}
  - {name: crate_5, prototype: crate, at: [10, -15, 0]}
  - {name: crate_6, prototype: crate, at: [60, -27, 0]}
  - {name: crate_7, prototype: crate, at: [110, -26, 0]}
  - {name: crate_8, prototype: crate, at: [-150, 15, 0]}
  - {name: tow_tractor_1, prototype: tow_tractor, at: [-130, -8, 90]}
  - {name: tow_tractor_2, prototype: tow_tractor, at: [50, -4, 0]}
  - {name: tow_tractor_3, prototype: tow_tractor, at: [110, 5, 45]}
  - {name: crew_1, prototype: crew_member, at: [-45, 8, 0]}
  - {name: crew_2, prototype: crew_member, at: [-20, -18, 30]}
  - {name: crew_3, prototype: crew_member, at: [5, -10, 0]}
  - {name: crew_4, prototype: crew_member, at: [45, -2, 90]}
  - {name: crew_5, prototype: crew_member, at: [90, -5, 0]}
  - {name: crew_6, prototype: crew_member, at: [-135, -5, 0]}
  - {name: crew_7, prototype: crew_member, at: [130, 10, 0]}
  - {name: crew_8, prototype: crew_member, at: [-60, 25, 0]}
