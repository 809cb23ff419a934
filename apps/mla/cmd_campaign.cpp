// `mla campaign`: operability campaigns on Dask distributed (docs/campaign.md). The driver is
// Python (the openmla package, `python3 -m openmla.campaign`); this command checks the flags
// like every other command, then replaces itself with that interpreter:
//   mla campaign run --matrix M --out DIR [--workers N | --scheduler tcp://HOST:8786 | --serial]
//                    [--retry-failed]
//   mla campaign operability DIR [--success-threshold X]
// The package is found in the build tree (build/python) when the tool runs from it, else where
// `cmake --install` put it; PYTHONPATH keeps its other entries after it.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_flags.hpp"
#include "command_registry.hpp"

namespace {

namespace fs = std::filesystem;

struct CampaignArgs {
  std::string matrix, out, scheduler, dir;
  int workers = 2;
  bool serial = false, retry_failed = false;
  double success_threshold = 0.8;
};

// The folder holding the openmla package: the build tree's, else the installed one.
std::string package_parent() {
  if (fs::is_directory(fs::path(MLA_PYTHON_BUILD_DIR) / "openmla")) return MLA_PYTHON_BUILD_DIR;
  return MLA_PYTHON_INSTALL_DIR;
}

int exec_python(const std::vector<std::string>& args) {
  std::string path = package_parent();
  if (const char* old = std::getenv("PYTHONPATH"); old != nullptr && *old != '\0') {
    path += ':';
    path += old;
  }
  if (setenv("PYTHONPATH", path.c_str(), 1) != 0) {
    std::cerr << "mla campaign: cannot set PYTHONPATH: " << std::strerror(errno) << '\n';
    return 1;
  }
  std::vector<std::string> argv_s = {MLA_PYTHON_EXECUTABLE, "-m", "openmla.campaign"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  execv(MLA_PYTHON_EXECUTABLE, argv.data());
  std::cerr << "mla campaign: cannot start " << MLA_PYTHON_EXECUTABLE << ": "
            << std::strerror(errno) << '\n';
  return 1;
}

mla::cli::CommandGroupRegistration group{
    "campaign", "operability campaigns on Dask (docs/campaign.md): run, operability"};

mla::cli::CommandRegistration run_reg{
    "campaign run", "run the closed-loop connection cases of a matrix (results.jsonl)",
    [](CLI::App& app) {
      auto a = std::make_shared<CampaignArgs>();
      app.add_option("--matrix", a->matrix, "campaign matrix (YAML, docs/campaign.md)")->required();
      app.add_option("--out", a->out, "campaign folder (results.jsonl, resumed)")->required();
      CLI::Option* workers = mla::cli::add_integer(
          app, "--workers", a->workers, 1, 1024, "workers of the embedded LocalCluster (default 2)");
      CLI::Option* scheduler =
          app.add_option("--scheduler", a->scheduler, "a running Dask scheduler (tcp://HOST:8786)");
      CLI::Option* serial = app.add_flag("--serial", a->serial, "run the cases here, one by one");
      workers->excludes(scheduler)->excludes(serial);
      scheduler->excludes(serial);
      app.add_flag("--retry-failed", a->retry_failed, "run the cases recorded as failed again");
      return std::function<int()>([a, workers, scheduler, serial]() -> int {
        std::vector<std::string> args = {"run", "--matrix", a->matrix, "--out", a->out};
        if (workers->count() > 0) args.insert(args.end(), {"--workers", std::to_string(a->workers)});
        if (scheduler->count() > 0) args.insert(args.end(), {"--scheduler", a->scheduler});
        if (serial->count() > 0) args.emplace_back("--serial");
        if (a->retry_failed) args.emplace_back("--retry-failed");
        return exec_python(args);
      });
    }};

mla::cli::CommandRegistration operability_reg{
    "campaign operability", "operability tables, envelopes, heat maps and report of a campaign",
    [](CLI::App& app) {
      auto a = std::make_shared<CampaignArgs>();
      app.add_option("dir", a->dir, "campaign folder (results.jsonl)")->required();
      mla::cli::add_number(app, "--success-threshold", a->success_threshold, {1e-9, 1.0},
                           "success rate from which a cell is operable (default 0.8)");
      return std::function<int()>([a]() -> int {
        std::ostringstream threshold;
        threshold << std::setprecision(17) << a->success_threshold;
        return exec_python({"operability", a->dir, "--success-threshold", threshold.str()});
      });
    }};

}  // namespace
