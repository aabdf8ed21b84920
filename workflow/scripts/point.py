"""Snakemake script: one sweep point's run files -> a markdown table (results/points/).

Expects: input.runs (the point's run files, every seed, growth and push), output[0] (the
table), params.steady (the steady-state thresholds), log[0].
"""

from rootsweep.analysis.runs import point_markdown
from rootsweep.analysis.steady_state import SteadyRule
from rootsweep.workflow import as_list, logged, named

sm = snakemake  # noqa: F821 (injected by Snakemake)
with logged(sm) as log:
    text = point_markdown(as_list(named(sm.input, "runs")),
                          SteadyRule.from_config(named(sm.params, "steady", {})))
    with open(sm.output[0] + ".tmp", "w") as f:
        f.write(text)
    import os
    os.replace(sm.output[0] + ".tmp", sm.output[0])
    log.info("%s\n%s", sm.output[0], text)
