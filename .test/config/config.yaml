# flexmech: the reduced test configuration, a small grid that runs the whole workflow
# (every rule: grid, figures, sweeps, stability charts, steady state, the four-bar study,
# validation) in about a minute. Used by the tests (tests/test_workflow.py reduced_config()) and by snakemake --lint.
mechanism:
  L3: 0.3048
  E: 69000000000.0
  rho: 2770.0
  b: 0.0254
  h: 0.00206
integration:
  integrator: rk4
  steps_per_cycle: null
  cycles: 2.0
  samples_per_cycle: 90
  model: nonlinear
  rho_inf: 0.9
grid:
  omega2:
  - 40.0
  - 50.0
  - 60.0
  mass_ratio:
  - 0.25
  - 0.5
  length_ratio:
  - 0.4
  - 0.5
  n_masses:
  - 5
  - 6
figure_n_masses: 5
cases_per_job: 5
sweeps:
  design:
    parameters:
      omega2:
        linspace:
        - 30.0
        - 60.0
        - 4
      length_ratio:
      - 0.3
      - 0.5
      mass_ratio:
      - 0.25
      - 0.5
      n_masses:
      - 5
    integration:
      cycles: 2.0
    cases_per_job: 5
    histories:
      omega2:
      - 40.0
      length_ratio:
      - 0.5
      mass_ratio:
      - 0.25
    map: true
  four_bar:
    linkage: four-bar
    parameters:
      omega2:
      - 30.0
      - 60.0
      rocker_ratio:
      - 0.6
      - 1.2
      - 1.8
      n_masses:
      - 5
    cases_per_job: 6
    map: true
  four_bar_elastic:
    linkage: four-bar
    rocker_n_masses: 3
    parameters:
      omega2:
      - 30.0
      - 60.0
      rocker_ratio:
      - 0.6
      - 1.2
      n_masses:
      - 3
    map: true
stability_charts:
  speed:
    speed_ratio:
    - 0.1
    - 1.0
    length_ratio:
    - 0.5
    mass_ratio:
    - 0.25
    - 0.5
    n_masses: 3
  axial_load:
    speed_ratio:
    - 0.1
    - 1.0
    length_ratio:
    - 0.5
    axial_load:
    - 0.1
    - 0.5
    n_masses: 3
  four_bar:
    linkage: four-bar
    speed_ratio:
    - 0.1
    - 1.0
    length_ratio:
    - 0.3
    mass_ratio:
    - 0.25
    n_masses: 3
  four_bar_elastic:
    linkage: four-bar
    speed_ratio:
    - 0.1
    - 1.0
    length_ratio:
    - 0.3
    rocker_n_masses: 3
    n_masses: 3
four_bar:
  speeds:
  - 40.0
  - 60.0
  n_masses: 5
  rocker_n_masses: 3
steady_state:
  damping_ratio: 0.02
  n_masses: 9
  peak_speeds:
  - 40.0
  - 60.0
figures:
- fig3_01
- fig3_02
- fig3_03
- fig3_05
- fig3_11
validation:
  grid:
    omega2:
    - 50.0
    mass_ratio:
    - 0.25
    length_ratio:
    - 0.5

