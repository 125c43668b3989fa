"""Drive an FMI 3.0 FMU through the whole Co-Simulation call sequence with fmpy's FMU3Slave.

usage: fmi3_call_sequence.py FMU STEPS STEP_SIZE [NAME=VALUE ...] [@N:NAME=VALUE ...]
                             [--jacobian UNKNOWN,... KNOWN,...] --watch NAME ...

The arguments and the printed runs are those of call_sequence.py (its FMI 2.0 twin), so a caller
can compare an FMI 3 FMU with the FMI 2 one: the watched outputs after every step of a plain run,
of a run resumed from fmi3GetFMUState/fmi3SetFMUState, of one resumed from a serialized state in
a second instance, and of the run repeated after fmi3Reset. Besides: what fmi3DoStep reported
(any eventHandlingNeeded, terminateSimulation or earlyReturn, and whether lastSuccessfulTime
was always the end of the step), fmi3GetVersion, and with --jacobian the directional
derivatives d UNKNOWN / d KNOWN right after initialisation.
"""
import json
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave


def parse(argv):
    fmu, steps, h = argv[0], int(argv[1]), float(argv[2])
    starts, timed, watch, jacobian, i = {}, {}, [], None, 3
    while i < len(argv):
        if argv[i] == "--watch":
            watch = argv[i + 1:]
            break
        if argv[i] == "--jacobian":
            jacobian = (argv[i + 1].split(","), argv[i + 2].split(","))
            i += 3
            continue
        if argv[i].startswith("@"):
            at, assignment = argv[i][1:].split(":", 1)
            name, value = assignment.split("=", 1)
            timed.setdefault(int(at), []).append((name, value))
        else:
            name, value = argv[i].split("=", 1)
            starts[name] = value
        i += 1
    return fmu, steps, h, starts, timed, watch, jacobian


def setter(slave, var, text):
    if var.type == "Float64":
        slave.setFloat64([var.valueReference], [float(text)])
    elif var.type == "Int32":
        slave.setInt32([var.valueReference], [int(text)])
    elif var.type in ("Int64", "Enumeration"):
        slave.setInt64([var.valueReference], [int(text)])
    elif var.type == "Boolean":
        slave.setBoolean([var.valueReference], [text.lower() in ("1", "true")])
    else:
        slave.setString([var.valueReference], [text])


def getter(slave, var):
    if var.type == "Float64":
        return slave.getFloat64([var.valueReference])[0]
    if var.type == "Int32":
        return slave.getInt32([var.valueReference])[0]
    if var.type in ("Int64", "Enumeration"):
        return slave.getInt64([var.valueReference])[0]
    if var.type == "Boolean":
        return bool(slave.getBoolean([var.valueReference])[0])
    return slave.getString([var.valueReference])[0].decode()


def main():
    fmu, steps, h, starts, timed, watch, jacobian = parse(sys.argv[1:])
    md = read_model_description(fmu)
    by_name = {v.name: v for v in md.modelVariables}
    watched = [by_name[n] for n in watch]
    folder = extract(fmu)
    messages = []
    reports = {"flags": False, "last_time_is_step_end": True}

    def logger(environment, status, category, message):
        messages.append(f"[{category.decode()}] {message.decode()}")

    def new(name):
        slave = FMU3Slave(guid=md.guid, unzipDirectory=folder,
                          modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        slave.instantiate(loggingOn=True, logMessage=logger)
        return slave

    def start(slave):
        for name, text in starts.items():
            setter(slave, by_name[name], text)
        slave.enterInitializationMode(startTime=0.0)
        slave.exitInitializationMode()

    def run(slave, first, last):
        rows = []
        for n in range(first, last):
            for name, text in timed.get(n, []):
                setter(slave, by_name[name], text)
            event, terminate, early, last_time = slave.doStep(
                currentCommunicationPoint=n * h, communicationStepSize=h)
            reports["flags"] |= bool(event or terminate or early)
            reports["last_time_is_step_end"] &= last_time == n * h + h
            rows.append([getter(slave, v) for v in watched])
        return rows

    a = new("a")
    start(a)
    derivatives = {}
    if jacobian:
        for unknown in jacobian[0]:
            for known in jacobian[1]:
                d = a.getDirectionalDerivative([by_name[unknown].valueReference],
                                               [by_name[known].valueReference], [1.0])
                derivatives[f"d{unknown}/d{known}"] = d[0]
    plain = run(a, 0, steps)

    a.reset()
    start(a)
    half = steps // 2
    first_half = run(a, 0, half)
    state = a.getFMUState()
    serialized = a.serializeFMUState(state)
    after_save = run(a, half, steps)
    a.setFMUState(state)
    after_restore = run(a, half, steps)
    a.freeFMUState(state)

    b = new("b")
    start(b)
    restored = b.deserializeFMUState(serialized)
    b.setFMUState(restored)
    after_deserialize = run(b, half, steps)
    b.freeFMUState(restored)

    a.reset()
    start(a)
    after_reset = run(a, 0, steps)

    version = a.getVersion()
    for slave in (a, b):
        slave.terminate()
        slave.freeInstance()
    shutil.rmtree(folder, ignore_errors=True)
    print(json.dumps({
        "plain": plain,
        "resumed": first_half + after_save,
        "restored": first_half + after_restore,
        "deserialized": first_half + after_deserialize,
        "after_reset": after_reset,
        "state_bytes": len(serialized),
        "do_step": reports,
        "version": version,
        "jacobian": derivatives,
        "messages": messages,
    }))


if __name__ == "__main__":
    main()
