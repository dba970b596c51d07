#pragma once
// The calibration window (scenario key calibration_window): the magnetometer samples the batch
// ellipsoid fit sees, and where the paper's convergence count (fig. 8) starts: at its first sample.
//
//   handheld    every sample whose truth phase is handheld (the calibration shake; the default)
//   phases      every sample whose phase is one of a listed set, e.g. "handheld, figure8"
//   time_range  every sample with start_s <= t - t_0 <= end_s (t_0: the first sample)

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"

namespace imubench::eval {

struct CalibrationWindowParams {
  enum class Window { kHandheld, kPhases, kTimeRange };

  Window window = Window::kHandheld;  ///< which samples the ellipsoid fit sees
  std::string phases = "handheld";    ///< window phases: phase names separated by commas or spaces
  double start_s = 0.0;               ///< window time_range: first time after the first sample (s)
  double end_s = 0.0;                 ///< window time_range: last time after the first sample (s)
  double paper_count_hold_s = 0.5;    ///< the paper's count: how long |h^| must hold the level (s)

  template <class V>
  void visit(V& v) {
    v.choice(Choice<Window>{"window",
                            {{"handheld", Window::kHandheld}, {"phases", Window::kPhases},
                             {"time_range", Window::kTimeRange}},
                            "samples of the ellipsoid fit: the hand-held phase, listed phases, or a time range"},
             window);
    v.value({"phases", "-", 1.0, Range::any(),
             "window phases: names separated by commas (rest, handheld, place, desk_rotation, pause, turntable, "
             "free_acceleration, tilt, figure8)"},
            phases);
    v.value({"start_s", "s", 1.0, Range::atLeast(0), "window start after the first sample (time_range)"}, start_s);
    v.value({"end_s", "s", 1.0, Range::atLeast(0), "window end after the first sample (time_range)"}, end_s);
    v.value({"paper_count_hold_s", "s", 1.0, Range::atLeast(0),
             "the paper's convergence count: |h^| must stay on the converged side of the level this long"},
            paper_count_hold_s);
  }

  /// Every name in phases is a phase; end_s > start_s for time_range.
  void validate(const std::string& path, std::vector<std::string>& errors) const;
};

/// The phases named in a list ("handheld, figure8"); names that are no phase go to *unknown.
std::vector<Phase> parsePhaseList(const std::string& list, std::vector<std::string>* unknown = nullptr);

/// 1 for the samples inside the window, 0 elsewhere; t_s and phase are sample-aligned (the shorter rules).
std::vector<std::uint8_t> calibrationWindowMask(std::span<const double> t_s, std::span<const Phase> phase,
                                        const CalibrationWindowParams& params);

/// Where the paper's convergence count starts and how many samples its level must hold.
struct PaperCountWindow {
  std::size_t start = 0;         ///< the first sample of the calibration window (0 if it is empty)
  std::size_t hold_samples = 1;  ///< paper_count_hold_s in samples at the stream's mean rate, at least 1
};

/// PaperCountWindow of a stream (t_s and phase sample-aligned).
PaperCountWindow paperCountWindow(std::span<const double> t_s, std::span<const Phase> phase,
                                  const CalibrationWindowParams& params);

/// The window in words for reports, e.g. "handheld", "phases handheld, figure8", "t = 5.0 to 10.0 s".
std::string calibrationWindowText(const CalibrationWindowParams& params);

}  // namespace imubench::eval
