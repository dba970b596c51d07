#include "imubench/app/twin_command.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <sstream>

#include "imubench/app/benchmark.hpp"
#include "imubench/app/errors.hpp"
#include "imubench/app/log_reader.hpp"
#include "imubench/app/run_folder.hpp"
#include "imubench/app/twin_report.hpp"

namespace fs = std::filesystem;

namespace imubench::app {

const char* const kTwinUsage =
    "usage: imubench twin LOG|FOLDER [--config FILE.yaml] [--profile FILE.yaml] [--seeds N] [--out DIR]\n"
    "                     [--force] [--no-plots] [--diagnostics] [--threads N]\n"
    "\n"
    "A recorded trial against its simulated twin: the device identified from the log (or --profile,\n"
    "as `imubench identify` writes it), the log's reference motion driven through MuJoCo, measured by\n"
    "that profile with N sensor seeds, and every configured estimator run on the real log and on each\n"
    "twin, scored with the same protocol. Writes summary.md (the twin's truth residuals; per estimator\n"
    "the real and simulated RMSE and their ratio), twin.csv, profile.yaml and PNGs (heading error real\n"
    "against simulated; real against simulated gyroscope and field). The log needs its reference\n"
    "orientation and position. Over a FOLDER: a sub-folder per log and one table of every trial.\n"
    "\n"
    "options:\n"
    "  --config FILE   estimators, layout and scoring, as for replay (default: replay's defaults)\n"
    "  --profile FILE  the device profile to simulate with (default: identified from each log)\n"
    "  --seeds N       sensor seeds per twin (default 3)\n"
    "  --out DIR       output folder (default: results/twin/<log name>, or results/twin/<folder name>)\n"
    "  --force         replace an existing output folder (only once the new one is complete)\n"
    "  --threads N     worker threads (default: all hardware threads); results do not depend on it\n"
    "  --no-plots      skip the PNGs\n"
    "  --diagnostics   also est_<name>_real.csv and est_<name>_twin<seed>.csv (replay's estimate and\n"
    "                  diagnostic channels of the real log and of every twin) and twin_reference.csv\n"
    "  -h, --help      this text\n";

namespace {

unsigned positive(const std::string& flag, const std::string& text) {
  unsigned value = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || value == 0) {
    throw InputError(flag + " " + text + ": expected a whole number >= 1");
  }
  return value;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int twinCommand(const std::vector<std::string>& args, std::ostream& out) {
  std::optional<std::string> input, config_path, profile_path, out_path;
  unsigned seeds = 3, threads = 0;
  bool force = false, plots = true, diagnostics = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto next = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw InputError(a + " needs a value (see imubench twin --help)");
      return args[++i];
    };
    if (a == "-h" || a == "--help") {
      out << kTwinUsage;
      return 0;
    } else if (a == "--config") {
      config_path = next();
    } else if (a == "--profile") {
      profile_path = next();
    } else if (a == "--seeds") {
      seeds = positive(a, next());
    } else if (a == "--threads") {
      threads = positive(a, next());
    } else if (a == "--out") {
      out_path = next();
    } else if (a == "--force") {
      force = true;
    } else if (a == "--diagnostics") {
      diagnostics = true;
    } else if (a == "--no-plots") {
      plots = false;
    } else if (!a.empty() && a[0] == '-') {
      throw InputError("unknown option " + a + " (see imubench twin --help)");
    } else if (input) {
      throw InputError("one LOG or FOLDER at a time (got " + *input + " and " + a + ")");
    } else {
      input = a;
    }
  }
  if (!input) throw InputError("missing LOG or FOLDER (see imubench twin --help)");
  const ReplayConfig config = config_path ? loadReplayConfig(*config_path) : defaultReplayConfig();
  std::optional<LoadedProfile> profile;
  std::string profile_text;
  if (profile_path) {
    profile = loadDeviceProfile(*profile_path);
    profile_text = readText(*profile_path);
  }
  const bool folder = fs::is_directory(*input);
  const std::vector<fs::path> logs = folder ? benchmarkLogs(*input) : std::vector<fs::path>{*input};
  const fs::path target = out_path ? fs::path(*out_path)
                                   : fs::path("results") / "twin" / (folder ? fs::path(*input).lexically_normal().filename()
                                                                            : fs::path(logStem(*input)));
  // every log read and checked for a reference before anything is simulated or written
  std::vector<RecordedLog> recorded;
  for (const auto& path : logs) {
    recorded.push_back(readLog(path, config.log));
    requireTwinReference(recorded.back());
  }
  RunFolder run(target, force);
  std::vector<TwinTrial> trials;
  trials.reserve(recorded.size());
  for (const RecordedLog& log : recorded) {
    out << "twin: " << log.path.string() << " (" << seeds << " seeds)\n" << std::flush;
    trials.push_back(runTwin(log, config, profile ? &*profile : nullptr, static_cast<int>(seeds), threads,
                             diagnostics));
    const fs::path dir = folder ? run.dir() / trials.back().name : run.dir();
    fs::create_directories(dir);
    writeTwinTrial(dir, trials.back(), profile_text, plots, threads);
    if (diagnostics) writeTwinDiagnostics(dir, trials.back());
    // the streams are not needed once the trial's figures are drawn
    for (TwinEstimate& e : trials.back().estimates) {
      EstimatorResult freed;
      freed.spec = e.real.result.spec;
      e.real.result = std::move(freed);
      e.first_twin = {};
      e.later_twins.clear();
    }
    trials.back().twin_log = {};
  }
  if (folder) {
    std::vector<const TwinTrial*> all;
    for (const auto& t : trials) all.push_back(&t);
    writeText(run.dir() / "summary.md", twinFolderMarkdown(all, *input));
    writeText(run.dir() / "twin.csv", twinCsv(all));
  }
  run.commit();
  out << "twin: " << run.target().string() << "/summary.md\n";
  return 0;
}

}  // namespace imubench::app
