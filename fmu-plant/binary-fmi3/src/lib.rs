//! The binary of QuarterCar-fmi3.fmu: every fmi3* function for [`fmu_plant::QuarterCar`], nothing else.

fmi_export::export_fmu3!(fmu_plant::QuarterCar);
