# The flexmech workflow configuration: JSON Schema (draft 2020-12), written in YAML.
# Validation (flexmech.studies.config.validate_config, and snakemake.utils.validate in the
# workflow) fills in every `default` below. Every key is listed in config/README.md, whose
# tables must agree with this file (tests/test_config.py checks it).
$schema: https://json-schema.org/draft/2020-12/schema
title: flexmech workflow configuration
description: >-
  Mechanism, integration and the grid of cases of a flexmech study, and the optional
  sweeps, stability charts, steady state and validation report (SI units).
type: object
additionalProperties: false
required: [mechanism, integration, grid, cases_per_job, figure_n_masses]
properties:
  mechanism:
    type: object
    description: >-
      Fixed properties of the coupler (a uniform elastic beam) and the slider's offset;
      omega2, mass_ratio, length_ratio and n_masses come from the grid.
    additionalProperties: false
    required: [L3, E, rho, b, h]
    properties:
      L3:
        type: number
        exclusiveMinimum: 0
        description: coupler length L3 [m]
      E:
        type: number
        exclusiveMinimum: 0
        description: Young's modulus of the coupler [Pa]
      rho:
        type: number
        exclusiveMinimum: 0
        description: density of the coupler [kg/m^3]
      b:
        type: number
        exclusiveMinimum: 0
        description: width of the rectangular section [m]
      h:
        type: number
        exclusiveMinimum: 0
        description: height of the rectangular section, in the plane of bending [m]
      offset_ratio:
        type: number
        default: 0.0
        description: >-
          slider offset ratio e/L3 [1], the slider's line at Y = e (0 is the thesis's
          in-line linkage); every length ratio L2/L3 used with it needs L2/L3 + |e/L3| < 1
      rayleigh_alpha:
        type: number
        minimum: 0
        default: 0.0
        description: mass-proportional Rayleigh damping alpha [1/s] (0 is undamped)
      rayleigh_beta:
        type: number
        minimum: 0
        default: 0.0
        description: stiffness-proportional Rayleigh damping beta [s] (0 is undamped)
  integration:
    type: object
    description: how every case of the grid is integrated and sampled
    additionalProperties: false
    required: [integrator, cycles, samples_per_cycle, model]
    properties:
      integrator:
        enum: [rk4, generalized-alpha]
        description: >-
          time integrator: rk4 (explicit, step limited by the highest lumped frequency) or
          generalized-alpha (implicit, Chung & Hulbert 1993)
      steps_per_cycle:
        type: [integer, "null"]
        minimum: 1
        default: null
        description: >-
          integration steps per crank revolution [1]; null: RK4 at 80 % of its stability
          limit (2 sqrt 2 / omega_max), generalized-alpha 4096
      cycles:
        type: number
        exclusiveMinimum: 0
        description: crank revolutions from rest at theta2 = 0 [1]
      samples_per_cycle:
        type: integer
        minimum: 1
        description: stored samples per crank revolution [1] (360 is one per degree)
      model:
        enum: [nonlinear, linear, foreshortening]
        description: >-
          equations of motion: nonlinear (all terms of eq. 2.79), linear (the products
          with the deflection dropped) or foreshortening (the bent coupler keeps its
          length, its chord shortens: docs/model.md section 10; an elastic rocker's too,
          section 15; the coupler must be elastic)
      rho_inf:
        type: number
        minimum: 0
        maximum: 1
        default: 0.9
        description: >-
          spectral radius at infinite step of generalized-alpha [1], in [0, 1] (unused by
          rk4)
  grid:
    type: object
    description: the cases of the Chapter 3 study, the product of the four lists
    additionalProperties: false
    required: [omega2, mass_ratio, length_ratio, n_masses]
    properties:
      omega2:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        description: crank speeds omega2 [rad/s]
      mass_ratio:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        description: slider to coupler mass ratios M4/M3 [1]
      length_ratio:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        description: crank to coupler length ratios L2/L3 [1], in (0, 1)
      n_masses:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1}
        description: numbers of lumped masses n of the coupler [1]
  cases_per_job:
    type: integer
    minimum: 1
    description: cases of the grid run by one Snakemake job [1]
  figure_n_masses:
    type: integer
    minimum: 1
    description: number of lumped masses n drawn by the Chapter 3 figures [1]; must be in grid.n_masses
  figures:
    type: array
    uniqueItems: true
    items:
      type: string
      pattern: ^fig3_(0[1-9]|1[0-5])$
    default: [fig3_01, fig3_02, fig3_03, fig3_04, fig3_05, fig3_06, fig3_07, fig3_08, fig3_09,
              fig3_10, fig3_11, fig3_12, fig3_13, fig3_14, fig3_15]
    description: the Chapter 3 figures to make, fig3_01 to fig3_15 (default all of 3.1-3.15)
  sweeps:
    type: object
    default: {}
    description: named design-space sweeps (summary measures per case); none by default
    additionalProperties:
      type: object
      description: one sweep, named by its key
      additionalProperties: false
      required: [parameters]
      properties:
        parameters:
          type: object
          description: >-
            the axes of the sweep (at least one); its cases are their product; a parameter
            not given takes the value of `mechanism`, or the Mechanism default for a grid
            parameter (omega2 50 rad/s, mass_ratio 0.25, length_ratio 0.5, n_masses 9)
          additionalProperties: false
          minProperties: 1
          properties:
            omega2: {$ref: "#/$defs/axis", description: "crank speeds omega2 [rad/s]"}
            mass_ratio: {$ref: "#/$defs/axis", description: "mass ratios M4/M3 [1]"}
            length_ratio: {$ref: "#/$defs/axis", description: "length ratios L2/L3 [1]"}
            offset_ratio: {$ref: "#/$defs/axis", description: "slider offset ratios e/L3 [1]"}
            ground_ratio: {$ref: "#/$defs/axis", description: "four-bar ground ratios L1/L3 [1]"}
            rocker_ratio: {$ref: "#/$defs/axis", description: "four-bar rocker ratios L4/L3 [1]"}
            rocker_inertia_ratio: {$ref: "#/$defs/axis", description: "four-bar rocker inertias I4/(M4 L4^2) [1]"}
            n_masses: {$ref: "#/$defs/axis", description: "numbers of the coupler's lumped masses n [1]; 0, a rigid coupler, beside an elastic rocker (four-bar)"}
            L3: {$ref: "#/$defs/axis", description: "coupler lengths [m]"}
            E: {$ref: "#/$defs/axis", description: "Young's moduli [Pa]"}
            rho: {$ref: "#/$defs/axis", description: "densities [kg/m^3]"}
            b: {$ref: "#/$defs/axis", description: "section widths [m]"}
            h: {$ref: "#/$defs/axis", description: "section heights [m]"}
        linkage:
          enum: [slider-crank, four-bar]
          default: slider-crank
          description: >-
            the linkage of every case: the slider-crank, or the four-bar (its ground_ratio,
            rocker_ratio, rocker_inertia_ratio axes, or their defaults 1.2, 0.9, 1/3;
            length_ratio's default 0.3; mass_ratio the rigid rocker's; rocker_n_masses)
        branch:
          enum: [open, crossed]
          default: open
          description: the four-bar's assembly branch (not used by the slider-crank)
        rocker_n_masses:
          type: integer
          minimum: 0
          default: 0
          description: >-
            the four-bar's rocker: 0, rigid (of mass_ratio and rocker_inertia_ratio); n4 >= 1,
            an elastic rocker of n4 lumped masses, of the coupler's section and material
            (not used by the slider-crank)
        cases_per_job:
          type: integer
          minimum: 1
          default: 4096
          description: cases per Snakemake job (one numba-parallel kernel call) [1]
        integration:
          type: object
          description: how the cases of the sweep are integrated (always RK4)
          additionalProperties: false
          default: {}
          properties:
            cycles:
              type: number
              exclusiveMinimum: 0
              default: 2.0
              description: crank revolutions from rest [1]
            steps_per_cycle:
              type: [integer, "null"]
              minimum: 1
              default: null
              description: >-
                RK4 steps per crank revolution [1]; null: 50 % of the RK4 stability limit of
                each case
            model:
              enum: [nonlinear, linear, foreshortening]
              default: nonlinear
              description: equations of motion, nonlinear, linear or foreshortening
        histories:
          type: object
          additionalProperties: false
          default: {}
          description: >-
            keep the full histories of the cases whose values are all listed here (a
            parameter not listed is not filtered on); none are kept when empty
          properties:
            omega2: {type: array, uniqueItems: true, items: {type: number}, description: "crank speeds [rad/s]"}
            mass_ratio: {type: array, uniqueItems: true, items: {type: number}, description: "mass ratios M4/M3 [1]"}
            length_ratio:
              type: array
              uniqueItems: true
              items: {type: number}
              description: length ratios L2/L3 [1]
            offset_ratio:
              type: array
              uniqueItems: true
              items: {type: number}
              description: slider offset ratios e/L3 [1]
            ground_ratio: {type: array, uniqueItems: true, items: {type: number}, description: "four-bar ground ratios L1/L3 [1]"}
            rocker_ratio: {type: array, uniqueItems: true, items: {type: number}, description: "four-bar rocker ratios L4/L3 [1]"}
            rocker_inertia_ratio: {type: array, uniqueItems: true, items: {type: number}, description: "four-bar rocker inertias I4/(M4 L4^2) [1]"}
            n_masses:
              type: array
              uniqueItems: true
              items: {type: number}
              description: numbers of lumped masses [1]
            L3: {type: array, uniqueItems: true, items: {type: number}, description: "coupler lengths [m]"}
            E: {type: array, uniqueItems: true, items: {type: number}, description: "Young's moduli [Pa]"}
            rho: {type: array, uniqueItems: true, items: {type: number}, description: "densities [kg/m^3]"}
            b: {type: array, uniqueItems: true, items: {type: number}, description: "section widths [m]"}
            h: {type: array, uniqueItems: true, items: {type: number}, description: "section heights [m]"}
        map:
          type: boolean
          default: false
          description: >-
            draw the design maps of this sweep (needs omega2 and length_ratio axes; one
            column per mass_ratio)
        stability:
          type: boolean
          default: false
          description: also store the largest Floquet modulus per case (one monodromy per case)
  stability_charts:
    type: object
    default: {}
    description: named Floquet stability charts of the linearised equations; none by default
    additionalProperties:
      type: object
      description: >-
        one chart, named by its key: the largest Floquet modulus over speed_ratio and either
        (length_ratio, mass_ratio) or (length_ratio, axial_load)
      additionalProperties: false
      required: [speed_ratio]
      properties:
        speed_ratio:
          $ref: "#/$defs/axis"
          description: crank speed over the first natural frequency, omega2/omega1 [1]
        length_ratio:
          $ref: "#/$defs/axis"
          default: [0.5]
          description: length ratios L2/L3 [1]
        mass_ratio:
          $ref: "#/$defs/axis"
          description: >-
            mass ratios M4/M3 [1]; excludes axial_load; when neither is given the chart is
            over mass_ratio [0.25] (no schema default, since a default would exclude
            axial_load)
        axial_load:
          $ref: "#/$defs/axis"
          description: >-
            axial load parameter M4 L2 omega2^2 / P_Euler [1] (the mass ratio is set to give
            it at each speed); excludes mass_ratio
        n_masses:
          type: integer
          minimum: 1
          default: 5
          description: number of lumped masses n of the chart [1]
        linkage:
          enum: [slider-crank, four-bar]
          default: slider-crank
          description: >-
            the linkage: the slider-crank, or the four-bar (its length_ratio the crank's,
            mass_ratio the rigid rocker's; axial_load is the slider's)
        ground_ratio:
          type: number
          exclusiveMinimum: 0
          description: the four-bar's ground ratio L1/L3 [1]; absent, 1.2
        rocker_ratio:
          type: number
          exclusiveMinimum: 0
          description: the four-bar's rocker ratio L4/L3 [1]; absent, 0.9
        rocker_inertia_ratio:
          type: number
          exclusiveMinimum: 0
          description: the four-bar's rocker inertia I4/(M4 L4^2) [1]; absent, 1/3
        branch:
          enum: [open, crossed]
          description: the four-bar's assembly branch; absent, open
        rocker_n_masses:
          type: integer
          minimum: 0
          description: >-
            the four-bar's rocker: absent or 0, rigid; n4 >= 1, elastic with n4 lumped
            masses of the coupler's section (its mass its own: one mass_ratio at most)
      not:
        required: [mass_ratio, axial_load]
  validation:
    type: object
    additionalProperties: false
    default: {}
    description: settings of the validation report
    properties:
      enabled:
        type: boolean
        default: true
        description: >-
          make the validation report (convergence in n and in the time step, the Galerkin
          comparison); false switches it off
      grid:
        type: object
        additionalProperties: false
        description: >-
          cases of the Galerkin comparison; absent: the Chapter 3 grid; a key not given takes
          its values from `grid`
        properties:
          omega2:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number}
            description: crank speeds omega2 [rad/s] (one Snakemake job each)
          mass_ratio:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number}
            description: mass ratios M4/M3 [1]
          length_ratio:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number}
            description: length ratios L2/L3 [1]
      fe:
        type: object
        additionalProperties: false
        default: {}
        description: >-
          the lumped models against a finite-element beam (Exudyn, the optional extra fe)
          on the cases of the Galerkin comparison
        properties:
          enabled:
            type: boolean
            default: true
            description: >-
              compare the thesis and foreshortening models with finite elements; needs the
              Python package exudyn (pip install 'flexmech[fe]'); false switches it off
          n_elements:
            type: integer
            minimum: 2
            multipleOf: 2
            default: 16
            description: >-
              ANCF cable elements of the FE coupler [1], even (a node at the midpoint); 16
              are within 1.5e-5 of the peak of 32 on the thesis example
          steps_per_cycle:
            type: integer
            minimum: 360
            multipleOf: 360
            default: 8640
            description: >-
              FE time steps per revolution [1], a multiple of 360 (one sample a degree)
  steady_state:
    type: object
    additionalProperties: false
    description: >-
      the steady state of the damped coupler, found by shooting; optional: its presence
      switches the study on
    required: [damping_ratio, peak_speeds]
    properties:
      damping_ratio:
        type: number
        exclusiveMinimum: 0
        description: modal damping ratio of the first two modes, by Rayleigh damping [1]
      n_masses:
        type: integer
        minimum: 1
        default: 9
        description: number of lumped masses n [1]
      peak_speeds:
        $ref: "#/$defs/axis"
        description: crank speeds omega2 of the peak curve [rad/s]
  four_bar:
    type: object
    additionalProperties: false
    description: >-
      the four-bar study (an elastic coupler, a rigid or elastic rocker): its mechanism
      drawn, and the links' midpoint deflections from rest at a few crank speeds; optional:
      its presence switches the study on. The section and material are those of `mechanism`
    properties:
      length_ratio:
        type: number
        default: 0.3
        description: crank to coupler length ratio L2/L3 [1]
      ground_ratio:
        type: number
        default: 1.2
        description: ground to coupler length ratio L1/L3 [1]
      rocker_ratio:
        type: number
        default: 0.9
        description: rocker to coupler length ratio L4/L3 [1]
      rocker_inertia_ratio:
        type: number
        default: 0.3333333333333333
        description: rocker inertia about O4 over M4 L4^2 [1] (1/3, a uniform bar)
      mass_ratio:
        type: number
        default: 0.25
        description: rocker to coupler mass ratio M4/M3 [1]
      branch:
        enum: [open, crossed]
        default: open
        description: the assembly branch
      rocker_n_masses:
        type: integer
        minimum: 0
        default: 0
        description: >-
          lumped masses of an elastic rocker of the coupler's section and material [1]; 0,
          a rigid rocker (of mass_ratio and rocker_inertia_ratio)
      speeds:
        $ref: "#/$defs/axis"
        default: [40.0, 60.0, 80.0]
        description: crank speeds omega2 of the midpoint histories [rad/s]
      n_masses:
        type: integer
        minimum: 1
        default: 31
        description: number of lumped masses n of the coupler [1]
      cycles:
        type: number
        exclusiveMinimum: 0
        default: 2.0
        description: crank revolutions from rest [1]
$defs:
  axis:
    description: >-
      values of one parameter: a list of values, or {linspace: [start, stop, count]}, or
      {logspace: [start, stop, count]} (count values from start to stop, both included)
    oneOf:
      - type: array
        minItems: 1
        items: {type: number}
      - type: object
        additionalProperties: false
        required: [linspace]
        properties:
          linspace:
            type: array
            description: "[start, stop, count]: count values evenly spaced from start to stop"
            prefixItems:
              - {type: number}
              - {type: number}
              - {type: integer, minimum: 1}
            minItems: 3
            maxItems: 3
      - type: object
        additionalProperties: false
        required: [logspace]
        properties:
          logspace:
            type: array
            description: >-
              [start, stop, count]: count values evenly spaced in log from start to stop,
              both > 0
            prefixItems:
              - {type: number, exclusiveMinimum: 0}
              - {type: number, exclusiveMinimum: 0}
              - {type: integer, minimum: 1}
            minItems: 3
            maxItems: 3
