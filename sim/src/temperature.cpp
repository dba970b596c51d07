#include "imubench/sim/temperature.hpp"

#include <cmath>

#include "imubench/sim/sensor_error_terms.hpp"

namespace imubench::sim {

double temperatureAt(const TemperatureParams& p, double t_since_start_s) {
  return p.end_degC + (p.start_degC - p.end_degC) * std::exp(-t_since_start_s / p.time_constant_s);
}

void addTemperatureBias(Eigen::Vector3d& bias, const Eigen::Vector3d& coeff_per_degC, double temperature_degC,
                        double reference_degC) {
  if (isAllZero(coeff_per_degC)) return;
  bias += coeff_per_degC * (temperature_degC - reference_degC);
}

Eigen::Matrix3d scaleMisalignmentAt(const Eigen::Matrix3d& M, const Eigen::Vector3d& coeff_per_degC,
                                    double temperature_degC, double reference_degC) {
  if (isAllZero(coeff_per_degC)) return M;
  Eigen::Matrix3d M_T = M;
  M_T.diagonal() += coeff_per_degC * (temperature_degC - reference_degC);
  return M_T;
}

}  // namespace imubench::sim
