#pragma once
// The estimators a scenario can name, their parameters, and the one factory.
//   paper          PaperEstimator (paper_estimator.hpp)
//   mahony6        MahonyEstimator, no magnetometer
//   mahony9_raw    MahonyEstimator, raw magnetometer
//   madgwick6      MadgwickEstimator, no magnetometer
//   madgwick9_raw  MadgwickEstimator, raw magnetometer
//   mahony9_ellipsoid    MahonyEstimator, magnetometer through a fixed calibration (the ellipsoid fit)
//   madgwick9_ellipsoid  MadgwickEstimator, the same
// A new type is one enum value, one row in estimatorTypes(), one case in visitParams() and
// makeEstimator().

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "imubench/estimator/estimator.hpp"
#include "imubench/estimator/madgwick.hpp"
#include "imubench/estimator/mahony.hpp"
#include "imubench/estimator/paper_estimator.hpp"

namespace imubench {

enum class EstimatorType {
  kPaper,
  kMahony6,
  kMahony9Raw,
  kMadgwick6,
  kMadgwick9Raw,
  kMahony9Ellipsoid,
  kMadgwick9Ellipsoid,
};

/// Every type with its scenario name, in a fixed order.
const std::vector<std::pair<const char*, EstimatorType>>& estimatorTypes();

/// The scenario name of a type ("paper", "mahony6", ...).
const char* estimatorTypeName(EstimatorType type);

/// The type with that name, or nullopt.
std::optional<EstimatorType> estimatorTypeFromName(std::string_view name);

/// True if the type reads the magnetometer (and so can observe heading).
bool usesMagnetometer(EstimatorType type);

/// True if the type reads the magnetometer through EstimatorSpec::mag_calibration.
bool usesFixedCalibration(EstimatorType type);

/// One estimator of a scenario: a display name (CSV file names), its type and its parameters.
struct EstimatorSpec {
  std::string name;                         ///< unique within a scenario, [A-Za-z0-9_-]+
  EstimatorType type = EstimatorType::kPaper;
  PaperEstimatorParams paper;               ///< used when type == kPaper
  MahonyParams mahony;                      ///< used by mahony6 / mahony9_raw / mahony9_ellipsoid
  MadgwickParams madgwick;                  ///< used by madgwick6 / madgwick9_raw / madgwick9_ellipsoid
  /// Used by mahony9_ellipsoid / madgwick9_ellipsoid. Not a scenario parameter (visitParams()
  /// skips it): the app fills it from the ellipsoid fit on the hand-held window before the run.
  FixedMagCalibration mag_calibration;

  /// Visit the parameters of the selected type only (flat: their fields are this spec's keys).
  template <class V>
  void visitParams(V& v) {
    switch (type) {
      case EstimatorType::kPaper: paper.visit(v); return;
      case EstimatorType::kMahony6:
      case EstimatorType::kMahony9Raw:
      case EstimatorType::kMahony9Ellipsoid: mahony.visit(v); return;
      case EstimatorType::kMadgwick6:
      case EstimatorType::kMadgwick9Raw:
      case EstimatorType::kMadgwick9Ellipsoid: madgwick.visit(v); return;
    }
  }

  void validate(const std::string& path, std::vector<std::string>& errors) const;
};

/// The estimator a spec describes (allocates once, here; never per step).
std::unique_ptr<Estimator> makeEstimator(const EstimatorSpec& spec);

}  // namespace imubench
