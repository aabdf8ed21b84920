"""Copy one point's produced pieces into sweep.stored_runs (``SweepPlan.point_pieces``) without
ever replacing a committed piece by a different one.

A packing's compaction log and benchmark belong to every run on that packing (growth and push
of one seed): when a run was made on a recompaction of the seed (another machine, another
day: the compaction is chaotic, so the packing is not bit-identical), its compaction pieces
differ from the stored ones, and copying them would silently rewrite the record of the run
already stored. So a stored piece that exists and differs from the produced one is a
conflict: nothing is copied, and the conflict names both files (store the new compaction
under another name, or pass ``replace`` when the new run does replace the old one). The
point's table (results/points/r<ratio>.md) is derived from the runs and always rewritten.
"""

import filecmp
import os
import shutil


class StoreConflict(ValueError):
    """A stored piece exists and differs from the produced one."""


def plan_copies(groups, replace=False):
    """The (produced, stored) pairs to copy and the notes to print, from point_pieces' groups
    (the first group is the point's table). A group whose first file was not produced is
    skipped (already stored, or not run yet); a group with part of its pieces missing is an
    error (a run is stored with its benchmark and logs or not at all); a stored piece that
    differs from the produced one raises StoreConflict unless ``replace``. Nothing is copied
    here, so a conflict anywhere leaves the stored folder as it was."""
    copies, notes, conflicts = [], [], []
    for i, group in enumerate(groups):
        src, dst = group[0]
        if not os.path.exists(src):
            notes.append(f"{src} " + (f"already stored ({dst})" if os.path.exists(dst)
                                      else "not produced yet, not stored"))
            continue
        missing = [a for a, _ in group if not os.path.exists(a)]
        if missing:
            raise FileNotFoundError(f"{src} has no {missing}: not stored")
        for a, b in group:
            if i > 0 and not replace and os.path.exists(b) and \
                    not filecmp.cmp(a, b, shallow=False):
                conflicts.append(f"{b} differs from {a}")
            elif not (os.path.exists(b) and filecmp.cmp(a, b, shallow=False)):
                copies.append((a, b))
    if conflicts:
        raise StoreConflict(
            "a stored piece would be replaced by a different one (a run on a recompaction of "
            "its packing?): " + "; ".join(conflicts) + ". Nothing stored: store the new "
            "piece under another name, or pass --replace if the new run replaces the old")
    return copies, notes


def copy_pieces(copies):
    """Copy each (produced, stored) pair, its folder made; returns the lines to print."""
    lines = []
    for a, b in copies:
        os.makedirs(os.path.dirname(b) or ".", exist_ok=True)
        shutil.copy2(a, b)
        lines.append(f"{a} -> {b}")
    return lines
