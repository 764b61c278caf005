#include "slider/node/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace slider::log {

void init(const std::string& component, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(component);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

}  // namespace slider::log
