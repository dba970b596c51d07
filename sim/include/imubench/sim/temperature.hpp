#pragma once
// Temperature of the sensor module over a run and its effect on the gyro and accelerometer.
//
//   profile   T(t) = T_end + (T_start - T_end) e^(-(t - t_0) / tau)     (an exponential warm-up,
//             t_0 the first sample; T_start = T_end is a constant temperature)
//   bias      b_T,k = c_b (T_k - T_ref)             per axis, added to the sensor's bias
//   scale     M_k = M + diag(c_s (T_k - T_ref))     per axis, the scale part of (I + M)
// c_b = 0 and c_s = 0 are off: nothing is applied, the bits of a run are unchanged. At the
// defaults (25 degC throughout, reference 25 degC) the coefficients have no effect either.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"

namespace imubench::sim {

struct TemperatureParams {
  /// temperature at the first sample (degC)
  double start_degC = 25.0;
  /// temperature the module settles to (degC)
  double end_degC = 25.0;
  /// time constant tau of the exponential approach from start to end (s)
  double time_constant_s = 600.0;
  /// reference temperature T_ref at which the temperature terms are zero (degC)
  double reference_degC = 25.0;

  template <class V>
  void visit(V& v) {
    v.value({"start_degC", "degC", 1.0, Range::any(), "module temperature at the first sample"},
            start_degC);
    v.value({"end_degC", "degC", 1.0, Range::any(),
             "temperature the module settles to (exponential warm-up from start_degC)"},
            end_degC);
    v.value({"time_constant_s", "s", 1.0, Range::above(0),
             "time constant of the warm-up from start_degC to end_degC"},
            time_constant_s);
    v.value({"reference_degC", "degC", 1.0, Range::any(),
             "temperature at which the temperature bias and scale terms are zero"},
            reference_degC);
  }
};

/// T(t) (degC) at time t_since_start_s after the first sample.
double temperatureAt(const TemperatureParams& p, double t_since_start_s);

/// Adds coeff (T - T_ref) to bias (unit of bias per degC, per axis); coeff = 0: untouched.
void addTemperatureBias(Eigen::Vector3d& bias, const Eigen::Vector3d& coeff_per_degC, double temperature_degC,
                        double reference_degC);

/// M + diag(coeff (T - T_ref)), the scale-misalignment at temperature T (coeff in 1/degC per
/// axis); coeff = 0 returns M.
Eigen::Matrix3d scaleMisalignmentAt(const Eigen::Matrix3d& M, const Eigen::Vector3d& coeff_per_degC,
                                    double temperature_degC, double reference_degC);

}  // namespace imubench::sim
