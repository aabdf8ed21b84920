"""Figures of the paper, one function per figure, drawn from stored results only.

Each function reads HDF5 files (the sweep file ``analysis/sweep.h5``, run files, the packing
file), never runs a simulation, writes ``<out>.png`` and ``<out>.pdf`` (``out`` is the PNG
path; the PDF goes beside it) and returns the two paths. Missing optional data (no push
run, no sensitivity runs, ...) leaves that curve out and says so on the panel.

    fig5_sensitivity(sweep_path, out)          Fig. 5: force vs D_chamber/D_root; vs velocity
    fig6_force_pressure(sweep_path, out)       Fig. 6: force and pressure vs D_root/D50
    fig7_contact_forces(packing_path, out, sweep_path=None)   Fig. 7: contact-force PDF
    fig8_growth_vs_push(run_paths, out, ratios=(0.1, 6.8), sweep_path=None)   Fig. 8
    fig_speed(sweep_path, out)                 wall time and particle-steps/s of the runs
    fig_triaxial(triaxial_paths, out)          stress ratio, volumetric strain vs axial strain
    fig_triaxial_sizes(sizes_path, out)        friction angles against sample size
    make_all(sweep_path, run_paths, packing_path, out_dir, triaxial_paths=())   all of them
"""

from .fig5 import fig5_sensitivity
from .fig6 import fig6_force_pressure
from .fig7 import fig7_contact_forces
from .fig8 import fig8_growth_vs_push
from .speed import fig_speed
from .triaxial import fig_triaxial, fig_triaxial_sizes

#: standard file names (docs/architecture.md, "The result store") of each figure function
FIGURE_NAMES = {
    "fig5": "fig5_sensitivity.png",
    "fig6": "fig6_force_pressure.png",
    "fig7": "fig7_contact_pdf.png",
    "fig8": "fig8_growth_vs_push.png",
    "speed": "fig_speed.png",
    "triaxial": "fig_triaxial.png",
}


def make_all(sweep_path, run_paths, packing_path, out_dir, triaxial_paths=()):
    """Every figure under out_dir with its standard name; returns {key: (png, pdf)}.
    packing_path may be None (Fig. 7 is then skipped); without triaxial_paths the triaxial
    figure says so on its panel."""
    from pathlib import Path
    out_dir = Path(out_dir)
    made = {
        "fig5": fig5_sensitivity(sweep_path, out_dir / FIGURE_NAMES["fig5"]),
        "fig6": fig6_force_pressure(sweep_path, out_dir / FIGURE_NAMES["fig6"]),
        "fig8": fig8_growth_vs_push(run_paths, out_dir / FIGURE_NAMES["fig8"],
                                    sweep_path=sweep_path),
        "speed": fig_speed(sweep_path, out_dir / FIGURE_NAMES["speed"]),
        "triaxial": fig_triaxial(list(triaxial_paths), out_dir / FIGURE_NAMES["triaxial"]),
    }
    if packing_path is not None:
        made["fig7"] = fig7_contact_forces(packing_path, out_dir / FIGURE_NAMES["fig7"],
                                           sweep_path)
    return made


__all__ = ["fig5_sensitivity", "fig6_force_pressure", "fig7_contact_forces",
           "fig8_growth_vs_push", "fig_speed", "fig_triaxial", "fig_triaxial_sizes", "make_all",
           "FIGURE_NAMES"]
