#include "foxglove/foxglove_protocol.hpp"

#include <limits>
#include <nlohmann/json.hpp>

namespace octosim::foxglove {

using nlohmann::json;

namespace {

std::string dump(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

void put_le(std::uint8_t* out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint64_t get_le(const char* in, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{static_cast<unsigned char>(in[i])} << (8 * i);
  return v;
}

/// A JSON number that is a whole u32 (ids), or nothing.
std::optional<std::uint32_t> u32(const json& j) {
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v <= std::numeric_limits<std::uint32_t>::max()) return static_cast<std::uint32_t>(v);
  } else if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if (v >= 0 && v <= std::numeric_limits<std::uint32_t>::max()) return static_cast<std::uint32_t>(v);
  }
  return std::nullopt;
}

template <class F>
std::optional<std::string> for_each_in(const json& doc, const char* key, F&& each) {
  auto it = doc.find(key);
  if (it == doc.end() || !it->is_array()) return std::string(key) + " must be an array";
  for (const auto& e : *it)
    if (auto error = each(e)) return error;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> choose_subprotocol(std::string_view offered) {
  while (!offered.empty()) {
    const auto comma = offered.find(',');
    const std::string_view one = trim(offered.substr(0, comma));
    if (one == kSdkSubprotocol || one == kLegacySubprotocol) return std::string(one);
    if (comma == std::string_view::npos) break;
    offered.remove_prefix(comma + 1);
  }
  return std::nullopt;
}

std::string server_info(std::string_view name, const std::vector<std::string>& capabilities,
                        std::string_view session_id,
                        const std::vector<std::pair<std::string, std::string>>& metadata) {
  json meta = json::object();
  for (const auto& [k, v] : metadata) meta[k] = v;
  return dump({{"op", "serverInfo"},
               {"name", name},
               {"capabilities", capabilities},
               {"supportedEncodings", {"json"}},
               {"metadata", meta},
               {"sessionId", session_id}});
}

std::string advertise(const std::vector<ChannelInfo>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "jsonschema"}});
  return dump({{"op", "advertise"}, {"channels", std::move(list)}});
}

std::string unadvertise(const std::vector<std::uint32_t>& channel_ids) {
  return dump({{"op", "unadvertise"}, {"channelIds", channel_ids}});
}

std::string status(StatusLevel level, std::string_view message, std::string_view id) {
  json j = {{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}};
  if (!id.empty()) j["id"] = id;
  return dump(j);
}

MessageDataHeader message_data_header(std::uint32_t subscription_id, std::uint64_t log_time_ns) {
  MessageDataHeader h{};
  h[0] = 0x01;
  put_le(h.data() + 1, subscription_id, 4);
  put_le(h.data() + 5, log_time_ns, 8);
  return h;
}

TimeMessage time_message(std::uint64_t time_ns) {
  TimeMessage m{};
  m[0] = 0x02;
  put_le(m.data() + 1, time_ns, 8);
  return m;
}

ClientText parse_client_text(std::string_view text) {
  json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) return Malformed{"a text message must be a JSON object"};
  auto op_it = doc.find("op");
  if (op_it == doc.end() || !op_it->is_string()) return Malformed{"a message needs a string \"op\""};
  const std::string op = *op_it;
  if (op == "subscribe") {
    Subscribe s;
    auto error = for_each_in(doc, "subscriptions", [&](const json& e) -> std::optional<std::string> {
      if (!e.is_object() || !e.contains("id") || !e.contains("channelId"))
        return "each subscription needs an id and a channelId";
      const auto id = u32(e["id"]), channel = u32(e["channelId"]);
      if (!id || !channel) return "subscription and channel ids are integers in [0, 2^32)";
      s.subscriptions.emplace_back(*id, *channel);
      return std::nullopt;
    });
    if (error) return Malformed{"subscribe: " + *error};
    return s;
  }
  if (op == "unsubscribe") {
    Unsubscribe u;
    auto error = for_each_in(doc, "subscriptionIds", [&](const json& e) -> std::optional<std::string> {
      const auto id = u32(e);
      if (!id) return "subscription ids are integers in [0, 2^32)";
      u.subscription_ids.push_back(*id);
      return std::nullopt;
    });
    if (error) return Malformed{"unsubscribe: " + *error};
    return u;
  }
  if (op == "advertise") {
    ClientAdvertise a;
    auto error = for_each_in(doc, "channels", [&](const json& e) -> std::optional<std::string> {
      if (!e.is_object()) return "each channel is an object";
      const auto id = e.contains("id") ? u32(e["id"]) : std::nullopt;
      if (!id) return "each channel needs an integer id";
      ClientChannel c;
      c.id = *id;
      if (!e.contains("topic") || !e["topic"].is_string()) return "each channel needs a string topic";
      if (!e.contains("encoding") || !e["encoding"].is_string())
        return "each channel needs a string encoding";
      c.topic = e["topic"];
      c.encoding = e["encoding"];
      if (auto it = e.find("schemaName"); it != e.end() && it->is_string()) c.schema_name = *it;
      a.channels.push_back(std::move(c));
      return std::nullopt;
    });
    if (error) return Malformed{"advertise: " + *error};
    return a;
  }
  if (op == "unadvertise") {
    ClientUnadvertise u;
    auto error = for_each_in(doc, "channelIds", [&](const json& e) -> std::optional<std::string> {
      const auto id = u32(e);
      if (!id) return "channel ids are integers in [0, 2^32)";
      u.channel_ids.push_back(*id);
      return std::nullopt;
    });
    if (error) return Malformed{"unadvertise: " + *error};
    return u;
  }
  return Unsupported{op};
}

ClientBinary parse_client_binary(std::string_view bytes) {
  if (bytes.empty()) return Malformed{"an empty binary message"};
  const auto opcode = static_cast<unsigned char>(bytes[0]);
  if (opcode != 0x01) return Unsupported{"binary opcode " + std::to_string(opcode)};
  if (bytes.size() < 5) return Malformed{"a MessageData needs a 4-byte channel id"};
  ClientMessageData m;
  m.channel_id = static_cast<std::uint32_t>(get_le(bytes.data() + 1, 4));
  m.payload = bytes.substr(5);
  return m;
}

}  // namespace octosim::foxglove
