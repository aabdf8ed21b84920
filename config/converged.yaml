# Converged profile (`snakemake -j2 --configfile config/converged.yaml`): the chamber rule the
# chamber study found, applied to the sweep. D_chamber = max(20 D_root, 136 D50) (the paper's
# sizes: at D_root/D50 = 0.1 the two boundary types agree at 136 D50, +2.6 +/- 1.6 % on one
# packing; at 6.8 they close to 12 % at 20 D_root), in the study's slabs (the tip
# max(1.5 D_root, 5 D50) below the top, the top rigid where the compaction left it), refined with
# R_ref = max(1 D_root, 5 D50) (the cheapest R_ref inside the seed spread, at both ratios),
# every packing compacted by radius growth. README, "The converged profile".
#
# The whole profile costs more than one working session (`rootsweep estimate --config
# config/converged.yaml`): every sweep point is its own target, `snakemake -j2 --configfile
# config/converged.yaml point_r<ratio>` (under 90 minutes each, ratio 15 excepted), and its run
# files are committed under docs/reproduction/converged/runs/ (series only); the analysis takes
# a run from there when it is stored (sweep.stored_runs), so the profile is assembled from
# committed pieces and only the missing points run.
threads: 2
sample:
  D50: 0.001
  porosity: 0.41
  porosity_tol: 0.03
  time_step: spectral
  safety: 0.8
  triaxial: {time_step: spectral, safety: 0.8}
  # growth_shells_from_ratio 15: at 15 (a core of 99,000 fine grains, a few thousand coarse
  # ones per shell) the coarse shells jam while the mean coordination is still below 1 and
  # were crushed at the loose growth rate (overlap 0.5 R at step 3,756): there the growth
  # slows once any shell touches (scenes/sample.py growth_coordination); below 15 the mean,
  # as every committed packing was made.
  # core_servo_from_ratio 10: the 15 packing so made left its refined core at 68.9 kPa of 100
  # (refused); from 10 on the compaction ends with the core servo, the core's radii scaled by
  # one factor (a fraction of a percent) until the core carries the pressure
  # (scenes/sample.py Compaction._core_servo; the 10 full chamber: x 1.000136, core 100.5 kPa);
  # below 10 none, as every committed packing
  # checkpoint_every 20,000: the 15 compaction runs about 35 steps a second (198,000 grains)
  # core_servo_step 1e-3, core_servo_max 0.03: the 15 quarter's core was loose (28 kPa after
  # 0.33 % of the first law, 180,650 steps); from that checkpoint the chord-and-halving servo
  # took 23 chunks and 2.0 % of the core's radii to 97.95 kPa (scenes/sample.py _core_servo),
  # beyond the default 1 %: the core's grains end 2 % larger than drawn (D_root / D50 of the
  # core 14.7, recorded as core_servo_scale)
  # long_rounds_from_ratio 10: with shells coarser than 3 D50 (4.4 D50 at 10, 6.6 at 15) three
  # chunks at each friction leave the densification rate-limited: the 15 quarter reached the
  # porosity only frictionless, its soil near the tip at 0.415-0.43 with coordination 2.1-2.6
  # and 30-38 % rattlers (the 6.8 packings: 0.387-0.398, 4.0-4.9, 8-20 %); the 10 quarter at
  # 0.07 deg with its core at 34.2 kPa (refused). Nine chunks a round: the 10 quarter reached
  # it at 3.31 deg (the 3 D50 packings: 2.3-3.3), core 100.1 kPa, coordination 4.4-4.9, the
  # 6.8 quarters' soil (`rootsweep soil`; README, "Ratio 15"); below 10 three, as every
  # committed packing. Not enough at 15: the 15 quarter so made reached it at 0.39 deg with its
  # core looser still (0.42-0.44, half its grains rattlers within 0.5 D_root): the shells shield it
  # low_friction_growth_from_ratio 15: at 15 the packing grows at 3.31 deg (the friction the
  # 3 D50 packings reached the porosity at) into a box at porosity + 0.005, no friction
  # rounds: the 15 quarter so made (52,500 steps, 1,036 s) has the 6.8 packings' soil, 0.387-
  # 0.409 within 4 D_root, coordination 4.6-4.9, rattlers 9-11 %, its core at 101.7 kPa
  # without the servo (`rootsweep soil`; README, "Ratio 15")
  compaction: {method: growth, growth_shells_from_ratio: 15.0, core_servo_from_ratio: 10.0,
               core_servo_step: 1.0e-3, core_servo_max: 0.03, checkpoint_every: 20000,
               long_rounds_from_ratio: 10.0, long_round_chunks: 9,
               low_friction_growth_from_ratio: 15.0}
  # the chamber study's refinement (scenes/refinement.py): R_ref = max(1 D_root, 5 D50), then
  # shells 1.5x coarser out to max(3 D50, 0.44 D_root) grains: 3 D50 up to D_root/D50 = 6.8
  # (every committed point), 6.6 D50 at 15, where the coarsest grains are then the same
  # fraction of D_root (0.44) as at 6.8, so the shells look the same from the intruder
  # (593,000 grains at 15 with 3 D50, 198,000 with this; README, "The converged profile");
  # measured: the 15 packing refused, its core at 68.9 kPa of 100 (the coarse shells arch):
  # hence the core servo above
  refinement: {per_root: 1.0, per_d50: 5.0, factor: 1.5, max_scale: 3.0,
               max_scale_per_root: 0.44, layers: 4}
chamber:
  per_root: 20
  per_d50: 136
  tip_depth: {per_root: 1.5, per_d50: 5.0}
  # the quarter chamber (sample.sector = quarter: the 90-degree sector about the axis, its
  # two cut planes rigid frictionless walls, a quarter of the grains), measured beside the
  # full chamber at 2.6, 4.5 and 6.8 (test_ratios: each point runs a quarter growth run per packing seed too):
  # -26 %, -19 %, -3 % (4.5 and 6.8 with the 5 D_root travel; the flat planes loosen the
  # soil along the axis), outside the seed spread below 6.8; at 6.8 over three packings each
  # -1.1 +/- 2.2 %, inside it. from_ratio 15: ratio 15 runs in a quarter (62,231 grains
  # against 198,000; 2.1 core-hours against 7.4), the only point that does. Above 6.8 the
  # quarter is checked at 10 (test_ratios 10): quarter 15.11 +/- 0.10 MPa against the full
  # chamber's 14.26 +/- 0.03, +6.0 % (one packing each, both steady; a second quarter
  # packing +9.1 %, the two +7.6 +/- 1.6 %; docs/reproduction/check10/): the quarter's
  # error is -26, -19, -1.1, +6.0 % at 2.6, 4.5, 6.8, 10, so the number at 15 carries a
  # quarter's error of +6 % or more (README, "The converged profile", "Ratio 10 in the full
  # chamber"). Under the long7 rule (7 D_root of travel, windows from 2.5 D_root;
  # docs/reproduction/converged/long7/): -2.7 +/- 2.8 % at 4.5 (the -19 % was its early stop),
  # +1.1 +/- 2.6 % at 6.8 over three packings each; 10 not yet rerun under it
  quarter: {from_ratio: 15.0, test_ratios: [2.6, 4.5, 6.8, 10.0]}
penetration:
  # constant-stress side walls at the sample pressure, base and top rigid (BC1-like): at
  # the converged widths within 3 % (0.1, 136 D50) and 12 % (6.8, 20 D_root) of rigid walls,
  # and the bound that reaches a steady pressure: in six rigid walls the growing body
  # compresses the closed box (lateral stress 100 -> 199 kPa over 5 D_root at 6.8, the
  # pressure with it; README, "Chamber convergence", docs/reproduction/converged/bracket/)
  walls: lateral_servo
  velocity: 1.0
  record_every: 100
  time_step: spectral
  safety: 0.8
  max_overlap: 0.75
  # measured (docs/reproduction/plateau/): at 6.8 the start-up transient ends after about
  # 2.5 D_root of travel (flat at 15.7-16.1 MPa to 6 D_root), so the former 3 D_root left the
  # steady window in its tail, about 10 % low; 3 D_root of soil left below the end of travel
  # (the base's share fell from +26 % to +5 % at 20 D_root going from 0.75 to 3 D_root; no
  # base effect in any run with >= 3.75 D_root below the tip); 30 D50 / 3 D50 below 3
  # ratio_split 3 (the default profile: 1): below D_root/D50 = 3 the travel, its margin and
  # the steady window are in D50, since the tip's fluctuations are set by the grains: at 1 a
  # 1 D_root window is one grain (measured: a run "steady" over 1 D50 with a +41 % trend,
  # one grain passing the tip)
  # 7 D_root of travel from D_root/D50 = 3 on (was 5, at first 3) and 4 D_root of soil left
  # below (was 3): the long7 rule, the profile's from session 42. The start-up rise lasts
  # about 2.5 D_root at 6.8 in 20 D_root (4.5 D_root at 40 D_root), so the window starts at
  # 2.5 D_root at the earliest (min_start_root below) and needs 2 D_root after it plus the
  # confirmation's 1 D_root
  # (docs/reproduction/converged/long7/, README, "A window start past the transient")
  max_travel: {per_root: 7.0, per_d50: 30.0, bottom_margin_root: 4.0, bottom_margin_d50: 3.0,
               ratio_split: 3.0}
  # confirm_root 1 / confirm_d50 10 (new; the committed runs under stored_runs were made without
  # it, and the report marks those that stopped at a first pass): a run stops only at a
  # passing check 1 D_root (10 D50) beyond its first. Measured: seed 0 at 40 D_root and 0.39
  # first passed at 3.34 D_root and then climbed 20 % to 5 D_root (widths/tip/p039/); replayed,
  # the confirmed rule never stops it, and stops the 6 D_root plateau (plateau/long6) at
  # 5.68 D_root within 1 % of its full mean (tests/test_steady_state.py). Within the former 5
  # D_root limit, a run at 6.8 stops only if it first passes by about 4 D_root and again by 5;
  # most go to the limit (0.8-1.7 D_root more than the committed runs' first-pass stops at
  # 3.3-4.2 D_root), and long6 cut at 5 D_root fails the analysis' test on its transient's tail (+7.3 %,
  # MSER's start at 1.71 D_root) with a mean within 1 % of its 6 D_root one
  # min_start_root 2.5 (the long7 rule): the stop rule's MSER searches from 2.5 D_root on,
  # like the analysis' (steady.min_start_root): a first pass at 4.5 D_root at the earliest,
  # the stop 1 D_root on
  stop: {check_every: 10, min_travel_root: 2.0, min_travel_d50: 15.0, ratio_split: 3.0,
         confirm_root: 1.0, confirm_d50: 10.0, min_start_root: 2.5}
sweep:
  # 0.5, 1.5 and 4.5 beside the issue's list: four points below 1 (three leave the slope one
  # degree of freedom: +/- 3.6 measured) and four above (1 itself belongs to neither regime)
  ratios: [0.03, 0.1, 0.3, 0.5, 1.0, 1.5, 2.6, 4.5, 6.8, 10.0, 15.0]
  push_ratios: [0.1, 6.8]
  seeds: [0, 1, 2]
  # seed_ratios 6.8: three packings at 6.8 too (growth and push), so that the pressure and the
  # growth-vs-push saving there carry a seed spread, not one packing's number
  seed_ratios: [6.8]
  # six growth packings at 0.1 (push keeps three): one packing's 15 D50 window resolves a
  # trend only to 204-302 %, the ensemble test's resolution shrinks as 1/sqrt(n) (138 % with
  # three; README, "Steady state you can trust"); six at 0.03 too (session 44): the ensemble
  # test refused its three packings (their mean curve rose sevenfold over 13 D50, p = 0.003,
  # a count of rare grain encounters), and only more packings say whether the rise is the
  # soil's; the new seeds' runs stop with the confirmation (confirm_d50), the first three's
  # at their first pass
  point_seeds: [{ratio: 0.1, seeds: [0, 1, 2, 3, 4, 5], modes: [growth]},
                {ratio: 0.03, seeds: [0, 1, 2, 3, 4, 5], modes: [growth]}]
  # the pieces under the long7 rule first (docs/reproduction/converged/long7/runs/: 4.5, 6.8
  # growth and push on three packings, the quarter tests at 4.5, 6.8 and 10), then the
  # profile's other pieces (runs/: below 3 unchanged by the rule, since there the travel and
  # the window are in D50; above 3 the 5 D_root runs, which the rule judges short windows:
  # 10 and 15 are read from there, not rerun, until their long7 reruns are stored in long7/runs,
  # made with long7/start.sh, which runs them in a worktree with stored_runs off)
  stored_runs: [docs/reproduction/converged/long7/runs, docs/reproduction/converged/runs]
# min_travel_root 2 (was 1): at 6.8 the start-up transient lasts ~2.5 D_root and ends in a
# slow rise (6-7 % over its last 1.5 D_root) that a 1 D_root window passes at p > 0.05; a
# 2 D_root window of a 3 D_root run reaches back into the steep part and fails the trend test,
# while the 6 D_root run's window passes (tests/test_steady_state.py, committed series)
# min_start_root 2.5 (the long7 rule; was 0): from D_root/D50 = 3 on the window starts past the
# start-up rise; the 5 D_root runs still stored (10, 15) are then short windows, not steady
steady:
  ratio_split: 3.0
  min_travel_root: 2.0
  min_travel_d50: 15.0
  min_start_root: 2.5
  alpha: 0.05
  trend_tol: 0.05
# the chamber and velocity sensitivity is the chamber study (docs/reproduction/chamber/):
# one chamber and one velocity here, the sweep's own 6.8 run
sensitivity:
  ratio: 6.8
  chamber_per_root: [20]
  velocities: [1.0]
triaxial:
  chamber_per_d50: 12
  periodic_grains: 8000
analysis:
  force_ratios: [0.03, 6.8]
  # stored_report's pile-line angle: the periodic cell of these grains at porosity 0.41
  # (`snakemake -j2 triaxial_sizes`, committed)
  stored_triaxial: docs/reproduction/triaxial_sizes/tests/periodic_n8000_p0.41_s0.h5
  # stored_report's Fig. 7 and <F_tip>/<F_particles>: the profile's plain packing of the same
  # grains (`snakemake -j2 results/packings/plain_c12.h5 --configfile config/converged.yaml`,
  # committed with its log)
  stored_packing: docs/reproduction/converged/packing/plain_c12.h5
  # stored_report's twin pairs: rigid-wall runs (penetration.walls: fixed) on the packings of
  # stored runs, each compared with its side-wall twin record by record (analysis/bracket.py)
  stored_bracket: docs/reproduction/converged/bracket
  # stored_report's width series (analysis/width.py; docs/reproduction/widths/): the
  # profile's slab at 6.8, its far field capped at 6 D50, 20 and 40 D_root, side walls; one
  # folder a compaction protocol (the profile's friction rounds; grown at 3.31 deg).
  # Measured: at equal soil ahead of the tip (0.380 / 0.381) 40 D_root is +15.7 % above
  # 20 D_root (19.65 against 16.99 MPa): 20 D_root is not converged at 6.8 (README,
  # "Beyond the paper's chamber"). tip/p039: judged at the tip with the paper's 0.39
  # (compaction.porosity_at: tip; soil 0.387 / 0.388 within 1 D_root at both widths): 40
  # D_root +5.2 % above 20 D_root (15.38 against 14.62 MPa, one packing each); seed 0 at 40
  # D_root climbs on to 18.1 MPa at 5 D_root (not steady; session 31): no verdict
  # tip/p039/tall: 20 and 40 D_root in the tall slab, 7 D_root of travel (session 34), the
  # long7 rule's width pair: 40 D_root +5.8 % above 20 D_root (tests/test_steady_state.py)
  stored_widths: [docs/reproduction/widths/rounds, docs/reproduction/widths/low_friction,
                  docs/reproduction/widths/tip/p039, docs/reproduction/widths/tip/p039/tall]
  # the rigid twins and the width series above but the tall one were made and stopped under
  # the rule of sessions 30-41 (MSER from the first record, 3.3-5 D_root of travel), so under
  # the long7 rule they are short windows: each folder judged by the rule it was made under,
  # the report saying so (its windows may hold the start-up rise's tail, 2-3 % low at 6.8)
  stored_steady:
    docs/reproduction/converged/bracket: {min_start_root: 0.0}
    docs/reproduction/widths/rounds: {min_start_root: 0.0}
    docs/reproduction/widths/low_friction: {min_start_root: 0.0}
    docs/reproduction/widths/tip/p039: {min_start_root: 0.0}
  chamber_study: ["docs/reproduction/chamber/analysis_ratio~6.8.h5",
                  "docs/reproduction/chamber/analysis_ratio~0.1.h5"]
speed_vs_error:
  in_main: false
  ratios: [0.1, 6.8]
  chain_min_ratio: 1.0
  reference: {safety: 0.25, velocity: 0.5, density_scale: 1.0, representation: analytic}
  levers:
    safety: [0.8]
  refinement: {per_root: 1.0, per_d50: 3.0, factor: 1.5, max_scale: 3.0, layers: 4}
  active_zone: {per_root: 1.5, per_d50: 4.0, freeze_fraction: 0.01, wake_fraction: 0.03, every: 50}
