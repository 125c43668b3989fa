//! The binary of RoadEstimator.fmu: every fmi2* function for [`fmu_estimator::RoadEstimator`], nothing else.

fmi_export::export_fmu!(fmu_estimator::RoadEstimator);
