"""Checks the folders `cargo xtask cross-check` wrote, as the FMI cross-check does.

Every model folder is validated by fmpy's cross-check repository rules
(fmpy.cross_check.validate_vendor_repo.validate_test_fmu: file sizes, model description, the
_ref.opt entries, the CSV columns). The folders of this platform are then simulated as fmpy's
cross-check driver simulates them (python -m fmpy.cross_check --simulate: the _in.csv input, the
_ref.opt stop time and step size, the _ref.csv outputs; fmpy picks its own communication step, 8 ms here against the reference's
10 ms, as another importer would) and the result is scored against
_ref.csv with fmpy's two cross-check validations: the repository rules'
(fmpy.cross_check.validate_result: a problem if more than 10 % of a signal's samples leave the
band around the reference) and the cross-check driver's score (fmpy.util.validate_result: the
largest fraction of a signal's samples outside the band, 0 = all inside).

Usage: cross_check_fmpy.py OUT_DIR PLATFORM; prints one JSON object, keyed by model folder.
"""

import json
import os
import sys

import fmpy
from fmpy.cross_check import validate_result as repository_rules
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu
from fmpy.util import read_csv, read_ref_opt_file
from fmpy.util import validate_result as driver_score


def model_folders(out_dir):
    """fmus/<fmi version>/<type>/<platform>/<tool>/<version>/<model>."""
    root = os.path.join(out_dir, "fmus")
    for current, dirs, files in os.walk(root):
        depth = os.path.relpath(current, root).count(os.sep)
        if depth == 5:
            yield current


def simulate(model_dir):
    """What fmpy's cross-check driver does for one folder."""
    name = os.path.basename(model_dir)
    opts = read_ref_opt_file(os.path.join(model_dir, name + "_ref.opt"))
    reference = read_csv(os.path.join(model_dir, name + "_ref.csv"))
    in_path = os.path.join(model_dir, name + "_in.csv")
    result = fmpy.simulate_fmu(
        filename=os.path.join(model_dir, name + ".fmu"),
        validate=False,
        step_size=opts["StepSize"],
        stop_time=opts["StopTime"],
        input=read_csv(in_path) if os.path.isfile(in_path) else None,
        output=reference.dtype.names[1:],
    )
    problem = repository_rules(
        result=result, reference=reference, t_start=opts["StartTime"], t_stop=opts["StopTime"]
    )
    outside = float(driver_score(result=result, reference=reference))
    return {
        "band_problem": problem,
        "outside_band": outside,
        "rows": int(result.size),
        "stop_time": float(result["time"][-1]),
    }


def main():
    out_dir, platform = sys.argv[1], sys.argv[2]
    report = {}
    for folder in model_folders(out_dir):
        entry = {"problems": validate_test_fmu(folder)}
        if os.sep + platform + os.sep in folder:
            entry.update(simulate(folder))
        report[os.path.relpath(folder, out_dir)] = entry
    print(json.dumps(report))


if __name__ == "__main__":
    main()
