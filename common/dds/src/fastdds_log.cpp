#include "fcs/dds/fastdds_log.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <memory>
#include <mutex>

namespace fcs::dds {

namespace {

namespace fastdds = eprosima::fastdds::dds;

std::mutex g_mutex;
std::shared_ptr<spdlog::logger> g_logger;  // where the entries go; null: spdlog's default logger
bool g_routed = false;

class SpdlogConsumer final : public fastdds::LogConsumer {
 public:
  void Consume(const fastdds::Log::Entry& e) override {
    std::shared_ptr<spdlog::logger> logger;
    {
      std::lock_guard<std::mutex> lock(g_mutex);
      logger = g_logger ? g_logger : spdlog::default_logger();
    }
    const spdlog::level::level_enum level = e.kind == fastdds::Log::Kind::Error     ? spdlog::level::err
                                            : e.kind == fastdds::Log::Kind::Warning ? spdlog::level::warn
                                                                                    : spdlog::level::info;
    const char* category = e.context.category != nullptr ? e.context.category : "log";
    logger->log(level, "Fast DDS {}: {}", category, e.message);
  }
};

void install(std::shared_ptr<spdlog::logger> logger) {
  static std::once_flag once;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    g_logger = std::move(logger);
    g_routed = true;
  }
  std::call_once(once, [] {
    fastdds::Log::ClearConsumers();
    fastdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
  });
}

}  // namespace

void route_fastdds_log_to_default_logger() { install(nullptr); }

void route_fastdds_log(const std::string& program) {
  auto logger = spdlog::get("fastdds");
  if (!logger) logger = spdlog::stderr_logger_mt("fastdds");
  logger->set_pattern(program + ": %v");
  logger->flush_on(spdlog::level::info);
  install(std::move(logger));
}

void route_fastdds_log_if_unrouted() {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_routed) return;
  }
  route_fastdds_log(program_invocation_short_name);
}

void flush_fastdds_log() { fastdds::Log::Flush(); }

}  // namespace fcs::dds
