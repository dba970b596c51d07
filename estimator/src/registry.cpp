#include "imubench/estimator/registry.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <type_traits>
#include <utility>

namespace imubench {
namespace {

template <std::size_t... I>
constexpr auto typeNames(std::index_sequence<I...>) {
  return std::array<std::string_view, sizeof...(I)>{std::variant_alternative_t<I, EstimatorType>::kType...};
}

template <std::size_t... I>
std::optional<EstimatorType> typeFromName(std::string_view name, std::index_sequence<I...>) {
  std::optional<EstimatorType> out;
  // the fold stops at the first match; its value is out's
  static_cast<void>(((name == std::variant_alternative_t<I, EstimatorType>::kType
                          ? (out.emplace(std::in_place_index<I>), true)
                          : false) ||
                     ...));
  return out;
}

/// &t.mag_calibration of the selected alternative, or nullptr (const follows the variant's).
template <class Variant>
auto calibrationOf(Variant& type) {
  using Result = std::conditional_t<std::is_const_v<Variant>, const FixedMagCalibration*, FixedMagCalibration*>;
  return std::visit(
      [](auto& t) -> Result {
        if constexpr (requires { t.mag_calibration; }) {
          return &t.mag_calibration;
        } else {
          return nullptr;
        }
      },
      type);
}

constexpr auto kIndices = std::make_index_sequence<std::variant_size_v<EstimatorType>>{};

/// Walks a type's params with key paths and calls f(key, field, member) on each environment field.
template <class F>
struct EnvironmentFieldVisitor {
  F& f;
  std::string prefix;

  template <class T>
  void value(const Field& field, T& member) {
    if constexpr (std::is_same_v<T, double>) {
      if (field.environment != EnvironmentValue::kNone) f(prefix + field.key, field, member);
    }
  }
  template <class E>
  void choice(const Choice<E>&, E&) {}
  template <class P>
  void group(const char* key, P& sub) {
    EnvironmentFieldVisitor nested{f, prefix + key + "."};
    sub.visit(nested);
  }
};

template <class F>
void forEachEnvironmentField(EstimatorSpec& spec, F f) {
  EnvironmentFieldVisitor<F> visitor{f, ""};
  spec.visitParams(visitor);
}

}  // namespace

std::span<const std::string_view> estimatorTypeNames() {
  static constexpr auto kNames = typeNames(kIndices);
  return kNames;
}

std::optional<EstimatorType> estimatorTypeFromName(std::string_view name) { return typeFromName(name, kIndices); }

const char* EstimatorSpec::typeName() const {
  return std::visit([](const auto& t) { return t.kType; }, type);
}

bool EstimatorSpec::usesMagnetometer() const {
  return std::visit([](const auto& t) { return t.kUsesMagnetometer; }, type);
}

FixedMagCalibration* EstimatorSpec::fixedCalibration() { return calibrationOf(type); }

const FixedMagCalibration* EstimatorSpec::fixedCalibration() const { return calibrationOf(type); }

void EstimatorSpec::applyEnvironment(const KnownEnvironment& env) {
  forEachEnvironmentField(*this, [&](const std::string& key, const Field& field, double& member) {
    if (std::find(environment_keys_set.begin(), environment_keys_set.end(), key) == environment_keys_set.end()) {
      member = env.value(field.environment);
    }
  });
}

std::vector<EnvironmentParam> EstimatorSpec::environmentParams() const {
  std::vector<EnvironmentParam> out;
  EstimatorSpec copy = *this;  // visitParams() is non-const
  forEachEnvironmentField(copy, [&](const std::string& key, const Field& field, double& member) {
    out.push_back({key, field, member});
  });
  return out;
}

void EstimatorSpec::validate(const std::string& path, std::vector<std::string>& errors) const {
  const bool name_ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
  if (!name_ok) {
    errors.push_back(path + ".name = \"" + name + "\": must be non-empty, letters, digits, _ or -");
  }
  std::visit(
      [&](const auto& t) {
        if constexpr (requires { t.params.validate(path, errors); }) t.params.validate(path, errors);
      },
      type);
}

std::unique_ptr<Estimator> makeEstimator(const EstimatorSpec& spec) {
  return std::visit([](const auto& t) { return t.make(); }, spec.type);
}

}  // namespace imubench
