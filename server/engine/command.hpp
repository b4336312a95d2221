#pragma once
/// Live commands to a running run (README, "WebSocket"). Parsed and
/// validated at the edge (engine/command_json.hpp); past it only these types.

#include <array>
#include <string>
#include <variant>

namespace octosim::engine {

struct SetpointCommand {
  std::array<double, 4> target{0, 0, 1.5, 0};  // x, y, z [m], psi [rad]
  double blend = 2.0;                          // quintic blend [s]
};
struct PauseCommand {};
struct ResumeCommand {};
struct PaceCommand {
  double value = 1.0;  // 0: as fast as possible; p: p × real time
};
struct GustCommand {
  std::array<double, 3> accel{0, 0, 0};  // [m/s²], like W
  double duration = 1.0;                 // [s]
};
struct FaultCommand {
  int rotor = 1;               // 1..8
  double effectiveness = 0.0;  // 0..1
  bool known_to_allocator = true;
};
struct MassCommand {
  double scale = 1.0;  // relative to the nominal mass
};

using CommandBody = std::variant<SetpointCommand, PauseCommand, ResumeCommand, PaceCommand, GustCommand,
                                 FaultCommand, MassCommand>;

struct Command {
  std::string id;  // the client's, echoed in the ack
  CommandBody body;
};

/// "setpoint", "pause", ... as in the JSON messages.
inline const char* command_name(const CommandBody& body) {
  static constexpr const char* kNames[] = {"setpoint", "pause", "resume", "pace", "gust", "fault", "mass"};
  return kNames[body.index()];
}

}  // namespace octosim::engine
