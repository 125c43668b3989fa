//! The binary of RoadEstimator-fmi3.fmu: every fmi3* function for [`fmu_estimator::RoadEstimator`], nothing else.

fmi_export::export_fmu3!(fmu_estimator::RoadEstimator);
