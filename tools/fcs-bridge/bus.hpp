// fcs-bridge's bus side: one DomainParticipant ("fcs-bridge") with a reader on every FCS topic and,
// when clients may publish them, writers of fcs/fault_command and fcs/parameter_request, on the services' bus
// (fcs/service/raw.hpp). Readers carry the raw CDR bytes; their handlers copy each sample into the bus
// queue and return: they never wait for the websocket thread, so a slow client cannot reach the loop.
#pragma once

#include "fcs/dds/participant.hpp"

#include "fcs/bridge/core.hpp"
#include "fcs/bridge/queues.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fcs::bridge {

class Bus {
 public:
  // The QoS profiles must be loaded (recording::join_bus_config). Throws std::runtime_error.
  // Joins as p.name in p.run's partitions (every run for kAnyRun: fault commands then reach each one).
  Bus(const dds::ParticipantOptions& p, SharedDropOldestQueue<BusSample>& queue, bool fault_writer,
      bool parameter_writer);
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // What DDS itself lost (never received: a gap the writer could no longer repair) or rejected (no
  // room in a reader's history) on each topic so far; "" when nothing.
  std::string dds_losses() const;

  // Publishes a fault command's CDR bytes; false (why says so) when there is no writer or DDS refuses it.
  bool write_fault_command(const std::vector<std::uint8_t>& bytes, std::string& why);
  bool write_parameter_request(const std::vector<std::uint8_t>& bytes, std::string& why);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fcs::bridge
