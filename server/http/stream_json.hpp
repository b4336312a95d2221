#pragma once
/// The WebSocket JSON of a live run (README, "WebSocket"), written from the engine's
/// typed messages (engine/stream_encoder.hpp):
///   {"type":"hello","run":{...config,"id","status","progress","t"},"columns":[...],
///    "history":[[...],...],"events":[{event},...]}
///   {"type":"frame","t","progress","rows":[[...],...]}
///   {"type":"event","t","kind","detail"}
///   {"type":"ack","id","command","t"}  or  {"type":"error","id","detail"}
///   {"type":"end","status","metrics":{...},"t","reason"?}
///   {"type":"internals","axis","controller","t","step",...}  (engine/internals_json.hpp)
/// Keys come out in alphabetical order (nlohmann::json's object); a paused run's hello shows
/// the status "paused"; an end carries its reason unless the run completed.

#include <nlohmann/json_fwd.hpp>

#include "engine/stream_encoder.hpp"

namespace octosim::http {

nlohmann::json hello_message(const engine::HelloData& hello);
nlohmann::json frame_message(const engine::FrameData& frame);
nlohmann::json event_message(const engine::FlightEvent& event);
nlohmann::json reply_message(const engine::CommandReply& reply);
nlohmann::json end_message(const engine::RunEnd& end);
/// {"type":"internals", ...engine::internals_to_json}
nlohmann::json internals_message(const engine::InternalsSnapshot& snapshot);

/// The JSON text of each message (compact; invalid UTF-8 replaced, never thrown). Stateless.
class JsonStreamEncoder final : public engine::StreamEncoder {
 public:
  Text hello(const engine::HelloData& hello) const override;
  Text frame(const engine::FrameData& frame) const override;
  Text event(const engine::FlightEvent& event) const override;
  Text reply(const engine::CommandReply& reply) const override;
  Text end(const engine::RunEnd& end) const override;
  Text internals(const engine::InternalsSnapshot& snapshot) const override;
};

}  // namespace octosim::http
