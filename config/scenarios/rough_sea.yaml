# Scenario `rough_sea`: the nominal run in a rough sea (three times the roll, pitch and heave of
# the moderate sea state) with twice the airframe shake.
include: nominal.yaml

sim:
  scenario_name: rough_sea
  sea_state: rough
  shake_scale: 2.0
