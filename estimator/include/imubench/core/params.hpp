#pragma once
// Parameter reflection: every Params struct lists its fields once, in a visit() member, with key,
// unit, valid range and meaning. The YAML reader, the resolved-config writer and the docs all walk
// that one list, so a default, a unit and a range are never written twice.
//
// A Params struct looks like:
//
//   struct GyroParams {
//     double noise_density = 7e-3 * kDegToRad;   ///< white noise density (rad/s/sqrt(Hz))
//     template <class V> void visit(V& v) {
//       v.value({"noise_density_dps_per_rthz", "deg/s/sqrt(Hz)", kRadToDeg, Range::atLeast(0),
//                "gyro white noise density"}, noise_density);
//     }
//   };
//
// Visitors implement (T = double, int, bool, Eigen::Vector3d, Eigen::Matrix3d):
//   void value(const Field&, T& member);                       // scalar, vector or matrix
//   template <class E> void choice(const Choice<E>&, E& member);  // enum from a string
//   template <class P> void group(const char* key, P& sub);      // nested Params (calls sub.visit)
// Cross-field rules that a Range cannot express live in a validate() member:
//   void validate(const std::string& path, std::vector<std::string>& errors) const;

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace imubench {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

/// Valid range of a field, in the units of its YAML key (every element, for vectors/matrices).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< true: lo itself is not allowed
  bool hi_open = false;

  static Range any() { return {}; }
  static Range atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Range above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }

  bool contains(double x) const {
    if (std::isnan(x)) return false;
    if (lo_open ? !(x > lo) : !(x >= lo)) return false;
    if (hi_open ? !(x < hi) : !(x <= hi)) return false;
    return true;
  }
  /// e.g. "> 0", "[0, 1]", ">= 0", "any finite number"
  std::string describe() const;
};

/// One documented field. The struct holds SI units; the YAML value is to_yaml * struct value.
struct Field {
  const char* key;       ///< YAML key, unit-suffixed where the unit is not SI (e.g. "rate_dps")
  const char* unit;      ///< unit of the YAML value, human-readable ("deg/s", "uT", "-")
  double to_yaml = 1.0;  ///< factor: yaml_value = to_yaml * struct_value (e.g. kRadToDeg)
  Range range = {};      ///< valid range of the YAML value
  const char* doc = "";  ///< meaning, one line
};

/// An enum field parsed from one of a fixed set of names.
template <class E>
struct Choice {
  const char* key;
  std::initializer_list<std::pair<const char*, E>> options;
  const char* doc = "";
};

inline std::string Range::describe() const {
  auto num = [](double x) {
    std::string s = std::to_string(x);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "any finite number";
  std::string out;
  if (has_lo && !has_hi) {
    out.append(lo_open ? "> " : ">= ").append(num(lo));
  } else if (!has_lo) {
    out.append(hi_open ? "< " : "<= ").append(num(hi));
  } else {
    out.append(lo_open ? "(" : "[").append(num(lo)).append(", ").append(num(hi));
    out.append(hi_open ? ")" : "]");
  }
  return out;
}

}  // namespace imubench
