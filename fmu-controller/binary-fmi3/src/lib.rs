//! The binary of SuspensionController-fmi3.fmu: every fmi3* function for [`fmu_controller::SuspensionController`], nothing else.

fmi_export::export_fmu3!(fmu_controller::SuspensionController);
