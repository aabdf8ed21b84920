$schema: "http://json-schema.org/draft-07/schema#"
description: rootsweep configuration (profiles in config/). Lengths in m, stresses in Pa.
type: object
additionalProperties: false
properties:
  sample:
    type: object
    additionalProperties: false
    default: {}
    properties:
      D50: {type: number, exclusiveMinimum: 0, default: 0.001, description: median grain diameter}
      D_chamber: {type: number, exclusiveMinimum: 0, default: 0.015, description: width of the chamber (x and y)}
      sector: {type: string, enum: [full, quarter], default: full, description: "the part of the chamber simulated: full, or the quarter x >= 0, y >= 0 about the intruder axis (its x_min and y_min walls the symmetry planes, rigid and frictionless; forces are the quarter body's, pressures over a quarter of the tip's area); quarter needs an intruder"}
      H_chamber: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "height of the chamber (z); null: D_chamber (the paper's cube)"}
      psd:
        type: object
        additionalProperties: false
        default: {kind: uniform, spread: 0.3}
        properties:
          kind: {type: string, enum: [uniform, table], default: uniform}
          spread: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.3, description: "radii uniform in [1-spread, 1+spread] x D50/2"}
          diameters: {type: array, items: {type: number, exclusiveMinimum: 0}}
          passing: {type: array, items: {type: number, minimum: 0, maximum: 1}}
      density: {type: number, exclusiveMinimum: 0, default: 2650.0}
      porosity: {type: number, exclusiveMinimum: 0.26, exclusiveMaximum: 0.6, default: 0.39}
      porosity_tol: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.01}
      pressure: {type: number, exclusiveMinimum: 0, default: 100000.0}
      stress_tol: {type: number, exclusiveMinimum: 0, maximum: 0.2, default: 0.01}
      unbalanced_tol: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.01}
      seed: {type: integer, minimum: 0, default: 0}
      damping: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0.2}
      safety: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.5, description: "dt = safety x the critical step (of time_step's kind)"}
      time_step: {type: string, enum: [gershgorin, spectral], default: gershgorin, description: "gershgorin: the guaranteed row-sum bound, dt then kept; spectral: 2 / sqrt(lambda_max) of the contact network by Lanczos, followed as the network changes (a loose cloud keeps the a priori bound)"}
      contact:
        type: object
        additionalProperties: false
        default: {}
        properties:
          Ec: {type: number, exclusiveMinimum: 0, default: 500000000.0}
          alpha_s: {type: number, minimum: 0, default: 0.3}
          alpha_r: {type: number, minimum: 0, default: 5.0}
          phi_c_deg: {type: number, minimum: 0, exclusiveMaximum: 90, default: 19.0}
          eta_r: {type: number, minimum: 0, default: 0.55}
      compaction:
        type: object
        additionalProperties: false
        default: {}
        properties:
          friction_start_deg: {type: number, minimum: 0, exclusiveMaximum: 90, default: 19.0, description: contact friction of the first compaction stage}
          friction_factor: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.7, description: tan(phi) is multiplied by this while the porosity is above target}
          chunk: {type: integer, minimum: 10, default: 1000, description: steps between checks}
          round_chunks: {type: integer, minimum: 1, maximum: 100, default: 3, description: "chunks at each friction before the porosity is judged again and the friction lowered (3: every committed packing). Measured: with shells coarser than 3 D50 three chunks a round leave the densification rate-limited (the porosity falls by about the same amount each round whatever the friction: 0.0006-0.0016 at 6.6 D50 against 0.004-0.010 at 3 D50), so the target is reached only near zero friction"}
          long_rounds_from_ratio: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "a refined packing with D_root/D50 at or above this holds each friction long_round_chunks chunks instead of round_chunks (null: never)"}
          long_round_chunks: {type: integer, minimum: 1, maximum: 100, default: 9, description: "chunks at each friction from long_rounds_from_ratio on. Measured on the 10 quarter (4.4 D50 shells): 3 chunks reached the porosity at 0.07 deg, the core at 34.2 kPa (refused); 9 at 3.31 deg, the core at 100.1 kPa, coordination 4.6 (the 6.8 packings' 4.4)"}
          low_friction_growth_from_ratio: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "a refined packing with D_root/D50 at or above this grows (and is first compacted) at low_friction_growth_deg into a box at porosity + low_friction_growth_slack, instead of friction_start_deg and growth_slack (null: never)"}
          low_friction_growth_deg: {type: number, minimum: 0, exclusiveMaximum: 90, default: 3.31, description: "the low-friction growth's contact friction: 3.31 deg, where the 3 D50 packings reached the target porosity (19 deg x 0.7^5 in tan)"}
          low_friction_growth_slack: {type: number, exclusiveMinimum: 0, maximum: 0.2, default: 0.005, description: "the low-friction growth box's porosity above the target"}
          max_steps: {type: integer, minimum: 1000, default: 3000000}
          porosity_at: {type: string, enum: [box, tip], default: box, description: "the porosity the friction rounds judge against sample.porosity: box (the whole chamber's; every committed packing) or tip (the soil ahead of the intruder's tip: within tip_porosity_radius_per_root D_root of its axis, from 5 D_root below the tip up to it, the slab `rootsweep soil` rings; needs sample.intruder). Measured at 6.8: box-judged packings leave 0.375-0.397 ahead of the tip for boxes at 0.400-0.408, and the tip pressure moves about 1 % per 0.001 of it (docs/reproduction/widths/README.md)"}
          tip_porosity_radius_per_root: {type: number, exclusiveMinimum: 0, maximum: 4, default: 1.0, description: "porosity_at = tip: the radius of the judged soil about the intruder's axis, in D_root"}
          method: {type: string, enum: [walls, growth], default: walls, description: "walls: the six walls servo a loose cloud to the pressure; growth: the cloud shrunk into a box of the chamber's shape, every radius grown by one factor to full size (the stress builds in every shell at once: a refined packing's coarse shells do not arch over its core), then the walls protocol from there"}
          growth_slack: {type: number, exclusiveMinimum: 0, maximum: 0.2, default: 0.02, description: "growth: the box holds the full-size grains at porosity + this"}
          growth_rate: {type: number, exclusiveMinimum: 0, maximum: 0.001, default: 5.0e-6, description: "growth: relative radius growth per step once the grains touch (mean coordination >= 1)"}
          growth_rate_loose: {type: number, exclusiveMinimum: 0, maximum: 0.01, default: 1.0e-4, description: "growth: relative radius growth per step in the loose cloud (mean coordination < 1)"}
          growth_every: {type: integer, minimum: 1, maximum: 10000, default: 50, description: "growth: steps between radius increments (the neighbour list is rebuilt at each)"}
          growth_shells_from_ratio: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "growth of a refined packing with D_root/D50 at or above this: the growth slows to growth_rate once the grains of any refinement shell touch once each on average, not the mean of all grains (measured with the mean: overlaps of 0.5 R within 3,800 steps, still at the loose rate, at D_root/D50 = 15 and at 6.8 in a 40 D_root chamber with a 6 D50 far field (seed 0 at step 3,825; seed 1 grew through; with the per-shell watch seed 0 grew through too); our reading, not measured shell by shell: a few coarse shells jam while a core of many fine grains keeps the mean below 1); null: the mean everywhere (every committed packing)"}
          core_servo_from_ratio: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "a refined packing with D_root/D50 at or above this ends with the core servo: once in equilibrium, the radii of the grains within R_ref of the axis scale by one factor (a stress-controlled radius expansion, walls held at the pressure) until the refined core's mean stress is within 3 x stress_tol of the pressure (growth leaves the core shielded by its coarse shells: measured 68.9 kPa of 100 at D_root/D50 = 15); null: none (every committed packing)"}
          core_servo_step: {type: number, exclusiveMinimum: 0, maximum: 0.001, default: 2.0e-4, description: "core servo: the largest relative radius change per chunk"}
          core_servo_max: {type: number, exclusiveMinimum: 0, maximum: 0.05, default: 0.01, description: "core servo: the largest total relative radius change of the core (beyond it the packing is refused: its shells hold the core); within it the time step's safety covers the smaller grains"}
          checkpoint_every: {type: integer, minimum: 0, default: 100000, description: "steps between checkpoints of `rootsweep compact` (<out>.ckpt, written between chunks; a killed compaction resumes from the last one bit for bit, scenes/checkpoint.py); 0: none"}
          max_wall_speed: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.5, description: "cap of the servo walls' speed [m/s]: faster walls fling grains into each other (and into a thin intruder)"}
      intruder:
        description: "compact the sample around the intruder (tip at tip_height, by default the centre; shaft up through the top wall)"
        type: [object, "null"]
        default: null
        additionalProperties: false
        properties:
          ratio: {type: number, exclusiveMinimum: 0, description: D_root / D50}
          half_angle_deg: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 90, default: 30.0, description: "half the aperture, the paper's aperture being 60 deg"}
          tip_height: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "height of the tip above the bottom wall [m]; null: half the chamber height (the paper's centre)"}
        required: [ratio]
      refinement:
        description: "particle refinement (scenes/refinement.py): the PSD within R_ref = max(per_root D_root, per_d50 D50, D_root/2 + 2 D50) of the intruder axis, coaxial shells of coarser grains beyond (scale min(factor^k, max_scale), each shell `layers` of its grain diameters thick, every shell at the target porosity); null: one grain size everywhere"
        type: [object, "null"]
        default: null
        additionalProperties: false
        properties:
          per_root: {type: number, minimum: 0, default: 1.0, description: "refinement radius in D_root"}
          per_d50: {type: number, minimum: 0, default: 5.0, description: "refinement radius in D50"}
          factor: {type: number, exclusiveMinimum: 1, maximum: 4, default: 1.5, description: "grain scale ratio between successive shells"}
          max_scale: {type: number, minimum: 1, maximum: 20, default: 4.0, description: "largest grain scale (of D50)"}
          max_scale_per_root: {type: number, minimum: 0, maximum: 2, default: 0.0, description: "with an intruder the largest grain scale is max(max_scale, max_scale_per_root x D_root / D50): the coarsest grains a fixed fraction of D_root at every ratio (0: max_scale alone)"}
          layers: {type: number, minimum: 3, maximum: 100, default: 6, description: "thickness of each shell in its own grain diameters"}
          core_stress_min: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.75, description: "the compacted packing is refused unless the refined core (from 1.5 D50 off the intruder to R_ref) holds at least this fraction of the pressure: coarse shells can arch and shield it (measured: 9 kPa of 100 in a 10 D_root box)"}
      triaxial:
        type: object
        additionalProperties: false
        default: {}
        properties:
          inertial_number: {type: number, exclusiveMinimum: 0, maximum: 0.01, default: 0.001, description: "sets the axial strain rate: I = rate D50 sqrt(rho / sigma3)"}
          max_axial_strain: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.2, description: "the test ends here (the critical-state angle is the mean over 15-20 %)"}
          record_every: {type: integer, minimum: 1, default: 500}
          time_step: {type: [string, "null"], enum: [gershgorin, spectral, null], default: null, description: "null: keep the packing's dt and kind; else dt = safety x this kind of critical step"}
          safety: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.8}
  penetration:
    type: object
    additionalProperties: false
    default: {}
    properties:
      mode: {type: string, enum: [growth, push], default: growth}
      velocity: {type: number, exclusiveMinimum: 0, maximum: 100, default: 1.0, description: "tip velocity in m/s"}
      representation: {type: string, enum: [analytic, sphere_chain], default: analytic, description: "analytic cone + cylinder, or the paper's shaft of overlapping spheres"}
      safety: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1, default: 0.5, description: "dt = safety x the critical step of the network at the start of the run (null: the packing's dt)"}
      time_step: {type: [string, "null"], enum: [gershgorin, spectral, null], default: null, description: "kind of critical step that safety multiplies (null: the packing's, sample.time_step)"}
      density_scale: {type: number, exclusiveMinimum: 0, maximum: 1000000, default: 1.0, description: "mass scaling of the grains (dt grows as its square root); admitted while the scaled inertial number stays below inertial_bound"}
      inertial_bound: {type: number, exclusiveMinimum: 0, default: 0.1, description: "quasi-static bound on the inertial number I = (v / D_root) D50 sqrt(rho / p) of a density-scaled run"}
      chain_spacing: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.25, description: "sphere_chain: distance between chain-sphere centres, a fraction of D_root"}
      depth_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.5, description: "used when max_travel is null: the travel limit as a fraction of the distance from the start to the bottom wall"}
      max_travel:
        description: "travel limit: per_root x D_root for D_root/D50 >= ratio_split, per_d50 x D50 below; it must leave bottom_margin between the tip and the bottom wall; null: depth_fraction"
        type: [object, "null"]
        default: null
        additionalProperties: false
        properties:
          per_root: {type: number, exclusiveMinimum: 0, default: 3.0}
          per_d50: {type: number, exclusiveMinimum: 0, default: 30.0}
          ratio_split: {type: number, exclusiveMinimum: 0, default: 1.0}
          bottom_margin_root: {type: number, minimum: 0, default: 1.0, description: "room left below the tip at the end of the travel, in D_root (D_root/D50 >= ratio_split)"}
          bottom_margin_d50: {type: number, minimum: 0, default: 5.0, description: "room left below the tip at the end of the travel, in D50 (D_root/D50 < ratio_split)"}
      stop:
        description: "travel until steady: every check_every records the pressure series is tested (analysis/steady_state.py, these thresholds) and the run stops once it passes (and passes again confirm_root D_root or confirm_d50 D50 further on); null: always travel to the limit. The analysis applies its own thresholds (section steady of the workflow config) to the stored series"
        type: [object, "null"]
        default: null
        additionalProperties: false
        properties:
          check_every: {type: integer, minimum: 1, default: 10}
          min_travel_root: {type: number, exclusiveMinimum: 0, default: 1.0}
          min_travel_d50: {type: number, exclusiveMinimum: 0, default: 10.0}
          ratio_split: {type: number, exclusiveMinimum: 0, default: 1.0}
          alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05}
          trend_tol: {type: number, exclusiveMinimum: 0, default: 0.05}
          min_records: {type: integer, minimum: 3, default: 20}
          batches: {type: integer, minimum: 3, default: 10}
          min_start_root: {type: number, minimum: 0, default: 0.0, description: "earliest start of the steady window in D_root (D_root/D50 >= ratio_split): MSER searches the series from this depth on; 0: from the first record"}
          min_start_d50: {type: number, minimum: 0, default: 0.0, description: "the same in D50, for D_root/D50 < ratio_split"}
          confirm_root: {type: number, minimum: 0, default: 0.0, description: "travel in D_root (D_root/D50 >= ratio_split) by which a first pass must be confirmed: the run stops at the first check that passes at least this far beyond the first passing one (analysis/steady_state.py stop_check); 0: stop at the first pass"}
          confirm_d50: {type: number, minimum: 0, default: 0.0, description: "the same in D50, for D_root/D50 < ratio_split"}
      record_every: {type: integer, minimum: 1, default: 200}
      checkpoint_every: {type: integer, minimum: 0, default: 200, description: "records between checkpoints (<out>.ckpt; a killed run resumes from the last one bit for bit, scenes/checkpoint.py); 0: none"}
      active_zone:
        description: "freeze grains far from the tip (dem/simulate.py): grains farther than max(per_root D_root, per_d50 D50) from the apex and slower than freeze_fraction x velocity stop being integrated; they wake when a neighbour is faster than wake_fraction x velocity, when they touch the intruder, or when the tip comes near (checked every `every` steps); null: every grain integrated"
        type: [object, "null"]
        default: null
        additionalProperties: false
        properties:
          per_root: {type: number, minimum: 0, default: 1.5}
          per_d50: {type: number, minimum: 0, default: 4.0}
          freeze_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.01}
          wake_fraction: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.03}
          every: {type: integer, minimum: 1, maximum: 100000, default: 50}
      walls: {type: string, enum: [fixed, servo, lateral_servo], default: fixed, description: "chamber boundary: fixed (six rigid walls, the paper; BC3-like), lateral_servo (side walls at the confining pressure, base and top fixed; BC1-like), servo (all six at the pressure)"}
      max_overlap: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.5, description: "an overlap deeper than this fraction of the smaller radius (grain-grain, chain sphere) or of the grain radius (walls, cone, analytic shaft) stops the run"}
  bench:
    type: object
    additionalProperties: false
    properties:
      particles: {type: array, items: {type: integer, minimum: 2}}
      steps: {type: integer, minimum: 1}
      threads: {type: integer, minimum: 1}
