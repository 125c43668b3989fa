"""fmpy's FMI 3 Co-Simulation importer (FMU3Slave) driven step by step with the step lengths
qcar passes: every fmi3DoStep of length exactly STEP from t_n = start + n*STEP.

usage: fmpy_fixed_steps.py FMU STOP_TIME STEP OUT.csv

fmpy's simulate_fmu passes t_(n+1) - t_n instead, which differs from STEP in the last bits;
an FMU with a fixed internal step (Roberts) can then take one more tiny internal step and
differ by far more than rounding. This script removes that difference so the importers, not
the step policies, are compared. Float64 outputs only (what such FMUs have).
"""
import sys

from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave


def main():
    fmu, stop, step, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
    md = read_model_description(fmu)
    slave = FMU3Slave(guid=md.guid, unzipDirectory=extract(fmu),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName='fmpy')
    slave.instantiate()
    experiment = md.defaultExperiment
    start = float(experiment.startTime or 0) if experiment else 0.0
    slave.enterInitializationMode(startTime=start, stopTime=stop)
    slave.exitInitializationMode()
    outputs = [v for v in md.modelVariables if v.causality == 'output' and v.type == 'Float64']
    refs = [v.valueReference for v in outputs]
    steps = round((stop - start) / step)
    with open(out, 'w') as f:
        f.write(','.join(['"time"'] + ['"%s"' % v.name for v in outputs]) + '\n')
        def row(time):
            f.write(','.join(repr(x) for x in [time] + list(slave.getFloat64(refs))) + '\n')
        row(start)
        for n in range(steps):
            slave.doStep(currentCommunicationPoint=start + n * step, communicationStepSize=step)
            row(start + (n + 1) * step)
    slave.terminate()
    slave.freeInstance()
    print('{"rows": %d}' % (steps + 1))


if __name__ == "__main__":
    main()
