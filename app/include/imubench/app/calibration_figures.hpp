#pragma once
// The report's calibration figures, like the paper's figs. 6-8, plus the EKF's observability:
//   calibration_point_clouds.png   fig. 6: raw, ellipsoid-fit and EKF-corrected readings, three
//                                  projections each, with the ideal circle of radius M
//   calibration_sphere_distance.png fig. 7: |h^| - M per sample for the same three data sets
//   calibration_convergence.png    fig. 8: the online |h^| and |h_wv| = |W_end^-1 (m - V_end)| over
//                                  the first seconds of the calibration window, the paper's level and count
//   calibration_observability.png  the direction error next to the EKF's observability diagnostic
// "EKF" is the first estimator with a calibration score (V^ and W^ channels); figures whose data
// are missing (no such estimator, a refused fit) are left out.

#include <vector>

#include "imubench/app/figure_jobs.hpp"
#include "imubench/app/run.hpp"
#include "imubench/app/run_columns.hpp"

namespace imubench::app {

/// columns: with needs.mag (the readings) whenever a result has a calibration score or the fit succeeded.
void addCalibrationFigures(const Scenario& scenario, const RunColumns& columns,
                           const std::vector<EstimatorResult>& results, const EllipsoidBaseline& ellipsoid,
                           FigureJobs& figures);

}  // namespace imubench::app
