#pragma once
// The report's attitude, trust, bias and disturbance figures (the calibration figures are in
// calibration_figures.hpp):
//   heading_deviation.png      heading deviation at stops (the paper's tables 2 and 3)
//   euler_<estimator>.png      Euler angles against truth, one per estimator
//   heading_error.png          signed heading error over time
//   field_norm.png             |h^| of the estimators that calibrate, against M
//   field_direction_error.png  calibrated-field direction error, estimators and the ellipsoid fit
//   trust.png                  xi_a and xi_m
//   gyro_bias.png              gyro-bias estimates against the true bias
//   disturbance.png            heading error and xi_m with the disturbance windows (if any)
// Figures without data (no estimator has the channel) are left out.

#include <vector>

#include "imubench/app/figure_jobs.hpp"
#include "imubench/app/run.hpp"

namespace imubench::app {

void addRunFigures(const Scenario& scenario, const TruthStream& truth, const sim::SensorTruth& sensor_truth,
                   const std::vector<EstimatorResult>& results, const EllipsoidBaseline& ellipsoid,
                   FigureJobs& figures);

}  // namespace imubench::app
