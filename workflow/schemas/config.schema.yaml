$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  rootsweep workflow config (config/config.yaml, smoke.yaml, paper.yaml). The sample and
  penetration sections are the package's own (src/rootsweep/schema/config.schema.yaml) and
  are checked by it as the Snakefile loads; this schema checks the workflow's keys.
type: object
additionalProperties: false
$defs:
  vertical_entry:
    type: object
    additionalProperties: false
    properties:
      widths: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 1}}
      bottom:
        oneOf:
          - {type: number, exclusiveMinimum: 0, maximum: 100}
          - {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, maximum: 100}}
      walls: {type: array, minItems: 1, items: {type: string, enum: [fixed, lateral_servo, servo]}}
      modes: {type: array, minItems: 1, items: {type: string, enum: [growth, push]}}
    required: [widths, bottom]
properties:
  threads: {type: integer, minimum: 1, maximum: 256, description: "threads of every simulation job (NUMBA_NUM_THREADS)"}
  sample: {type: object, description: "base sample section (D_chamber and intruder are set per packing)"}
  penetration: {type: object}
  chamber:
    type: object
    additionalProperties: false
    properties:
      per_root: {type: number, exclusiveMinimum: 1, description: "D_chamber >= per_root x D_root (paper: 20)"}
      per_d50: {type: number, minimum: 3, description: "D_chamber >= per_d50 x D50 (paper: 136)"}
      tip_depth:
        description: "the chamber study's slab for the sweep: the tip max(per_root D_root, per_d50 D50) under the top, the travel and its margin (x 1.25) below it; null: the paper's cube rule (the tip D_chamber / 2 below the top)"
        type: [object, "null"]
        additionalProperties: false
        properties:
          per_root: {type: number, exclusiveMinimum: 0, maximum: 100}
          per_d50: {type: number, exclusiveMinimum: 0, maximum: 1000}
        required: [per_root, per_d50]
      quarter:
        description: "the quarter chamber (sample.sector = quarter: a 90-degree sector about the axis, its two cut planes rigid frictionless walls; a quarter of the grains): from_ratio, the sweep ratios from which every run is a quarter's (seed k's packing: intruder_r<ratio>_c<cd50>_q_seed<k>.h5); test_ratios, ratios whose point also runs a quarter growth run per packing seed beside the full ones (the quarter's error, measured)"
        type: [object, "null"]
        additionalProperties: false
        properties:
          from_ratio: {type: [number, "null"], exclusiveMinimum: 0}
          test_ratios: {type: array, items: {type: number, exclusiveMinimum: 0}}
    required: [per_root, per_d50]
  sweep:
    type: object
    additionalProperties: false
    properties:
      ratios: {type: array, minItems: 2, items: {type: number, exclusiveMinimum: 0, maximum: 100}, description: "D_root / D50 of the growth runs"}
      push_ratios: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 100}, description: "ratios with a push run beside the growth run (must be in ratios)"}
      seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0}, description: "packings (sample.seed) of each point below seeds_below: the point is their ensemble mean; 0 is the profile's own packing"}
      seeds_below: {type: number, exclusiveMinimum: 0, description: "D_root/D50 below which a point is a seed ensemble (default 1)"}
      seed_ratios: {type: array, items: {type: number, exclusiveMinimum: 0}, description: "points at or above seeds_below that are seed ensembles too (their seed spread measured); each must be one of sweep.ratios (default none)"}
      point_seeds:
        type: array
        description: "points with their own packings (growth and push alike unless modes says), before seeds / seed_ratios: e.g. six packings at 0.1, where one packing's window resolves a trend only to 204-302 % and the ensemble test's resolution shrinks as 1/sqrt(n)"
        items:
          type: object
          additionalProperties: false
          properties:
            ratio: {type: number, exclusiveMinimum: 0}
            seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
            modes: {type: array, minItems: 1, uniqueItems: true, items: {enum: [growth, push]}, description: "the modes these packings run (default both; the other mode keeps seeds / seed_ratios)"}
          required: [ratio, seeds]
      inertial_target: {type: number, exclusiveMinimum: 0, maximum: 0.1, description: "mass-scale each sweep run by the largest power of 2 (<= max_density_scale) keeping I = (v / D_root) D50 sqrt(s rho / p) at or below this; absent: penetration.density_scale"}
      max_density_scale: {type: number, minimum: 1, maximum: 1024}
      stored_runs:
        description: "a folder of committed run files (series only), or a list of folders searched in order: a sweep run whose file name is there is read from the first folder holding it instead of being run (the converged profile's pieces); its benchmarks and logs lie in <folder>/../benchmarks and ../logs; store_point copies new pieces into the first folder"
        oneOf:
          - {type: string}
          - {type: array, items: {type: string}, minItems: 1}
    required: [ratios, push_ratios]
  steady:
    type: object
    additionalProperties: false
    description: "thresholds of the analysis' steady-state test (analysis/steady_state.py SteadyRule); changing them reruns only analysis, figures and report"
    properties:
      min_travel_root: {type: number, exclusiveMinimum: 0}
      min_travel_d50: {type: number, exclusiveMinimum: 0}
      ratio_split: {type: number, exclusiveMinimum: 0}
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      trend_tol: {type: number, exclusiveMinimum: 0}
      min_records: {type: integer, minimum: 3}
      batches: {type: integer, minimum: 3}
      min_start_root: {type: number, minimum: 0, description: "earliest start of the steady window in D_root (D_root/D50 >= ratio_split): MSER searches the series from this depth on (default 0: from the first record)"}
      min_start_d50: {type: number, minimum: 0, description: "the same in D50, for D_root/D50 < ratio_split"}
      ensemble_gate: {type: boolean, description: "an entry over two or more steady packings enters the tables only where their mean curve passes the steady test too (default true)"}
  sensitivity:
    type: object
    additionalProperties: false
    properties:
      ratio: {type: number, exclusiveMinimum: 0}
      chamber_per_root: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 1}}
      velocities: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, maximum: 100}}
    required: [ratio, chamber_per_root, velocities]
  triaxial:
    type: object
    additionalProperties: false
    properties:
      chamber_per_d50: {type: number, minimum: 3, description: "the rigid-wall box of the plain packing (Fig. 7's forces, the walled triaxial test)"}
      periodic_grains: {type: integer, minimum: 100, maximum: 1000000, default: 8000, description: "grains of the periodic-cell triaxial test whose friction angle the pile-theory line uses (issue 13; sizes converged from 8,000 on, README)"}
    required: [chamber_per_d50]
  triaxial_sizes:
    type: object
    additionalProperties: false
    description: "`snakemake -j2 triaxial_sizes`: the friction angle against sample size for both boundary types"
    properties:
      periodic:
        type: array
        description: "periodic cells: per target porosity, the sizes and the packings (seeds) of each"
        items:
          type: object
          additionalProperties: false
          properties:
            porosity: {type: number, exclusiveMinimum: 0.26, exclusiveMaximum: 0.6}
            grains: {type: array, items: {type: integer, minimum: 100}}
            seeds: {type: array, items: {type: integer, minimum: 1}, description: "packings per size (same length as grains)"}
          required: [porosity, grains, seeds]
      walls:
        type: object
        additionalProperties: false
        description: "rigid-wall boxes at sample.porosity"
        properties:
          chamber_per_d50: {type: array, items: {type: number, minimum: 3}}
          seeds: {type: array, items: {type: integer, minimum: 1}, description: "packings per box (same length)"}
        required: [chamber_per_d50, seeds]
    required: [periodic, walls]
  chamber_study:
    type: object
    additionalProperties: false
    description: "`snakemake -j2 chamber_study`: chamber-width convergence per ratio, both boundary types"
    properties:
      walls: {type: array, minItems: 1, items: {type: string, enum: [fixed, lateral_servo, servo]}}
      modes: {type: array, minItems: 1, items: {type: string, enum: [growth, push]}}
      refinement:
        type: object
        additionalProperties: false
        properties:
          factor: {type: number, exclusiveMinimum: 1, maximum: 4}
          max_scale: {type: number, minimum: 1, maximum: 8}
          layers: {type: integer, minimum: 1, maximum: 20}
          core_stress_min: {type: number, exclusiveMinimum: 0, maximum: 1}
        required: [factor, max_scale, layers]
      studies:
        type: array
        items:
          type: object
          additionalProperties: false
          properties:
            ratio: {type: number, exclusiveMinimum: 0, maximum: 100}
            unit: {type: string, enum: [root, d50], description: "unit of widths, tip_depth and rref: D_root or D50"}
            tip_depth: {type: number, exclusiveMinimum: 0, maximum: 100, description: "tip below the top, in the unit"}
            widths: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 1, maximum: 1000}}
            seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0}}
            refine_from: {type: [number, "null"], description: "widths from this on are refined with rref (null: none)"}
            rref: {type: number, exclusiveMinimum: 0, maximum: 100, description: "refinement radius R_ref, in the unit"}
            compaction: {type: string, enum: [walls, growth], description: "compaction of every packing of the width series (sample.compaction.method; default walls)"}
            protocol_widths: {type: array, items: {type: number, exclusiveMinimum: 1}, description: "widths at which the series' runs are repeated on packings of the other compaction protocol"}
            vertical_test:
              description: "the series' runs at these widths in slabs with `bottom` (in the unit; one margin or a list) of soil left below the tip at the end of the travel instead of penetration.max_travel's bottom margin; one entry or a list of entries"
              oneOf:
                - {$ref: "#/$defs/vertical_entry"}
                - {type: array, minItems: 1, items: {$ref: "#/$defs/vertical_entry"}}
            refused:
              type: array
              description: "cases that cannot finish, with the measured reason (left out of the plan, listed in the analysis)"
              items:
                type: object
                additionalProperties: false
                properties:
                  walls: {type: string, enum: [fixed, lateral_servo, servo]}
                  width: {type: number}
                  mode: {type: string, enum: [growth, push]}
                  why: {type: string}
                required: [walls, width, why]
            refinement_test:
              type: object
              additionalProperties: false
              properties:
                width: {type: number, exclusiveMinimum: 1}
                rref: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
                growth_rref: {type: array, items: {type: number, exclusiveMinimum: 0}, description: "R_ref values also compacted by radius growth (the two protocols compared at one width)"}
                seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0}}
                compaction: {type: string, enum: [walls, growth], default: walls, description: "the compaction of the test's unrefined seeds and its rref packings"}
              required: [width, rref, seeds]
            ensemble:
              type: object
              additionalProperties: false
              description: "more packings of the width series' kind (its R_ref and compaction) at each width, so that each width's mean carries the packing spread (analysis.chamber.ensemble_test)"
              properties:
                seeds: {type: array, minItems: 1, items: {type: integer, minimum: 0}}
                widths: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 1}, description: "widths of the series (default all)"}
                modes: {type: array, minItems: 1, items: {type: string, enum: [growth, push]}}
                walls: {type: array, minItems: 1, items: {type: string, enum: [fixed, lateral_servo, servo]}}
              required: [seeds]
          required: [ratio, unit, tip_depth, widths]
    required: [walls, modes, refinement, studies]
  analysis:
    type: object
    additionalProperties: false
    properties:
      force_ratios: {type: array, items: {type: number, exclusiveMinimum: 0}, description: "ratios of <F_tip>/<F_particles> (paper: 0.03, 6.8)"}
      stored_packing: {type: string, description: "a stored packing (e.g. docs/reproduction/converged/packing/plain_c12.h5) whose grain-grain normal forces the stored_report's Fig. 7 and <F_tip>/<F_particles> use"}
      stored_triaxial: {type: string, description: "a stored periodic triaxial test (e.g. docs/reproduction/triaxial_sizes/tests/periodic_n8000_p0.41_s0.h5) whose peak angle the stored_report's pile line uses"}
      stored_bracket: {type: string, description: "a folder of run files with the other boundary type (penetration.walls) on the same packings as stored runs (e.g. docs/reproduction/converged/bracket), each compared with its twin in the stored_report; absent for none"}
      stored_widths: {type: [string, array], items: {type: string}, description: "a folder of run files of one scene at two or more chamber widths, or a list of such folders, one series each (e.g. docs/reproduction/widths/rounds), the successive-size verdict in the stored_report and Fig. 5 (a); absent for none"}
      stored_steady:
        type: object
        description: "{folder: overrides of the steady section}: the stored_bracket and stored_widths runs of that folder judged by the rule they were made under (e.g. {min_start_root: 0} for series stopped before the late window start), the report saying so; absent: every folder by the profile's steady rule"
        additionalProperties:
          type: object
          properties:
            min_start_root: {type: number, minimum: 0}
            min_start_d50: {type: number, minimum: 0}
            min_travel_root: {type: number, exclusiveMinimum: 0}
            min_travel_d50: {type: number, exclusiveMinimum: 0}
          additionalProperties: false
      chamber_study: {type: array, items: {type: string}, description: "stored chamber-study analysis files (e.g. docs/reproduction/chamber/analysis_ratio~6.8.h5), one Fig. 5 panel each, that the report draws on; [] for none"}
    required: [force_ratios]
  speed_vs_error:
    type: object
    additionalProperties: false
    properties:
      ratios: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
      in_main: {type: boolean, description: "part of the main job (rule all); false: only its own target, snakemake speed_vs_error"}
      chain_min_ratio: {type: number, minimum: 0, description: "sphere_chain only at D_root/D50 >= this (thin chains overlap grains too deeply)"}
      reference:
        type: object
        additionalProperties: false
        properties:
          safety: {type: number, exclusiveMinimum: 0, maximum: 1}
          velocity: {type: number, exclusiveMinimum: 0, maximum: 100}
          density_scale: {type: number, exclusiveMinimum: 0}
          representation: {type: string, enum: [analytic, sphere_chain]}
        required: [safety, velocity, density_scale, representation]
      levers:
        type: object
        additionalProperties: false
        properties:
          safety: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}}
          spectral: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 1}, description: "dt = value x the spectral critical step (penetration.time_step = spectral)"}
          velocity: {type: array, items: {type: number, exclusiveMinimum: 0, maximum: 100}}
          density_scale: {type: array, items: {type: number, exclusiveMinimum: 0}}
          representation: {type: array, items: {type: string, enum: [analytic, sphere_chain]}}
          chamber_scale: {type: array, items: {type: number, exclusiveMinimum: 0.3, maximum: 5}, description: "D_chamber = value x the profile's chamber at that ratio"}
          refinement: {type: array, items: {type: number, minimum: 1, maximum: 5}, description: "particle refinement (speed_vs_error.refinement) in a chamber value x the profile's; at value > 1 compared with the plain run of that chamber"}
          active_zone: {type: array, items: {type: number, minimum: 1, maximum: 5}, description: "active zone (speed_vs_error.active_zone), chamber scale as for refinement"}
          seed: {type: array, items: {type: integer, minimum: 0}, description: "the packing from another random cloud (sample.seed): the realization spread, the noise floor of the levers that change the packing"}
          "refinement+active_zone": {type: array, items: {type: number, minimum: 1, maximum: 5}, description: "both levers at once, chamber scale as for refinement"}
      refinement: {type: object, description: "sample.refinement section of the refined packings (package schema)"}
      active_zone: {type: object, description: "penetration.active_zone section of the active-zone runs (package schema)"}
    required: [ratios, reference, levers]
  bench:
    type: object
    additionalProperties: false
    properties:
      particles: {type: array, items: {type: integer, minimum: 2}}
      steps: {type: integer, minimum: 1}
      threads: {type: integer, minimum: 1}
required: [threads, sample, penetration, chamber, sweep, sensitivity, triaxial, analysis, speed_vs_error]
