"""fmpy validates an FMI 3.0 FMU of ours and simulates it beside its FMI 2.0 twin.

usage: fmi3_export.py FMI2.fmu FMI3.fmu STOP STEP [NAME=VALUE ...] [NAME@TIME=VALUE ...]

NAME=VALUE is a start value (parameters, inputs); NAME@TIME=VALUE steps the Real input NAME to
VALUE at TIME s (it is 0 before its first step, or its start value). Both FMUs are run with
fmpy.simulate_fmu on the same grid with the same inputs and every output recorded.

Prints one JSON object: the problems fmpy's validate_fmu finds in the FMI 3 FMU, its
fmiVersion, the number of rows and the output names of each run, and every output sample whose
bits differ between the two runs (at most the first ten), and the range of each output of the
FMI 3 run (so a caller can see the run did something).
"""
import json
import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu


def parse(argv):
    starts, steps = {}, {}
    for arg in argv:
        name, value = arg.split("=", 1)
        if "@" in name:
            name, at = name.split("@", 1)
            steps.setdefault(name, []).append((float(at), float(value)))
        else:
            starts[name] = value
    return starts, steps


def typed(md, starts):
    """Start values in the Python type of each variable."""
    kinds = {v.name: v.type for v in md.modelVariables}
    out = {}
    for name, text in starts.items():
        kind = kinds[name]
        if kind in ("Real", "Float64", "Float32"):
            out[name] = float(text)
        elif kind == "Boolean":
            out[name] = text.lower() in ("1", "true")
        elif kind == "String":
            out[name] = text
        else:
            out[name] = int(text)
    return out


def input_table(steps, stop):
    """Piecewise-constant signals as fmpy's input table: each step is a repeated time."""
    if not steps:
        return None
    times = sorted({0.0, stop} | {at for signal in steps.values() for at, _ in signal})
    rows = []
    for t in times:
        before = [value_at(steps[name], t, before=True) for name in steps]
        after = [value_at(steps[name], t, before=False) for name in steps]
        if before != after:
            rows.append((t, *before))
        rows.append((t, *after))
    dtype = [("time", np.float64)] + [(name, np.float64) for name in steps]
    return np.array(rows, dtype=dtype)


def value_at(signal, t, before):
    value = 0.0
    for at, v in sorted(signal):
        if at < t or (at == t and not before):
            value = v
    return value


def run(fmu, stop, step, starts, inputs):
    md = read_model_description(fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    result = simulate_fmu(fmu, stop_time=stop, step_size=step, output_interval=step,
                          start_values=typed(md, starts), input=inputs, output=outputs,
                          fmi_type="CoSimulation")
    return md, outputs, result


def bits(column):
    if column.dtype == np.float64:
        return column.view(np.uint64)
    return column.astype(np.int64)


def main(argv):
    fmu2, fmu3, stop, step = argv[0], argv[1], float(argv[2]), float(argv[3])
    starts, steps = parse(argv[4:])
    inputs = input_table(steps, stop)
    problems = validate_fmu(fmu3)
    md2, names2, r2 = run(fmu2, stop, step, starts, inputs)
    md3, names3, r3 = run(fmu3, stop, step, starts, inputs)
    differences = []
    if names2 == names3 and len(r2) == len(r3):
        for name in ["time"] + names2:
            a, b = bits(r2[name]), bits(r3[name])
            for row in np.nonzero(a != b)[0][:10]:
                differences.append({"name": name, "row": int(row), "fmi2": float(r2[name][row]),
                                    "fmi3": float(r3[name][row])})
    print(json.dumps({
        "problems": problems,
        "fmi_version": md3.fmiVersion,
        "rows": [len(r2), len(r3)],
        "outputs": [names2, names3],
        "differences": differences[:10],
        "ranges": {name: [float(np.min(r3[name])), float(np.max(r3[name]))] for name in names3},
    }))


if __name__ == "__main__":
    main(sys.argv[1:])
