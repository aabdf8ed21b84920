"""A profile as a table of runs, nothing simulated: ``plan.sweep`` (the main workflow's
sweep, sensitivity, triaxial and speed-against-error runs: ``SweepPlan``) and
``plan.chamber`` (the chamber study's packings and runs). workflow/rules/common.smk binds
their names for the rules."""

from .chamber import (COMPACTIONS, UNITS, other_comp, packing_path, parse_rref, parse_top,
                      refusal, rref_token, run_path, series_comp, series_rref, study_runs,
                      study_sample, tag, top_token, vertical_cases, ensemble_cases)
from .sweep import (LEVER_TOKEN, STEP_KIND, STEP_TOKEN, SweepPlan, sector_for,
                    tip_depth_for)

__all__ = ["COMPACTIONS", "UNITS", "other_comp", "packing_path", "parse_rref", "parse_top",
           "refusal", "rref_token", "run_path", "series_comp", "series_rref", "study_runs",
           "study_sample", "tag", "top_token", "vertical_cases", "ensemble_cases", "LEVER_TOKEN", "STEP_KIND",
           "STEP_TOKEN", "SweepPlan", "sector_for", "tip_depth_for"]
