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
#include "imubench/app/run_columns.hpp"

namespace imubench::app {

/// columns: with needs.euler (the truth's Euler angles), .gyro_bias (if an estimator estimates it)
/// and .disturbance (if the scenario has disturbances); each result's euler_deg reduced, or its q_WB.
void addRunFigures(const Scenario& scenario, const RunColumns& columns, const std::vector<EstimatorResult>& results,
                   const EllipsoidBaseline& ellipsoid, FigureJobs& figures);

}  // namespace imubench::app
