#pragma once
/// The teacher's view of a class: every live run with its record (owner, scenario, controller)
/// and its engine track (state, latest position against the reference, a short x-y trace), and
/// one command sent to every running run at once, each run recording it as its own event.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "engine/command.hpp"
#include "engine/live_track.hpp"
#include "service/run_service.hpp"

namespace octosim::service {

struct ClassTile {
  store::RunRecord record;  // without its config
  engine::LiveTrack track;
};

/// Live runs (queued or running in the engine and in the store), oldest first: two indexed
/// store reads on the service's executor, then one lock per run in the engine.
void class_tiles(RunService& service, double window, std::size_t max_points,
                 std::function<void(Outcome<std::vector<ClassTile>>)> reply);

struct BroadcastAck {
  std::string run;
  engine::CommandReply reply;  // ok with its t, or refused with its detail
};

/// Sends `command` to every run running now (a queued run has no flight to apply it to yet);
/// `reply` gets one ack per run, in id order, once every run has answered.
void broadcast_command(RunService& service, const engine::Command& command,
                       std::function<void(std::vector<BroadcastAck>)> reply);

}  // namespace octosim::service
