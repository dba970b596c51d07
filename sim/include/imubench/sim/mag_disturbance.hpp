#pragma once
// Magnetic disturbances: time-windowed, labelled changes of the field the magnetometer sees, on
// top of the Earth field m_W (environment.hpp). Listed in a scenario under `disturbances:`.
//
// Window. Disturbance i acts over [start_s, end_s] with weight w_i(t): 0 outside, a quintic
// smoothstep 0 -> 1 over the first ramp_s, 1, 1 -> 0 over the last ramp_s (ramp_s = 0: steps).
// Label. TruthSample::disturbance is a bitmask: bit i is set when start_s <= t <= end_s of the
// i-th disturbance of the list (closed window, ramps included), so at most 8 disturbances.
//
// Field. The Earth-field modifications act on m_W in list order, each with its weight:
//   magnitude            m' = (1 + w (s - 1)) m                       direction kept
//   inclination          m' = |m| (cos I' u_h, -sin I'), I' = I + w delta   (u_h: unit horizontal
//                        direction of m) a rotation in the vertical plane of m: |m|, u_h kept
//   horizontal_rotation  m' = Rz(w delta) m (positive: counter-clockwise seen from above)
//                        |m| and inclination kept
// and the sources add their fields, in W, at the module's position p_W(t):
//   offset               d = w b_W
//   dipole               d = w mu0/(4 pi) (3 r (mu . r) / |r|^5 - mu / |r|^3), r = p_W - p_dipole_W
// (mu0/(4 pi) = 1e-7 T m/A = 0.1 uT m^3/(A m^2)), so the dipole's field falls with distance as the
// module moves: a running hard disk beside the desk (the paper's section 3.2). The truth field is
//   h_B = R_WB^T m_W (MuJoCo) + R_WB^T (m'_W(t) - m_W + sum of d)
// on the labelled samples; the samples outside every window are left untouched (bit-identical).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"
#include "imubench/sim/environment.hpp"

namespace imubench::sim {

/// At most this many disturbances: one bit each in TruthSample::disturbance.
inline constexpr std::size_t kMaxDisturbances = 8;

/// Closest allowed approach of the module to a dipole (m): the point-dipole field is meaningless
/// inside the 39 x 39 x 8 mm module itself, and diverges as 1 / r^3.
inline constexpr double kMinDipoleDistance_m = 0.02;

/// The time window every disturbance type shares.
struct DisturbanceWindow {
  double start_s = 0.0;  ///< window start (s)
  double end_s = 0.0;    ///< window end (s); must be > start_s
  double ramp_s = 0.0;   ///< smooth rise after start_s and fall before end_s (s); 0 = steps

  template <class V>
  void visitWindow(V& v) {
    v.value(Field{"start_s", "s", 1.0, Range::atLeast(0.0), "start of the window (labelled from here)"}, start_s);
    v.value(Field{"end_s", "s", 1.0, Range::above(0.0), "end of the window (labelled up to here); > start_s"},
            end_s);
    v.value(Field{"ramp_s", "s", 1.0, Range::atLeast(0.0),
                  "smooth rise after start_s and fall before end_s; 0 = steps; at most (end_s - start_s) / 2"},
            ramp_s);
  }

  /// start_s <= t_s <= end_s.
  bool contains(double t_s) const { return t_s >= start_s && t_s <= end_s; }
  /// w(t) in [0, 1] (see the header).
  double weight(double t_s) const;
};

/// A magnetic dipole fixed in W: a magnet, a loudspeaker, a running hard disk.
struct DipoleDisturbance : DisturbanceWindow {
  static constexpr const char* kType = "dipole";
  Eigen::Vector3d position_W_m = Eigen::Vector3d(0.3, 0.0, 0.754);  ///< dipole position in W (m)
  Eigen::Vector3d moment_W_Am2 = Eigen::Vector3d(0.5, 0.0, 0.0);    ///< dipole moment in W (A m^2)

  template <class V>
  void visit(V& v) {
    visitWindow(v);
    v.value(Field{"position_m", "m", 1.0, Range::any(),
                  "dipole position in W (the module rests at (0, 0, 0.754) on the desk)"},
            position_W_m);
    v.value(Field{"moment_Am2", "A m^2", 1.0, Range::any(), "dipole moment in W"}, moment_W_Am2);
  }
};

/// A uniform field added in W.
struct OffsetDisturbance : DisturbanceWindow {
  static constexpr const char* kType = "offset";
  Eigen::Vector3d field_W_uT = Eigen::Vector3d(10.0, 0.0, 0.0);  ///< added field in W (uT)

  template <class V>
  void visit(V& v) {
    visitWindow(v);
    v.value(Field{"field_uT", "uT", 1.0, Range::any(), "uniform field added in W (east, north, up)"}, field_W_uT);
  }
};

/// The Earth field's magnitude scaled, its direction kept.
struct MagnitudeDisturbance : DisturbanceWindow {
  static constexpr const char* kType = "magnitude";
  double scale = 1.2;  ///< factor s on |m_W| (-)

  template <class V>
  void visit(V& v) {
    visitWindow(v);
    v.value(Field{"scale", "-", 1.0, Range{0.0, 10.0, true, false}, "factor on the field's magnitude"}, scale);
  }
};

/// The Earth field turned in its vertical plane: inclination changed, magnitude and horizontal
/// direction kept.
struct InclinationDisturbance : DisturbanceWindow {
  static constexpr const char* kType = "inclination";
  double delta = 10.0 * kDegToRad;  ///< change of the inclination, positive dips further down (rad)

  template <class V>
  void visit(V& v) {
    visitWindow(v);
    v.value(Field{"delta_deg", "deg", kRadToDeg, Range::closed(-180.0, 180.0),
                  "change of the inclination (positive: dips further down); the result must stay in [-90, 90]"},
            delta);
  }
};

/// The Earth field turned about the vertical: magnitude and inclination kept.
struct HorizontalRotationDisturbance : DisturbanceWindow {
  static constexpr const char* kType = "horizontal_rotation";
  double delta = 20.0 * kDegToRad;  ///< rotation about world up, positive counter-clockwise from above (rad)

  template <class V>
  void visit(V& v) {
    visitWindow(v);
    v.value(Field{"delta_deg", "deg", kRadToDeg, Range::closed(-180.0, 180.0),
                  "rotation of the field about world up (positive: counter-clockwise seen from above)"},
            delta);
  }
};

using MagDisturbance = std::variant<DipoleDisturbance, OffsetDisturbance, MagnitudeDisturbance,
                                    InclinationDisturbance, HorizontalRotationDisturbance>;

/// The window of any disturbance.
const DisturbanceWindow& window(const MagDisturbance& d);

/// Its `type` key, e.g. "dipole".
const char* typeName(const MagDisturbance& d);

/// Field of a point dipole of moment mu (A m^2) at offset r_m (m) from it, in uT, in the frame of
/// r and mu. r must be nonzero.
Eigen::Vector3d dipoleField_uT(const Eigen::Vector3d& r_m, const Eigen::Vector3d& moment_Am2);

/// The label of time t_s: bit i set when disturbance i's window contains t_s.
std::uint8_t disturbanceLabel(const std::vector<MagDisturbance>& list, double t_s);

/// The change of the field in W at time t_s and module position p_W_m: m'_W(t) - m_W + sum of d.
Eigen::Vector3d disturbanceField_W_uT(const std::vector<MagDisturbance>& list, const Environment& env, double t_s,
                                      const Eigen::Vector3d& p_W_m);

/// Checks what the ranges cannot: at most kMaxDisturbances, start_s < end_s, 2 ramp_s <= end_s -
/// start_s, and an inclination change keeping I + delta within [-90, 90] deg. Messages name
/// path[i].key, e.g. "disturbances[1].end_s = 40: must be > start_s = 50".
void validateDisturbances(const std::vector<MagDisturbance>& list, const Environment& env, const std::string& path,
                          std::vector<std::string>& errors);

/// Labels every sample and adds the disturbances to h_B (see the header). No list: the stream is
/// returned unchanged. Throws std::runtime_error naming the disturbance if the module comes within
/// kMinDipoleDistance_m of an active dipole.
TruthStream applyMagDisturbances(TruthStream truth, const std::vector<MagDisturbance>& list, const Environment& env);

}  // namespace imubench::sim
