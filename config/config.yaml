# flexmech: configuration of the Chapter 3 study (Çömen 2011). Checked against
# workflow/schemas/config.schema.yaml, which fills in every default, before anything
# runs; every key is documented in config/README.md. SI units throughout.

# The thesis example mechanism, Section 3.3.1 (after Sadler & Sandor 1973).
mechanism:
  L3: 0.3048     # coupler length [m]
  E: 6.9e+10     # Young's modulus [Pa]
  rho: 2770.0    # density [kg/m^3]
  b: 0.0254      # section width [m]
  h: 0.00206     # section height, in the plane of bending [m]

integration:
  integrator: rk4         # or generalized-alpha
  steps_per_cycle: null   # null: RK4 at 80 % of its stability limit (2 sqrt 2 / omega_max)
  cycles: 2.0             # revolutions from rest at theta2 = 0, as in the thesis figures
  samples_per_cycle: 360  # one sample per degree of crank angle
  model: nonlinear        # all terms of eq. 2.79 (corrected), as the thesis; or linear, or
                          # foreshortening (the chord of the bent coupler shortens: closer to the beam)
  rho_inf: 0.9            # generalized-alpha only

# Chapter 3 grid: omega2 x M4/M3 x L2/L3 x n (values as rounded decimals).
grid:
  omega2: [40.0, 50.0, 60.0]
  mass_ratio: [0.1, 0.25, 0.5]
  length_ratio: [0.3, 0.4, 0.5]
  n_masses: [31]

# n for the figures: convergence study of the example's peak midpoint deflection
# (the validation report, results/validation/summary.csv; docs/model.md): n = 15 is 1.3 % above the Richardson limit,
# n = 31 is 0.3 % above it (order 2 in n), at 14 ms a case. 31 is odd, so a mass sits at
# the midpoint and no interpolation enters the plotted curve.
figure_n_masses: 31

# Nine cases per job: the 27 cases of Chapter 3 are three jobs.
cases_per_job: 9

# Design-space sweeps: summary measures per case (peak and RMS midpoint deflection, peak
# bending stress and where, peak joint forces, omega2/omega1, status), run in chunks of
# cases_per_job, each one numba-parallel kernel call. Axes: lists, {linspace: [a, b, count]}
# or {logspace: [a, b, count]} over omega2, mass_ratio, length_ratio, n_masses, L3, E, rho, b, h.
sweeps:
  design:
    # 41 x 21 x 3 = 2583 cases around the Chapter 3 grid; about 1 s of kernel time.
    parameters:
      omega2: {linspace: [20.0, 100.0, 41]}
      length_ratio: {linspace: [0.2, 0.6, 21]}
      mass_ratio: [0.1, 0.25, 0.5]
      n_masses: [9]
    integration: {cycles: 2.0}
    cases_per_job: 1000
    histories: {omega2: [40.0, 60.0], length_ratio: [0.4], mass_ratio: [0.25]}
    map: true
  four_bar:
    # The four-bar study's linkage (key four_bar below) over the rocker lengths of its
    # crank-rocker range, L4/L3 from 0.5 to 1.9 (Grashof: s + l = p + q at both ends, where
    # the map draws its boundaries): 41 x 35 x 3 = 4305 cases, about 2 s of kernel time.
    linkage: four-bar
    parameters:
      omega2: {linspace: [20.0, 100.0, 41]}
      rocker_ratio: {linspace: [0.52, 1.88, 35]}
      mass_ratio: [0.1, 0.25, 0.5]
      length_ratio: [0.3]
      ground_ratio: [1.2]
      n_masses: [9]
    integration: {cycles: 2.0}
    cases_per_job: 1000
    map: true
  four_bar_elastic:
    # The same four-bar with its rocker elastic (the coupler's section, 9 masses): 31 x 27
    # = 837 cases, about 3 s (run_summary of 1107 such cases, 20-80 rad/s: 3.7 s on 2
    # cores). Beyond L4/L3 = 1.3 and 80 rad/s the slender rocker nears its own first
    # frequency (omega1 falls as 1/L4^2) and deflects past the model's range.
    linkage: four-bar
    rocker_n_masses: 9
    parameters:
      omega2: {linspace: [20.0, 80.0, 31]}
      rocker_ratio: {linspace: [0.52, 1.3, 27]}
      length_ratio: [0.3]
      ground_ratio: [1.2]
      n_masses: [9]
    integration: {cycles: 2.0}
    cases_per_job: 1000
    map: true

# Dynamic stability charts: the largest Floquet multiplier of the linearised equations
# over omega2/omega1 and (L2/L3, M4/M3) or the axial load parameter M4 L2 omega2^2/P_Euler.
stability_charts:
  speed:
    speed_ratio: {linspace: [0.05, 2.2, 44]}
    length_ratio: [0.3, 0.4, 0.5]
    mass_ratio: [0.1, 0.25, 0.5]
    n_masses: 5
  axial_load:
    speed_ratio: {linspace: [0.05, 2.2, 44]}
    length_ratio: [0.5]
    axial_load: {linspace: [0.02, 1.0, 10]}
    n_masses: 5
  four_bar:
    # The four-bar study's linkage (ground 1.2 L3, rocker 0.9 L3) over its crank length.
    linkage: four-bar
    speed_ratio: {linspace: [0.05, 2.2, 44]}
    length_ratio: [0.2, 0.3, 0.4]
    mass_ratio: [0.1, 0.25, 0.5]
    ground_ratio: 1.2
    rocker_ratio: 0.9
    n_masses: 5
  four_bar_elastic:
    # The same with its rocker elastic (the coupler's section, 5 masses; its mass is its
    # own, so one chart column): 132 monodromies of 10 coordinates, 13 s on 2 cores
    # (studies.stability.chart).
    linkage: four-bar
    speed_ratio: {linspace: [0.05, 2.2, 44]}
    length_ratio: [0.2, 0.3, 0.4]
    ground_ratio: 1.2
    rocker_ratio: 0.9
    rocker_n_masses: 5
    n_masses: 5

# The four-bar study: flexmech's own crank-rocker with the thesis's coupler (the section
# and material of mechanism above) and a rocker of the same section, elastic, drawn to
# scale, and both links' midpoint deflections from rest at a few speeds; its design map and
# stability chart (a rigid uniform-bar rocker) are sweeps.four_bar and
# stability_charts.four_bar.
four_bar:
  length_ratio: 0.3          # crank L2/L3
  ground_ratio: 1.2          # ground L1/L3
  rocker_ratio: 0.9          # rocker L4/L3
  rocker_inertia_ratio: 0.3333333333333333  # I4/(M4 L4^2): a uniform bar
  mass_ratio: 0.25           # rocker M4/M3
  branch: open
  rocker_n_masses: 31        # an elastic rocker of the coupler's section (0: rigid)
  speeds: [40.0, 60.0, 80.0] # crank speeds of the midpoint histories [rad/s]
  n_masses: 31
  cycles: 2.0

# Steady state of the damped coupler (the thesis's cases are undamped: this is beyond it).
# Rayleigh damping giving damping_ratio to the first two modes; the periodic response is
# found by shooting. Peak curve over peak_speeds for the example's mass ratio.
steady_state:
  damping_ratio: 0.02
  n_masses: 9
  peak_speeds: {linspace: [20.0, 100.0, 41]}
