# Synthetic campaign written by mcswift synth (seed 3, noise level 1).
# The planted truth is in truth.json.
tire:
  name: synthetic 120/70ZR17 front (seed 3)
  unloaded_radius: 0.299 m
  width: 0.12 m
  pressure: 250 kPa
  nominal_load: 1300 N
experiments:
  - id: static_z_0
    type: static_load
    load_case: Z
    camber: 0 deg
    data: static/static_z_0.csv
  - id: static_z_5
    type: static_load
    load_case: Z
    camber: 5 deg
    data: static/static_z_5.csv
  - id: static_z_10
    type: static_load
    load_case: Z
    camber: 10 deg
    data: static/static_z_10.csv
  - id: static_z_15
    type: static_load
    load_case: Z
    camber: 15 deg
    data: static/static_z_15.csv
  - id: static_z_30
    type: static_load
    load_case: Z
    camber: 30 deg
    data: static/static_z_30.csv
  - id: static_z_45
    type: static_load
    load_case: Z
    camber: 45 deg
    data: static/static_z_45.csv
  - id: static_r_0
    type: static_load
    load_case: R
    camber: 0 deg
    data: static/static_r_0.csv
  - id: static_r_5
    type: static_load
    load_case: R
    camber: 5 deg
    data: static/static_r_5.csv
  - id: static_r_10
    type: static_load
    load_case: R
    camber: 10 deg
    data: static/static_r_10.csv
  - id: static_r_15
    type: static_load
    load_case: R
    camber: 15 deg
    data: static/static_r_15.csv
  - id: static_r_30
    type: static_load
    load_case: R
    camber: 30 deg
    data: static/static_r_30.csv
  - id: static_r_45
    type: static_load
    load_case: R
    camber: 45 deg
    data: static/static_r_45.csv
  - id: re_sweep
    type: rolling_radius
    data: rolling/re.csv
