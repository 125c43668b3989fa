"""fmpy's simulate_fmu on one FMU, written as fmpy writes a result CSV.

usage: reference_fmpy.py FMU STOP_TIME OUTPUT_INTERVAL OUT.csv [INPUT.csv]

The grid is given, so qcar simulate can run the same one; the rest is fmpy's defaults
(Co-Simulation, every output recorded, inputs from INPUT.csv as fmpy reads them).
"""
import sys

from fmpy import simulate_fmu
from fmpy.util import read_csv, write_csv


def main():
    fmu, stop, interval, out = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
    signals = read_csv(sys.argv[5]) if len(sys.argv) > 5 else None
    result = simulate_fmu(fmu, stop_time=stop, output_interval=interval, input=signals,
                          fmi_type='CoSimulation')
    write_csv(out, result)
    print('{"rows": %d}' % len(result))


if __name__ == "__main__":
    main()
