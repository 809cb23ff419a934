// Fuzz harness of the controller's configuration (mla/deploy/controller_config.hpp, the file of
// `mla control --config`): any text, written to a file, is either refused with a
// std::invalid_argument, or gives a configuration within the documented ranges: the PLC and
// screen endpoints with a port in 1..65535 (0 for a screen on any free port), a positive time
// scale and cycle, watchdog counts of at least one.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "mla/deploy/controller_config.hpp"

namespace {

// The input's file, in a folder of this process' own (relative paths in it resolve there).
const std::filesystem::path& input_file() {
  static const std::filesystem::path file = [] {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("mla-fuzz-controller-config-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir / "controller.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(input_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  mla::deploy::ControllerConfig c;
  try {
    c = mla::deploy::load_controller_config(input_file());
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const bool plc_ok = c.plc.port >= 1 && c.plc.port <= 65535 && !c.plc.host.empty();
  const bool hmi_ok = !c.hmi_listen || (c.hmi_listen->port >= 0 && c.hmi_listen->port <= 65535);
  const double te = c.scenario.controller_period_s;
  const bool timing_ok = std::isfinite(c.time_scale) && c.time_scale > 0.0 && std::isfinite(te) &&
                         te > 0.0 && c.plc_response_timeout_s > 0.0 && c.heartbeat_cycles >= 1 &&
                         c.deadline_misses_to_stop >= 1;
  if (!plc_ok || !hmi_ok || !timing_ok) __builtin_trap();  // accepted, yet out of range
  return 0;
}
