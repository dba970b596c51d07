#include "imubench/estimator/registry.hpp"

#include <algorithm>
#include <cctype>

namespace imubench {

const std::vector<std::pair<const char*, EstimatorType>>& estimatorTypes() {
  static const std::vector<std::pair<const char*, EstimatorType>> kTypes = {
      {"paper", EstimatorType::kPaper},
      {"mahony6", EstimatorType::kMahony6},
      {"mahony9_raw", EstimatorType::kMahony9Raw},
      {"madgwick6", EstimatorType::kMadgwick6},
      {"madgwick9_raw", EstimatorType::kMadgwick9Raw},
      {"mahony9_ellipsoid", EstimatorType::kMahony9Ellipsoid},
      {"madgwick9_ellipsoid", EstimatorType::kMadgwick9Ellipsoid},
  };
  return kTypes;
}

const char* estimatorTypeName(EstimatorType type) {
  for (const auto& [name, t] : estimatorTypes()) {
    if (t == type) return name;
  }
  return "unknown";
}

std::optional<EstimatorType> estimatorTypeFromName(std::string_view name) {
  for (const auto& [n, t] : estimatorTypes()) {
    if (name == n) return t;
  }
  return std::nullopt;
}

bool usesMagnetometer(EstimatorType type) {
  return type != EstimatorType::kMahony6 && type != EstimatorType::kMadgwick6;
}

bool usesFixedCalibration(EstimatorType type) {
  return type == EstimatorType::kMahony9Ellipsoid || type == EstimatorType::kMadgwick9Ellipsoid;
}

void EstimatorSpec::validate(const std::string& path, std::vector<std::string>& errors) const {
  const bool name_ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
  if (!name_ok) {
    errors.push_back(path + ".name = \"" + name + "\": must be non-empty, letters, digits, _ or -");
  }
  if (type == EstimatorType::kPaper) paper.validate(path, errors);
}

std::unique_ptr<Estimator> makeEstimator(const EstimatorSpec& spec) {
  switch (spec.type) {
    case EstimatorType::kPaper: return std::make_unique<PaperEstimator>(spec.paper);
    case EstimatorType::kMahony6: return std::make_unique<MahonyEstimator>(spec.mahony, MagInput::kNone);
    case EstimatorType::kMahony9Raw: return std::make_unique<MahonyEstimator>(spec.mahony, MagInput::kRaw);
    case EstimatorType::kMadgwick6:
      return std::make_unique<MadgwickEstimator>(spec.madgwick, MagInput::kNone);
    case EstimatorType::kMadgwick9Raw:
      return std::make_unique<MadgwickEstimator>(spec.madgwick, MagInput::kRaw);
    case EstimatorType::kMahony9Ellipsoid:
      return std::make_unique<MahonyEstimator>(spec.mahony, MagInput::kEllipsoid, spec.mag_calibration);
    case EstimatorType::kMadgwick9Ellipsoid:
      return std::make_unique<MadgwickEstimator>(spec.madgwick, MagInput::kEllipsoid, spec.mag_calibration);
  }
  return nullptr;
}

}  // namespace imubench
