"""fmpy's simulate_fmu on one FMU, written as fmpy writes a result CSV.

usage: reference_fmpy.py FMU STOP_TIME OUTPUT_INTERVAL OUT.csv [INPUT.csv] [--use-event-mode]

The grid is given, so qcar simulate can run the same one; the rest is fmpy's defaults
(Co-Simulation, every output recorded, inputs from INPUT.csv as fmpy reads them).
With --use-event-mode (FMI 3), fmpy handles events in Event Mode and samples a communication
point twice when an event was handled there, before and after; only the row after is kept, the
one qcar records.
"""
import sys

import numpy as np
from fmpy import simulate_fmu
from fmpy.util import read_csv, write_csv


def main():
    args = [a for a in sys.argv[1:] if a != '--use-event-mode']
    event_mode = len(args) < len(sys.argv) - 1
    fmu, stop, interval, out = args[0], float(args[1]), float(args[2]), args[3]
    signals = read_csv(args[4]) if len(args) > 4 else None
    options = {'use_event_mode': True} if event_mode else {}
    result = simulate_fmu(fmu, stop_time=stop, output_interval=interval, input=signals,
                          fmi_type='CoSimulation', **options)
    if event_mode and len(result) > 1:
        time = result['time']
        last_of_each = np.append(time[1:] != time[:-1], True)
        result = result[last_of_each]
    write_csv(out, result)
    print('{"rows": %d}' % len(result))


if __name__ == "__main__":
    main()
