#pragma once
/// The Foxglove WebSocket protocol, server side: what goes on the wire and what comes back
/// (https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md; `foxglove.sdk.v1`, the
/// current Foxglove SDK's name, is the same protocol as `foxglove.websocket.v1`). Text messages
/// are JSON objects with an `op`; binary messages start with an opcode byte and carry
/// little-endian integers. Pure functions, no I/O: the session (foxglove_session.hpp) sends them.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace octosim::foxglove {

inline constexpr std::string_view kSdkSubprotocol = "foxglove.sdk.v1";
inline constexpr std::string_view kLegacySubprotocol = "foxglove.websocket.v1";

/// The subprotocol to answer with, from a Sec-WebSocket-Protocol header ("a, b, c"): the first
/// the client offers that we speak, or nothing.
std::optional<std::string> choose_subprotocol(std::string_view offered);

/// A channel as advertised: its id, topic and JSON Schema (message encoding "json",
/// schema encoding "jsonschema").
struct ChannelInfo {
  std::uint32_t id = 0;
  std::string topic;
  std::string schema_name;
  std::string schema;
};

enum class StatusLevel { info = 0, warning = 1, error = 2 };

std::string server_info(std::string_view name, const std::vector<std::string>& capabilities,
                        std::string_view session_id,
                        const std::vector<std::pair<std::string, std::string>>& metadata);
std::string advertise(const std::vector<ChannelInfo>& channels);
std::string unadvertise(const std::vector<std::uint32_t>& channel_ids);
std::string status(StatusLevel level, std::string_view message, std::string_view id = {});

/// Binary MessageData's header (opcode 0x01, u32 subscription id, u64 log time [ns]); the
/// message's payload follows it in the same WebSocket message.
using MessageDataHeader = std::array<std::uint8_t, 13>;
MessageDataHeader message_data_header(std::uint32_t subscription_id, std::uint64_t log_time_ns);
/// Binary Time (opcode 0x02, u64 time [ns]).
using TimeMessage = std::array<std::uint8_t, 9>;
TimeMessage time_message(std::uint64_t time_ns);

// ---- From the client

struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (subscription id, channel id)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic, encoding, schema_name;
};
struct ClientAdvertise {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
  std::vector<std::uint32_t> channel_ids;
};
/// An op this server does not offer (getParameters, subscribeConnectionGraph, ...): answered
/// with a status, not an error that ends the session.
struct Unsupported {
  std::string op;
};
/// A message that breaks the protocol; `detail` says how.
struct Malformed {
  std::string detail;
};
using ClientText =
    std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise, Unsupported, Malformed>;
ClientText parse_client_text(std::string_view text);

/// A binary client message: MessageData (opcode 0x01) on a channel the client advertised.
struct ClientMessageData {
  std::uint32_t channel_id = 0;
  std::string_view payload;  // into the message given
};
using ClientBinary = std::variant<ClientMessageData, Unsupported, Malformed>;
ClientBinary parse_client_binary(std::string_view bytes);

}  // namespace octosim::foxglove
